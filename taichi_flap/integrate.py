"""Modified Euler (Heun), the paper's integrator (sec. 2.6): second order, two evaluations
of the accelerations per step."""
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
