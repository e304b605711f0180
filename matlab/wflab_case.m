function c = wflab_case(path_or_struct)
% WFLAB_CASE  A validated wflab case, from a case file or a struct in its layout.
%
%   c = wflab_case('cases/paper_3x3.yaml')
%   c = wflab_case(s)
%
%   Returns a struct with every key of a case file, defaults filled in (c.domain.nx,
%   c.inflow.u_ms, c.farm.turbines{k}.x_m, ...: the schema of docs/cases.md). Edit it and pass it
%   to wflab_simulator, wflab_run, wflab_steady or wflab_case again; every wflab function that
%   takes a case takes a file name or such a struct. Lists with objects (farm.turbines) are cells
%   of structs; a struct array with two or more elements is read as a list too.
%
%   Checked as the CLI checks a case file: unknown keys (with a "did you mean"), wrong types,
%   missing required keys and every rule of the model (turbines inside the domain, rotor cells,
%   ...) raise the error wflab:config with the CLI's message, naming each key, value and what
%   is allowed.
%
%   See also wflab_case_from_wp, wflab_simulator, wflab_fingerprint.
c = wflab_mex('case', path_or_struct);
end
