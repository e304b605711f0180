function test_mex_wp()
% wflab_case_from_wp: the Wp struct of WFSim's layoutSet_sowfa_9turb_apc_alm_turbl with the
% paper's overrides (Nx = 50, Ny = 25, u_Inf = 8) is cases/paper_3x3.yaml; every field that
% cannot be honoured is refused by name.
case_file = fullfile(env_or_fail('WFLAB_SOURCE_DIR'), 'cases', 'paper_3x3.yaml');
paper = wflab_case(case_file);
Wp = paper_wp();

c = wflab_case_from_wp(Wp);
want = wflab_fingerprint(case_file);
if ~strcmp(wflab_fingerprint(c), want)
  error('test:fail', 'fingerprint of the Wp case %s, of paper_3x3.yaml %s', wflab_fingerprint(c), want);
end
% With the paper file's name and solver keys it is the very same case.
same = wflab_case_from_wp(Wp, 'name', 'paper_3x3', 'solver', paper.solver);
if ~isequal(same, paper)
  error('test:fail', 'wflab_case_from_wp(Wp, name, solver) differs from wflab_case(paper_3x3.yaml)');
end
% The fingerprint sees the physics: the layout file's own u_Inf is another case.
file_wp = Wp;
file_wp.site.u_Inf = 12.0214;
if strcmp(wflab_fingerprint(wflab_case_from_wp(file_wp)), want)
  error('test:fail', 'u_Inf = 12.0214 gives the fingerprint of u_Inf = 8');
end

% A Wp after WFSim's meshing/InitWFSim (its derived fields) is accepted when they fit.
meshed = with_meshing(Wp);
if ~strcmp(wflab_fingerprint(wflab_case_from_wp(meshed)), want)
  error('test:fail', 'a meshed Wp gives another fingerprint');
end
stale = meshed;
stale.mesh.Nx = 60;  % changed after meshing: its derived arrays no longer fit
expect_error(@() wflab_case_from_wp(stale), 'wflab:config', 'Wp.Nu', 'Wp.mesh.ldxx');

% Unknown and missing fields, by name.
bad = Wp;
bad.site.TI = 0.06;
expect_error(@() wflab_case_from_wp(bad), 'wflab:config', 'Wp.site.TI');
bad = Wp;
bad.turbines = Wp.turbine;
expect_error(@() wflab_case_from_wp(bad), 'wflab:config', 'Wp.turbines');
bad = Wp;
bad.mesh = rmfield(bad.mesh, 'Ny');
expect_error(@() wflab_case_from_wp(bad), 'wflab:config', 'Wp.mesh.Ny', 'missing');
bad = rmfield(Wp, 'site');
expect_error(@() wflab_case_from_wp(bad), 'wflab:config', 'Wp.site.u_Inf', 'Wp.site.Rho');
% Wrong types and values, by Wp field and case key (the library's rules and message).
bad = Wp;
bad.sim.startUniform = 'yes';
expect_error(@() wflab_case_from_wp(bad), 'wflab:config', 'Wp.sim.startUniform');
bad = Wp;
bad.turbine.Cry = bad.turbine.Cry(1:8);
expect_error(@() wflab_case_from_wp(bad), 'wflab:config', 'Wp.turbine.Cry', '8 values');
bad = Wp;
bad.mesh.Nx = 3;
expect_error(@() wflab_case_from_wp(bad), 'wflab:config', 'Wp.mesh.Nx (domain.nx)', '3');
bad = Wp;
bad.turbine.Crx(2) = 3000;
expect_error(@() wflab_case_from_wp(bad), 'wflab:config', 'Wp.turbine.Crx(2) (farm.turbines[1].x_m)', '3000');

% WFSim's solver options.
opts = struct('Projection', 0, 'Linearversion', 0, 'exportLinearSol', 0, 'exportPressures', 1, ...
              'printConvergence', 0, 'conv_eps', 1e-5, 'max_it_dyn', 2, 'max_it', 3);
co = wflab_case_from_wp(Wp, opts);
if co.solver.conv_eps ~= 1e-5 || co.solver.max_it_dyn ~= 2 || co.solver.max_it ~= 3
  error('test:fail', 'modelOptions not mapped: conv_eps %g, max_it_dyn %g, max_it %g', co.solver.conv_eps, ...
        co.solver.max_it_dyn, co.solver.max_it);
end
steady_first = Wp;
steady_first.sim.startUniform = false;
cs = wflab_case_from_wp(steady_first, opts);
if cs.solver.max_it_steady ~= 3 || cs.time.start_uniform
  error('test:fail', 'startUniform false: max_it_steady %g, start_uniform %d', cs.solver.max_it_steady, cs.time.start_uniform);
end
opts.Projection = 1;
expect_error(@() wflab_case_from_wp(Wp, opts), 'wflab:config', 'modelOptions.Projection');
opts.Projection = 0;
opts.solver = 'direct';
expect_error(@() wflab_case_from_wp(Wp, opts), 'wflab:config', 'modelOptions.solver');
printf('test_mex_wp: Wp of the paper case = paper_3x3.yaml (fingerprint %s); bad fields refused by name\n', want);
end

function Wp = paper_wp()
% As WFSim's layoutDefinitions/layoutSet_sowfa_9turb_apc_alm_turbl.m returns it, with the
% paper's Nx, Ny and u_Inf (spec/wfsim-model.md §6). The coordinates are written in metres as in
% paper_3x3.yaml: the layout file's [0.4048 ... 1.6639]*1e3 differs from these decimals in the
% last bit for 5 of the 18 coordinates (e.g. 1.6639*1e3 ~= 1663.9), which the fingerprint sees.
Wp = struct('description', '9 NREL 5MW turbines case, based on a SOWFA ALM simulation');
Wp.sim = struct('h', 1.0, 'startUniform', true);
Wp.turbine = struct('Crx', [404.8 402.4 400.0 1036.8 1034.4 1032.0 1668.8 1666.3 1663.9], ...
                    'Cry', [1158.4 779.2 400.0 1154.3 775.2 396.0 1150.3 771.1 391.9], ...
                    'Drotor', 126.4, 'powerscale', 0.99, 'forcescale', 1.9);
Wp.site = struct('u_Inf', 8.0, 'v_Inf', 0.0, 'p_init', 0.0, 'lm_slope', 0.05, 'd_lower', 140.0, ...
                 'd_upper', 1000.0, 'Rho', 1.20);
Wp.mesh = struct('Lx', 2518.8, 'Ly', 1558.4, 'Nx', 50, 'Ny', 25);
end

function Wp = with_meshing(Wp)
% The fields WFSim's meshing.m adds (written here from its rules, not with WFSim's code).
nx = Wp.mesh.Nx;
ny = Wp.mesh.Ny;
x = linspace(0, Wp.mesh.Lx, nx);
y = linspace(0, Wp.mesh.Ly, ny);
Wp.Nu = (nx - 3) * (ny - 2);
Wp.Nv = (nx - 2) * (ny - 3);
Wp.Np = (nx - 2) * (ny - 2) - 2;
Wp.turbine.N = numel(Wp.turbine.Crx);
Wp.mesh.ldxx = repmat(x', 1, ny);
Wp.mesh.ldyy = repmat(y, nx, 1);
for f = {'ldxx2', 'ldyy2', 'dxx', 'dyy', 'dxx2', 'dyy2'}
  Wp.mesh.(f{1}) = zeros(nx, ny);
end
Wp.mesh.xline = zeros(Wp.turbine.N, 1);
Wp.mesh.yline = cell(1, Wp.turbine.N);
Wp.mesh.ylinev = cell(1, Wp.turbine.N);
end
