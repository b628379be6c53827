"""Fused kernels: the solver's steps as few launches as possible.

Each launch costs Taichi some 0.15-0.2 ms of argument handling on the host, as much as the
kernels' own work for a butterfly-sized lattice, so the vortex-lattice state calls these
instead of the single-purpose kernels they are built from (the top-level loops of a kernel
run one after the other). Every parallel top-level loop also costs a thread-pool dispatch
(measured here: about 60 us, against 4 us serialised), so the light loops of the building
blocks are serialised and only the Biot-Savart sums (and the influence matrix) run in
parallel.
"""
import taichi as ti

from .biot_savart import velocity_loops
from .geometry import geometry_loops
from .influence import influence_loop
from .lattice import segment_loops
from .loads import midpoint_loops


@ti.kernel
def prepare_wing(
    X: ti.types.ndarray(dtype=ti.f64, ndim=3),
    Xd: ti.types.ndarray(dtype=ti.f64, ndim=3),
    s_frac: ti.types.ndarray(dtype=ti.f64, ndim=1),
    v_inf: ti.types.ndarray(dtype=ti.f64, ndim=1),
    travel: ti.f64,
    rc4: ti.f64,
    symmetric: ti.i32,
    ring: ti.types.ndarray(dtype=ti.f64, ndim=3),
    ring_d: ti.types.ndarray(dtype=ti.f64, ndim=3),
    colloc: ti.types.ndarray(dtype=ti.f64, ndim=2),
    colloc_d: ti.types.ndarray(dtype=ti.f64, ndim=2),
    normal: ti.types.ndarray(dtype=ti.f64, ndim=2),
    area: ti.types.ndarray(dtype=ti.f64, ndim=1),
    mid: ti.types.ndarray(dtype=ti.f64, ndim=2),
    mid_d: ti.types.ndarray(dtype=ti.f64, ndim=2),
    shed_line: ti.types.ndarray(dtype=ti.f64, ndim=2),
    A: ti.types.ndarray(dtype=ti.f64, ndim=2),
):
    """Panel geometry (geometry.panel_geometry), the end of the nascent row
    shed_line = TE + travel (v_inf - v_TE) (3, ns+1), the bound segments' midpoints
    (loads.midpoint_loops) and the influence matrix (influence.influence_loop)."""
    geometry_loops(X, Xd, s_frac, ring, ring_d, colloc, colloc_d, normal, area)
    nc = ring.shape[1] - 1
    ti.loop_config(serialize=True)  # light: a parallel dispatch costs more
    for j in range(ring.shape[2]):
        for k in ti.static(range(3)):
            shed_line[k, j] = ring[k, nc, j] + travel * (v_inf[k] - ring_d[k, nc, j])
    midpoint_loops(ring, ring_d, mid, mid_d)
    influence_loop(ring, shed_line, colloc, normal, rc4, symmetric, A)


@ti.kernel
def lattice_velocity(
    ring: ti.types.ndarray(dtype=ti.f64, ndim=3),
    gamma: ti.types.ndarray(dtype=ti.f64, ndim=1),
    shed_line: ti.types.ndarray(dtype=ti.f64, ndim=2),
    wake_lines: ti.types.ndarray(dtype=ti.f64, ndim=3),
    wake_gamma: ti.types.ndarray(dtype=ti.f64, ndim=2),
    r0: ti.i32,
    r1: ti.i32,
    pts: ti.types.ndarray(dtype=ti.f64, ndim=2),
    n_pts: ti.i32,
    rc4: ti.f64,
    symmetric: ti.i32,
    seg_a: ti.types.ndarray(dtype=ti.f64, ndim=2),
    seg_b: ti.types.ndarray(dtype=ti.f64, ndim=2),
    seg_g: ti.types.ndarray(dtype=ti.f64, ndim=1),
    out: ti.types.ndarray(dtype=ti.f64, ndim=2),
    partial: ti.types.ndarray(dtype=ti.f64, ndim=3),
):
    """The segments of ring rows [r0, r1) (lattice.build_segments), then the velocity they and
    their images induce at pts[:, :n_pts] (biot_savart.velocity_at_points) into out."""
    segment_loops(ring, gamma, shed_line, wake_lines, wake_gamma, r0, r1, seg_a, seg_b, seg_g)
    ns = ring.shape[2] - 1
    nr = r1 - r0
    n_seg = (nr + 1) * ns + nr * (ns + 1)
    velocity_loops(pts, n_pts, seg_a, seg_b, seg_g, n_seg, rc4, symmetric, out, partial)
