function st = wflab_steady(c)
% WFLAB_STEADY  The steady solve of a case, for wflab_steady_solve.
%
%   st = wflab_steady(c)          % c: a case file name or case struct
%
%   Holds its own model (never a plant) and the last steady state: each wflab_steady_solve
%   starts Newton from the previous one (the first time-steps from uniform flow with the
%   inputs held until the flow settles, then Newton). The solve and its gradient are
%   `wflab optimize`'s (optim::SteadyObjective, docs/optimum.md). st is a wflab_handle.
%
%   Errors: wflab:config for a bad case or one without turbines.
%
%   See also wflab_steady_solve.
st = wflab_handle(wflab_mex('steady', c), 'steady');
end
