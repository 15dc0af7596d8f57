function [M, K, s, Sx] = paper_matching(Np, r)
  % The paper's case (shaft of Table 1, T = 10 ms, poles 0.8971 +- 0.1434i) in GNU Octave:
  % c2d, acker, and the N_c = 1 matching equations M q = r K' (eq. 15 times its denominator).
  % Shared by generate_centre_reference.m and bench/octave_pipeline.m.
  J = 0.0192; b = 0.0011; T = 0.01; p = [0.8971+0.1434i, 0.8971-0.1434i];
  sys = c2d(ss(-b/J, 1/J, 1, 0), T, 'zoh');
  At = [sys.a 0; sys.a 1]; Bt = [sys.b; sys.b]; Ct = [0 1];
  K = acker(At, Bt, p);
  Sx = zeros(Np, 2); s = zeros(Np, 1);
  for i = 1:Np
    Sx(i, :) = Ct * At^i;
    s(i) = Ct * At^(i-1) * Bt;
  end
  M = (s .* (Sx - s * K))';
end
