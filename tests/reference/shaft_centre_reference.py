#!/usr/bin/python3
"""Reference values for the analytic centre of the exact MPC weights of the "shaft" plant.

What it computes
----------------
For the first-order plant J w' = T_m - b w + d, sampled with period T:

* exact zero-order hold: Ad = exp(-b T / J), Bd = (1 - Ad) / b, Cd = 1;
* the incremental model, state [dx; y]:
  At = [[Ad, 0], [Cd Ad, 1]], Bt = [Bd; Cd Bd], Ct = [0, 1];
* the desired poles, either given directly or from an overshoot / settling-time
  spec by the "envelope" rule:
  zeta = -ln(delta) / sqrt(pi^2 + ln^2 delta), sigma = -ln(beta) / t_s,
  w_n = sigma / zeta, w_d = w_n sqrt(1 - zeta^2),
  z = exp(-sigma T) (cos(w_d T) +- j sin(w_d T)),
  phi(z) = z^2 - 2 Re(z1) z + |z1|^2;
* the Ackermann gain K = [0, 1] C^-1 phi(At), C = [Bt, At Bt];
* for the MPC with control horizon 1 and prediction horizon Np,
  Sx_i = Ct At^i, s_i = Ct At^(i-1) Bt (i = 1..Np), R = r = 1, Q = diag(q):
  Kx(q) = (sum q_i s_i Sx_i) / (r + sum q_i s_i^2), and Kx(q) = K is the linear
  system M q = r K^T with column i of M equal to s_i (Sx_i - s_i K)^T;
* the analytic centre of {q > 0 : M q = r K^T}: the maximiser of sum log q_i.

Method
------
All arithmetic is Python `decimal` at 50 significant digits (exp, ln and sqrt
are the Decimal methods, which are correctly rounded; pi comes from the
Decimal-recipe series; cos and sin are Taylor series).  The centre is found on
the dual: minimise g(y) = r K y - sum log((M^T y)_i) over y in R^2, whose
minimiser gives q_i = 1 / (M^T y)_i.  Phase I: the columns M_i must lie in an
open half-plane; the two extreme column directions u_a, u_b (found by cross
products) give the strictly feasible y0 = u_a + u_b, scaled by the exact line
minimiser t = Np / (r K y0).  Phase II: damped Newton (2x2 Hessian solved by
Cramer's rule) with a backtracking (Armijo) line search that keeps M^T y > 0
while the Newton decrement is >= 1/4 and full steps inside that region (g is
self-concordant), until |M q - r K| / |K| < 1e-46.  At the end the KKT
conditions (|M q - r K| tiny, q > 0, 1/q_i = (M^T y)_i), the gain identity
Kx(q) = K, and the closed-loop characteristic polynomial
det(zI - At + Bt K) = phi(z) are checked in full precision, and the whole
computation is repeated at 80 digits to show how many digits of the 50-digit
result are correct; all of this is printed to stderr, not into the .inc.
stdout is the C++ include file:

    python3 tests/reference/shaft_centre_reference.py > tests/reference/shaft_centre.inc

Independence
------------
This script was written from the formulas above only, independently of the
C++ code of mpctune (nothing under tuner/ or core/ was read or used).
"""

import sys
import time
from decimal import Decimal as D, getcontext

getcontext().prec = 50


def pi():
    """pi by the Decimal-documentation recipe (series of 3 sin-like terms)."""
    getcontext().prec += 5
    three = D(3)
    lasts, t, s, n, na, d, da = 0, three, 3, 1, 0, 0, 24
    while s != lasts:
        lasts = s
        n, na = n + na, na + 8
        d, da = d + da, da + 32
        t = (t * n) / d
        s += t
    getcontext().prec -= 5
    return +s


def cos_sin(x):
    """Taylor series for cos x and sin x (|x| is small here)."""
    getcontext().prec += 10
    c, s = D(0), D(0)
    term = D(1)  # x^k / k!
    k = 0
    eps = D(10) ** -(getcontext().prec + 2)
    while True:
        if k % 4 == 0:
            c += term
        elif k % 4 == 1:
            s += term
        elif k % 4 == 2:
            c -= term
        else:
            s -= term
        k += 1
        term = term * x / k
        if abs(term) < eps and k > 4:
            break
    getcontext().prec -= 10
    return +c, +s


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(len(b))) for j in range(len(b[0]))]
            for i in range(len(a))]


def spec_poles(delta, ts, beta, T):
    """Envelope rule: returns (Re z1, |z1|^2)."""
    ld = delta.ln()
    zeta = -ld / (pi() ** 2 + ld ** 2).sqrt()
    sigma = -beta.ln() / ts
    wn = sigma / zeta
    wd = wn * (1 - zeta ** 2).sqrt()
    rho = (-sigma * T).exp()
    c, s = cos_sin(wd * T)
    re, im = rho * c, rho * s
    return re, re * re + im * im, dict(zeta=zeta, sigma=sigma, wn=wn, wd=wd, re=re, im=im)


def solve_case(J, b, T, re, mod2, Np, r=D(1)):
    tol = D(10) ** -(getcontext().prec - 4)
    Ad = (-b * T / J).exp()
    Bd = (1 - Ad) / b
    Cd = D(1)
    At = [[Ad, D(0)], [Cd * Ad, D(1)]]
    Bt = [[Bd], [Cd * Bd]]
    Ct = [[D(0), D(1)]]

    # Ackermann
    AB = matmul(At, Bt)
    C = [[Bt[0][0], AB[0][0]], [Bt[1][0], AB[1][0]]]
    detC = C[0][0] * C[1][1] - C[0][1] * C[1][0]
    Cinv = [[C[1][1] / detC, -C[0][1] / detC], [-C[1][0] / detC, C[0][0] / detC]]
    A2 = matmul(At, At)
    I = [[D(1), D(0)], [D(0), D(1)]]
    phiA = [[A2[i][j] - 2 * re * At[i][j] + mod2 * I[i][j] for j in range(2)] for i in range(2)]
    K = matmul([[D(0), D(1)]], matmul(Cinv, phiA))[0]

    # Prediction rows
    Sx, s = [], []
    P = I  # At^(i-1)
    for i in range(1, Np + 1):
        s.append(matmul(Ct, matmul(P, Bt))[0][0])
        P = matmul(P, At)  # At^i
        Sx.append(matmul(Ct, P)[0])
    M = [[s[i] * (Sx[i][k] - s[i] * K[k]) for i in range(Np)] for k in range(2)]
    cols = [(M[0][i], M[1][i]) for i in range(Np)]

    # Phase I: extreme directions of the columns
    unit = [(c0 / (c0 * c0 + c1 * c1).sqrt(), c1 / (c0 * c0 + c1 * c1).sqrt()) for c0, c1 in cols]

    def cross(u, v):
        return u[0] * v[1] - u[1] * v[0]

    ua = ub = None
    for u in unit:  # ua: every other column is counter-clockwise (cross >= 0) of it
        if all(cross(u, v) >= 0 for v in unit):
            ua = u
        if all(cross(u, v) <= 0 for v in unit):
            ub = u
    if ua is None or ub is None:
        raise RuntimeError("columns of M do not lie in an open half-plane: no y with M^T y > 0")
    y = [ua[0] + ub[0], ua[1] + ub[1]]
    a = [c0 * y[0] + c1 * y[1] for c0, c1 in cols]
    if min(a) <= 0:
        raise RuntimeError("phase I failed (columns span a half-plane or more)")
    Ky = r * (K[0] * y[0] + K[1] * y[1])
    if Ky <= 0:
        raise RuntimeError("g unbounded below along y0: K not in the interior of cone(M), infeasible")
    t = D(Np) / Ky
    y = [t * y[0], t * y[1]]

    def g(y):
        a = [c0 * y[0] + c1 * y[1] for c0, c1 in cols]
        if min(a) <= 0:
            return None
        return r * (K[0] * y[0] + K[1] * y[1]) - sum(ai.ln() for ai in a)

    # Phase II: damped Newton
    it = 0
    while True:
        it += 1
        a = [c0 * y[0] + c1 * y[1] for c0, c1 in cols]
        q = [1 / ai for ai in a]
        grad = [r * K[k] - sum(M[k][i] * q[i] for i in range(Np)) for k in range(2)]
        H = [[sum(M[k][i] * M[l][i] * q[i] * q[i] for i in range(Np)) for l in range(2)] for k in range(2)]
        detH = H[0][0] * H[1][1] - H[0][1] * H[1][0]
        dy = [-(H[1][1] * grad[0] - H[0][1] * grad[1]) / detH,
              -(-H[1][0] * grad[0] + H[0][0] * grad[1]) / detH]
        lam2 = -(grad[0] * dy[0] + grad[1] * dy[1])  # Newton decrement squared
        gnorm = max(abs(x) for x in grad) / max(abs(x) for x in K)
        if gnorm < tol:
            break
        if it > 100:
            raise RuntimeError("Newton did not converge: relative gradient %s" % gnorm)
        step = D(1)
        # g is self-concordant, so inside lam < 1/4 the full step stays feasible and
        # converges quadratically; there no line search is needed (it would only
        # compare values of g below their rounding level).
        g0 = g(y) if lam2 >= D("0.0625") else None
        while lam2 >= D("0.0625"):
            yn = [y[0] + step * dy[0], y[1] + step * dy[1]]
            gn = g(yn)
            if gn is not None and gn <= g0 - D("0.25") * step * lam2:
                break
            step /= 2
            if step < D("1e-30"):
                raise RuntimeError("line search failed")
        y = [y[0] + step * dy[0], y[1] + step * dy[1]]
        if min(c0 * y[0] + c1 * y[1] for c0, c1 in cols) <= 0:
            raise RuntimeError("Newton step left the domain")
    a = [c0 * y[0] + c1 * y[1] for c0, c1 in cols]
    q = [1 / ai for ai in a]

    # Checks
    res = [sum(M[k][i] * q[i] for i in range(Np)) - r * K[k] for k in range(2)]
    den = r + sum(q[i] * s[i] ** 2 for i in range(Np))
    Kx = [sum(q[i] * s[i] * Sx[i][k] for i in range(Np)) / den for k in range(2)]
    ABK = [[At[i][j] - Bt[i][0] * K[j] for j in range(2)] for i in range(2)]
    tr = ABK[0][0] + ABK[1][1]
    dt = ABK[0][0] * ABK[1][1] - ABK[0][1] * ABK[1][0]
    checks = dict(
        newton_iterations=it,
        newton_decrement_sq=lam2,
        stationarity_res=max(abs(x) for x in res),
        rel_stationarity_res=max(abs(x) for x in res) / max(abs(x) for x in K),
        min_q=min(q),
        dual_complementarity=max(abs(q[i] * a[i] - 1) for i in range(Np)),
        Kx_minus_K=max(abs(Kx[k] - K[k]) for k in range(2)),
        charpoly_trace_err=abs(tr - 2 * re),
        charpoly_det_err=abs(dt - mod2),
    )
    return dict(Ad=Ad, Bd=Bd, K=K, q=q, y=y, s=s, checks=checks)


def fmt(x):
    return format(float(x), ".17g")


def build_cases():
    """The three cases, parsed at the current Decimal precision."""
    cases = []
    # Case A
    J, b, T = D("0.05"), D("0.004"), D("0.005")
    re, mod2, info = spec_poles(D("0.08"), D("0.25"), D("0.02"), T)
    cases.append(("A", "J = 0.05, b = 0.004, T = 0.005, delta = 0.08, t_s = 0.25, beta = 0.02, Np = 11, r = 1",
                  J, b, T, re, mod2, 11, info))
    # Case B
    J, b, T = D("0.0192"), D("0.0011"), D("0.01")
    pr, pim = D("0.8971"), D("0.1434")
    cases.append(("B", "J = 0.0192, b = 0.0011, T = 0.01, poles z = 0.8971 +- 0.1434j, Np = 6, r = 1",
                  J, b, T, pr, pr * pr + pim * pim, 6, dict(re=pr, im=pim)))
    # Case C
    beta = D(50) / (D(3058) - D(3058) * D("10.318") / D("27.806"))
    re, mod2, info = spec_poles(D("0.15"), D("0.4"), beta, T)
    info = dict(beta=beta, **info)
    cases.append(("C", "J = 0.0192, b = 0.0011, T = 0.01, delta = 0.15, t_s = 0.4, "
                  "beta = 50/(3058 - 3058*10.318/27.806), Np = 6, r = 1",
                  J, b, T, re, mod2, 6, info))
    return cases


def main():
    e = sys.stderr
    getcontext().prec = 80
    hi = {c[0]: solve_case(*c[2:8]) for c in build_cases()}
    getcontext().prec = 50
    out = ["// Generated by tests/reference/shaft_centre_reference.py (Python decimal, 50 digits); do not edit.",
           "// Analytic centre of {q > 0 : Kx(q) = K} (Nc = 1, R = r = 1) for the shaft plant J w' = T_m - b w + d,",
           "// exact ZOH, incremental model [dx; y], Ackermann K for the desired poles (envelope rule if from a spec)."]
    body = []
    for name, desc, J, b, T, re, mod2, Np, info in build_cases():
        t0 = time.perf_counter()
        res = solve_case(J, b, T, re, mod2, Np)
        dt = time.perf_counter() - t0
        out.append("// Case %s: %s" % (name, desc))
        body.append("constexpr double kShaftCentre%s_K[2] = {%s};" % (name, ", ".join(fmt(k) for k in res["K"])))
        body.append("constexpr double kShaftCentre%s_Q[%d] = {%s};" % (name, Np, ", ".join(fmt(v) for v in res["q"])))
        print("=== Case %s (%.3f s at 50 digits)" % (name, dt), file=e)
        for k, v in info.items():
            print("  %s = %s" % (k, v), file=e)
        print("  Ad = %s\n  Bd = %s" % (res["Ad"], res["Bd"]), file=e)
        for k, v in enumerate(res["K"]):
            print("  K[%d] = %s" % (k, v), file=e)
        print("  y = %s" % [str(v) for v in res["y"]], file=e)
        for i, v in enumerate(res["q"]):
            print("  q[%d] = %s" % (i + 1, v), file=e)
        for k, v in res["checks"].items():
            print("  %s = %s" % (k, v if isinstance(v, int) else "%.3E" % v), file=e)
        h = hi[name]
        getcontext().prec = 90
        dq = max(abs(res["q"][i] - h["q"][i]) / h["q"][i] for i in range(Np))
        dk = max(abs(res["K"][k] - h["K"][k]) / abs(h["K"][k]) for k in range(2))
        getcontext().prec = 50
        print("  max rel diff vs 80-digit run: q %.3E, K %.3E" % (dq, dk), file=e)
        bad = [i for i in range(Np) if float(res["q"][i]) != float(h["q"][i])]
        print("  doubles identical to 80-digit run: %s" % ("yes" if not bad and all(
            float(res["K"][k]) == float(h["K"][k]) for k in range(2)) else "NO %s" % bad), file=e)
    print("\n".join(out + body))


if __name__ == "__main__":
    t0 = time.perf_counter()
    main()
    print("total time %.3f s" % (time.perf_counter() - t0), file=sys.stderr)
