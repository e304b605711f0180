function wflab_save_state(sim, path)
% WFLAB_SAVE_STATE  Writes a simulator's state as a checkpoint (the CLI's --save-state format).
%
%   wflab_save_state(sim, 'spinup.ckpt')
%
%   The full state (u, v, p, the last solution and the two before it, time, step count) and
%   the case's physics fingerprint, bit-exactly and atomically (format: docs/outputs.md). It
%   loads with wflab_load_state, `wflab run --load-state` and Python's
%   wflab.Simulator.load_state, and the run continues bit-identically.
%
%   Errors: wflab:io if the file cannot be written; wflab:numerical if the state holds a NaN or
%   Inf; wflab:handle for a stale handle.
%
%   See also wflab_load_state, wflab_run.
wflab_mex('save_state', sim, path);
end
