% The whole chain of `mpctune tune examples/hdct_1to3_upshift.yaml` in GNU Octave, in a loop:
% the poles by the envelope formula, octave_design.m (c2d, acker, the analytic centre of the
% weights, the forward check), the MPC's closed-loop poles, then the three scenarios of 2 s at
% T = 10 ms (nominal; eq. 22's disturbance; the same with the observer of eq. 18), each with its
% step metrics and its verdict against the spec; the same chain as bench/scipy_chain.py.
% Usage: octave --no-gui --quiet bench/octave_chain.m [runs]
% The time per chain is the process's CPU time, as BM_TuneChain's items_per_second counts it: the
% cost on one core, whatever else the machine runs (nothing here runs in parallel).
1;
pkg load control
addpath(fileparts(mfilename('fullpath')));
addpath(fullfile(fileparts(mfilename('fullpath')), '..', 'tests', 'reference'));

function c = config()
  % examples/hdct_1to3_upshift.yaml, and mpctune's defaults for what it leaves out
  c.J = 0.0192; c.b = 0.0011; c.T = 0.01;
  c.speed_rpm = 3058; c.from_ratio = 27.806; c.to_ratio = 10.318;
  c.overshoot = 0.15; c.settling_s = 0.4; c.band_rpm = 50;
  c.Np = 6; c.r = 1; c.L = 2; c.duration_s = 2;
  c.overshoot_tol = 0.005; c.settling_tol_s = c.T; c.pole_tol = 1e-3;  % verify.*
  c.settled_share = 0.25;  % settled: inside the band from then on, for the last 25 % at least
  paper = struct('constant', 2.1866, 'sines', [2 10 1; 1.5 2 pi/2]);  % eq. 22: rows [a f phase]
  none = struct('constant', 0, 'sines', zeros(0, 3));
  c.scenarios = struct('name', {'nominal', 'disturbed', 'compensated'}, ...
                       'dist', {none, paper, paper}, 'observer', {false, false, true});
end

function p = envelope_poles(overshoot, settling_s, band, T)
  % The dominant pair: zeta from the overshoot, sigma = -ln(band) / t_s (the envelope rule).
  l = log(overshoot);
  zeta = -l / sqrt(pi^2 + l^2);
  sigma = -log(band) / settling_s;
  omega_d = sigma / zeta * sqrt(1 - zeta^2);
  z = exp((-sigma + 1i * omega_d) * T);
  p = [z, conj(z)];
end

function [Phi, xi0] = transition(c, dist, x0)
  % Phi = expm(F T) of the shaft augmented with what drives it over a sample, once per run:
  % xi = [x; u; d_0; sin; cos of each sine of d], u and d_0 constant states, each sine a harmonic
  % oscillator, so that xi_(k+1) = Phi xi_k integrates dx/dt = A x + B u + E d exactly with u
  % held. The shaft's E = B = 1/J.
  ns = rows(dist.sines);
  m = 3 + 2 * ns;
  F = zeros(m);
  F(1, 1:3) = [-c.b / c.J, 1 / c.J, 1 / c.J];
  xi0 = [x0; 0; dist.constant; zeros(2 * ns, 1)];
  for i = 1:ns
    j = 2 + 2 * i; w = 2 * pi * dist.sines(i, 2); phase = dist.sines(i, 3);
    F(1, j) = dist.sines(i, 1) / c.J;
    F(j, j + 1) = w; F(j + 1, j) = -w;
    xi0(j:j + 1) = [sin(phase); cos(phase)];
  end
  Phi = expm(F * c.T);
end

function [y, torque] = simulate(c, Ad, Bd, Kx, x0, w, dist, observer)
  % One scenario: the output [rad/s] and the applied torque [N m] at each sample. The controller
  % is runtime/mpctune_runtime.c's law for a first-order plant, in double (mpctune runs
  % header.scalar, float for this config): u_k = u_(k-1) + du_k, du_k = Ky w - Kx [dx_k; y_k]
  % (eq. 12), less B_d^+ E_d d_hat_k with the observer of eq. 18 in its estimate form, from the
  % de-energized start x_(-1) = x_0, u_(-1) = 0, d_hat_0 = 0.
  [Phi, xi] = transition(c, dist, x0);
  samples = round(c.duration_s / c.T);
  ky = Kx(2);  % the gain on w is Kx's on y
  L = c.L * observer;  % without the observer d_hat stays 0
  ed = Bd;  % E_d = B_d: the shaft's E = B
  comp = Bd * ed / (Bd * Bd); a_minus_1 = Ad - 1;  % B_d^+ E_d
  x_prev = x0; u = 0; estimate = 0; predicted = 0;
  y = zeros(samples + 1, 1); torque = y;
  for k = 1:samples + 1
    x = xi(1);  % y = C x, C = 1, measured without noise
    dx = x - x_prev;
    d_hat = estimate + L * (dx - predicted);
    u += (ky * w - Kx(2) * x) - Kx(1) * dx;  % eq. 12
    applied = u - comp * d_hat;  % no torque limit in this config
    estimate = d_hat; predicted = a_minus_1 * x + Bd * applied + ed * d_hat; x_prev = x;
    y(k) = x; torque(k) = applied;
    if k > samples, break; end
    xi(2) = applied;
    xi = Phi * xi;
  end
end

function [overshoot, settling, peak] = step_metrics(c, y, torque, y0, w)
  % Overshoot (fraction of the step), settling time [s] or NaN, peak torque [N m].
  step = w - y0;
  overshoot = max(0, max(sign(step) * (y - w))) / abs(step);
  since = find(abs(y - w) > c.band_rpm, 1, 'last');
  if isempty(since), since = 0; end
  n = numel(y); end_s = (n - 1) * c.T;
  settling = NaN;
  if since < n && end_s - since * c.T >= c.settled_share * end_s, settling = since * c.T; end
  peak = max(abs(torque));
end

function [p, q, Kx, resid, pole_distance, runs, verdict] = chain(c)
  rpm = 2 * pi / 60;  % rad/s per rpm
  y0 = c.speed_rpm; w = c.speed_rpm * c.to_ratio / c.from_ratio;
  p = envelope_poles(c.overshoot, c.settling_s, c.band_rpm / abs(w - y0), c.T);
  [Ad, Bd, ~, q, Kx, resid] = octave_design(c.J, c.b, c.T, p, c.Np, c.r);
  cl = eig([Ad 0; Ad 1] - [Bd; Bd] * Kx);
  pole_distance = max(abs(sort(cl) - sort(p(:))));
  runs = struct('name', {}, 'overshoot', {}, 'settling', {}, 'peak', {}, 'meets', {});
  for sc = c.scenarios
    [y, torque] = simulate(c, Ad, Bd, Kx, y0 * rpm, w * rpm, sc.dist, sc.observer);
    [o, t, pk] = step_metrics(c, y / rpm, torque, y0, w);
    meets = o <= c.overshoot + c.overshoot_tol && t <= c.settling_s + c.settling_tol_s;  % NaN: false
    runs(end + 1) = struct('name', sc.name, 'overshoot', o, 'settling', t, 'peak', pk, 'meets', meets);
  end
  verdict = ifelse_text(pole_distance <= c.pole_tol && runs(1).meets, 'pass', 'fail');
end

function t = ifelse_text(cond, yes, no)
  if cond, t = yes; else, t = no; end
end

args = argv();
runs = 20;
if numel(args) > 0, runs = str2double(args{1}); end
c = config();
[p, q, Kx, resid, pole_distance, scenarios, verdict] = chain(c);
printf('octave poles = %.6f +- %.6fi\n', real(p(1)), abs(imag(p(1))));
printf('octave q = %s\n', mat2str(q', 6));
printf('octave Kx = %s\n', mat2str(Kx, 9));
printf('octave residual = %.3g, poles within %.3g\n', resid, pole_distance);
for s = scenarios
  if isnan(s.settling), settled = 'not settled within the run';
  else, settled = sprintf('settling %.2f s', s.settling); end
  printf('octave %s: %s, overshoot %.6f, %s, peak %.6f N m\n', s.name, ifelse_text(s.meets, 'pass', 'fail'), ...
         s.overshoot, settled, s.peak);
end
printf('octave verdict = %s\n', verdict);
if runs > 0
  t0 = cputime; for k = 1:runs, chain(c); end; s = (cputime - t0) / runs;
  printf('octave us_per_chain = %.0f\n', s * 1e6);
  printf('octave chains_per_s = %.2f\n', 1 / s);
end
