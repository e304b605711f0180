function wfsim_style_loop(duration_s)
% WFSIM_STYLE_LOOP  A WFSim script's time loop with wflab as the plant.
%
%   In Octave or MATLAB, from the repository folder, after `make build`:
%     addpath('build/matlab'); addpath('examples/matlab'); wfsim_style_loop(600)
%
%   The Wp struct is the one of WFSim's layoutSet_sowfa_9turb_apc_alm_turbl.m with the paper's
%   grid and wind (written out here, so WFSim need not be installed; with WFSim on the path use
%   Wp = layoutSet_sowfa_9turb_apc_alm_turbl() instead). Where a WFSim script calls
%   InitWFSim and then WFSim_timestepping(sol, sys, Wp, turbInput, modelOptions) every step, it
%   calls wflab_simulator once and wflab_step every step. The controller here is a MATLAB
%   function of the measured powers: the front row yaws to 20 degrees after 100 s.
if nargin < 1
  duration_s = 600;
end
Wp = struct('description', '9 NREL 5MW turbines, SOWFA ALM (WFSim layoutSet_sowfa_9turb_apc_alm_turbl)');
Wp.sim = struct('h', 1.0, 'startUniform', true);
Wp.turbine = struct('Crx', [404.8 402.4 400.0 1036.8 1034.4 1032.0 1668.8 1666.3 1663.9], ...
                    'Cry', [1158.4 779.2 400.0 1154.3 775.2 396.0 1150.3 771.1 391.9], ...
                    'Drotor', 126.4, 'powerscale', 0.99, 'forcescale', 1.9);
Wp.site = struct('u_Inf', 8.0, 'v_Inf', 0.0, 'p_init', 0.0, 'lm_slope', 0.05, 'd_lower', 140.0, ...
                 'd_upper', 1000.0, 'Rho', 1.20);
Wp.mesh = struct('Lx', 2518.8, 'Ly', 1558.4, 'Nx', 50, 'Ny', 25);
modelOptions = struct('Projection', 0, 'Linearversion', 0, 'exportLinearSol', 0, 'exportPressures', 1, ...
                      'printConvergence', 0, 'conv_eps', 1e-6, 'max_it_dyn', 1, 'max_it', 1);

c = wflab_case_from_wp(Wp, modelOptions, 'name', 'wfsim_style_loop');
sim = wflab_simulator(c);                    % InitWFSim: uniform flow at t = 0
n = numel(Wp.turbine.Crx);
steps = round(duration_s / Wp.sim.h);
P = zeros(steps, n);
ct = 2 * ones(n, 1);
yaw = zeros(n, 1);
tic;
for k = 1:steps
  if k * Wp.sim.h > 100
    yaw(1:3) = 20;                            % front row T1..T3
  end
  P(k, :) = wflab_step(sim, ct, yaw)';        % WFSim_timestepping
end
wall = toc;
f = wflab_fields(sim);                        % sol.u, sol.v, sol.p in WFSim's orientation
fprintf('%d steps in %.2f s (%.3f ms a step); farm power %.3f MW at t = %g s; u in [%.2f, %.2f] m/s\n', ...
       steps, wall, 1e3 * wall / steps, sum(P(end, :)) / 1e6, f.time_s, min(f.u(:)), max(f.u(:)));
end
