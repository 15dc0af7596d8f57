"""The paper's case (Np = 6, Nc = 1) in scipy, the same pipeline as `mpctune tune`:
ZOH by expm, Ackermann's formula, the analytic centre of the exact weights (SLSQP, as NLopt),
the forward check. Usage: /usr/bin/python3 bench/scipy_pipeline.py [runs]
design() is also the design step of bench/scipy_chain.py (the whole chain)."""
import sys
import timeit

import numpy as np
from scipy.linalg import expm
from scipy.optimize import minimize

PAPER_POLES = [0.8971 + 0.1434j, 0.8971 - 0.1434j]


def design(J, b, T, poles, Np, r):
    """The shaft J, b at T with the poles, Np, Nc = 1, R = r: (Ad, Bd, K, q, Kx, residual), Kx
    the MPC's gain on [dx; y - w] by the forward map and residual ||Kx - K||_inf."""
    blk = expm(np.array([[-b / J, 1 / J], [0.0, 0.0]]) * T)
    Ad, Bd = blk[0, 0], blk[0, 1]
    At = np.array([[Ad, 0.0], [Ad, 1.0]])
    Bt = np.array([Bd, Bd])
    Ct = np.array([0.0, 1.0])
    ctrb = np.column_stack([Bt, At @ Bt])
    phi = np.real(np.poly(poles))
    phiA = At @ At + phi[1] * At + phi[2] * np.eye(2)
    K = np.linalg.solve(ctrb.T, np.array([0.0, 1.0])) @ phiA
    Sx = np.array([Ct @ np.linalg.matrix_power(At, i) for i in range(1, Np + 1)])
    s = np.array([Ct @ np.linalg.matrix_power(At, i - 1) @ Bt for i in range(1, Np + 1)])
    M = (s[:, None] * (Sx - s[:, None] * K)).T
    beq = r * K
    q0 = r / (Np * s**2)
    res = minimize(lambda q: -np.sum(np.log(q)), q0, jac=lambda q: -1.0 / q, method="SLSQP",
                   bounds=[(1e-12, None)] * Np,
                   constraints=[{"type": "eq", "fun": lambda q: M @ q - beq, "jac": lambda q: M}],
                   options={"ftol": 1e-15, "maxiter": 3000})
    q = res.x
    Kx = (s * q) @ Sx / (s @ (q * s) + r)
    return Ad, Bd, K, q, Kx, np.max(np.abs(Kx - K))


def pipeline():
    _, _, _, q, _, resid = design(0.0192, 0.0011, 0.01, PAPER_POLES, 6, 1.0)
    return q, resid


if __name__ == "__main__":
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    q, resid = pipeline()
    us = timeit.timeit(pipeline, number=runs) / runs * 1e6
    print("scipy q = " + np.array2string(q, precision=6))
    print("scipy residual = %.3g" % resid)
    print("scipy us_per_run = %.0f" % us)
