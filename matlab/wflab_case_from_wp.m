function c = wflab_case_from_wp(Wp, varargin)
% WFLAB_CASE_FROM_WP  A wflab case from WFSim's Wp struct (the output of a layoutSet_*.m file).
%
%   c = wflab_case_from_wp(Wp)
%   c = wflab_case_from_wp(Wp, modelOptions)          % WFSim's solverSet_*(Wp) struct too
%   c = wflab_case_from_wp(..., 'name', NAME, 'solver', S)
%
%   Wp is the struct a WFSim layout function returns (TUDelft-DataDrivenControl/WFSim,
%   layoutDefinitions/layoutSet_*.m), before or after WFSim's meshing/InitWFSim. Returns a
%   case struct (as wflab_case) for wflab_simulator, wflab_run, wflab_steady, ... . Every
%   field of Wp is either mapped, or checked and left to wflab to derive, or refused:
%
%   Wp field             case key                  meaning (units)
%   sim.h                time.dt_s                 sampling time h [s] (the model steps tau = h/2)
%   sim.startUniform     time.start_uniform        true: start from uniform flow; false: the
%                                                  first step is a steady solve (true/false, 1/0)
%   turbine.Crx          farm.turbines{k}.x_m      rotor centre x of turbine k [m], streamwise
%   turbine.Cry          farm.turbines{k}.y_m      rotor centre y of turbine k [m]
%   turbine.Drotor       turbine.diameter_m        rotor diameter D [m]; a vector of one per
%                                                  turbine gives farm.turbines{k}.diameter_m
%                                                  (a wflab extension: WFSim needs one D)
%   turbine.powerscale   turbine.power_scale       power scaling c_p [-] (vector: per turbine)
%   turbine.forcescale   turbine.force_scale       thrust scaling c_f [-] (vector: per turbine)
%   site.u_Inf           inflow.u_ms               inflow u [m/s] (and the uniform initial u)
%   site.v_Inf           inflow.v_ms               inflow v [m/s] (and the uniform initial v)
%   site.p_init          inflow.p_init_pa          initial pressure [Pa]
%   site.lm_slope        turbulence.lm_slope       mixing-length ramp slope [-] (WFSim's layout
%                                                  files comment "(m)"; it multiplies a distance
%                                                  in m to give a length: a slope, spec §3)
%   site.d_lower         turbulence.d_lower_m      start of the mixing-length ramp behind a rotor [m]
%   site.d_upper         turbulence.d_upper_m      end of the ramp [m]
%   site.Rho             air.density_kg_m3         air density [kg/m^3]
%   mesh.Lx, mesh.Ly     domain.length_x_m, _y_m   domain size [m]
%   mesh.Nx, mesh.Ny     domain.nx, domain.ny      grid lines in x and y (WFSim's layout files
%                                                  say "number of cells"; meshing.m makes
%                                                  linspace(0, Lx, Nx): Nx nodes, as wflab's nx)
%
%   All of these are required (WFSim reads every one). Accepted and not used:
%   description (free text; the case is named by 'name'). Fields WFSim's meshing and InitWFSim
%   add (Nu, Nv, Np, Nalpha, turbine.N, mesh.ldxx, ldyy, ldxx2, ldyy2, dxx, dyy, dxx2, dyy2,
%   xline, yline, ylinev) are derived again by wflab from the fields above, by the same rules
%   (spec §1); they are checked against them (counts, array sizes, the node coordinates), so a
%   Wp whose mesh was changed after meshing is refused. Any other field is refused by name.
%
%   modelOptions (WFSim's solverSet_default(Wp) and the like): conv_eps -> solver.conv_eps,
%   max_it_dyn -> solver.max_it_dyn, max_it -> solver.max_it (startUniform) or
%   solver.max_it_steady (not startUniform); printConvergence and exportPressures are accepted
%   (wflab prints nothing; wflab_fields always gives p); Projection, Linearversion and
%   exportLinearSol must be 0 (wflab solves the full system; its linearisation is
%   wflab_steady_solve's gradient). Without modelOptions the solver keys keep wflab's defaults.
%
%   Options: 'name' (default 'wfsim_wp'), 'solver' (a struct of case solver keys, e.g.
%   struct('linear_solver', 'gmres'), applied last).
%
%   Errors: wflab:config naming the Wp field (and the case key) for a missing, unknown, wrongly
%   typed or invalid field, with the CLI's message for the rules of a case.
%
%   See also wflab_case, wflab_simulator, wflab_fingerprint.

name = 'wfsim_wp';
solver_keys = struct();
model_options = [];
args = varargin;
if ~isempty(args) && isstruct(args{1})
  model_options = args{1};
  args = args(2:end);
end
if mod(numel(args), 2) ~= 0
  error('wflab:config', 'wflab_case_from_wp: options = %d values: name, value pairs (''name'', ''solver'')', numel(args));
end
for k = 1:2:numel(args)
  if ~ischar(args{k})
    error('wflab:config', 'wflab_case_from_wp option name = %s: ''name'' or ''solver''', disp_value(args{k}));
  end
  switch args{k}
    case 'name'
      name = args{k + 1};
    case 'solver'
      solver_keys = args{k + 1};
    otherwise
      error('wflab:config', 'wflab_case_from_wp option = %s: one of name, solver', disp_value(args{k}));
  end
end

% Wp field -> case key (scalars), in the order of the help text.
map = {
  'sim.h',            'time.dt_s'
  'sim.startUniform', 'time.start_uniform'
  'turbine.Crx',      'farm.turbines[k].x_m'
  'turbine.Cry',      'farm.turbines[k].y_m'
  'turbine.Drotor',   'turbine.diameter_m'
  'turbine.powerscale', 'turbine.power_scale'
  'turbine.forcescale', 'turbine.force_scale'
  'site.u_Inf',       'inflow.u_ms'
  'site.v_Inf',       'inflow.v_ms'
  'site.p_init',      'inflow.p_init_pa'
  'site.lm_slope',    'turbulence.lm_slope'
  'site.d_lower',     'turbulence.d_lower_m'
  'site.d_upper',     'turbulence.d_upper_m'
  'site.Rho',         'air.density_kg_m3'
  'mesh.Lx',          'domain.length_x_m'
  'mesh.Ly',          'domain.length_y_m'
  'mesh.Nx',          'domain.nx'
  'mesh.Ny',          'domain.ny'
};
derived = {'Nu', 'Nv', 'Np', 'Nalpha', 'turbine.N', 'mesh.ldxx', 'mesh.ldyy', 'mesh.ldxx2', 'mesh.ldyy2', ...
           'mesh.dxx', 'mesh.dyy', 'mesh.dxx2', 'mesh.dyy2', 'mesh.xline', 'mesh.yline', 'mesh.ylinev'};
accepted = {'description'};
groups = {'sim', 'turbine', 'site', 'mesh'};

issues = {};
if ~isstruct(Wp) || numel(Wp) ~= 1
  error('wflab:config', 'Wp = %s: a 1x1 struct, as a WFSim layoutSet_*.m function returns', disp_value(Wp));
end

% Unknown fields, at the top and in each group.
known = [groups, accepted, derived(~cellfun(@(s) any(s == '.'), derived))];
for f = fieldnames(Wp)'
  if ~any(strcmp(f{1}, known))
    issues{end + 1} = sprintf('Wp.%s: not a WFSim field wflab can honour (known: %s)', f{1}, strjoin(known, ', '));
  end
end
for g = groups
  if ~isfield(Wp, g{1})
    continue;  % reported below as missing fields
  end
  sub = Wp.(g{1});
  if ~isstruct(sub) || numel(sub) ~= 1
    issues{end + 1} = sprintf('Wp.%s = %s: a 1x1 struct', g{1}, disp_value(sub));
    continue;
  end
  mine = [map(strncmp(map(:, 1), [g{1} '.'], numel(g{1}) + 1), 1)', derived(strncmp(derived, [g{1} '.'], numel(g{1}) + 1))];
  leaf = cellfun(@(s) s(numel(g{1}) + 2:end), mine, 'UniformOutput', false);
  for f = fieldnames(sub)'
    if ~any(strcmp(f{1}, leaf))
      issues{end + 1} = sprintf('Wp.%s.%s: not a WFSim field wflab can honour (known in Wp.%s: %s)', g{1}, f{1}, g{1}, ...
                                strjoin(leaf, ', '));
    end
  end
end

% The mapped fields: present and of the right type.
v = struct();
for r = 1:size(map, 1)
  path = map{r, 1};
  [val, ok] = get_path(Wp, path);
  if ~ok
    issues{end + 1} = sprintf('Wp.%s: missing (required: %s)', path, map{r, 2});
    continue;
  end
  is_vector = any(strcmp(path, {'turbine.Crx', 'turbine.Cry', 'turbine.Drotor', 'turbine.powerscale', 'turbine.forcescale'}));
  if strcmp(path, 'sim.startUniform')
    if ~((islogical(val) || isnumeric(val)) && isscalar(val) && (val == 0 || val == 1))
      issues{end + 1} = sprintf('Wp.%s = %s: true or false (or 1 or 0)', path, disp_value(val));
      continue;
    end
    val = logical(val);
  elseif ~(isnumeric(val) && isreal(val) && (isscalar(val) || (is_vector && (isvector(val) || isempty(val)))))
    if is_vector
      issues{end + 1} = sprintf('Wp.%s = %s: a real number or vector (one per turbine)', path, disp_value(val));
    else
      issues{end + 1} = sprintf('Wp.%s = %s: a real number', path, disp_value(val));
    end
    continue;
  else
    val = double(val(:)');
  end
  v.(strrep(path, '.', '_')) = val;
end
if isempty(issues)
  n = numel(v.turbine_Crx);
  if numel(v.turbine_Cry) ~= n
    issues{end + 1} = sprintf('Wp.turbine.Cry = %d values: one per turbine, as Wp.turbine.Crx (%d)', numel(v.turbine_Cry), n);
  end
  for p = {'Drotor', 'powerscale', 'forcescale'}
    m = numel(v.(['turbine_' p{1}]));
    if m ~= 1 && m ~= n
      issues{end + 1} = sprintf('Wp.turbine.%s = %d values: one number, or one per turbine (%d)', p{1}, m, n);
    end
  end
end
if isempty(issues)
  issues = check_derived(Wp, v, n, issues);
end
if ~isempty(issues)
  raise(issues);
end

% The case struct, in the layout of a case file.
s = struct();
s.name = name;
s.domain = struct('length_x_m', v.mesh_Lx, 'length_y_m', v.mesh_Ly, 'nx', v.mesh_Nx, 'ny', v.mesh_Ny);
s.time = struct('dt_s', v.sim_h, 'start_uniform', v.sim_startUniform);
s.air = struct('density_kg_m3', v.site_Rho);
s.inflow = struct('u_ms', v.site_u_Inf, 'v_ms', v.site_v_Inf, 'p_init_pa', v.site_p_init);
s.turbine = struct('diameter_m', v.turbine_Drotor(1), 'force_scale', v.turbine_forcescale(1), ...
                   'power_scale', v.turbine_powerscale(1));
s.turbulence = struct('lm_slope', v.site_lm_slope, 'd_lower_m', v.site_d_lower, 'd_upper_m', v.site_d_upper);
turbines = cell(1, n);
own = {'Drotor', 'diameter_m'; 'forcescale', 'force_scale'; 'powerscale', 'power_scale'};
for k = 1:n
  t = struct('x_m', v.turbine_Crx(k), 'y_m', v.turbine_Cry(k));
  for r = 1:size(own, 1)
    vals = v.(['turbine_' own{r, 1}]);
    if numel(vals) > 1 && any(vals ~= vals(1))
      t.(own{r, 2}) = vals(k);
    end
  end
  turbines{k} = t;
end
s.farm = struct('turbines', {turbines});
sol = struct();
if ~isempty(model_options)
  [sol, issues] = solver_from_options(model_options, v.sim_startUniform);
  if ~isempty(issues)
    raise(issues);
  end
end
if ~isstruct(solver_keys) || numel(solver_keys) ~= 1
  error('wflab:config', 'wflab_case_from_wp option solver = %s: a struct of case solver keys', disp_value(solver_keys));
end
for f = fieldnames(solver_keys)'
  sol.(f{1}) = solver_keys.(f{1});
end
if ~isempty(fieldnames(sol))
  s.solver = sol;
end

try
  c = wflab_mex('case', s);
catch err
  if ~strcmp(err.identifier, 'wflab:config')
    rethrow(err);
  end
  error('wflab:config', '%s', to_wp_keys(err.message, map));
end
end

function [val, ok] = get_path(s, path)
parts = strsplit(path, '.');
val = s;
ok = true;
for p = parts
  if ~isstruct(val) || numel(val) ~= 1 || ~isfield(val, p{1})
    ok = false;
    val = [];
    return;
  end
  val = val.(p{1});
end
end

function issues = check_derived(Wp, v, n, issues)
% The fields WFSim's meshing.m and InitWFSim.m derive, if present, must be those of this Wp.
nx = v.mesh_Nx;
ny = v.mesh_Ny;
counts = {'Nu', (nx - 3) * (ny - 2); 'Nv', (nx - 2) * (ny - 3); 'Np', (nx - 2) * (ny - 2) - 2; 'turbine.N', n};
for r = 1:size(counts, 1)
  [val, ok] = get_path(Wp, counts{r, 1});
  if ok && ~(isnumeric(val) && isscalar(val) && val == counts{r, 2})
    issues{end + 1} = sprintf('Wp.%s = %s: %d, as meshing.m derives it from Wp.mesh.Nx, Ny and Wp.turbine.Crx', ...
                              counts{r, 1}, disp_value(val), counts{r, 2});
  end
end
grids = {'mesh.ldxx', 'mesh.ldyy', 'mesh.ldxx2', 'mesh.ldyy2', 'mesh.dxx', 'mesh.dyy', 'mesh.dxx2', 'mesh.dyy2'};
for g = grids
  [val, ok] = get_path(Wp, g{1});
  if ok && ~(isnumeric(val) && isequal(size(val), [nx ny]))
    issues{end + 1} = sprintf('Wp.%s = %s: an Nx x Ny = %d x %d array, as meshing.m makes it from Wp.mesh', ...
                              g{1}, disp_value(val), nx, ny);
  end
end
% The node coordinates: meshing.m's linspace(0, L, N), to rounding.
nodes = {'mesh.ldxx', @(a) a(:, 1)', v.mesh_Lx, nx; 'mesh.ldyy', @(a) a(1, :), v.mesh_Ly, ny};
for r = 1:size(nodes, 1)
  [val, ok] = get_path(Wp, nodes{r, 1});
  if ok && isnumeric(val) && isequal(size(val), [nx ny])
    want = linspace(0, nodes{r, 3}, nodes{r, 4});
    if max(abs(nodes{r, 2}(val) - want)) > 1e-9 * nodes{r, 3}
      issues{end + 1} = sprintf('Wp.%s: nodes other than linspace(0, %g, %d) (the mesh was changed after meshing)', ...
                                nodes{r, 1}, nodes{r, 3}, nodes{r, 4});
    end
  end
end
for g = {'mesh.xline', 'mesh.yline', 'mesh.ylinev'}
  [val, ok] = get_path(Wp, g{1});
  if ok && numel(val) ~= n
    issues{end + 1} = sprintf('Wp.%s = %s: one entry per turbine (%d), as meshing.m makes it', g{1}, disp_value(val), n);
  end
end
end

function [sol, issues] = solver_from_options(o, start_uniform)
sol = struct();
issues = {};
if ~isstruct(o) || numel(o) ~= 1
  issues{end + 1} = sprintf('modelOptions = %s: a 1x1 struct (WFSim''s solverSet_*(Wp))', disp_value(o));
  return;
end
for f = fieldnames(o)'
  val = o.(f{1});
  switch f{1}
    case {'Projection', 'Linearversion', 'exportLinearSol'}
      if ~(isscalar(val) && (isnumeric(val) || islogical(val)) && val == 0)
        why = struct('Projection', 'wflab solves the full system (spec §5); projecting away continuity is not implemented', ...
                     'Linearversion', 'wflab''s linearisation is wflab_steady_solve''s gradient, not WFSim''s linear matrices', ...
                     'exportLinearSol', 'wflab has no linear solution of WFSim''s linear version');
        issues{end + 1} = sprintf('modelOptions.%s = %s: 0 (%s)', f{1}, disp_value(val), why.(f{1}));
      end
    case {'printConvergence', 'exportPressures'}
      % Accepted: wflab prints nothing, and wflab_fields always returns p.
    case 'conv_eps'
      sol.conv_eps = val;
    case 'max_it_dyn'
      sol.max_it_dyn = val;
    case 'max_it'
      if start_uniform
        sol.max_it = val;
      else
        sol.max_it_steady = val;
      end
    otherwise
      issues{end + 1} = sprintf(['modelOptions.%s: not a WFSim solver option wflab can honour (known: Projection, ' ...
                                 'Linearversion, exportLinearSol, exportPressures, printConvergence, conv_eps, max_it_dyn, max_it)'], f{1});
  end
end
end

function raise(issues)
% One message in the CLI's form: "key = value: allowed", or "N problems:" and one line each.
if numel(issues) == 1
  error('wflab:config', '%s', issues{1});
end
error('wflab:config', '%d problems:%s', numel(issues), sprintf('\n  - %s', issues{:}));
end

function msg = to_wp_keys(msg, map)
% The case keys of a wflab message, named by their Wp fields as well.
[tok, starts, ends] = regexp(msg, 'farm\.turbines\[(\d+)\](\.(x_m|y_m|diameter_m|force_scale|power_scale))?', ...
                             'tokens', 'start', 'end');
wp_of = struct('x_m', 'Crx', 'y_m', 'Cry', 'diameter_m', 'Drotor', 'force_scale', 'forcescale', 'power_scale', 'powerscale');
for m = numel(tok):-1:1
  k = str2double(tok{m}{1}) + 1;
  key = msg(starts(m):ends(m));
  if numel(tok{m}) > 1 && ~isempty(tok{m}{2})
    field = wp_of.(tok{m}{2}(2:end));
    repl = sprintf('Wp.turbine.%s(%d) (%s)', field, k, key);
  else
    repl = sprintf('turbine %d: Wp.turbine.Crx(%d), Cry(%d) (%s)', k, k, k, key);
  end
  msg = [msg(1:starts(m) - 1) repl msg(ends(m) + 1:end)];
end
for r = 1:size(map, 1)
  if isempty(strfind(map{r, 2}, '[k]'))
    msg = regexprep(msg, ['(?<![\w.])' regexptranslate('escape', map{r, 2}) '(?![\w])'], ...
                    sprintf('Wp.%s (%s)', map{r, 1}, map{r, 2}));
  end
end
end

function s = disp_value(v)
if ischar(v)
  s = ['''' v ''''];
elseif (isnumeric(v) || islogical(v)) && isscalar(v)
  s = num2str(v, 17);
else
  s = sprintf('%s %s', strjoin(arrayfun(@num2str, size(v), 'UniformOutput', false), 'x'), class(v));
end
end
