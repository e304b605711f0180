function test_mex_steady()
% wflab_steady_solve: a converged steady state whose gradient matches central differences of the
% steady farm power (C'_T and yaw of the first turbine), and whose simulator stays put.
c = wflab_case(fullfile(env_or_fail('WFLAB_SOURCE_DIR'), 'cases', 'two_turbine_row.yaml'));
n = numel(c.farm.turbines);
st = wflab_steady(c);
ct = 1.8 * ones(n, 1);
yaw = zeros(n, 1);
yaw(1) = 15;
[p, g, info, sim] = wflab_steady_solve(st, ct, yaw);
if ~info.converged || info.residual > 1e-10 || abs(sum(p) - info.farm_power_w) > 1e-6 * info.farm_power_w
  error('test:fail', 'steady solve: converged %d, residual %g, sum(P) %.10g vs farm %.10g', info.converged, ...
        info.residual, sum(p), info.farm_power_w);
end
if ~isequal(size(g.ct), [n 1]) || ~isequal(size(g.yaw_deg), [n 1])
  error('test:fail', 'gradient sizes %s, %s (expected %d x 1)', mat2str(size(g.ct)), mat2str(size(g.yaw_deg)), n);
end
h_ct = 1e-3;
h_yaw = 1e-2;
e = zeros(n, 1);
e(1) = 1;
fd_ct = (sum(wflab_steady_solve(st, ct + h_ct * e, yaw)) - sum(wflab_steady_solve(st, ct - h_ct * e, yaw))) / (2 * h_ct);
fd_yaw = (sum(wflab_steady_solve(st, ct, yaw + h_yaw * e)) - sum(wflab_steady_solve(st, ct, yaw - h_yaw * e))) / (2 * h_yaw);
rel_ct = abs(g.ct(1) - fd_ct) / abs(fd_ct);
rel_yaw = abs(g.yaw_deg(1) - fd_yaw) / abs(fd_yaw);
printf('test_mex_steady: dP/dCT_1 %.8g (FD %.8g, rel %.1e), dP/dyaw_1 %.8g W/deg (FD %.8g, rel %.1e)\n', g.ct(1), fd_ct, ...
       rel_ct, g.yaw_deg(1), fd_yaw, rel_yaw);
if rel_ct > 1e-4 || rel_yaw > 1e-4
  error('test:fail', 'gradient differs from central differences: rel %.2e (ct), %.2e (yaw)', rel_ct, rel_yaw);
end
% The steady state's simulator: stepping it with the same inputs changes the powers by little.
p1 = wflab_step(sim, ct, yaw);
if max(abs(p1 - p) ./ p) > 1e-6
  error('test:fail', 'a step from the steady state changes the powers by %.2e', max(abs(p1 - p) ./ p));
end
expect_error(@() wflab_steady_solve(st, 11, 0), 'wflab:config', 'ct[0] = 11');
end
