function sim = wflab_load_state(c, path)
% WFLAB_LOAD_STATE  A simulator at the state of a checkpoint of this case.
%
%   sim = wflab_load_state(c, 'spinup.ckpt')
%
%   c is a case file name or struct; the checkpoint may come from wflab_save_state,
%   `wflab run --save-state` or Python's Simulator.save_state. Time and step count continue
%   from the checkpoint; the last inputs read C'_T 2, yaw 0 (a checkpoint holds no inputs).
%
%   Errors: wflab:config (with the CLI's message) if the file is missing, not a checkpoint,
%   damaged, or of another grid or case (physics fingerprint).
%
%   See also wflab_save_state, wflab_simulator, wflab_fingerprint.
sim = wflab_handle(wflab_mex('load_state', c, path), 'simulator');
end
