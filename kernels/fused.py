"""Fused kernels: the solver's steps as few launches as possible.

Each launch costs Taichi host time per argument (measured here: about 14 us a launch, 8 us
per NumPy array, 4 us per Taichi ndarray, 1.5 us per scalar), as much as the kernels' own
work for a butterfly-sized lattice, so one evaluation of the vortex-lattice state is two
launches, one on each side of the (LAPACK) solve, built from the loops of the single-purpose
modules (the top-level loops of a kernel run one after the other). Every parallel top-level
loop also costs a thread-pool dispatch (about 60 us here, against 4 us serialised), so one
parallel loop an evaluation carries the heavy work before the solve: the wake's Biot-Savart
sums at the collocation points and midpoints, and the rows of the influence scratch. After
the solve, the wing's velocity at its own midpoints runs in one thread for a small wing and
in parallel for a large one (the caller's choice). For a small wing (tens of panels) the
whole evaluation is one launch, evaluate_small, with the dense solve done inside it in one
thread: on the 2-core machine of issue 10 an array argument cost 10-18 us, so that saves
the second launch's arguments and the LAPACK call from Python. The solver binds
evaluate_small and the roll-up's lattice_velocity_mixed (or lattice_velocity, its double
twin) once (kernels/prepared.py), so on the CPU their arguments no longer cost anything per
launch; the two-launch path and the queries (double precision) are plain calls.
"""
import taichi as ti

from . import F32_2, F64_1, F64_2, F64_3, settings

I32_1 = ti.types.ndarray(dtype=ti.i32, ndim=1)

from .biot_savart import (add_velocity_loop, chunk_count, mixed_velocity_loops, reduce_chunks,
                          to_mixed, velocity_loops, velocity_task)
from .geometry import geometry_loops, midpoint_loops, shed_line_loop
from .influence import assemble_loop, influence_row
from .lattice import rows_segment_count, segment_loops, wing_strength_loops
from .loads import load_loop



@ti.func
def _before_loops(X: ti.template(), Xd: ti.template(), s_frac: ti.template(),
                  cz_ring: ti.template(), cz_pan: ti.template(), lift: ti.template(),
                  v_inf: ti.template(), u_te: ti.template(), travel, symmetric,
                  ring: ti.template(), ring_d: ti.template(), shed_line: ti.template(),
                  pts: ti.template(), pts_d: ti.template(), pt_c2: ti.template(),
                  normal: ti.template(), area: ti.template(), gamma_prev: ti.template(),
                  wake_lines: ti.template(), wake_gamma: ti.template(), line_c2: ti.template(),
                  n_rows, seg_a: ti.template(), seg_b: ti.template(), seg_g: ti.template(),
                  seg_c2: ti.template(), W: ti.template(), u: ti.template(),
                  partial: ti.template(), A: ti.template(), rhs: ti.template(), far_mode,
                  far_w, n_near, next0, next1, far_cur: ti.template(), far_prev: ti.template(),
                  far_out: ti.template(), far_next: ti.template()):
    """The loops of before_solve, to be called at a kernel's top level."""
    nc = X.shape[1] - 1
    ns = X.shape[2] - 1
    npan = nc * ns
    n_block = rows_segment_count(nc + 1, ns)
    geometry_loops(X, Xd, s_frac, cz_ring, cz_pan, ring, ring_d, pts, pts_d, normal, area,
                   lift)
    midpoint_loops(ring, ring_d, npan, pts, pts_d)
    shed_line_loop(ring, ring_d, v_inf, u_te, travel, shed_line)
    segment_loops(ring, gamma_prev, shed_line, wake_lines, wake_gamma, line_c2, 0, nc + 1, 0,
                  seg_a, seg_b, seg_g, seg_c2)
    # the wake as three sub-lattices (kernels/lattice.py; superposed, they are the whole
    # wake): the near rows [0, n_near), the far rows [n_near, n_rows) when far_mode sums
    # them, the next far set's rows [next0, next1) when far_mode is 2 (empty otherwise)
    far1 = n_rows if far_mode > 0 else n_near
    nxt1 = next1 if far_mode > 1 else next0
    n_near_seg = rows_segment_count(n_near, ns)
    n_far_seg = rows_segment_count(far1 - n_near, ns)
    n_next_seg = rows_segment_count(nxt1 - next0, ns)
    q_far = n_block + n_near_seg
    q_next = q_far + n_far_seg
    segment_loops(ring, gamma_prev, shed_line, wake_lines, wake_gamma, line_c2, nc + 1,
                  nc + 1 + n_near, n_block, seg_a, seg_b, seg_g, seg_c2)
    segment_loops(ring, gamma_prev, shed_line, wake_lines, wake_gamma, line_c2,
                  nc + 1 + n_near, nc + 1 + far1, q_far, seg_a, seg_b, seg_g, seg_c2)
    segment_loops(ring, gamma_prev, shed_line, wake_lines, wake_gamma, line_c2, nc + 1 + next0,
                  nc + 1 + nxt1, q_next, seg_a, seg_b, seg_g, seg_c2)
    n_all = pts.shape[1]
    c_near = chunk_count(n_all, n_near_seg)
    c_far = chunk_count(n_all, n_far_seg)
    c_next = chunk_count(n_all, n_next_seg)
    t_near = n_all * c_near
    t_far = n_all * c_far if far_mode > 0 else 0
    t_next = n_all * c_next if far_mode > 1 else 0
    n_vel = t_near + t_far + t_next
    # the one parallel loop: the wake's velocity sums at every point (each sum's chunks in
    # columns of partial of its own), then the rows of W
    for t in range(n_vel + npan):
        if t < t_near:
            velocity_task(t, pts, pt_c2, n_all, seg_a, seg_b, seg_g, seg_c2, n_block, q_far,
                          c_near, symmetric, u, partial, 0)
        elif t < t_near + t_far:
            velocity_task(t - t_near, pts, pt_c2, n_all, seg_a, seg_b, seg_g, seg_c2, q_far,
                          q_next, c_far, symmetric, far_out, partial, t_near)
        elif t < n_vel:
            velocity_task(t - t_near - t_far, pts, pt_c2, n_all, seg_a, seg_b, seg_g, seg_c2,
                          q_next, q_next + n_next_seg, c_next, symmetric, far_next, partial,
                          t_near + t_far)
        else:
            influence_row(t - n_vel, seg_a, seg_b, seg_c2, pts, normal, n_block, symmetric, W)
    reduce_chunks(n_all, c_near, partial, u, 0)
    if far_mode > 0:
        reduce_chunks(n_all, c_far, partial, far_out, t_near)
    if far_mode > 1:
        reduce_chunks(n_all, c_next, partial, far_next, t_near + t_far)
    assemble_loop(nc, ns, W, A)
    # the far rows' velocity: just summed, or extrapolated from the last two sums (the
    # multi-rate wake sum of taichi_flap/engine/lattice.py)
    ti.loop_config(serialize=settings.SERIAL_LIGHT)  # light (kernels/settings.py)
    for i in range(n_all):
        for k in ti.static(range(3)):
            if far_mode > 0:
                u[k, i] += far_out[k, i]
            else:
                u[k, i] += far_cur[k, i] + far_w * (far_cur[k, i] - far_prev[k, i])
    ti.loop_config(serialize=settings.SERIAL_LIGHT)  # light (kernels/settings.py)
    for i in range(npan):
        acc = 0.0
        for k in ti.static(range(3)):
            acc += normal[k, i] * (v_inf[k] - pts_d[k, i] + u[k, i])
        rhs[i] = -acc


@ti.kernel
def before_solve(
    X: F64_3, Xd: F64_3, s_frac: F64_1, cz_ring: F64_3, cz_pan: F64_2, lift: F64_2,
    v_inf: F64_1, u_te: F64_2, travel: ti.f64, symmetric: ti.i32,
    ring: F64_3, ring_d: F64_3, shed_line: F64_2, pts: F64_2, pts_d: F64_2, pt_c2: F64_1,
    normal: F64_2, area: F64_1, gamma_prev: F64_1, wake_lines: F64_3, wake_gamma: F64_2,
    line_c2: F64_1, n_rows: ti.i32, seg_a: F64_2, seg_b: F64_2, seg_g: F64_1, seg_c2: F64_1,
    W: F64_2, u: F64_2, partial: F64_2, A: F64_2, rhs: F64_1, far_mode: ti.i32, far_w: ti.f64,
    n_near: ti.i32, next0: ti.i32, next1: ti.i32, far_cur: F64_2, far_prev: F64_2,
    far_out: F64_2, far_next: F64_2,
):
    """Everything an evaluation needs before its solve.

    From the flat panel vertices X (3, nc+1, ns+1), m, their velocities Xd, m/s, and the
    camber cz_ring, cz_pan (kernels/geometry.py): the ring vertices and velocities (ring,
    ring_d), the camber's lift of the panels' centres (3, npan), the shed line (3, ns+1)
    after the time ``travel`` (with the induced velocity u_te (3, ns+1) at the trailing edge),
    the points pts (3, npan + nmid), collocation points first, then the bound segments'
    midpoints, with their velocities pts_d, the normals and areas (npan); the segment table:
    the wing block from slot 0 (kernels/lattice.py, strengths of gamma_prev, rewritten after
    the solve), then the n_rows shed rows, with the cores of line_c2; the wake's velocity u
    (3, npan + nmid) at all the points (their own cores pt_c2: zeros); the
    influence matrix A (npan, npan) with its scratch W; and the right-hand side
    rhs (npan,) = -(v_inf - v_colloc + u) . n (no normal flow through the wing).

    The wake's velocity u is that of its near rows [0, n_near) (wake_gamma's numbering,
    0 the newest), summed here, plus that of its far rows [n_near, n_rows): with far_mode
    1 or 2 summed here as well and written to far_out (3, npan + nmid), with far_mode 0
    extrapolated from the two last sums far_cur, far_prev as far_cur + far_w (far_cur -
    far_prev) (the multi-rate sum of taichi_flap/engine/lattice.py). far_mode 2 also writes the
    velocity of rows [next0, next1) to far_next (the far rows after the next shedding). The
    segment table then holds the wing block, the near rows, the far rows, the next ones.
    """
    _before_loops(X, Xd, s_frac, cz_ring, cz_pan, lift, v_inf, u_te, travel, symmetric, ring,
                  ring_d, shed_line, pts, pts_d, pt_c2, normal, area, gamma_prev, wake_lines,
                  wake_gamma, line_c2, n_rows, seg_a, seg_b, seg_g, seg_c2, W, u, partial, A,
                  rhs, far_mode, far_w, n_near, next0, next1, far_cur, far_prev, far_out,
                  far_next)


@ti.func
def _after_loops(X: ti.template(), lift: ti.template(), ring: ti.template(),
                 gamma: ti.template(), gamma_prev: ti.template(), v_inf: ti.template(),
                 symmetric, rho, dt, load_model,
                 pts: ti.template(), pts_d: ti.template(), normal: ti.template(),
                 area: ti.template(), seg_a: ti.template(), seg_b: ti.template(),
                 seg_g: ti.template(), seg_c2: ti.template(), u: ti.template(),
                 force: ti.template(), moment: ti.template(), parallel: ti.template()):
    """The loops of after_solve, to be called at a kernel's top level."""
    nc = ring.shape[1] - 1
    ns = ring.shape[2] - 1
    npan = nc * ns
    n_block = rows_segment_count(nc + 1, ns)
    wing_strength_loops(gamma, nc, ns, seg_g)
    add_velocity_loop(pts, npan, pts.shape[1], seg_a, seg_b, seg_g, seg_c2, 0, n_block,
                      symmetric, u, parallel)
    load_loop(X, lift, ring, pts, pts_d, u, npan, v_inf, gamma, gamma_prev, normal, area, rho,
              dt, load_model, symmetric, force, moment)


@ti.kernel
def after_solve(
    X: F64_3, lift: F64_2, ring: F64_3, gamma: F64_1, gamma_prev: F64_1, v_inf: F64_1,
    symmetric: ti.i32, rho: ti.f64, dt: ti.f64, load_model: ti.i32, pts: F64_2, pts_d: F64_2, normal: F64_2,
    area: F64_1, seg_a: F64_2, seg_b: F64_2, seg_g: F64_1, seg_c2: F64_1, u: F64_2,
    force: F64_2, moment: F64_2, parallel: ti.template(),
):
    """The loads of the solved circulation gamma (npan,): the wing block's strengths, its
    velocity added at the midpoints (u then holds the whole lattice's velocity there), and the
    per-panel force and moment about the origin (3, npan) (kernels/loads.py; load_model:
    its model). parallel: run the midpoint sum as a parallel loop (for a large
    wing) rather than in one thread."""
    _after_loops(X, lift, ring, gamma, gamma_prev, v_inf, symmetric, rho, dt, load_model, pts,
                 pts_d, normal, area, seg_a, seg_b, seg_g, seg_c2, u, force, moment, parallel)


@ti.func
def _solve_loop(A: ti.template(), rhs: ti.template(), lu: ti.template(), x: ti.template(),
                status: ti.template()):
    """x = A^-1 rhs by Gaussian elimination with partial pivoting in one thread, on the copy
    lu of A (A and rhs are left as they are); status[0] = 1 when A or rhs holds a non-finite
    value, 2 when a pivot is zero (a singular matrix), else 0. A loop to be called at a
    kernel's top level: for the small systems of a butterfly-sized wing (tens of unknowns),
    where it costs less than a LAPACK call from Python."""
    n = rhs.shape[0]
    ti.loop_config(serialize=True)
    for _ in range(1):
        bad = 0
        for i in range(n):
            x[i] = rhs[i]
            if ti.math.isnan(rhs[i]) or ti.math.isinf(rhs[i]):
                bad = 1
            for j in range(n):
                lu[i, j] = A[i, j]
                if ti.math.isnan(A[i, j]) or ti.math.isinf(A[i, j]):
                    bad = 1
        if bad == 0:
            for k in range(n):
                p = k
                big = ti.abs(lu[k, k])
                for i in range(k + 1, n):
                    if ti.abs(lu[i, k]) > big:
                        big = ti.abs(lu[i, k])
                        p = i
                if big == 0.0:
                    bad = 2
                    break
                if p != k:
                    for j in range(k, n):
                        t = lu[k, j]
                        lu[k, j] = lu[p, j]
                        lu[p, j] = t
                    t = x[k]
                    x[k] = x[p]
                    x[p] = t
                for i in range(k + 1, n):
                    f = lu[i, k] / lu[k, k]
                    if f != 0.0:
                        for j in range(k + 1, n):
                            lu[i, j] -= f * lu[k, j]
                        x[i] -= f * x[k]
        if bad == 0:
            for r in range(n):
                i = n - 1 - r
                acc = x[i]
                for j in range(i + 1, n):
                    acc -= lu[i, j] * x[j]
                x[i] = acc / lu[i, i]
        status[0] = bad


@ti.kernel
def evaluate_small(
    X: F64_3, Xd: F64_3, s_frac: F64_1, cz_ring: F64_3, cz_pan: F64_2, lift: F64_2,
    v_inf: F64_1, u_te: F64_2, travel: ti.f64, symmetric: ti.i32,
    ring: F64_3, ring_d: F64_3, shed_line: F64_2, pts: F64_2, pts_d: F64_2, pt_c2: F64_1,
    normal: F64_2, area: F64_1, gamma_prev: F64_1, wake_lines: F64_3, wake_gamma: F64_2,
    line_c2: F64_1, n_rows: ti.i32, seg_a: F64_2, seg_b: F64_2, seg_g: F64_1, seg_c2: F64_1,
    W: F64_2, u: F64_2, partial: F64_2, A: F64_2, rhs: F64_1, lu: F64_2, gamma: F64_1,
    status: I32_1, rho: ti.f64, dt: ti.f64, load_model: ti.i32, force: F64_2, moment: F64_2,
    far_mode: ti.i32, far_w: ti.f64, n_near: ti.i32, next0: ti.i32, next1: ti.i32,
    far_cur: F64_2, far_prev: F64_2, far_out: F64_2, far_next: F64_2,
):
    """A whole evaluation in one launch, for a small wing: before_solve, the dense solve
    (_solve_loop, in one thread: gamma (npan,) and status), then after_solve's loads (the
    wing's own sum at its midpoints in one thread), the wake's near and far rows as
    before_solve says. What a launch costs in arguments (a dozen microseconds an array) is
    that of the two launches and the LAPACK call it replaces."""
    _before_loops(X, Xd, s_frac, cz_ring, cz_pan, lift, v_inf, u_te, travel, symmetric, ring,
                  ring_d, shed_line, pts, pts_d, pt_c2, normal, area, gamma_prev, wake_lines,
                  wake_gamma, line_c2, n_rows, seg_a, seg_b, seg_g, seg_c2, W, u, partial, A,
                  rhs, far_mode, far_w, n_near, next0, next1, far_cur, far_prev, far_out,
                  far_next)
    _solve_loop(A, rhs, lu, gamma, status)
    _after_loops(X, lift, ring, gamma, gamma_prev, v_inf, symmetric, rho, dt, load_model, pts,
                 pts_d, normal, area, seg_a, seg_b, seg_g, seg_c2, u, force, moment, False)


@ti.kernel
def lattice_velocity(
    ring: F64_3, gamma: F64_1, shed_line: F64_2, wake_lines: F64_3, wake_gamma: F64_2,
    line_c2: F64_1, r0: ti.i32, r1: ti.i32, pts: F64_2, pt_c2: F64_1, n_pts: ti.i32,
    symmetric: ti.i32, seg_a: F64_2, seg_b: F64_2, seg_g: F64_1, seg_c2: F64_1, out: F64_2,
    partial: F64_2,
):
    """The segments of ring rows [r0, r1) (lattice.build_segments), then the velocity they and
    their images induce at pts[:, :n_pts] of cores pt_c2 (biot_savart.velocity_at_points)
    into out."""
    segment_loops(ring, gamma, shed_line, wake_lines, wake_gamma, line_c2, r0, r1, 0, seg_a,
                  seg_b, seg_g, seg_c2)
    n_seg = rows_segment_count(r1 - r0, ring.shape[2] - 1)
    velocity_loops(pts, pt_c2, n_pts, seg_a, seg_b, seg_g, seg_c2, 0, n_seg, symmetric, out,
                   partial)


@ti.kernel
def lattice_velocity_mixed(
    ring: F64_3, gamma: F64_1, shed_line: F64_2, wake_lines: F64_3, wake_gamma: F64_2,
    line_c2: F64_1, r0: ti.i32, r1: ti.i32, pts: F64_2, pt_c2: F64_1, n_pts: ti.i32,
    symmetric: ti.i32, seg_a: F64_2, seg_b: F64_2, seg_g: F64_1, seg_c2: F64_1, out: F64_2,
    partial: F64_2, pts32: F32_2, seg32: F32_2, box: F64_1,
):
    """lattice_velocity in mixed precision (kernels/biot_savart.py): the segments built in
    float64, then copied with the targets to the float32 tables pts32 (4, >= n_pts) and
    seg32 (8, >= n_seg) (box (4,): to_mixed's scratch) and summed there; out (3, >= n_pts)
    in float64, m/s. For a wake's roll-up."""
    segment_loops(ring, gamma, shed_line, wake_lines, wake_gamma, line_c2, r0, r1, 0, seg_a,
                  seg_b, seg_g, seg_c2)
    n_seg = rows_segment_count(r1 - r0, ring.shape[2] - 1)
    to_mixed(pts, pt_c2, n_pts, seg_a, seg_b, seg_g, seg_c2, n_seg, pts32, seg32, box)
    mixed_velocity_loops(pts32, n_pts, seg32, n_seg, symmetric, out, partial)
