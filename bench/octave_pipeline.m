% The paper's case (Np = 6, Nc = 1) in GNU Octave, the same pipeline as `mpctune tune`:
% c2d, acker, the analytic centre of the exact weights (sqp), the forward check.
% Usage: octave --no-gui --quiet bench/octave_pipeline.m [runs]   (prints q and us per run)
1;
pkg load control
addpath(fullfile(fileparts(mfilename('fullpath')), '..', 'tests', 'reference'));
function [q, resid] = pipeline()
  Np = 6; r = 1;
  [M, K, s, Sx] = paper_matching(Np, r);   % c2d, acker, the matching equations
  beq = r * K';
  q0 = r ./ (Np * s.^2);
  q = sqp(q0, @(q) -sum(log(q)), @(q) M * q - beq, [], 1e-12 * ones(Np, 1), [], 3000, 1e-12);
  Kx = (s' * diag(q) * Sx) / (s' * diag(q) * s + r);
  resid = max(abs(Kx - K));
end
args = argv();
runs = 20;
if numel(args) > 0, runs = str2double(args{1}); end
[q, resid] = pipeline();
printf('octave q = %s\n', mat2str(q', 6));
printf('octave residual = %.3g\n', resid);
if runs > 0
  tic; for k = 1:runs, pipeline(); end; us = toc / runs * 1e6;
  printf('octave us_per_run = %.0f\n', us);
end
