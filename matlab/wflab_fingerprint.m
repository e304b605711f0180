function fp = wflab_fingerprint(c)
% WFLAB_FINGERPRINT  The physics fingerprint of a case, as 16 hexadecimal digits.
%
%   fp = wflab_fingerprint(c)     % c: a case file name or case struct
%
%   A hash of everything that defines the flow model (grid, constants, inflow, turbine layout),
%   not of the name or the solver settings. Checkpoints carry it: a checkpoint is refused by a
%   case of another fingerprint. Two cases with the same fingerprint simulate the same physics.
%
%   See also wflab_case, wflab_case_from_wp, wflab_save_state.
fp = wflab_mex('fingerprint', c);
end
