#!/usr/bin/env python3
"""Recomputes, independently of mpctune, the numbers docs/theory.md (§8 to §10) and
docs/validation.md state about the paper's case, in plain Python (no packages). The paper:
"Optimal speed synchronization control with disturbance compensation for a hybrid
dual-clutch transmission" (shaft J = 0.0192 kg m^2, b = 0.0011 N m s/rad, T = 10 ms, the
printed poles 0.8971 +- 0.1434i, Table 2, the disturbance of eq. 22).

Run from the repository root:
    python3 tests/reference/theory_checks.py > tests/reference/theory_checks.txt
It also reads tests/reference/octave_centre.inc (GNU Octave's centre) to compare with its own.
The C++ tests that check the same claims on mpctune's code are named in each section.
"""
import cmath
import itertools
import math
import os
import random
import re

J, B, T = 0.0192, 0.0011, 0.01
PAPER_POLE = complex(0.8971, 0.1434)
TABLE2_Q = [0.0198, 0.0124, 0.110, 0.0123, 0.0192, 0.1672]
TABLE2_R = 8.7829
W0 = 3058 * 2 * math.pi / 60            # rad/s, the 1-3 upshift's motor speed
WT = W0 * 10.318 / 27.806               # rad/s, its target
BETA = 50 / (3058 * (1 - 10.318 / 27.806))  # the 50 rpm band as a fraction of the step


def plant(j=J, b=B, t=T):
    """ZOH of J w' = u - b w + d: A_d, B_d (= E_d)."""
    return math.exp(-b * t / j), -math.expm1(-b * t / j) / b


def ackermann(ad, bd, p):
    """K for At = [[Ad, 0], [Ad, 1]], Bt = [Bd, Bd] and the poles p, conj(p)."""
    c1, c0 = -2 * p.real, abs(p) ** 2
    at = [[ad, 0.0], [ad, 1.0]]
    a2 = [[sum(at[i][k] * at[k][j] for k in range(2)) for j in range(2)] for i in range(2)]
    phi = [[a2[i][j] + c1 * at[i][j] + c0 * (i == j) for j in range(2)] for i in range(2)]
    ab = [ad * bd, ad * bd + bd]
    # controllability matrix [Bt, At Bt]; v solves its transpose times v = e_2
    ct = [[bd, bd], [ab[0], ab[1]]]
    det = ct[0][0] * ct[1][1] - ct[0][1] * ct[1][0]
    v = [-ct[0][1] / det, ct[0][0] / det]
    return [v[0] * phi[0][j] + v[1] * phi[1][j] for j in range(2)]


def pole(ad, bd, k):
    """The closed-loop pole of At - Bt K with the larger imaginary part (or the larger one)."""
    m = [[ad - bd * k[0], -bd * k[1]], [ad - bd * k[0], 1 - bd * k[1]]]
    tr, det = m[0][0] + m[1][1], m[0][0] * m[1][1] - m[0][1] * m[1][0]
    disc = cmath.sqrt(tr * tr / 4 - det)
    z = tr / 2 + disc
    return z if z.imag >= 0 else tr / 2 - disc


def prediction(ad, bd, np_):
    """Rows S_x[i] = [Ad g_i, 1] and s_i = Bd g_i, g_i = 1 + Ad + ... + Ad^(i-1)."""
    g = [sum(ad ** j for j in range(i)) for i in range(1, np_ + 1)]
    return [[ad * gi, 1.0] for gi in g], [bd * gi for gi in g]


def mpc_gain(ad, bd, q, r):
    """N_c = 1: K_x = sum q_i s_i S_x[i] / (sum q_i s_i^2 + r)."""
    sx, s = prediction(ad, bd, len(q))
    h = sum(qi * si * si for qi, si in zip(q, s)) + r
    return [sum(qi * si * sx[i][j] for i, (qi, si) in enumerate(zip(q, s))) / h for j in range(2)]


def solve2(a, rhs):
    det = a[0][0] * a[1][1] - a[0][1] * a[1][0]
    return [(rhs[0] * a[1][1] - rhs[1] * a[0][1]) / det, (a[0][0] * rhs[1] - a[1][0] * rhs[0]) / det]


def centre(ad, bd, k, np_, r=1.0):
    """max sum log q s.t. M q = r K: Newton on the dual, 1/q = M^T y."""
    sx, s = prediction(ad, bd, np_)
    m = [[s[i] * (sx[i][j] - s[i] * k[j]) for i in range(np_)] for j in range(2)]
    q = [r / (np_ * si * si) for si in s]
    g = [1 / qi for qi in q]
    y = solve2([[sum(m[a][i] * m[c][i] for i in range(np_)) for c in range(2)] for a in range(2)],
               [sum(m[a][i] * g[i] for i in range(np_)) for a in range(2)])
    for _ in range(100):
        q = [1 / (m[0][i] * y[0] + m[1][i] * y[1]) for i in range(np_)]
        res = [r * k[a] - sum(m[a][i] * q[i] for i in range(np_)) for a in range(2)]
        jac = [[sum(m[a][i] * q[i] ** 2 * m[c][i] for i in range(np_)) for c in range(2)] for a in range(2)]
        dy = solve2(jac, res)
        y = [y[0] - dy[0], y[1] - dy[1]]
    q = [1 / (m[0][i] * y[0] + m[1][i] * y[1]) for i in range(np_)]
    assert min(q) > 0
    return q


def zeta_of(z):
    st, wt = -math.log(abs(z)), cmath.phase(z)
    return st / math.hypot(st, wt)


def overshoot_of(zeta):
    return math.exp(-math.pi * zeta / math.sqrt(1 - zeta * zeta))


AD, BD = plant()
K = ackermann(AD, BD, PAPER_POLE)
LD = math.log(0.15)
ZETA = -LD / math.sqrt(math.pi ** 2 + LD * LD)
RULES = {'envelope': -math.log(BETA) / 0.4,
         'damped_envelope': -math.log(BETA * math.sqrt(1 - ZETA ** 2)) / 0.4,
         'classic': 4 / 0.4}


def residual(kx, k):
    return abs(kx[0] - k[0]) + abs(kx[1] - k[1])


def section(title):
    print()
    print('## ' + title)


print('# Numbers of docs/theory.md and docs/validation.md, recomputed by tests/reference/theory_checks.py')
print('A_d = %.10f, B_d = E_d = %.10f, K (Ackermann, paper poles) = [%.9f, %.9f]' % (AD, BD, K[0], K[1]))

section('§8 the printed pole and the settling rules [Paper.PrintedPoleDigitsExcludeTheZetaOfFifteenPercent, '
        'Paper.WithTFreeEveryRuleComesWithin2e4]')
zs = [zeta_of(complex(0.8971 + i * 1e-5, 0.1434 + j * 1e-5)) for i in range(-5, 6) for j in range(-5, 6)]
print('zeta of the printed pole %.5f; over its four digits %.5f to %.5f, overshoot %.3f to %.3f %%'
      % (zeta_of(PAPER_POLE), min(zs), max(zs), 100 * overshoot_of(max(zs)), 100 * overshoot_of(min(zs))))
print('zeta of 15 %% overshoot %.5f (outside: %s)' % (ZETA, ZETA < min(zs)))
print('beta = 50 rpm of the step = %.5f' % BETA)
for name, sigma in RULES.items():
    wd = sigma / ZETA * math.sqrt(1 - ZETA ** 2)

    def dist(t, sigma=sigma, wd=wd):
        return abs(cmath.exp(complex(-sigma, wd) * t) - PAPER_POLE)
    best = min((dist(0.009 + i * 1e-7), 0.009 + i * 1e-7) for i in range(20001))
    print('%-15s sigma %.4f 1/s; at T = 10 ms distance %.4f; T free: %.3g at T = %.2f ms; T from the modulus %.2f ms'
          % (name, sigma, dist(0.01), best[0], 1e3 * best[1], -1e3 * math.log(abs(PAPER_POLE)) / sigma))
print('sigma from the printed modulus at T = 10 ms: %.2f 1/s' % (-math.log(abs(PAPER_POLE)) / T))

section('§8 Table 2 as printed [Paper.Table2WeightsDoNotProduceThePrintedPoles, Paper.NoSimpleMisreadingOfTable2Reproduces]')
kx = mpc_gain(AD, BD, TABLE2_Q, TABLE2_R)
p = pole(AD, BD, kx)
print('K_x = [%.9f, %.10f], pole %.6f + %.6fi, %.4f from the printed one, |f_1| + |f_2| = %.4f'
      % (kx[0], kx[1], p.real, p.imag, abs(p - PAPER_POLE), residual(kx, K)))
for q3 in (0.110, 0.0110):
    q = list(TABLE2_Q)
    q[2] = q3
    variants = {'reversed Q': (q[::-1], TABLE2_R), '1/R': (q, 1 / TABLE2_R),
                'reversed Q, 1/R': (q[::-1], 1 / TABLE2_R),
                'squared': ([x * x for x in q], TABLE2_R ** 2)}
    print('q3 = %.4f: ' % q3 + ', '.join('%s %.3f' % (v, abs(pole(AD, BD, mpc_gain(AD, BD, *w)) - PAPER_POLE))
                                       for v, w in variants.items()))

section('§9 the centre and Table 2 with q3 = 0.0110 [Paper.Table2DigitsDoNotExplainTheGap, '
        'Tuner.CentreMatchesTable2ButForItsThirdWeight]')
C = centre(AD, BD, K, 6)
inc = open(os.path.join(os.path.dirname(os.path.abspath(__file__)), 'octave_centre.inc')).read()
octave = [float(x) for x in re.search(r'\{([^}]*)\}', inc).group(1).split(',')]
print('centre (r = 1) = (%s); largest relative difference from octave_centre.inc %.1e'
      % (', '.join('%.7f' % x for x in C), max(abs(a / b - 1) for a, b in zip(C, octave))))
FIXED = list(TABLE2_Q)
FIXED[2] = 0.0110
kx = mpc_gain(AD, BD, FIXED, TABLE2_R)
p = pole(AD, BD, kx)
print('corrected Table 2: pole %.6f + %.6fi, %.3g from the printed one, |f_1| + |f_2| = %.3g'
      % (p.real, p.imag, abs(p - PAPER_POLE), residual(kx, K)))
rel = [FIXED[i] / TABLE2_R / C[i] - 1 for i in range(6)]
print('entries / centre - 1: (%s) %%' % ', '.join('%+.2f' % (100 * x) for x in rel))
print('half a unit of the last printed digit, relative: up to %.2f %%' % (100 * max(5e-5 / x for x in FIXED)))
rounded = [round(x * TABLE2_R, 4) for x in C]
print('centre times R rounded to the table\'s digits: (%s), pole %.3g from the printed one'
      % (', '.join('%.4f' % x for x in rounded), abs(pole(AD, BD, mpc_gain(AD, BD, rounded, TABLE2_R)) - PAPER_POLE)))

# The seven printed weights within half a unit of their last digit: the exact minimum of a
# norm of the linearized error over the box (an optimal point has at most two coordinates
# strictly inside their bounds, so these are enumerated), relinearized until it stays put.
W0_ = FIXED + [TABLE2_R]
HALF = 5e-5


def f_gain(w):
    kxw = mpc_gain(AD, BD, w[:6], w[6])
    return [kxw[0] - K[0], kxw[1] - K[1]]


def f_pole(w):
    d = pole(AD, BD, mpc_gain(AD, BD, w[:6], w[6])) - PAPER_POLE
    return [d.real, d.imag]


def norm(r, kind):
    return {'l1': abs(r[0]) + abs(r[1]), 'l2': math.hypot(*r)}[kind]


def box_minimum(c, jac, lo, hi, kind):
    best = (float('inf'), None)
    for m in (0, 1, 2):
        for free in itertools.combinations(range(7), m):
            fixed = [i for i in range(7) if i not in free]
            for corner in itertools.product((0, 1), repeat=len(fixed)):
                d = [0.0] * 7
                for i, up in zip(fixed, corner):
                    d[i] = hi[i] if up else lo[i]
                base = [c[k] + sum(jac[k][i] * d[i] for i in fixed) for k in range(2)]
                cands = [[]] if m == 0 else []
                if m == 1:
                    i = free[0]
                    pts = [lo[i], hi[i]] + [-base[k] / jac[k][i] for k in range(2) if jac[k][i]]
                    g = sum(jac[k][i] ** 2 for k in range(2))
                    pts.append(-sum(jac[k][i] * base[k] for k in range(2)) / g)
                    cands = [[min(max(t, lo[i]), hi[i])] for t in pts]
                elif m == 2:
                    i, j = free
                    det = jac[0][i] * jac[1][j] - jac[0][j] * jac[1][i]
                    if det:
                        x = (-base[0] * jac[1][j] + base[1] * jac[0][j]) / det
                        y = (-jac[0][i] * base[1] + jac[1][i] * base[0]) / det
                        if lo[i] <= x <= hi[i] and lo[j] <= y <= hi[j]:
                            cands.append([x, y])
                    for k in range(2):
                        for u, v in ((i, j), (j, i)):
                            for t in (lo[u], hi[u]):
                                if jac[k][v]:
                                    sv = -(base[k] + jac[k][u] * t) / jac[k][v]
                                    if lo[v] <= sv <= hi[v]:
                                        cands.append([t, sv] if u == i else [sv, t])
                for cd in cands:
                    dd = list(d)
                    for idx, val in zip(free, cd):
                        dd[idx] = val
                    r = [c[k] + sum(jac[k][ii] * dd[ii] for ii in range(7)) for k in range(2)]
                    if norm(r, kind) < best[0]:
                        best = (norm(r, kind), dd)
    return best


def minimize(fun, kind):
    w = list(W0_)
    for _ in range(4):
        c = fun(w)
        jac = [[0.0] * 7 for _ in range(2)]
        for i in range(7):
            wp, wm = list(w), list(w)
            wp[i] += 1e-9
            wm[i] -= 1e-9
            for k, (a, b) in enumerate(zip(fun(wp), fun(wm))):
                jac[k][i] = (a - b) / 2e-9
        lo = [W0_[i] - HALF - w[i] for i in range(7)]
        hi = [W0_[i] + HALF - w[i] for i in range(7)]
        _, d = box_minimum(c, jac, lo, hi, kind)
        w = [w[i] + d[i] for i in range(7)]
    return norm(fun(w), kind), w


pole_min, pole_at = minimize(f_pole, 'l2')
res_min, res_at = minimize(f_gain, 'l1')
random.seed(1)
sampled = min(norm(f_pole([x + random.uniform(-HALF, HALF) for x in W0_]), 'l2') for _ in range(5000))
print('within the printed digits of all seven weights: the poles come no closer than %.4g (at %s),'
      % (pole_min, ', '.join('%.5f' % x for x in pole_at)))
print('  |f_1| + |f_2| stays above %.4g (at %s); 5000 random points: closest pole %.4g'
      % (res_min, ', '.join('%.5f' % x for x in res_at), sampled))
for jv, tv in ((0.0192, 0.01), (0.01915, 0.01), (0.01922, 0.01), (0.01925, 0.01), (0.0192, 0.00999)):
    ad, bd = plant(jv, B, tv)
    k = ackermann(ad, bd, PAPER_POLE)
    kxj = mpc_gain(ad, bd, FIXED, TABLE2_R)
    cj = centre(ad, bd, k, 6)
    print('J = %.5f, T = %.2f ms: corrected Table 2 %.2g from the poles, |f_1| + |f_2| = %.2g, entries / centre - 1'
          ' from %+.2f to %+.2f %%' % (jv, 1e3 * tv, abs(pole(ad, bd, kxj) - PAPER_POLE), residual(kxj, k),
                                       100 * min(FIXED[i] / TABLE2_R / cj[i] - 1 for i in range(6)),
                                       100 * max(FIXED[i] / TABLE2_R / cj[i] - 1 for i in range(6))))

section('§9 the smallest horizon [Paper.Np6IsSufficientForThePaperPoles, Tuner.PaperPolesBelowTheSmallestHorizon]')
sx, s = prediction(AD, BD, 6)
c = [(BD / AD) / si for si in s]
print('A_d/B_d = %.4f; c_i = (B_d/A_d)/s_i = (%s)' % (AD / BD, ', '.join('%.4f' % x for x in c)))
print('K_2/K_1 = %.4f, sum lambda = K_1 B_d/A_d = %.4f' % (K[1] / K[0], K[0] * BD / AD))
h = sum(qi * si * si for qi, si in zip(C, s)) + 1
print('at the centre lambda = (%s), sum %.4f' % (', '.join('%.4f' % (qi * si * si / h) for qi, si in zip(C, s)),
                                                  sum(qi * si * si / h for qi, si in zip(C, s))))


def nominal(k, u_start=0.0, n=200):
    """The exact discrete recursion of the nominal shift (docs/theory.md §10)."""
    x = xp = W0
    u = u_start
    ys = []
    for _ in range(n + 1):
        u += k[1] * WT - (k[0] * (x - xp) + k[1] * x)
        ys.append(x)
        xp, x = x, AD * x + BD * u
    return [(y - WT) / (W0 - WT) for y in ys]


def settling(e):
    return (max(i for i in range(len(e)) if abs(e[i]) > BETA) + 1) * T


section('validation.md Fig. 4 and theory.md §10: the nominal shift [Simulation.StepErrorLeavesTheEnvelopeButSettlesEarly]')
sigma = RULES['envelope']
wd = sigma / ZETA * math.sqrt(1 - ZETA ** 2)
z = cmath.exp(complex(-sigma, wd) * T)
ke = ackermann(AD, BD, z)
e = nominal(ke)
ratio = [abs(e[i]) / math.exp(-sigma * i * T) for i in range(len(e))]
print('envelope rule: K = [%.9f, %.9f], overshoot %.4f %%, settled from %.2f s'
      % (ke[0], ke[1], 100 * max(-x for x in e), settling(e)))
print('|e| / e^(-sigma t): largest %.4f at t = %.2f s; above 1 at samples %s'
      % (max(ratio[:15]), T * ratio.index(max(ratio[:15])),
         ', '.join(str(i) for i in range(1, 100) if ratio[i] > 1)))
ext = [i for i in range(3, 100) if abs(e[i]) >= max(abs(e[i - 1]), abs(e[i + 1]))]
print('extrema of the error: ' + ', '.join('sample %d: %.4f (ratio %.2f)' % (i, e[i], ratio[i]) for i in ext[:4]))
print('continuous second order: delta^2 = %.4f at 2 pi / omega_d = %.3f s; beta = %.4f' % (0.15 ** 2, 2 * math.pi / wd, BETA))
ep = nominal(K)
print('paper poles: overshoot %.2f %%, settled from %.2f s' % (100 * max(-x for x in ep), settling(ep)))
print('holding w_0 takes b w_0 = %.3f N m; at zero torque the shaft slows at %.2f rad/s^2' % (B * W0, B * W0 / J))
eq = nominal(ke, u_start=B * W0)
print('from equilibrium (u_(-1) = b w_0): overshoot %.4f %% (from u_(-1) = 0: %.4f %%)'
      % (100 * max(-x for x in eq), 100 * max(-x for x in e)))

section('theory.md §10 and validation.md Fig. 5: the observer [Observer.ErrorBoundIsSharpForRampAndAlternatingDisturbances, '
        'Observer.SimulatedErrorStaysWithinTheBoundAndReachesIt, Cli.ReportsTheDisturbanceErrorBound]')


def d22(t):
    return 2 * math.sin(20 * math.pi * t + 1) + 1.5 * math.cos(4 * math.pi * t) + 2.1866


def seen(k, n=400):
    """d averaged over sample k with the ZOH weights e^(A (T - tau)) E / E_d (Simpson)."""
    a, hh = -B / J, T / n
    tot = sum((1 if j in (0, n) else (4 if j % 2 else 2)) * math.exp(a * (T - j * hh)) / J * d22(k * T + j * hh)
              for j in range(n + 1))
    return tot * hh / 3 / BD


samples = 200
eps = max(abs(d22((k + 1) * T) - d22(k * T)) for k in range(samples))
avg = [seen(k) for k in range(samples + 1)]
eps_avg = max(abs(avg[k + 1] - avg[k]) for k in range(samples))
print('eq. 22 over 2 s: eps on the samples d(kT) %.4f N m, on the sample averages %.4f N m' % (eps, eps_avg))
for L in (0.5, 2.0):
    a = 1 - L * BD
    dh, worst = 0.0, 0.0
    for k in range(samples + 1):
        if k >= 60:
            worst = max(worst, abs(avg[k] - dh))
        dh = a * dh + L * BD * avg[k]
    print('L = %.1f: L E_d = %.4f, eq. 20 eps/(L E_d) = %.4f (%.4f eps), bound eps/(1 - |1 - L E_d|) = %.4f (%.4f eps);'
          ' error after 0.6 s up to %.4f' % (L, L * BD, eps / (L * BD), 1 / (L * BD), eps / (1 - abs(a)),
                                            1 / (1 - abs(a)), worst))
print('L E_d <= 1 exactly when L <= 1/E_d = %.4f' % (1 / BD))
for LEd in (0.5, 1.5, 2 * BD):
    a = 1 - LEd
    ramp = alt = 0.0
    for k in range(2000):
        ramp = a * ramp + 1
        alt = a * alt + (1 if k % 2 == 0 else -1)
    print('recursion at L E_d = %.4f, eps = 1: ramp settles at %.4f, alternating at %.4f, bound %.4f'
          % (LEd, abs(ramp), abs(alt), 1 / (1 - abs(a))))
