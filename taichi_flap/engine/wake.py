"""The wake's step: shedding a row, the roll-up's evaluation of the induced velocity at the
material vertices, their convection, the cores' growth with age (engine/lattice.py's docstring
says why each is as it is).

Functions over a VortexLattice ``lat``, called by its ``advance`` after the evaluation it
commits: they write the wake's arrays and its velocity history, never the wing's solution.
"""
from __future__ import annotations

import numpy as np

from ..core.errors import NumericalError
from ..kernels import lattice
from . import bindings
from .config import AeroLoads


def core2(lat, age):
    """Core squared (m^2) of wake vorticity of the given age (s)."""
    return lat.r0_2 + lat.cfg.core_growth * age


def shed_time(lat) -> float:
    """tau of the engine/lattice.py's docstring: time since the step after the last shedding, s."""
    n, k = lat.steps, lat.cfg.shed_every
    return 0.0 if n == 0 else (n - 1 - ((n - 1) // k) * k) * lat.cfg.dt


def te_velocity(lat) -> np.ndarray:
    """The induced velocity (3, ns+1) at the trailing-edge vertices of the last roll-up
    evaluation (zero before the first and for a prescribed wake). Not extrapolated: it
    only tilts the nascent row, whose length is half a shedding interval's travel, and
    an extrapolation of the velocity at a point that may pass near young vortices
    amplifies their noise into the shed line (a small-core outline wing rolled up every
    other step diverged with it)."""
    m = lat.ns + 1
    return np.ascontiguousarray(lat.u_wake[:, lat.cap * m:(lat.cap + 1) * m])


def rollup(lat, result: AeroLoads, flat, npts: int, n_step: int) -> None:
    """The induced velocity at every material vertex and at the trailing edge for the
    committed state, as the newest of the two roll-up evaluations (lines released since
    the previous one take it as their history too: one Euler interval). The trailing
    edge's vertices carry the core of newly shed vorticity."""
    m = lat.ns + 1
    nl = lat.n_rows
    line_c2 = current_line_c2(lat, result)
    # targets: the material vertices, then the trailing edge
    pts, c2 = lat.rollup_pts, lat.rollup_c2
    pts[:, :npts] = flat[:, :npts]
    pts[:, npts:npts + m] = result.ring[:, lat.nc, :]
    c2[:npts] = np.repeat(line_c2[lat.nc + 2:lat.nc + 2 + nl], m)
    c2[npts:npts + m] = lat.r0_2
    r1 = lat.nc + 1 + nl
    if bindings.direct(lattice.segment_count(r1, lat.ns), lat.cfg.wake_method):
        roll = lat._roll or bindings.bind_rollup(lat)
        np.copyto(roll.ring, result.ring)
        np.copyto(roll.gamma, result.gamma)
        np.copyto(roll.shed_line, result.shed_line)
        np.copyto(roll.line_c2, line_c2)
        roll.launch(r1=r1, n_pts=npts + m)
        out = roll.out[:, :npts + m]
    else:
        out = np.empty((3, npts + m))
        bindings.lattice_velocity(lat, result, line_c2, pts, c2, npts + m, out, lat.cfg.wake_method)
    if not np.all(np.isfinite(out)):
        raise NumericalError(n_step, n_step * lat.cfg.dt, "non-finite wake velocity")
    te = slice(lat.cap * m, None)
    np.copyto(lat.u_wake_prev, lat.u_wake)
    lat.u_wake[:, :npts] = out[:, :npts]
    lat.u_wake[:, te] = out[:, npts:]
    fresh = min(lat.fresh_rows, nl) * m
    lat.u_wake_prev[:, :fresh] = lat.u_wake[:, :fresh]
    lat.fresh_rows = 0
    lat.last_rollup = n_step


def shed(lat, result: AeroLoads, tau: float) -> None:
    """The shed line becomes material wake line 0 and a new row, carrying the current TE
    circulation, starts in front of it; the oldest row goes at the capacity. tau: that of
    the evaluation of ``result``."""
    nc, ns = lat.nc, lat.ns
    keep = min(lat.n_rows, lat.cap - 1)
    lat.wake_lines[:, 1:keep + 1] = lat.wake_lines[:, 0:keep]  # numpy copes with the overlap
    lat.wake_gamma[1:keep + 1] = lat.wake_gamma[0:keep]
    lat.wake_age[1:keep + 1] = lat.wake_age[0:keep]
    m = ns + 1
    for u in (lat.u_wake, lat.u_wake_prev):     # the material lines' part
        u[:, m:(keep + 1) * m] = u[:, 0:keep * m].copy()
    lat.wake_lines[:, 0, :] = result.shed_line
    lat.wake_gamma[0] = result.gamma[(nc - 1) * ns:]
    lat.wake_age[0] = 0.5 * tau
    lat.n_rows = keep + 1
    lat.fresh_rows += 1


def line_c2(lat, shed_c2: float) -> np.ndarray:
    """Cores squared of every vertex line (m^2): the wing's and the trailing edge's
    (fixed), the shed line's shed_c2, the wake lines' by their current ages."""
    line_c2 = lat.line_c2.copy()
    nl, nc = lat.n_rows, lat.nc
    line_c2[nc + 1] = shed_c2
    line_c2[nc + 2:nc + 2 + nl] = core2(lat, lat.wake_age[:nl])
    return line_c2


def current_line_c2(lat, result: AeroLoads) -> np.ndarray:
    """Cores squared of the lines of the wing state ``result`` and the current wake."""
    return line_c2(lat, result.line_c2[lat.nc + 1])

# ------------------------------------------------------------------ checkpoints


def step(lat, result: AeroLoads, n_step: int, tau: float) -> None:
    """The wake's part of committing step n_step (``result`` its evaluation, tau that
    evaluation's time since the last shedding): shed at a shedding, roll up at a roll-up
    step, then move every material vertex."""
    cfg, ns = lat.cfg, lat.ns
    flat = lat.wake_lines.reshape(3, -1)
    if n_step % cfg.shed_every == 0:
        shed(lat, result, tau)
    npts = lat.n_rows * (ns + 1)
    if cfg.free_wake and n_step % lat.rollup_every == 0:
        rollup(lat, result, flat, npts, n_step)
    # every step each material vertex moves with the freestream plus the induced velocity
    # extrapolated from the last two roll-up evaluations to the middle of the step
    # (engine/lattice.py's docstring; zero for a prescribed wake): a NumPy axpy on the wake's
    # few hundred vertices, where a kernel launch would cost more
    moved = lat.u_moved[:, :npts]
    if cfg.free_wake:
        w = (n_step - lat.last_rollup + 0.5) / lat.rollup_every
        u, up = lat.u_wake[:, :npts], lat.u_wake_prev[:, :npts]
        np.subtract((1.0 + w) * u, w * up, out=moved)
        flat[:, :npts] += cfg.dt * moved + lat.v_inf_dt[:, None]
    else:
        moved[:] = 0.0
        flat[:, :npts] += lat.v_inf_dt[:, None]
    lat.moved_rows, lat.moved_shed = lat.n_rows, n_step % cfg.shed_every == 0
    lat.wake_age[:lat.n_rows] += cfg.dt
