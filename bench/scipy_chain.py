"""The whole chain of `mpctune tune examples/hdct_1to3_upshift.yaml` in scipy, in a loop:
the poles by the envelope formula, design() of bench/scipy_pipeline.py (ZOH, Ackermann, the
analytic centre of the weights, the forward check), the MPC's closed-loop poles, then the three
scenarios of 2 s at T = 10 ms (nominal; eq. 22's disturbance; the same with the observer of
eq. 18), each with its step metrics and its verdict against the spec.
Usage: /usr/bin/python3 bench/scipy_chain.py [runs]
The time per chain is the process's CPU time, as BM_TuneChain's items_per_second counts it: the
cost on one core, whatever else the machine runs (nothing here runs in parallel)."""
import sys
import time
import timeit

import numpy as np
from scipy.linalg import expm

sys.dont_write_bytecode = True  # no bench/__pycache__ from the import below
from scipy_pipeline import design  # noqa: E402

RPM = 2 * np.pi / 60  # rad/s per rpm

# examples/hdct_1to3_upshift.yaml, and mpctune's defaults for what it leaves out
J, B, T = 0.0192, 0.0011, 0.01
SPEED_RPM, FROM_RATIO, TO_RATIO = 3058.0, 27.806, 10.318
OVERSHOOT, SETTLING_S, BAND_RPM = 0.15, 0.4, 50.0
NP, R, L_OBS, DURATION_S = 6, 1.0, 2.0, 2.0
OVERSHOOT_TOL, SETTLING_TOL_S, POLE_TOL = 0.005, T, 1e-3  # verify.*: 0.005, one sample, 1e-3
SETTLED_SHARE = 0.25  # settled: inside the band from then on, for at least the last 25 % of the run
PAPER_D = (2.1866, [(2.0, 10.0, 1.0), (1.5, 2.0, np.pi / 2)])  # eq. 22: (constant, [(a, f, phase)])
NO_D = (0.0, [])
SCENARIOS = [("nominal", NO_D, False), ("disturbed", PAPER_D, False), ("compensated", PAPER_D, True)]


def envelope_poles(overshoot, settling_s, band, T):
    """The dominant pair: zeta from the overshoot, sigma = -ln(band) / t_s (the envelope rule)."""
    l = np.log(overshoot)
    zeta = -l / np.sqrt(np.pi**2 + l**2)
    sigma = -np.log(band) / settling_s
    omega_d = sigma / zeta * np.sqrt(1 - zeta**2)
    z = np.exp(complex(-sigma, omega_d) * T)
    return [z, z.conjugate()]


def transition(T, dist):
    """Phi = expm(F T) of the shaft augmented with what drives it over a sample, once per run:
    xi = [x; u; d_0; sin, cos of each sine of d], u and d_0 constant states, each sine a
    harmonic oscillator, so that xi_(k+1) = Phi xi_k integrates dx/dt = A x + B u + E d exactly
    with u held. The shaft's E = B = 1/J. Returns Phi and xi_0 less x and u."""
    const, sines = dist
    m = 3 + 2 * len(sines)
    F = np.zeros((m, m))
    F[0, 0], F[0, 1], F[0, 2] = -B / J, 1 / J, 1 / J
    tail = [const]
    for i, (a, f, phase) in enumerate(sines):
        j, w = 3 + 2 * i, 2 * np.pi * f
        F[0, j] = a / J
        F[j, j + 1], F[j + 1, j] = w, -w
        tail += [np.sin(phase), np.cos(phase)]
    return expm(F * T), tail


def simulate(Ad, Bd, Kx, x0, w, dist, observer):
    """One scenario: the output [rad/s] and the applied torque [N m] at each sample. The
    controller is runtime/mpctune_runtime.c's law for a first-order plant, in double (mpctune
    runs header.scalar, float for this config): u_k = u_(k-1) + du_k, du_k = Ky w - Kx [dx_k; y_k]
    (eq. 12), less B_d^+ E_d d_hat_k with the observer of eq. 18 in its estimate form, from the
    de-energized start x_(-1) = x_0, u_(-1) = 0, d_hat_0 = 0."""
    Phi, tail = transition(T, dist)
    samples = round(DURATION_S / T)
    xi = np.array([x0, 0.0] + tail)
    kx_dx, kx_y = float(Kx[0]), float(Kx[1])
    ky = kx_y  # the gain on w is Kx's on y
    L = L_OBS if observer else 0.0  # without the observer d_hat stays 0
    bd = float(Bd)
    ed = bd  # E_d = B_d: the shaft's E = B
    comp, a_minus_1 = bd * ed / (bd * bd), float(Ad) - 1.0  # B_d^+ E_d
    x_prev, u, estimate, predicted = x0, 0.0, 0.0, 0.0
    ys, torques = [], []
    for k in range(samples + 1):
        x = float(xi[0])  # y = C x, C = 1, measured without noise
        dx = x - x_prev
        d_hat = estimate + L * (dx - predicted)
        u += (ky * w - kx_y * x) - kx_dx * dx  # eq. 12
        applied = u - comp * d_hat  # no torque limit in this config
        estimate, predicted, x_prev = d_hat, a_minus_1 * x + bd * applied + ed * d_hat, x
        ys.append(x)
        torques.append(applied)
        if k == samples:
            break
        xi[1] = applied
        xi = Phi @ xi
    return np.array(ys), np.array(torques)


def step_metrics(y, torque, y0, w, band):
    """Overshoot (fraction of the step), settling time [s] or None, peak torque [N m]."""
    step = w - y0
    overshoot = max(0.0, np.max(np.sign(step) * (y - w))) / abs(step)
    outside = np.flatnonzero(np.abs(y - w) > band)
    since = outside[-1] + 1 if outside.size else 0
    end = (len(y) - 1) * T
    settling = since * T if since < len(y) and end - since * T >= SETTLED_SHARE * end else None
    return overshoot, settling, np.max(np.abs(torque))


def chain():
    """The chain, once: (poles, design, pole distance, [(name, metrics, meets spec)], verdict)."""
    y0_rpm, w_rpm = SPEED_RPM, SPEED_RPM * TO_RATIO / FROM_RATIO
    poles = envelope_poles(OVERSHOOT, SETTLING_S, BAND_RPM / abs(w_rpm - y0_rpm), T)
    d = design(J, B, T, poles, NP, R)
    Ad, Bd, _, _, Kx, _ = d
    At = np.array([[Ad, 0.0], [Ad, 1.0]])
    cl = np.sort_complex(np.linalg.eigvals(At - np.outer([Bd, Bd], Kx)))
    pole_distance = np.max(np.abs(cl - np.sort_complex(poles)))
    runs = []
    for name, dist, observer in SCENARIOS:
        y, torque = simulate(Ad, Bd, Kx, y0_rpm * RPM, w_rpm * RPM, dist, observer)
        m = step_metrics(y / RPM, torque, y0_rpm, w_rpm, BAND_RPM)
        meets = m[0] <= OVERSHOOT + OVERSHOOT_TOL and m[1] is not None and m[1] <= SETTLING_S + SETTLING_TOL_S
        runs.append((name, m, meets))
    verdict = "pass" if pole_distance <= POLE_TOL and runs[0][2] else "fail"
    return poles, d, pole_distance, runs, verdict


if __name__ == "__main__":
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    poles, (_, _, _, q, Kx, resid), pole_distance, scenarios, verdict = chain()
    print("scipy poles = %.6f +- %.6fi" % (poles[0].real, abs(poles[0].imag)))
    print("scipy q = " + np.array2string(q, precision=6))
    print("scipy Kx = " + np.array2string(Kx, precision=9))
    print("scipy residual = %.3g, poles within %.3g" % (resid, pole_distance))
    for name, (overshoot, settling, peak), meets in scenarios:
        print("scipy %s: %s, overshoot %.6f, %s, peak %.6f N m" % (
            name, "pass" if meets else "fail", overshoot,
            "settling %.2f s" % settling if settling is not None else "not settled within the run", peak))
    print("scipy verdict = " + verdict)
    if runs > 0:
        s = timeit.Timer(chain, timer=time.process_time).timeit(number=runs) / runs
        print("scipy us_per_chain = %.0f" % (s * 1e6))
        print("scipy chains_per_s = %.1f" % (1 / s))
