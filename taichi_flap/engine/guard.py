"""The lattice's side of the run's health (taichi_flap/core/health.py): the scales a step's
load and circulation are judged against, and the influence matrix's condition number.

Functions over a VortexLattice ``lat``: ``check`` gives the health the step about to be
committed (called first by ``advance``: past a hard limit it raises and nothing is
committed); the rest compute what it needs. Reads the solution, never changes it.
"""
from __future__ import annotations

import math

import numpy as np

from .config import AeroLoads


def wing_size(lat, X) -> tuple[float, float]:
    """(S, c): the wing's area (both halves when symmetric), m^2, and its mean chord, m,
    of the flat grid X (the first one: checkpointed, so that a resumed run keeps them to
    the bit)."""
    d1 = X[:, 1:, 1:] - X[:, :-1, :-1]
    d2 = X[:, :-1, 1:] - X[:, 1:, :-1]
    area = 0.5 * np.linalg.norm(np.cross(d1, d2, axis=0), axis=0).sum()
    span = np.linalg.norm(X[:, 0, -1] - X[:, 0, 0])
    return (area * (1 + lat.sym), area / span if span > 0 else 0.0)


def scales(lat, xd) -> tuple[float, float]:
    """The health's scales of the committed step whose vertices move with xd (3, nc+1,
    ns+1), m/s (taichi_flap/core/health.py): the quasi-steady force rho S (pi V^2 + (pi / 4) c
    a), N, and the circulation V c, m^2/s; V the largest vertex speed relative to the air
    far away, a the largest vertex acceleration since the step before (before the first,
    the start's: from rest in the air to xd in one step)."""
    area, chord = lat.wing_size
    d = xd.reshape(3, -1)
    rel = lat.v_inf[:, None] - d
    # before the first commit the wing was at rest in the air: a start is impulsive
    acc = d - (lat.v_inf[:, None] if lat.xd_prev is None else lat.xd_prev.reshape(3, -1))
    v = math.sqrt(np.einsum("ij,ij->j", rel, rel).max())
    a = math.sqrt(np.einsum("ij,ij->j", acc, acc).max()) / lat.cfg.dt
    return (lat.cfg.rho * area * (math.pi * v * v + 0.25 * math.pi * chord * a),
            v * chord)


def check(lat, result: AeroLoads, n_step: int) -> None:
    """Give the health the step about to be committed: its evaluations' largest
    |Gamma| every step, and at every shedding its load over the quasi-steady scale and
    the influence matrix's 1-norm condition number (the matrix of the last evaluation:
    the committed one, which the loops commit before a corrector evaluates). The two
    costlier checks (60 and 140 us inside a butterfly run) ride on the shedding's rate: a
    folded nascent row or a wake through the wing stays for more than a shedding
    interval, and a one-step spike shows in the circulation."""
    ratio = cond = None
    if n_step % lat.cfg.shed_every == 0:
        scale, lat.g_scale = scales(lat, result.vertex_velocity)
        ratio = float(np.linalg.norm(result.force)) / scale if scale > 0.0 else 0.0
        cond = condition(lat)
    g = lat.g_step
    lat.g_step = 0.0
    lat.health.step(n_step, n_step * lat.cfg.dt, g, ratio, cond, lat.g_scale)
    lat.xd_prev = result.vertex_velocity


def condition(lat) -> float | None:
    """The 1-norm condition number of the last evaluation's influence matrix, estimated by
    LAPACK's dgecon on its LU factors (a solve's cost, O(n^2) past the factorisation);
    None for a matrix not yet filled."""
    from scipy.linalg import lapack

    if not lat.A.any():
        return None
    lu, _, info = lapack.dgetrf(lat.A)
    if info != 0:
        return math.inf
    rcond, _ = lapack.dgecon(lu, np.abs(lat.A).sum(axis=0).max(), norm="1")
    return 1.0 / rcond if rcond > 0.0 else math.inf
