"""The engine's Taichi bindings: the lattice's Taichi-owned arrays, its launches bound once,
and the one sum of the whole lattice's velocity at a set of points (direct or treecode).

Owns how the solver talks to kernels/: which arrays are Taichi ndarrays (taichi_array), the
one-launch evaluation and the roll-up's direct sum bound to arrays of their own
(kernels/prepared.py), and the choice between the direct sum and the treecode. Reads the
VortexLattice's arrays (engine/lattice.py sizes them); never decides what is solved or when.
"""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import taichi as ti

from ..kernels import biot_savart, fused, lattice, prepared, treecode
from .config import AeroLoads

# Biot-Savart evaluations above which the wing's sum at its own midpoints (after the solve)
# runs as a parallel loop: at one core's 3.4e8 evaluations/s, 2e5 take about 0.6 ms, ten
# times a parallel dispatch on the CPU (kernels/fused.py); a butterfly wing asks 2e4
PARALLEL_SELF_SUM = 200_000
# panels up to which an evaluation is one launch with the dense solve inside it
# (fused.evaluate_small, in one thread: 40 unknowns about 25 us, 64 about 0.1 ms) rather than
# two launches around a LAPACK call (each array argument of a plain launch costs Taichi about
# a dozen microseconds, and the call from Python about 40); CPU only. That launch and the
# roll-up's direct sum are bound once (kernels/prepared.py): an evaluation copies its inputs
# into the bound arrays and its results out of them, and Taichi's per-call handling of the
# arguments (2.5 ms of a butterfly evaluation's 4.6, issue 10) is gone
SMALL_SOLVE = 64
# segments of the whole lattice from which method "auto" rolls the wake up with the treecode:
# tools/bench_tree.py measured the direct sum 0.94 x the tree's time at 1e4 segments and
# 1.52 x at 2e4 (a rolled-up sheet, targets at its vertices, theta 0.3; 5.53 x at 1e5;
# 2026-12-16, a Xeon), and on an EPYC (2026-12-17) the mixed-precision direct sum (the
# default) 0.61 x at 1e4 and 1.01 x at 2e4, the double one 1.13 x and 1.93 x
TREE_MIN_SEGMENTS = 20_000


def taichi_array(shape_or_values):
    """A float64 Taichi ndarray: zeros of a shape, or a copy of a NumPy array."""
    if isinstance(shape_or_values, tuple):
        a = ti.ndarray(dtype=ti.f64, shape=shape_or_values)
        a.fill(0.0)
    else:
        a = ti.ndarray(dtype=ti.f64, shape=shape_or_values.shape)
        a.from_numpy(np.ascontiguousarray(shape_or_values, dtype=np.float64))
    return a


def lattice_velocity(lat, res: AeroLoads, line_c2, pts, pt_c2, n_pts: int, out,
                     method: str = "direct") -> None:
    """Velocity at pts[:, :n_pts] (own cores squared pt_c2) of the whole lattice of the
    wing state ``res`` and the current wake (lines' cores squared line_c2), with images:
    one launch (the segments built into the segment table on the way), or by the
    treecode (method "tree", or "auto" for a lattice of TREE_MIN_SEGMENTS segments or more:
    engine/lattice.py's docstring)."""
    r1 = lat.nc + 1 + lat.n_rows
    n_seg = lattice.segment_count(r1, lat.ns)
    if direct(n_seg, method):
        fused.lattice_velocity(res.ring, res.gamma, res.shed_line, lat.wake_lines,
                               lat.wake_gamma, line_c2, 0, r1, pts, pt_c2, n_pts, lat.sym,
                               lat.seg_a, lat.seg_b, lat.seg_g, lat.seg_c2, out,
                               lat.partial)
        return
    lattice.build_segments(res.ring, res.gamma, res.shed_line, lat.wake_lines,
                           lat.wake_gamma, line_c2, 0, r1, lat.seg_a, lat.seg_b,
                           lat.seg_g, lat.seg_c2)
    if lat.tree is None:
        lat.tree = treecode.SegmentTree(theta=lat.cfg.tree_theta)
    lat.tree.velocity(pts, pt_c2, n_pts, lat.seg_a, lat.seg_b, lat.seg_g, lat.seg_c2,
                      n_seg, lat.sym, out)


def direct(n_seg: int, method: str) -> bool:
    """Whether a sum over n_seg segments is the direct one under ``method``."""
    return method == "direct" or (method == "auto" and n_seg < TREE_MIN_SEGMENTS)


def bind_rollup(lat) -> SimpleNamespace:
    """The roll-up's direct sum (fused.lattice_velocity at the material vertices and the
    trailing edge, or its mixed-precision twin) bound to arrays of its own for the wing
    state (copied in) and the velocities (read out), beside the lattice's targets, wake
    and scratch (kernels/prepared.py)."""
    nc, ns = lat.nc, lat.ns
    grid = (3, nc + 1, ns + 1)
    b = SimpleNamespace(ring=np.zeros(grid), gamma=np.zeros(nc * ns),
                        shed_line=np.zeros((3, ns + 1)),
                        line_c2=np.zeros_like(lat.line_c2),
                        out=np.zeros_like(lat.rollup_pts))
    args = [b.ring, b.gamma, b.shed_line, lat.wake_lines, lat.wake_gamma, b.line_c2, 0,
            nc + 1, lat.rollup_pts, lat.rollup_c2, 0, lat.sym, lat.seg_a, lat.seg_b,
            lat.seg_g, lat.seg_c2, b.out, lat.partial]
    kernel = fused.lattice_velocity
    if lat.cfg.rollup_precision == "mixed":
        # the float32 tables of the targets and of the whole lattice's segments
        n_seg = lattice.segment_count(nc + 1 + lat.cap, ns)
        args += biot_savart.mixed_scratch(lat.rollup_pts.shape[1], n_seg)
        kernel = fused.lattice_velocity_mixed
    b.launch = prepared.Prepared(kernel, *args)
    lat._roll = b
    return b


def bind_small(lat) -> SimpleNamespace:
    """The one-launch evaluation (fused.evaluate_small) bound to arrays of its own: the
    inputs an evaluation copies in (flat grid and its velocities, camber, the trailing
    edge's induced velocity, the lines' cores) and the outputs it copies out, beside the
    lattice's own scratch and wake (kernels/prepared.py)."""
    nc, ns = lat.nc, lat.ns
    npan = nc * ns
    grid = (3, nc + 1, ns + 1)
    b = SimpleNamespace(X=np.zeros(grid), Xd=np.zeros(grid),
                        cz_ring=np.zeros((2, nc + 1, ns + 1)), cz_pan=np.zeros((5, npan)),
                        cambered=False, u_te=np.zeros((3, ns + 1)),
                        line_c2=np.zeros_like(lat.line_c2), ring=np.zeros(grid),
                        shed_line=np.zeros((3, ns + 1)), gamma=np.zeros(npan),
                        force=np.zeros((3, npan)), moment=np.zeros((3, npan)),
                        far_out=np.zeros_like(lat.far_cur),
                        far_next=np.zeros_like(lat.far_cur))
    b.launch = prepared.Prepared(
        fused.evaluate_small, b.X, b.Xd, lat.s_frac, b.cz_ring, b.cz_pan, lat.lift,
        lat.v_inf_k, b.u_te, 0.0, lat.sym, b.ring, lat.ring_d, b.shed_line, lat.pts,
        lat.pts_d, lat.pts_c2, lat.normal, lat.area, lat.gamma_prev, lat.wake_lines,
        lat.wake_gamma, b.line_c2, 0, lat.seg_a, lat.seg_b, lat.seg_g, lat.seg_c2,
        lat.W, lat.u, lat.partial, lat.A, lat.rhs, lat.lu, b.gamma, lat.status,
        lat.cfg.rho, lat.cfg.dt, lat.load_model, b.force, b.moment, 0, 0.0, 0, 0, 0,
        lat.far_cur, lat.far_prev, b.far_out, b.far_next)
    lat._small = b
    return b
