"""Time steppers for q'' = a(t, q, q'): modified Euler (Heun), the paper's integrator (sec.
2.6), and the same corrector iterated to convergence (the implicit trapezoidal rule) for the
strongly coupled passive torsion wing. Both are second order; neither knows what a computes.
"""
from __future__ import annotations

from typing import Callable

import numpy as np


def heun(accel: Callable, t: float, q: np.ndarray, qd: np.ndarray, dt: float,
         between: Callable | None = None):
    """One step from (t, q, qd) to t + dt. accel(t, q, qd) -> qdd. between(), if given, runs
    after the predictor's evaluation and before the corrector's (the place to commit the
    aerodynamic state of time t). Returns (q, qd, qdd_at_t)."""
    a0 = accel(t, q, qd)
    if between is not None:
        between()
    q1 = q + dt * qd
    qd1 = qd + dt * a0
    a1 = accel(t + dt, q1, qd1)
    return q + 0.5 * dt * (qd + qd1), qd + 0.5 * dt * (a0 + a1), a0


def trapezoidal(accel: Callable, t: float, q: np.ndarray, qd: np.ndarray, a0: np.ndarray,
                dt: float, free: np.ndarray, scale: np.ndarray | None = None,
                tol: float = 1e-12, max_iter: int = 40, omega0: float = 1.0):
    """One step of the implicit trapezoidal rule from (t, q, qd), a0 = accel(t, q, qd):

        qd1 = qd + dt/2 (a0 + a(t + dt, q1, qd1)),   q1 = q + dt/2 (qd + qd1),

    solved for the free coordinates' qd1 as the fixed point of Heun's corrector v -> H(v)
    (the first iterate is Heun's predictor) by interface quasi-Newton iteration with an
    inverse Jacobian from least squares (IQN-ILS, Degroote, Bruggeman, Haelterman & Vierendeels
    2009): from the iterates' residuals r = H(v) - v and images H(v), c solves
    min |dR c + r_k| over the differences of the residuals dR, and v_{k+1} = H(v_k) + dH c.
    With one free coordinate it is the secant method (Aitken's relaxation); for a linear map
    of n coordinates it is exact after n + 1 iterates. Plain iteration diverges once the air's
    added inertia is more than twice the structure's: the corrector's gain on the rate is
    then below -1.

    accel(t, q, qd) -> qdd (n,) must be the acceleration at the trial state against the
    aerodynamic state committed at t. free: (n,) bool, the coordinates integrated (the
    others are overwritten by the caller's trajectories). scale: (n,) weights that make the
    free rates comparable in the least squares (e.g. 1 / length for the translations; default
    1). Converged when every free rate's corrector residual, times dt, is below tol (rad or
    m) plus 1e-6 of the step's change. omega0: the relaxation of the first correction (1:
    Heun's corrector). Returns (q1, qd1, a1, iterations) with a1 = accel(t + dt, q1, qd1),
    the last evaluation: the next step's a0 (the state returned is the last one evaluated,
    so nothing is evaluated twice). Raises RuntimeError when it has not converged after
    max_iter.
    """
    free = np.asarray(free, dtype=bool)
    w = np.ones(int(free.sum())) if scale is None else np.asarray(scale, float)[free]
    v = qd + dt * a0                       # Heun's predictor
    R, Hs = [], []                         # the iterates' residuals and images (scaled)
    r = np.zeros(0)
    nf = int(free.sum())
    for k in range(1, max_iter + 1):
        q1 = q + 0.5 * dt * (qd + v)
        a1 = accel(t + dt, q1, v)
        h = (qd + 0.5 * dt * (a0 + a1))[free]
        r = h - v[free]
        if np.all(dt * np.abs(r) <= tol + 1e-6 * dt * np.abs(v - qd)[free]):
            return q1, v, a1, k
        R.append(w * r)
        Hs.append(w * h)
        v = v.copy()
        if len(R) == 1:
            v[free] += omega0 * r
            continue
        dR = np.array([R[i + 1] - R[i] for i in range(max(0, len(R) - 1 - nf), len(R) - 1)]).T
        dH = np.array([Hs[i + 1] - Hs[i] for i in range(max(0, len(R) - 1 - nf), len(R) - 1)]).T
        c = np.linalg.lstsq(dR, -R[-1], rcond=None)[0]
        v[free] = (Hs[-1] + dH @ c) / w
    raise RuntimeError(f"the coupled step did not converge in {max_iter} iterations "
                       f"(residual {np.max(np.abs(r)) * dt:.3g})")
