function [power_w, rotor_u_ms] = wflab_step(sim, ct, yaw_deg)
% WFLAB_STEP  One time step of the plant, as WFSim_timestepping.
%
%   [power_w, rotor_u_ms] = wflab_step(sim, ct, yaw_deg)
%   [power_w, rotor_u_ms] = wflab_step(sim)          % C'_T 2, yaw 0 (greedy)
%
%   ct       C'_T of every turbine: a number for all, or one per turbine (a vector).
%   yaw_deg  yaw [deg], a number for all or one per turbine.
%
%   Returns the turbine powers [W] and the rotor-mean streamwise velocities [m/s] of this step,
%   computed from the state at its start (spec §4.3), as new N x 1 columns: the P_i_W and U_i_ms
%   columns of the CLI's timeseries.csv. The state advances by one sampling time h.
%
%   Errors: wflab:config for inputs of the wrong size or out of the plant's ranges
%   (C'_T in [0, 10], |yaw| < 90 deg); wflab:numerical if the step fails (the state is then
%   unchanged); wflab:handle for a stale handle.
%
%   See also wflab_simulator, wflab_fields, wflab_run.

% wflab_step is a MEX function (build/matlab/wflab_step.mex, a link to wflab_mex.mex: a .m wrapper
% would add about 15 us per step in Octave); this file holds its help text and runs only if the
% link is missing.
error('wflab:internal', 'wflab_step.mex is missing next to %s: build with make build (docs/matlab.md)', mfilename('fullpath'));
end
