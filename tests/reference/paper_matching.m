function [M, K, s, Sx, Ad, Bd] = paper_matching(Np, r, J, b, T, p)
  % The N_c = 1 matching equations M q = r K' (eq. 15 times its denominator) in GNU Octave:
  % c2d, acker, the prediction rows. Without J, b, T, p it is the paper's case (the shaft of
  % Table 1, T = 10 ms, poles 0.8971 +- 0.1434i). Shared by generate_centre_reference.m and
  % bench/octave_design.m.
  if nargin < 3
    J = 0.0192; b = 0.0011; T = 0.01; p = [0.8971+0.1434i, 0.8971-0.1434i];
  end
  sys = c2d(ss(-b/J, 1/J, 1, 0), T, 'zoh');
  Ad = sys.a; Bd = sys.b;
  At = [Ad 0; Ad 1]; Bt = [Bd; Bd]; Ct = [0 1];
  K = acker(At, Bt, p);
  Sx = zeros(Np, 2); s = zeros(Np, 1);
  for i = 1:Np
    Sx(i, :) = Ct * At^i;
    s(i) = Ct * At^(i-1) * Bt;
  end
  M = (s .* (Sx - s * K))';
end
