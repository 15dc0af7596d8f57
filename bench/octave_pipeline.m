% The paper's case (Np = 6, Nc = 1) in GNU Octave, the same pipeline as `mpctune tune`:
% c2d, acker, the analytic centre of the exact weights (sqp), the forward check (octave_design.m).
% Usage: octave --no-gui --quiet bench/octave_pipeline.m [runs]   (prints q and us per run)
1;
pkg load control
addpath(fileparts(mfilename('fullpath')));
addpath(fullfile(fileparts(mfilename('fullpath')), '..', 'tests', 'reference'));
function [q, resid] = pipeline()
  [~, ~, ~, q, ~, resid] = octave_design(0.0192, 0.0011, 0.01, [0.8971+0.1434i, 0.8971-0.1434i], 6, 1);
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
