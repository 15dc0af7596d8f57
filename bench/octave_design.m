function [Ad, Bd, K, q, Kx, resid] = octave_design(J, b, T, p, Np, r)
  % The shaft J, b at T with the poles p, Np, N_c = 1, R = r in GNU Octave, as `mpctune tune`:
  % c2d, acker and the N_c = 1 matching equations (tests/reference/paper_matching.m), their
  % analytic centre (sqp), the forward check. Kx is the MPC's gain on [dx; y - w], resid
  % ||Kx - K||_inf. Shared by bench/octave_pipeline.m and bench/octave_chain.m (pkg control;
  % they put tests/reference on the path).
  [M, K, s, Sx, Ad, Bd] = paper_matching(Np, r, J, b, T, p);
  beq = r * K';
  q0 = r ./ (Np * s.^2);
  q = sqp(q0, @(q) -sum(log(q)), @(q) M * q - beq, [], 1e-12 * ones(Np, 1), [], 3000, 1e-12);
  Kx = (s' * diag(q) * Sx) / (s' * diag(q) * s + r);
  resid = max(abs(Kx - K));
end
