"""Biot-Savart law for straight vortex segments with a Rosenhead-Moore core.

Core model: the Rosenhead-Moore regularisation (Rosenhead 1930; Moore 1972) of the
Biot-Savart integral,

    v(p) = G/(4 pi) int dy x (p - y) / (|p - y|^2 + delta^2)^(3/2),

integrated exactly along a straight segment a -> b. With r1 = p - a, r2 = p - b, r0 = b - a
and c = r1 x r2 (|c| = rho |r0|, rho the distance of p from the segment's line)

    v = G/(4 pi) c (r0.r1 / sqrt(|r1|^2 + d2) - r0.r2 / sqrt(|r2|^2 + d2)) / (|c|^2 + d2 |r0|^2),

d2 = delta^2. delta -> 0 gives the singular segment (Katz & Plotkin 2001, eq. 10.115). Beside
a long straight filament the profile is G rho / (2 pi (rho^2 + delta^2)): it peaks at
rho = delta with G / (4 pi delta), half of the singular G / (2 pi delta) there. Unlike a
core factor on the distance to the segment's infinite line, the regularisation acts on the
distance to each point of the filament, so a curved filament discretised into segments
converges to the regularised curve: a circular ring of radius R translates at
G / (4 pi R) (ln(8 R / delta) - 1) (tests/test_biot_savart.py derives it).

The core of an evaluation is delta^2 = c2_seg + c2_pt: the segment's own core squared plus
that of the target point (zero for the wing's collocation points and midpoints, the vertex's
own core for a wake vertex), so that no vertex of core r feels more than G / (4 pi r) from
any one segment, however thin that segment's core.

Cost: two square roots and one division per evaluation (the divide/sqrt unit bounds the
kernel, tools/bench.py). No singular point for delta > 0: on the filament's line c = 0, at an
end point the bracket vanishes, and for a zero-length segment both do; the 1e-300 in the
denominator keeps 0/0 out for delta = 0 (a test setting only: scenes require cores > 0).

Symmetry plane y = 0: the image of a segment (a, b, G) is (Ma, Mb, -G) with M = diag(1,-1,1);
its velocity at p equals M v(Mp) of the segment itself, so the image costs a second point,
not a second segment load.

Mixed precision (a wake's roll-up, taichi_flap/engine/lattice.py): the segments and the targets are
copied to float32, x and z measured from the targets' bounding-box centre (y stays absolute:
the mirror plane is y = 0), each evaluation is done in float32, and the sum is float32 over
blocks of MIXED_BLOCK segments, float64 over the blocks. On the CPU it runs at twice the
double sum's rate (the divide/sqrt unit does twice the lanes; tools/bench.py). Its error is
float32's rounding of the coordinates, 2^-24 of their distance from the centre, relative to
a pair's separation: largest for the closest pairs, a vertex and its own line's segments a
core apart, so it grows with the wake's extent over its cores (measured: about 1e-6 of the
largest velocity on the butterfly's two-period wake and on a rolled-up sheet,
tests/test_biot_savart.py; 3e-5 on the AR 8 start's wake of 400 rows, 25 chords long with
cores of 0.01 chords, tools/bench.py: the treecode's error at its default angle). A far
pair's difference of two similar terms loses the digits of its distance over its length,
in a contribution that falls off as the square of that ratio. The wing's own sums (its
influence matrix, its loads, the wake at its points) are double throughout.
"""
import numpy as np
import taichi as ti

from . import F32_2, F64_1, F64_2, settings

FOUR_PI_INV = 1.0 / (4.0 * 3.141592653589793)
# The parallel loop of a sum runs over (point, chunk of segments) items. Taichi's CPU
# backend hands its thread pool tasks of at least 512 items (measured here: a 124-point sum
# in 372 items ran on one core whatever its loop_config, in 992 items on 1.5 when called
# back to back), so a sum at fewer than FEW_POINTS points splits its segments into chunks
# of at least MIN_CHUNK, at most MAX_CHUNKS, until the items reach PARALLEL_ITEMS: eight
# tasks for two cores, or threads enough for a GPU. (Within a butterfly run, launches of a
# few ms with Python between them, the idle core still wakes too late to take a share.)
PARALLEL_ITEMS = 4096
MIN_CHUNK = 32
MAX_CHUNKS = 32
FEW_POINTS = PARALLEL_ITEMS      # below this many points the segments are chunked
# the chunk sums: n_chunk * n_pts <= ceil(PARALLEL_ITEMS / n_pts) * n_pts
# < PARALLEL_ITEMS + n_pts <= PARALLEL_ITEMS + FEW_POINTS
SCRATCH_SHAPE = (3, PARALLEL_ITEMS + FEW_POINTS)
# segments summed in float32 before the float64 sum (module docstring): a guard for long
# sums at one target, whose float32 rounding grows with their length; measured, the
# coordinates' rounding dominates (4e4 segments in one chunk: 1.91e-5 of the largest
# velocity with the blocks, 2.05e-5 in one float32 sum)
MIXED_BLOCK = 64
# the float32 guard against 0/0 (the double sum's 1e-300 is below float32's range); the
# smallest denominator of a scene, s1 s2 d2 |r0|^2 at a vertex on its own segment's end with
# the butterfly's cores (1.5e-3 m, segments of 5e-3 m), is about 1e-16
TINY_F32 = 1e-30


@ti.func
def segment_velocity(px, py, pz, ax, ay, az, bx, by, bz, g, d2, tiny=1e-300):
    """Velocity (vx, vy, vz) at p induced by the segment a -> b of circulation g, core
    delta^2 = d2.

    Units: lengths in m, g in m^2/s, d2 in m^2; result in m/s, without the 1/(4 pi) factor
    (callers apply it once per sum). In the precision of its arguments: tiny, the guard of
    the denominator, of that precision too (a float32 caller passes TINY_F32: the default is
    a float64 constant, which would take the division to float64).
    """
    r1x = px - ax
    r1y = py - ay
    r1z = pz - az
    r2x = px - bx
    r2y = py - by
    r2z = pz - bz
    cx = r1y * r2z - r1z * r2y
    cy = r1z * r2x - r1x * r2z
    cz = r1x * r2y - r1y * r2x
    c2 = cx * cx + cy * cy + cz * cz
    l0x = bx - ax
    l0y = by - ay
    l0z = bz - az
    l2 = l0x * l0x + l0y * l0y + l0z * l0z
    s1 = ti.sqrt(r1x * r1x + r1y * r1y + r1z * r1z + d2)
    s2 = ti.sqrt(r2x * r2x + r2y * r2y + r2z * r2z + d2)
    e1 = l0x * r1x + l0y * r1y + l0z * r1z
    e2 = l0x * r2x + l0y * r2y + l0z * r2z
    k = g * (e1 * s2 - e2 * s1) / (s1 * s2 * (c2 + d2 * l2) + tiny)
    return k * cx, k * cy, k * cz


@ti.func
def mirrored_pair_velocity(px, py, pz, seg_a: ti.template(), seg_b: ti.template(), j, g, d2,
                           tiny=1e-300, b0: ti.template() = 0):
    """Velocity at p of segment j of the table (ends seg_a[0:3], seg_b[b0:b0+3]) with
    circulation g and core d2 plus that of its image in y = 0 (module docstring), without
    the 1/(4 pi); tiny as in segment_velocity."""
    ax = seg_a[0, j]
    ay = seg_a[1, j]
    az = seg_a[2, j]
    bx = seg_b[b0, j]
    by = seg_b[b0 + 1, j]
    bz = seg_b[b0 + 2, j]
    vx, vy, vz = segment_velocity(px, py, pz, ax, ay, az, bx, by, bz, g, d2, tiny)
    wx, wy, wz = segment_velocity(px, -py, pz, ax, ay, az, bx, by, bz, g, d2, tiny)
    return vx + wx, vy - wy, vz + wz


@ti.func
def segment_sum(px, py, pz, pc2, seg_a: ti.template(), seg_b: ti.template(),
                seg_g: ti.template(), seg_c2: ti.template(), j0, j1, symmetric):
    """Sum (sx, sy, sz) over segments j0..j1-1 (and their images when symmetric != 0) of the
    velocity at p, whose own core squared is pc2, without the 1/(4 pi) factor."""
    sx = 0.0
    sy = 0.0
    sz = 0.0
    if symmetric != 0:
        for j in range(j0, j1):
            vx, vy, vz = mirrored_pair_velocity(px, py, pz, seg_a, seg_b, j, seg_g[j],
                                                seg_c2[j] + pc2)
            sx += vx
            sy += vy
            sz += vz
    else:
        for j in range(j0, j1):
            vx, vy, vz = segment_velocity(px, py, pz, seg_a[0, j], seg_a[1, j], seg_a[2, j],
                                          seg_b[0, j], seg_b[1, j], seg_b[2, j], seg_g[j],
                                          seg_c2[j] + pc2)
            sx += vx
            sy += vy
            sz += vz
    return sx, sy, sz


@ti.func
def segment_sum_mixed(i, pts32: ti.template(), seg32: ti.template(), j0, j1, symmetric):
    """segment_sum at target i over segments j0..j1-1 (and images when symmetric != 0) of the
    float32 tables of to_mixed, pts32 (4, n) and seg32 (8, m) (module docstring): each
    evaluation float32, summed in float32 over blocks of MIXED_BLOCK segments and in float64
    over the blocks; returns the float64 sum without the 1/(4 pi) factor."""
    px = pts32[0, i]
    py = pts32[1, i]
    pz = pts32[2, i]
    pc2 = pts32[3, i]
    sx = 0.0
    sy = 0.0
    sz = 0.0
    tiny = ti.f32(TINY_F32)
    for blk in range((j1 - j0 + MIXED_BLOCK - 1) // MIXED_BLOCK):
        jb = j0 + blk * MIXED_BLOCK
        je = ti.min(jb + MIXED_BLOCK, j1)
        bx = ti.f32(0.0)
        by = ti.f32(0.0)
        bz = ti.f32(0.0)
        if symmetric != 0:
            for j in range(jb, je):
                vx, vy, vz = mirrored_pair_velocity(px, py, pz, seg32, seg32, j, seg32[6, j],
                                                    seg32[7, j] + pc2, tiny, 3)
                bx += vx
                by += vy
                bz += vz
        else:
            for j in range(jb, je):
                vx, vy, vz = segment_velocity(px, py, pz, seg32[0, j], seg32[1, j], seg32[2, j],
                                              seg32[3, j], seg32[4, j], seg32[5, j],
                                              seg32[6, j], seg32[7, j] + pc2, tiny)
                bx += vx
                by += vy
                bz += vz
        sx += ti.f64(bx)
        sy += ti.f64(by)
        sz += ti.f64(bz)
    return sx, sy, sz


@ti.func
def to_mixed(pts: ti.template(), pt_c2: ti.template(), n_pts, seg_a: ti.template(),
             seg_b: ti.template(), seg_g: ti.template(), seg_c2: ti.template(), n_seg,
             pts32: ti.template(), seg32: ti.template(), box: ti.template()):
    """The float32 tables of a mixed-precision sum: the targets pts[:, :n_pts] and their
    cores pt_c2 into pts32 (4, >= n_pts): x, y, z, core; the segments 0..n_seg-1 into seg32
    (8, >= n_seg): a, b, strength, core; x and z from the centre of the targets' bounding box
    (box (4,): its x and z ranges, m), y from the mirror plane (module docstring). Loops to
    be called at a kernel's top level."""
    ti.loop_config(serialize=settings.SERIAL_LIGHT)  # light (kernels/settings.py)
    for k in range(2):
        box[2 * k] = 1e300
        box[2 * k + 1] = -1e300
    ti.loop_config(serialize=settings.SERIAL_LIGHT)
    for i in range(n_pts):
        for k in ti.static(range(2)):
            ti.atomic_min(box[2 * k], pts[2 * k, i])
            ti.atomic_max(box[2 * k + 1], pts[2 * k, i])
    ti.loop_config(serialize=settings.SERIAL_LIGHT)
    for i in range(n_pts):
        for k in ti.static(range(3)):
            pts32[k, i] = ti.f32(pts[k, i] - _box_centre(box, k))
        pts32[3, i] = ti.f32(pt_c2[i])
    ti.loop_config(serialize=settings.SERIAL_LIGHT)
    for j in range(n_seg):
        for k in ti.static(range(3)):
            o = _box_centre(box, k)
            seg32[k, j] = ti.f32(seg_a[k, j] - o)
            seg32[3 + k, j] = ti.f32(seg_b[k, j] - o)
        seg32[6, j] = ti.f32(seg_g[j])
        seg32[7, j] = ti.f32(seg_c2[j])


@ti.func
def _box_centre(box: ti.template(), k: ti.template()):
    """The origin's coordinate k of to_mixed: the box's centre in x (k = 0) and z (k = 2),
    0 in y."""
    o = 0.0
    if ti.static(k != 1):
        o = 0.5 * (box[k] + box[k + 1])
    return o


@ti.func
def chunk_count(n_pts, n_seg):
    """How many chunks the segments of a sum at n_pts points are split into (see the
    constants above): 1 from FEW_POINTS points on, else enough for PARALLEL_ITEMS items, at
    most MAX_CHUNKS of at least MIN_CHUNK segments."""
    n_chunk = 1
    if n_pts < FEW_POINTS:
        want = (PARALLEL_ITEMS + ti.max(n_pts, 1) - 1) // ti.max(n_pts, 1)
        n_chunk = ti.max(1, ti.min(want, n_seg // MIN_CHUNK, MAX_CHUNKS))
    return n_chunk


@ti.func
def _task_range(t, n_pts, s0, s1, n_chunk):
    """Point i and segments [j0, j1) of task t of a chunked sum (velocity_task)."""
    per = (s1 - s0 + n_chunk - 1) // n_chunk
    j0 = s0 + (t // n_pts) * per
    return t % n_pts, j0, ti.min(j0 + per, s1)


@ti.func
def _task_result(t, i, n_chunk, sx, sy, sz, out: ti.template(), partial: ti.template(), p0):
    """A task's sum (without the 1/(4 pi)) to out[:, i], or to its chunk's column of partial."""
    if n_chunk == 1:
        out[0, i] = sx * FOUR_PI_INV
        out[1, i] = sy * FOUR_PI_INV
        out[2, i] = sz * FOUR_PI_INV
    else:
        partial[0, p0 + t] = sx
        partial[1, p0 + t] = sy
        partial[2, p0 + t] = sz


@ti.func
def velocity_task(t, pts: ti.template(), pt_c2: ti.template(), n_pts, seg_a: ti.template(),
                  seg_b: ti.template(), seg_g: ti.template(), seg_c2: ti.template(), s0, s1,
                  n_chunk, symmetric, out: ti.template(), partial: ti.template(), p0=0):
    """Task t < n_pts * n_chunk of the sum over segments s0..s1-1 (and images): point
    i = t % n_pts, chunk c = t // n_pts. One chunk writes out[:, i] (m/s); several write their
    sums to partial[:, p0 + t] for reduce_chunks (p0: where this sum's columns start, so that
    several sums of one loop share the scratch)."""
    i, j0, j1 = _task_range(t, n_pts, s0, s1, n_chunk)
    sx, sy, sz = segment_sum(pts[0, i], pts[1, i], pts[2, i], pt_c2[i], seg_a, seg_b, seg_g,
                             seg_c2, j0, j1, symmetric)
    _task_result(t, i, n_chunk, sx, sy, sz, out, partial, p0)


@ti.func
def reduce_chunks(n_pts, n_chunk, partial: ti.template(), out: ti.template(), p0=0):
    """out[:, i] = the chunk sums of point i (from column p0 of partial), added in chunk
    order (bit-for-bit repeatable), times 1/(4 pi); nothing with one chunk. A loop to be
    called at a kernel's top level."""
    if n_chunk > 1:
        ti.loop_config(serialize=settings.SERIAL_LIGHT)  # light (kernels/settings.py)
        for i in range(n_pts):
            for k in ti.static(range(3)):
                acc = 0.0
                for c in range(n_chunk):
                    acc += partial[k, p0 + c * n_pts + i]
                out[k, i] = acc * FOUR_PI_INV


@ti.func
def velocity_loops(pts: ti.template(), pt_c2: ti.template(), n_pts, seg_a: ti.template(),
                   seg_b: ti.template(), seg_g: ti.template(), seg_c2: ti.template(), s0, s1,
                   symmetric, out: ti.template(), partial: ti.template()):
    """out[:, i] = velocity at pts[:, i], i < n_pts, of segments s0..s1-1 (and images): the
    loops of velocity_at_points, to be called at a kernel's top level."""
    n_chunk = chunk_count(n_pts, s1 - s0)
    for t in range(n_pts * n_chunk):
        velocity_task(t, pts, pt_c2, n_pts, seg_a, seg_b, seg_g, seg_c2, s0, s1, n_chunk,
                      symmetric, out, partial)
    reduce_chunks(n_pts, n_chunk, partial, out)


@ti.func
def mixed_velocity_loops(pts32: ti.template(), n_pts, seg32: ti.template(), n_seg, symmetric,
                         out: ti.template(), partial: ti.template()):
    """velocity_loops over the float32 tables of to_mixed (module docstring), segments
    0..n_seg-1; out (3, >= n_pts) float64, m/s."""
    n_chunk = chunk_count(n_pts, n_seg)
    for t in range(n_pts * n_chunk):
        i, j0, j1 = _task_range(t, n_pts, 0, n_seg, n_chunk)
        sx, sy, sz = segment_sum_mixed(i, pts32, seg32, j0, j1, symmetric)
        _task_result(t, i, n_chunk, sx, sy, sz, out, partial, 0)
    reduce_chunks(n_pts, n_chunk, partial, out)


@ti.func
def add_velocity_loop(pts: ti.template(), p0, p1, seg_a: ti.template(), seg_b: ti.template(),
                      seg_g: ti.template(), seg_c2: ti.template(), s0, s1, symmetric,
                      out: ti.template(), parallel: ti.template()):
    """out[:, i] += velocity at pts[:, i], p0 <= i < p1 (points without a core of their own),
    of segments s0..s1-1 (and images), one task a point: in one thread unless ``parallel``
    (a compile-time bool) or a GPU (kernels/settings.py), for a light sum such as a small
    wing on its own midpoints, where a parallel dispatch would cost more than the work. To
    be called at a kernel's top level."""
    ti.loop_config(serialize=ti.static(settings.SERIAL_LIGHT and not parallel))
    for i in range(p0, p1):
        sx, sy, sz = segment_sum(pts[0, i], pts[1, i], pts[2, i], 0.0, seg_a, seg_b, seg_g,
                                 seg_c2, s0, s1, symmetric)
        out[0, i] += sx * FOUR_PI_INV
        out[1, i] += sy * FOUR_PI_INV
        out[2, i] += sz * FOUR_PI_INV


@ti.kernel
def velocity_at_points(
    pts: F64_2,
    pt_c2: F64_1,
    n_pts: ti.i32,
    seg_a: F64_2,
    seg_b: F64_2,
    seg_g: F64_1,
    seg_c2: F64_1,
    n_seg: ti.i32,
    symmetric: ti.i32,
    out: F64_2,
    partial: F64_2,
):
    """out[:, i] = velocity at pts[:, i] induced by segments 0..n_seg-1 (and their images).

    pts: (3, >= n_pts) points in the aero frame, m; pt_c2: (>= n_pts,) their own cores
    squared, m^2 (zero for a point without one). seg_a, seg_b: (3, >= n_seg) segment ends;
    seg_g: (>= n_seg,) circulation, m^2/s; seg_c2: (>= n_seg,) cores squared, m^2.
    out: (3, >= n_pts), m/s, overwritten. symmetric != 0 adds the image system in y = 0.

    The parallel loop runs over (point, chunk of segments) pairs: with few points (a wing's
    collocation points) a loop over points alone gives the thread pool, or a GPU, too few
    items to spread, so below FEW_POINTS points the segments are split into chunks (the
    constants above). The chunk sums go to the scratch ``partial`` (SCRATCH_SHAPE) and are
    added in a fixed order, so that results are the same bit for bit from run to run.
    """
    velocity_loops(pts, pt_c2, n_pts, seg_a, seg_b, seg_g, seg_c2, 0, n_seg, symmetric, out,
                   partial)


def mixed_scratch(n_pts: int, n_seg: int) -> list:
    """The arrays a mixed-precision sum at up to n_pts targets over up to n_seg segments
    copies its tables to (to_mixed): pts32 (4, n_pts) and seg32 (8, n_seg) in float32, box
    (4,) in float64: the trailing arguments of velocity_at_points_mixed and
    fused.lattice_velocity_mixed."""
    return [np.zeros((4, n_pts), np.float32), np.zeros((8, n_seg), np.float32), np.zeros(4)]


@ti.kernel
def velocity_at_points_mixed(
    pts: F64_2, pt_c2: F64_1, n_pts: ti.i32, seg_a: F64_2, seg_b: F64_2, seg_g: F64_1,
    seg_c2: F64_1, n_seg: ti.i32, symmetric: ti.i32, out: F64_2, partial: F64_2,
    pts32: F32_2, seg32: F32_2, box: F64_1,
):
    """velocity_at_points in mixed precision (module docstring), through the float32 tables
    pts32 (4, >= n_pts) and seg32 (8, >= n_seg) and the scratch box (4,) of to_mixed."""
    to_mixed(pts, pt_c2, n_pts, seg_a, seg_b, seg_g, seg_c2, n_seg, pts32, seg32, box)
    mixed_velocity_loops(pts32, n_pts, seg32, n_seg, symmetric, out, partial)
