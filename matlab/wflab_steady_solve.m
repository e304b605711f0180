function [power_w, grad, info, sim] = wflab_steady_solve(st, ct, yaw_deg)
% WFLAB_STEADY_SOLVE  The steady state of held inputs, its powers and the exact gradient.
%
%   [power_w, grad, info, sim] = wflab_steady_solve(st, ct, yaw_deg)
%
%   st from wflab_steady; ct (C'_T) and yaw_deg [deg]: a number for every turbine or one each.
%   Solves F_ss(X, q) = 0 (controllers.md eq. 0.2) and returns
%     power_w       N x 1 turbine powers [W] at the steady state
%     grad.ct       N x 1 dP_farm/dC'_T_i [W]      (the adjoint of the SFO sensitivity,
%     grad.yaw_deg  N x 1 dP_farm/dyaw_i [W/deg]    S' * 1, controllers.md eq. 1.2)
%     info          farm_power_w, converged, residual, newton_iterations, time_steps,
%                   solve_s, gradient_s
%     sim           a new simulator handle at the steady state (to read its fields or step on)
%   The gradient is computed only when asked for (nargout >= 2).
%
%   Errors: wflab:config for inputs out of range (C'_T in [0, 10], |yaw| < 90 deg),
%   wflab:numerical if the steady solve does not converge; wflab:handle for a stale handle.
%
%   See also wflab_steady, wflab_run.
if nargin < 2
  ct = 2;
end
if nargin < 3
  yaw_deg = 0;
end
if nargout > 3
  [power_w, grad, info, id] = wflab_mex('steady_solve', st, ct, yaw_deg);
  sim = wflab_handle(id, 'simulator');
elseif nargout == 3
  [power_w, grad, info] = wflab_mex('steady_solve', st, ct, yaw_deg);
elseif nargout == 2
  [power_w, grad] = wflab_mex('steady_solve', st, ct, yaw_deg);
else
  power_w = wflab_mex('steady_solve', st, ct, yaw_deg);
end
end
