function [Ad, Bd, K, q, Kx, resid] = octave_design(J, b, T, p, Np, r)
  % The shaft J, b at T with the poles p, Np, N_c = 1, R = r in GNU Octave, as `mpctune tune`:
  % c2d, acker, the N_c = 1 matching equations M q = r K' (eq. 15 times its denominator), their
  % analytic centre (sqp), the forward check. Kx is the MPC's gain on [dx; y - w], resid
  % ||Kx - K||_inf. Shared by bench/octave_pipeline.m and bench/octave_chain.m (pkg control).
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
  beq = r * K';
  q0 = r ./ (Np * s.^2);
  q = sqp(q0, @(q) -sum(log(q)), @(q) M * q - beq, [], 1e-12 * ones(Np, 1), [], 3000, 1e-12);
  Kx = (s' * diag(q) * Sx) / (s' * diag(q) * s + r);
  resid = max(abs(Kx - K));
end
