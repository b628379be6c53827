"""One evaluation of the lattice: geometry, the wake's velocity at the wing, the influence
matrix, the solve of the bound circulation, the loads (engine/lattice.py's docstring: the
multi-rate sum of the far wake, the nascent row).

Functions over a VortexLattice ``lat``: ``evaluate`` reads the committed state and writes only
the lattice's scratch (and the health's record of the largest |Gamma|); ``commit_far`` is the
one part of ``advance`` that belongs to the far wake's sums. No shedding, no roll-up here
(engine/wake.py), no Taichi arrays made here (engine/bindings.py).
"""
from __future__ import annotations

import numpy as np

from ..core.errors import NumericalError
from ..kernels import fused
from . import bindings, guard, wake
from .config import AeroLoads

_MIRROR = np.array([1.0, -1.0, 1.0])


def check_grid(lat, X) -> np.ndarray:
    X = np.ascontiguousarray(X, dtype=np.float64)
    if X.shape != (3, lat.nc + 1, lat.ns + 1):
        raise ValueError(f"vertex grid must be (3, {lat.nc + 1}, {lat.ns + 1}), "
                         f"got {X.shape}")
    return X


def check_camber(lat, camber):
    """The (cz_ring, cz_pan) pair as contiguous float64 arrays of the lattice's shapes."""
    cz_ring, cz_pan = (np.ascontiguousarray(a, dtype=np.float64) for a in camber)
    want = ((2, lat.nc + 1, lat.ns + 1), (5, lat.nc * lat.ns))
    if (cz_ring.shape, cz_pan.shape) != want:
        raise ValueError(f"camber arrays must be {want}, got {cz_ring.shape, cz_pan.shape}")
    return cz_ring, cz_pan


def evaluate(lat, X, Xd, camber=None) -> AeroLoads:
    """Circulation and loads for panel vertices X (3, nc+1, ns+1), m, moving with Xd, m/s,
    one step dt after the last committed one. Changes no state of the solution (it
    records the largest |Gamma| for the run's health, engine/guard.py).

    X, Xd are the flat plate's grid; camber, when given, is the pair (cz_ring (2, nc+1,
    ns+1), cz_pan (5, nc*ns)) of kernels/geometry.py: the camber surface's height along
    the flat panels' normals, its rate and slopes (taichi_flap.engine.camber samples it).

    Raises NumericalError (step = the step being evaluated) on a non-finite result.
    """
    X, Xd = check_grid(lat, X), check_grid(lat, Xd)
    cz_ring, cz_pan = lat.flat if camber is None else check_camber(lat, camber)
    if lat.wing_size is None:
        lat.wing_size = guard.wing_size(lat, X)
    nc, ns = lat.nc, lat.ns
    npan = nc * ns
    # the end of the nascent row (engine/lattice.py's docstring): f dt of the fluid's travel
    # past the TE, plus half the time since the last shedding (the centroid of what was shed
    # since)
    cfg = lat.cfg
    tau = wake.shed_time(lat)
    travel = cfg.shed_offset * cfg.dt + 0.5 * tau
    line_c2 = wake.line_c2(lat, wake.core2(lat, 0.5 * tau))
    # geometry, segment table, the wake's velocity at the collocation points and the
    # midpoints, influence matrix and right-hand side: one launch (with the solve and the
    # loads for a small wing)
    t = lat.steps * lat.cfg.dt
    mode, w, n_near, next0, next1 = far_plan(lat)
    if lat.one_launch:
        small = lat._small or bindings.bind_small(lat)
        np.copyto(small.X, X)
        np.copyto(small.Xd, Xd)
        if camber is not None:
            np.copyto(small.cz_ring, cz_ring)
            np.copyto(small.cz_pan, cz_pan)
        elif small.cambered:
            small.cz_ring.fill(0.0)
            small.cz_pan.fill(0.0)
        small.cambered = camber is not None
        np.copyto(small.u_te, wake.te_velocity(lat))
        np.copyto(small.line_c2, line_c2)
        small.launch(travel=travel, n_rows=lat.n_rows, far_mode=mode, far_w=w,
                     n_near=n_near, next0=next0, next1=next1)
        status = int(lat.status[0])
        if status == 1:
            raise NumericalError(lat.steps, t,
                                 "non-finite influence matrix or right-hand side")
        if status == 2:
            raise NumericalError(lat.steps, t, "singular influence matrix (a zero pivot)")
        return totals(lat, small.gamma.copy(), small.force.copy(), small.moment.copy(),
                            small.ring.copy(), small.shed_line.copy(), line_c2, t, Xd,
                            *far_result(lat, mode, small.far_out, small.far_next))
    ring = np.empty((3, nc + 1, ns + 1))
    shed_line = np.empty((3, ns + 1))
    fp = np.empty((3, npan))
    mp = np.empty((3, npan))
    far_out = np.empty_like(lat.far_cur)
    far_next = np.empty_like(lat.far_cur)
    fused.before_solve(X, Xd, lat.s_frac, cz_ring, cz_pan, lat.lift, lat.v_inf_k,
                       wake.te_velocity(lat), travel, lat.sym, ring,
                       lat.ring_d, shed_line, lat.pts, lat.pts_d, lat.pts_c2,
                       lat.normal, lat.area, lat.gamma_prev, lat.wake_lines,
                       lat.wake_gamma, line_c2, lat.n_rows, lat.seg_a, lat.seg_b,
                       lat.seg_g, lat.seg_c2, lat.W, lat.u, lat.partial, lat.A,
                       lat.rhs, mode, w, n_near, next0, next1, lat.far_cur,
                       lat.far_prev, far_out, far_next)
    if not (np.isfinite(lat.A).all() and np.isfinite(lat.rhs).all()):
        raise NumericalError(lat.steps, t, "non-finite influence matrix or right-hand side")
    try:
        gamma = np.linalg.solve(lat.A, lat.rhs)
    except np.linalg.LinAlgError as exc:
        raise NumericalError(lat.steps, t, f"singular influence matrix ({exc})") from None
    # loads: the wing's own velocity at the midpoints, Kutta-Joukowski and dphi/dt
    fused.after_solve(X, lat.lift, ring, gamma, lat.gamma_prev, lat.v_inf_k, lat.sym,
                      lat.cfg.rho, lat.cfg.dt, lat.load_model, lat.pts, lat.pts_d, lat.normal,
                      lat.area, lat.seg_a, lat.seg_b, lat.seg_g, lat.seg_c2, lat.u,
                      fp, mp, lat.parallel_self_sum)
    return totals(lat, gamma, fp, mp, ring, shed_line, line_c2, t, Xd,
                        *far_result(lat, mode, far_out, far_next))


def far_plan(lat) -> tuple[int, float, int, int, int]:
    """How the evaluation of the step after the last committed one sums the far wake
    (engine/lattice.py's docstring): (far_mode, far_w, n_near, next0, next1) of
    kernels/fused.before_solve. A sum at the evaluations of step 1 and every far_every
    steps after it (the steps before a shedding close each interval), extrapolated
    in between; with far_every 1 the whole wake summed every step."""
    k, n = lat.cfg.far_every, lat.n_rows
    if k == 1:
        return 1, 0.0, n, 0, 0
    e, shed, m = lat.steps, lat.cfg.shed_every, lat.cfg.near_rows
    phase = (e - 1) % k
    if phase:
        return 0, phase / k, min(m, n), 0, 0
    # the last sum before a shedding also takes the rows that will be far after it: the
    # newest near row moves to the far ones, the oldest row goes at the capacity
    last = (e - 1) % shed == shed - k
    return (2 if last else 1), 0.0, min(m, n), m - 1, max(min(n, lat.cap - 1), m - 1)


def far_result(lat, mode: int, far_out, far_next) -> tuple:
    """(far_wake, far_wake_next) of an AeroLoads: copies of what the evaluation summed."""
    if mode == 0 or lat.cfg.far_every == 1:
        return None, None
    return far_out.copy(), (far_next.copy() if mode == 2 else None)


def totals(lat, gamma, fp, mp, ring, shed_line, line_c2, t, xd, far_wake,
           far_wake_next) -> AeroLoads:
    """The evaluation's AeroLoads from its circulation and per-panel loads (the mirror
    half added when symmetric) and the grid's velocities xd; NumericalError on a
    non-finite result."""
    force = fp.sum(axis=1)
    moment = mp.sum(axis=1)
    if lat.sym:
        # the mirror half: F' = M F, and the moment (a pseudovector) M' = -M (r x F)
        force = force + _MIRROR * force
        moment = moment - _MIRROR * moment
    if not (np.isfinite(gamma).all() and np.isfinite(force).all()
            and np.isfinite(moment).all()):
        raise NumericalError(lat.steps, t, "non-finite circulation or load")
    # the health's record of this step's evaluations: the one state an evaluation
    # changes, which nothing reads back into the solution
    lat.g_step = max(lat.g_step, float(np.abs(gamma).max()))
    return AeroLoads(gamma, fp, mp, force, moment, ring, shed_line, line_c2, far_wake,
                     far_wake_next, xd.copy())


def commit_far(lat, result: AeroLoads, n_step: int) -> None:
    """Commit the far wake's sums of the evaluation ``result`` of step n_step (engine/lattice.py's
    docstring): the first after a shedding (steps 1, 1 + shed_every, ...) takes as the
    previous one that of the rows now far."""
    if result.far_wake is None:
        return
    after_shed = (n_step - 1) % lat.cfg.shed_every == 0
    np.copyto(lat.far_prev, lat.far_next if after_shed else lat.far_cur)
    np.copyto(lat.far_cur, result.far_wake)
    if result.far_wake_next is not None:
        np.copyto(lat.far_next, result.far_wake_next)
