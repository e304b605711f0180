function [ts, summary, final] = wflab_run(c, varargin)
% WFLAB_RUN  A closed-loop run of a built-in controller, as `wflab run --controller`.
%
%   ts = wflab_run(c, 'controller', 'sfo', 'duration', 1000, 'state', sim)
%   [ts, summary, final] = wflab_run(c, 'duration', s, ...)
%
%   c is a case file name or struct. Options (name, value pairs):
%     'duration'        run length [s], a whole number of time steps (required)
%     'controller'      a registered controller (default 'greedy'; wflab_controller_names)
%     'settings'        struct of its settings, the keys of cases/controllers/<name>.yaml
%                       (nested structs for dotted keys), as `--set key=value`
%     'state'           where the run starts: [] (uniform flow, default), a simulator handle
%                       (its current state; the simulator is not changed) or a checkpoint file
%     'estimator'       flow estimator of model-based controllers (default 'perfect';
%                       'open_loop', 'enkf': docs/estimation.md)
%     'estimator_config' its settings, as `--estimator-config`: a YAML file name or a struct
%                       of the same shape, e.g. struct('enkf', struct('members', 50),
%                       'measurements', struct('power', struct('sigma_w', 2e4)), 'warmup_s', 300)
%     'faults'          sensor drop-outs, stuck sensors and turbine trips, as `--faults`: a
%                       YAML file name or a struct array, e.g.
%                       struct('type', 'trip', 'turbine', 5, 'from_s', 600, 'to_s', 1200)
%     'compare_greedy'  also run greedy from the same state for the metrics (default true)
%     'out'             a folder to write the CLI's result files into (timeseries.csv,
%                       fields.csv, summary.json), after a complete run
%     'save_state'      a checkpoint file of the final state
%     'snapshot_every'  u, v every N steps into OUT/snapshots/ (needs 'out'; default 0)
%
%   The run is harness::run_case, the code of `wflab run`: the same bounds, timing, metrics
%   and summary. Returns ts, the columns of timeseries.csv as a struct of column vectors
%   (ts.t_s, ts.P_total_W, ts.P_1_W, ..., ts.U_1_ms, ..., ts.CT_1, ..., ts.yaw_1_deg, ...,
%   ts.update_s, and the controller's own columns); summary, summary.json as a struct; final,
%   a new simulator handle at the final state with the last inputs.
%
%   Errors: wflab:config for bad options (the CLI's messages), wflab:numerical if the run
%   fails, wflab:io if an output cannot be written. The run cannot be interrupted with Ctrl-C.
%
%   See also wflab_step, wflab_controller_names, wflab_simulator.
if nargout > 2
  [ts, summary, id] = wflab_mex('run', c, varargin{:});
  final = wflab_handle(id, 'simulator');
elseif nargout > 1
  [ts, summary] = wflab_mex('run', c, varargin{:});
else
  ts = wflab_mex('run', c, varargin{:});
end
end
