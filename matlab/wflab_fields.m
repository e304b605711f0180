function f = wflab_fields(sim)
% WFLAB_FIELDS  The flow fields of a simulator, in WFSim's orientation.
%
%   f = wflab_fields(sim)
%
%   A struct of copies (later steps do not change it):
%     f.u, f.v   velocities [m/s], Nx x Ny (x along the first index, as WFSim's sol.u, sol.v):
%                f.u(i, j) is the spec's u[i][j] (1-based), staggered: u on x-faces, v on y-faces
%                (docs/outputs.md)
%     f.p        pressure [Pa], Nx x Ny (the ghost-updated field, spec §5.4)
%     f.x_m      Nx x 1 primary-node x coordinates [m] (WFSim's Wp.mesh.ldxx(:, 1))
%     f.y_m      Ny x 1 primary-node y coordinates [m] (WFSim's Wp.mesh.ldyy(1, :)')
%     f.time_s   simulated time [s];  f.step  steps since the uniform start
%     f.ct, f.yaw_deg   the inputs of the last step (C'_T 2, yaw 0 before the first)
%
%   Errors: wflab:handle for a stale handle.
%
%   See also wflab_step, wflab_simulator.
f = wflab_mex('fields', sim);
end
