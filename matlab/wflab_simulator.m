function sim = wflab_simulator(c)
% WFLAB_SIMULATOR  The plant of a case: its WFSim flow model and one flow state.
%
%   sim = wflab_simulator(c)      % c: a case file name or case struct (wflab_case)
%
%   Starts from uniform flow (spec §5.1) at t = 0, as WFSim's InitWFSim does with
%   Wp.sim.startUniform. Step it with wflab_step, read it with wflab_fields, save it with
%   wflab_save_state; start a closed-loop run from it with wflab_run(c, ..., 'state', sim).
%   sim is a wflab_handle: the C++ object is freed when the last variable referring to it is
%   cleared (or by delete(sim)).
%
%   Errors: wflab:config for a bad case.
%
%   See also wflab_step, wflab_fields, wflab_load_state, wflab_handle.
sim = wflab_handle(wflab_mex('simulator', c), 'simulator');
end
