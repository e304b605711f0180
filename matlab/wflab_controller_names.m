function names = wflab_controller_names()
% WFLAB_CONTROLLER_NAMES  The registered controllers wflab_run can run, as a cell of names.
%
%   See also wflab_run.
names = wflab_mex('controller_names');
end
