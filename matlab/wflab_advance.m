function [power_w, rotor_u_ms] = wflab_advance(sim, steps, ct, yaw_deg)
% WFLAB_ADVANCE  Many time steps with constant inputs, in one C++ loop (fast-forward).
%
%   [power_w, rotor_u_ms] = wflab_advance(sim, steps, ct, yaw_deg)
%
%   As `steps` calls of wflab_step(sim, ct, yaw_deg) (the same state afterwards, bit for bit),
%   without returning to MATLAB between steps and without recording. Returns the outputs of the
%   last step (N x 1). On a wflab:numerical error the state is the one from before the call.
%
%   See also wflab_step, wflab_run.
if nargin < 3
  ct = 2;
end
if nargin < 4
  yaw_deg = 0;
end
[power_w, rotor_u_ms] = wflab_mex('advance', sim, steps, ct, yaw_deg);
end
