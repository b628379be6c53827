"""Benchmark of the Biot-Savart kernel and of one time step of the AR 8 impulsive case.

Run from the repository root:

    python tools/bench.py            # full run, about 1 to 2 minutes on 2 cores
    python tools/bench.py --quick    # small sizes, about 40 s
    python tools/bench.py --gpu      # the same on the GPU: compare with a CPU run

What it measures
----------------
1. Biot-Savart throughput, in segment evaluations per second: one evaluation is one
   (target point, segment) pair of the Rosenhead-Moore regularised segment formula of
   ``taichi_flap.kernels.biot_savart`` (an image pair with symmetric = 1 counts as two),
   with the core delta^2 = c2_seg[j] + c2_pt[i] of each pair. N random targets in the cube
   [-1, 1]^3 and M random short segments (each component of b - a uniform in
   [-0.05, 0.05]), normally distributed circulations; each segment has its own core radius,
   uniform in [CORE_MIN, CORE_MAX] (0.002-0.02), and so has the second half of the targets
   (the first half have none, like the wing's collocation points; the second half have one,
   like wake vertices); float64, Taichi CPU with all cores. Every kernel is run once first
   (compilation excluded) and the best of several repeats is reported.

   (a)  our kernel ``velocity_at_points``, symmetric = 0, component-major (3, n) ndarrays;
   (b)  a local kernel over Taichi fields, one 1-D field per component (x, y, z apart);
   (c)  a local kernel over (n, 3) ndarrays (row-major points);
   (a') our kernel with symmetric = 1;
   and a plain vectorised NumPy implementation of the same formula (one thread, targets in
   chunks so that its temporaries stay at a few MB), arranged as ``segment_velocity`` is
   (two square roots and one division). (b) and (c) call the same ``segment_velocity``
   Taichi function as (a), so they differ from it in memory layout only.
   The column "vs (a)" is each rate divided by the rate of (a) measured in the same run;
   above 1 is faster than (a). The agreement lines give max_i |v_i - v_ref,i| / |v_ref,i|
   (pointwise) and max_i |v_i - v_ref,i| / max_i |v_ref,i| (normwise) against the NumPy
   result (against (a) for (b) and (c)); for float64 they should be near 1e-12 or smaller.
   The project's target for (a) is >= 1.0e9 evaluations/s on a 2-core machine; the output
   prints the fraction of it reached. Nothing here passes or fails on a time.

2. Seconds per time step of scenes/validation/impulsive_ar8.yaml (4 x 13 panels per
   semispan, symmetric) with a wake of 400 shed rows (200 with --quick): the scene is run
   from the start, with its own free wake, until the lattice holds that many rows, then
   some further steps are timed with the wake capacity held at that size (wake: {rows: R},
   so every new row drops the oldest); the times are medians over the timed steps, with
   the fastest and slowest step alongside. A step is ``motion.place`` +
   ``VortexLattice.evaluate`` (influence matrix, solve, loads) + ``VortexLattice.advance``
   (shedding, free-wake roll-up, convection); the table splits it. The scene rolls the wake
   up every step (wake.rollup_every defaults to shed_every = 1): the lattice's velocity at
   every material wake vertex and at the trailing edge. The same is repeated with a
   prescribed wake (wake: {free: false}), where advance has no roll-up. The roll-up's
   direct sum is in mixed precision (wake.rollup_precision's default, kernels/biot_savart.py);
   on the 400-row lattice the section times it against the double sum and prints the
   mixed sum's error against it. "BS evals"
   is the number of segment evaluations the part asks of the Biot-Savart kernel and
   "BS rate" that number over the part's time: near the rate of (a) in section 1, the part
   is bound by the kernel; well below it, by the rest (solve, small kernels, Python).

3. Pictures (issue 9's targets): a tethered butterfly run (scenes/tethered.yaml, 100 steps a
   period, the paper's two-period wake) with snapshots over its recorded period; on the
   middle one, the Fig. 6 field at the paper's density (7 slices y = -0.12..0 m, 0.004 m
   apart, over the lattice's box: some 2e4 points; target under 1 s) and its figure; then
   the snapshots rendered offscreen by GGUI at 1280 x 720 (target >= 10 frames/s on the
   CPU), the whole video with its MP4 encoding, and the Matplotlib fallback.

4. The wing model's flapping case (scenes/validation/flap_free_wake.yaml): its run loop's
   wall time, best and median of repeats, and the first run's excess over the best (the
   kernels it alone compiles; sections 1-3 compiled the shared ones, so a fresh process
   compiles more: run it alone with python -m taichi_flap run to see that).

The machine the numbers come from is printed at the top. On a shared machine timings vary
from run to run, by up to a factor of two while something else runs; compare numbers from
the same run (the ratios) rather than across runs, and rerun when a number looks off.
"""

import argparse
import math
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "scenes" / "validation" / "impulsive_ar8.yaml"

from taichi_flap.core import runtime  # noqa: E402

# the only ti.init: float64, the CPU with all cores, or with --gpu CUDA; the
# header prints the backend that ran (a missing GPU falls back to the CPU with one line)
runtime.ensure("gpu" if "--gpu" in sys.argv[1:] else "cpu")

import taichi as ti  # noqa: E402

from taichi_flap import scene as scene_mod  # noqa: E402
from taichi_flap.engine import simulate, wake  # noqa: E402
from taichi_flap.kernels import fused, lattice  # noqa: E402
from taichi_flap.kernels.biot_savart import (  # noqa: E402
    FOUR_PI_INV, mixed_scratch, SCRATCH_SHAPE, segment_velocity, velocity_at_points)

SCRATCH = np.zeros(SCRATCH_SHAPE)  # the kernel's chunk sums

TARGET = 1.0e9  # evaluations/s on a 2-core machine (project brief)
CORE_MIN, CORE_MAX = 0.002, 0.02   # core radii of the random segments and cored targets, m


# ---------------------------------------------------------------------- layout variants
@ti.kernel
def _velocity_fields(px: ti.template(), py: ti.template(), pz: ti.template(),
                     ax: ti.template(), ay: ti.template(), az: ti.template(),
                     bx: ti.template(), by: ti.template(), bz: ti.template(),
                     g: ti.template(), c2: ti.template(), pc2: ti.template(),
                     n_pts: ti.i32, n_seg: ti.i32,
                     ox: ti.template(), oy: ti.template(), oz: ti.template()):
    """(b): the non-symmetric loop of velocity_at_points over 1-D Taichi fields (segment
    cores squared c2, target cores squared pc2)."""
    for i in range(n_pts):
        x = px[i]
        y = py[i]
        z = pz[i]
        d2i = pc2[i]
        sx = 0.0
        sy = 0.0
        sz = 0.0
        for j in range(n_seg):
            vx, vy, vz = segment_velocity(x, y, z, ax[j], ay[j], az[j], bx[j], by[j], bz[j],
                                          g[j], c2[j] + d2i)
            sx += vx
            sy += vy
            sz += vz
        ox[i] = sx * FOUR_PI_INV
        oy[i] = sy * FOUR_PI_INV
        oz[i] = sz * FOUR_PI_INV


@ti.kernel
def _velocity_rows(pts: ti.types.ndarray(dtype=ti.f64, ndim=2),
                   pt_c2: ti.types.ndarray(dtype=ti.f64, ndim=1), n_pts: ti.i32,
                   seg_a: ti.types.ndarray(dtype=ti.f64, ndim=2),
                   seg_b: ti.types.ndarray(dtype=ti.f64, ndim=2),
                   seg_g: ti.types.ndarray(dtype=ti.f64, ndim=1),
                   seg_c2: ti.types.ndarray(dtype=ti.f64, ndim=1), n_seg: ti.i32,
                   out: ti.types.ndarray(dtype=ti.f64, ndim=2)):
    """(c): the non-symmetric loop of velocity_at_points over (n, 3) ndarrays."""
    for i in range(n_pts):
        x = pts[i, 0]
        y = pts[i, 1]
        z = pts[i, 2]
        d2i = pt_c2[i]
        sx = 0.0
        sy = 0.0
        sz = 0.0
        for j in range(n_seg):
            vx, vy, vz = segment_velocity(x, y, z, seg_a[j, 0], seg_a[j, 1], seg_a[j, 2],
                                          seg_b[j, 0], seg_b[j, 1], seg_b[j, 2], seg_g[j],
                                          seg_c2[j] + d2i)
            sx += vx
            sy += vy
            sz += vz
        out[i, 0] = sx * FOUR_PI_INV
        out[i, 1] = sy * FOUR_PI_INV
        out[i, 2] = sz * FOUR_PI_INV


# ---------------------------------------------------------------------- NumPy reference
def numpy_velocity(pts, pt_c2, seg_a, seg_b, seg_g, seg_c2, chunk_elems=1 << 17):
    """The Rosenhead-Moore segment formula of the biot_savart docstring,

        v = G/(4 pi) c (r0.r1 / s1 - r0.r2 / s2) / (|c|^2 + d2 |r0|^2),  s_k = sqrt(|r_k|^2 + d2),

    d2 = seg_c2[j] + pt_c2[i], arranged as segment_velocity arranges it (one division:
    (r0.r1 s2 - r0.r2 s1) / (s1 s2 (|c|^2 + d2 |r0|^2))), vectorised over (target, segment)
    pairs, targets in chunks of about chunk_elems pairs. pts (3, n), pt_c2 (n,), seg_a/seg_b
    (3, m), seg_g (m,), seg_c2 (m,)."""
    n, m = pts.shape[1], seg_a.shape[1]
    out = np.empty((3, n))
    ax, ay, az = (seg_a[k][None, :] for k in range(3))
    bx, by, bz = (seg_b[k][None, :] for k in range(3))
    l0 = seg_b - seg_a
    l0x, l0y, l0z = (l0[k][None, :] for k in range(3))
    l2 = (l0 * l0).sum(axis=0)[None, :]
    g = seg_g[None, :]
    sc2 = seg_c2[None, :]
    nb = max(1, chunk_elems // max(m, 1))
    for i0 in range(0, n, nb):
        p = pts[:, i0:i0 + nb]
        px, py, pz = (p[k][:, None] for k in range(3))
        d2 = sc2 + pt_c2[i0:i0 + nb][:, None]
        r1x, r1y, r1z = px - ax, py - ay, pz - az
        r2x, r2y, r2z = px - bx, py - by, pz - bz
        cx = r1y * r2z - r1z * r2y
        cy = r1z * r2x - r1x * r2z
        cz = r1x * r2y - r1y * r2x
        c2 = cx * cx + cy * cy + cz * cz
        s1 = np.sqrt(r1x * r1x + r1y * r1y + r1z * r1z + d2)
        s2 = np.sqrt(r2x * r2x + r2y * r2y + r2z * r2z + d2)
        e1 = l0x * r1x + l0y * r1y + l0z * r1z
        e2 = l0x * r2x + l0y * r2y + l0z * r2z
        k = g * (e1 * s2 - e2 * s1) / (s1 * s2 * (c2 + d2 * l2) + 1e-300)
        out[0, i0:i0 + nb] = (k * cx).sum(axis=1)
        out[1, i0:i0 + nb] = (k * cy).sum(axis=1)
        out[2, i0:i0 + nb] = (k * cz).sum(axis=1)
    return out * FOUR_PI_INV


def numpy_velocity_symmetric(pts, pt_c2, seg_a, seg_b, seg_g, seg_c2):
    """With the image system in y = 0: v(p) + M v(Mp), M = diag(1, -1, 1) (the image of a
    segment has the segment's core)."""
    M = np.array([1.0, -1.0, 1.0])[:, None]
    return (numpy_velocity(pts, pt_c2, seg_a, seg_b, seg_g, seg_c2)
            + M * numpy_velocity(M * pts, pt_c2, seg_a, seg_b, seg_g, seg_c2))


def rel_diff(v, ref):
    """(pointwise, normwise) max relative difference of (3, n) velocity arrays."""
    dv = np.linalg.norm(v - ref, axis=0)
    nr = np.linalg.norm(ref, axis=0)
    return float(np.max(dv / np.maximum(nr, 1e-300))), float(dv.max() / nr.max())


# ---------------------------------------------------------------------- timing helpers
def best_of(fn, repeats):
    """Best wall time of fn() over repeats calls (fn is assumed warmed up)."""
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        ti.sync()
        best = min(best, time.perf_counter() - t0)
    return best


def fmt_rate(x):
    return f"{x:.3e}"


def rule(title):
    print()
    print(title)
    print("-" * len(title))


# ---------------------------------------------------------------------- section 1
def bench_biot_savart(n, m, repeats, np_repeats, sym_check):
    rng = np.random.default_rng(12345)
    pts = rng.uniform(-1.0, 1.0, (3, n))
    seg_a = rng.uniform(-1.0, 1.0, (3, m))
    seg_b = seg_a + 0.05 * rng.uniform(-1.0, 1.0, (3, m))
    seg_g = rng.normal(size=m)
    seg_c2 = rng.uniform(CORE_MIN, CORE_MAX, m) ** 2
    pt_c2 = np.zeros(n)
    pt_c2[n // 2:] = rng.uniform(CORE_MIN, CORE_MAX, n - n // 2) ** 2
    evals = float(n) * float(m)

    # (a) our kernel, component-major
    out_a = np.zeros((3, n))
    run_a = lambda: velocity_at_points(pts, pt_c2, n, seg_a, seg_b, seg_g, seg_c2, m, 0,  # noqa: E731
                                       out_a, SCRATCH)
    out_s = np.zeros((3, n))
    run_s = lambda: velocity_at_points(pts, pt_c2, n, seg_a, seg_b, seg_g, seg_c2, m, 1,  # noqa: E731
                                       out_s, SCRATCH)

    # (b) Taichi fields, one 1-D field per component
    f_p = [ti.field(ti.f64, shape=n) for _ in range(3)]
    f_a = [ti.field(ti.f64, shape=m) for _ in range(3)]
    f_b = [ti.field(ti.f64, shape=m) for _ in range(3)]
    f_g = ti.field(ti.f64, shape=m)
    f_c2 = ti.field(ti.f64, shape=m)
    f_pc2 = ti.field(ti.f64, shape=n)
    f_o = [ti.field(ti.f64, shape=n) for _ in range(3)]
    for k in range(3):
        f_p[k].from_numpy(np.ascontiguousarray(pts[k]))
        f_a[k].from_numpy(np.ascontiguousarray(seg_a[k]))
        f_b[k].from_numpy(np.ascontiguousarray(seg_b[k]))
    f_g.from_numpy(seg_g)
    f_c2.from_numpy(seg_c2)
    f_pc2.from_numpy(pt_c2)
    run_b = lambda: _velocity_fields(*f_p, *f_a, *f_b, f_g, f_c2, f_pc2, n, m, *f_o)  # noqa: E731

    # (c) (n, 3) ndarrays
    pts_r = np.ascontiguousarray(pts.T)
    a_r = np.ascontiguousarray(seg_a.T)
    b_r = np.ascontiguousarray(seg_b.T)
    out_c = np.zeros((n, 3))
    run_c = lambda: _velocity_rows(pts_r, pt_c2, n, a_r, b_r, seg_g, seg_c2, m, out_c)  # noqa: E731

    # warm-up: compile every kernel once
    t0 = time.perf_counter()
    for fn in (run_a, run_s, run_b, run_c):
        fn()
    ti.sync()
    t_warm = time.perf_counter() - t0

    # interleave the repeats so that drifting machine load hits every variant alike
    best = {"a": math.inf, "s": math.inf, "b": math.inf, "c": math.inf}
    fns = {"a": run_a, "s": run_s, "b": run_b, "c": run_c}
    for _ in range(repeats):
        for key, fn in fns.items():
            best[key] = min(best[key], best_of(fn, 1))

    ref = numpy_velocity(pts, pt_c2, seg_a, seg_b, seg_g, seg_c2)  # also the NumPy warm-up
    t_np = best_of(lambda: numpy_velocity(pts, pt_c2, seg_a, seg_b, seg_g, seg_c2), np_repeats)

    out_b = np.stack([f.to_numpy() for f in f_o])
    diff_a = rel_diff(out_a, ref)
    diff_b = rel_diff(out_b, out_a)
    diff_c = rel_diff(out_c.T, out_a)
    # the images on targets from both halves (without and with a core of their own)
    chk = np.r_[0:sym_check // 2, n // 2:n // 2 + sym_check - sym_check // 2]
    chk = chk[chk < n]
    ns_chk = len(chk)
    ref_s = numpy_velocity_symmetric(pts[:, chk], pt_c2[chk], seg_a, seg_b, seg_g, seg_c2)
    diff_s = rel_diff(out_s[:, chk], ref_s)

    r_a = evals / best["a"]
    r_b = evals / best["b"]
    r_c = evals / best["c"]
    r_s = 2.0 * evals / best["s"]
    r_np = evals / t_np
    chunk = max(1, (1 << 17) // m)

    rule(f"1. Biot-Savart throughput: N x M = {n} x {m} targets x segments, float64, "
         f"Rosenhead-Moore cores {CORE_MIN:g}-{CORE_MAX:g} per segment (and per target, "
         f"second half)")
    print(f"Taichi {runtime.backend()}, {runtime.threads() or 'GPU'} threads; best of {repeats} "
          f"repeats (NumPy: best of "
          f"{np_repeats}) after a warm-up run; compilation + warm-up took {t_warm:.2f} s")
    print()
    hdr = f"{'variant':<52} {'best s':>9} {'evals/s':>10} {'vs (a)':>7}"
    print(hdr)
    print("-" * len(hdr))
    rows = [
        ("(a)  velocity_at_points, (3, n) ndarrays, sym=0", best["a"], r_a),
        ("(b)  local kernel, 1-D fields per component", best["b"], r_b),
        ("(c)  local kernel, (n, 3) ndarrays", best["c"], r_c),
        ("(a') velocity_at_points, sym=1 (2 evals/pair)", best["s"], r_s),
        (f"NumPy vectorised, 1 thread, {chunk} targets/chunk", t_np, r_np),
    ]
    for name, t, r in rows:
        print(f"{name:<52} {t:>9.4f} {fmt_rate(r):>10} {r / r_a:>7.3f}")
    print()
    print(f"ratio (a) / NumPy, same run:                 {r_a / r_np:.1f}")
    print(f"target for (a): >= {TARGET:.1e} evaluations/s on a 2-core machine; "
          f"this run: {fmt_rate(r_a)} = {r_a / TARGET:.2f} of the target "
          f"({os.cpu_count()} cores here)")
    print()
    print(f"{'agreement':<44} {'pointwise':>10} {'normwise':>10}")
    for name, (pw, nw) in (("(a)  vs NumPy", diff_a), ("(b)  vs (a)", diff_b),
                           ("(c)  vs (a)", diff_c),
                           (f"(a') vs NumPy with images, {ns_chk} targets", diff_s)):
        print(f"{name:<44} {pw:>10.2e} {nw:>10.2e}")
    return dict(r_a=r_a, r_b=r_b, r_c=r_c, r_s=r_s, r_np=r_np, diff_a=diff_a, diff_s=diff_s,
                diff_b=diff_b, diff_c=diff_c, n=n, m=m)


# ---------------------------------------------------------------------- section 2
def step_evals(vl):
    """Biot-Savart evaluations asked by evaluate and by a roll-up step's advance at the
    current wake size."""
    nc, ns, R = vl.nc, vl.ns, vl.n_rows
    f = 2 if vl.sym else 1
    npan = nc * ns
    nmid = vl.pts.shape[1] - npan
    # the wake block at collocation points and midpoints, then the wing block at both (the
    # influence matrix at the former, the loads at the latter); kernels/fused.py
    ev = f * ((npan + nmid) * lattice.segment_count(R, ns) + (npan + nmid) * vl.n_block)
    # the roll-up (engine/wake.rollup): the whole lattice (wing block and wake) at the
    # R material lines' vertices and at the trailing edge, once every rollup_every steps
    adv = (f * ((R + 1) * (ns + 1) * lattice.segment_count(nc + 1 + R, ns))
           if vl.cfg.free_wake else 0)
    return ev, adv


def bench_step(free, rows, n_timed):
    base = scene_mod.load(SCENE)
    dt = base.dt
    sc = scene_mod.load(SCENE, {"time": {"duration": (rows + n_timed + 2) * dt},
                                "wake": {"free": free, "rows": rows}})
    vl, X_W = simulate.build(sc)
    if vl.cap != rows:
        raise RuntimeError(f"wake capacity is {vl.cap} rows, expected {rows}")
    motion = sc.motion
    n = 0
    t0 = time.perf_counter()
    while vl.n_rows < rows:
        X, Xd = motion.place(X_W, n * dt)
        vl.advance(vl.evaluate(X, Xd))
        n += 1
    ti.sync()
    t_ramp = time.perf_counter() - t0
    n_ramp = n
    t_place, t_eval, t_adv = [], [], []
    for _ in range(n_timed):
        ta = time.perf_counter()
        X, Xd = motion.place(X_W, n * dt)
        tb = time.perf_counter()
        res = vl.evaluate(X, Xd)
        ti.sync()
        tc = time.perf_counter()
        vl.advance(res)
        ti.sync()
        td = time.perf_counter()
        t_place.append(tb - ta)
        t_eval.append(tc - tb)
        t_adv.append(td - tc)
        n += 1
        if vl.n_rows != rows:
            raise RuntimeError(f"wake holds {vl.n_rows} rows, expected {rows}")
    ev, adv = step_evals(vl)
    precision = rollup_precisions(vl) if free else None
    tot = np.array(t_place) + np.array(t_eval) + np.array(t_adv)
    return dict(free=free, rows=rows, n_timed=n_timed, n_ramp=n_ramp, t_ramp=t_ramp,
                place=float(np.median(t_place)), eval=float(np.median(t_eval)),
                adv=float(np.median(t_adv)), step=float(np.median(tot)), step_min=float(tot.min()),
                step_max=float(tot.max()), ev=ev, adv_evals=adv, nc=vl.nc, ns=vl.ns,
                rollup_every=vl.rollup_every, precision=precision,
                cl=float(res.force[2] / (0.5 * sc.density * sc.speed ** 2
                                         * 2.0 * sc.planform.half_area)),
                steps_total=n, dt=dt)


def rollup_precisions(vl, repeats=3):
    """The roll-up's direct sum on the lattice as it stands (the last committed state, at its
    last roll-up's targets) in mixed and in double precision (fused.lattice_velocity_mixed
    and fused.lattice_velocity, plain calls): best seconds of each and the mixed sum's
    max |u_mixed - u_double| / max |u_double|."""
    m = vl.ns + 1
    res = vl.last
    n_pts = vl.n_rows * m + m
    r1 = vl.nc + 1 + vl.n_rows
    pts = np.ascontiguousarray(vl.rollup_pts[:, :n_pts])
    c2 = np.ascontiguousarray(vl.rollup_c2[:n_pts])
    n_seg = lattice.segment_count(r1, vl.ns)
    scratch32 = mixed_scratch(n_pts, n_seg)
    out = {}
    seconds = {}
    for name in ("double", "mixed"):
        u = np.zeros((3, n_pts))
        args = [res.ring, res.gamma, res.shed_line, vl.wake_lines, vl.wake_gamma,
                wake.current_line_c2(vl, res), 0, r1, pts, c2, n_pts, vl.sym, vl.seg_a, vl.seg_b,
                vl.seg_g, vl.seg_c2, u, vl.partial]
        kernel = fused.lattice_velocity
        if name == "mixed":
            args += scratch32
            kernel = fused.lattice_velocity_mixed
        kernel(*args)                   # compiled for these arguments' types first
        seconds[name] = best_of(lambda: kernel(*args), repeats)
        out[name] = u
    err = np.abs(out["mixed"] - out["double"]).max() / np.abs(out["double"]).max()
    return dict(points=n_pts, segments=n_seg, double=seconds["double"], mixed=seconds["mixed"],
                error=float(err))


def print_steps(results):
    r0 = results[0]
    rule(f"2. Time per step, AR 8 impulsive start ({SCENE.relative_to(ROOT)}), "
         f"{r0['nc']} x {r0['ns']} panels per semispan, symmetric, {r0['rows']} wake rows")
    for r in results:
        kind = "free wake" if r["free"] else "prescribed wake"
        print(f"{kind}: {r['n_ramp']} steps to reach {r['rows']} rows took {r['t_ramp']:.1f} s; "
              f"then {r['n_timed']} timed steps at {r['rows']} rows (capacity {r['rows']}); "
              f"CL after step {r['steps_total']} (Ut/c = {r['steps_total'] * r['dt']:.2f}): "
              f"{r['cl']:.5f}")
    if r0["free"]:
        print(f"free wake rolled up every {r0['rollup_every']} step(s): advance's BS evals are "
              f"those of a roll-up step")
    print("s/step: median over the timed steps; share: of the median step; BS: Biot-Savart")
    print()
    hdr = (f"{'wake':<11} {'part':<10} {'s/step':>9} {'share':>6} {'BS evals':>10} "
           f"{'BS rate/s':>10}")
    print(hdr)
    print("-" * len(hdr))
    for r in results:
        kind = "free" if r["free"] else "prescribed"
        parts = (("place", r["place"], 0), ("evaluate", r["eval"], r["ev"]),
                 ("advance", r["adv"], r["adv_evals"]))
        for name, t, e in parts:
            rate = fmt_rate(e / t) if e else "-"
            print(f"{kind:<11} {name:<10} {t:>9.4f} {t / r['step']:>6.1%} {e:>10.3g} {rate:>10}")
        e_tot = r["ev"] + r["adv_evals"]
        print(f"{kind:<11} {'step':<10} {r['step']:>9.4f} {1:>6.0%} {e_tot:>10.3g} "
              f"{fmt_rate(e_tot / r['step']):>10}   (min {r['step_min']:.4f}, "
              f"max {r['step_max']:.4f} s)")
    if len(results) == 2:
        print()
        ratio = results[0]["step"] / results[1]["step"]
        print(f"free / prescribed wake time per step: {ratio:.1f}")
    p = r0.get("precision")
    if p:
        print(f"the roll-up's sum at {r0['rows']} rows ({p['points']} targets x {p['segments']} "
              f"segments, images included), best of 3: mixed precision {p['mixed']:.4f} s, "
              f"double {p['double']:.4f} s (double / mixed {p['double'] / p['mixed']:.2f}); "
              f"max |u_mixed - u_double| / max |u_double| = {p['error']:.1e}")


# ---------------------------------------------------------------------- 3. pictures
def bench_pictures(n_frames):
    """The Fig. 6 field at the paper's density and the video's rendering rate, on a snapshot
    of the tethered butterfly with the paper's wake (two periods, 40 rows)."""
    import tempfile

    from taichi_flap import api
    from taichi_flap.viz import field, field_figure, render, view
    from taichi_flap.files import snapshots
    from taichi_flap.files.output_options import FieldSpec

    out = Path(tempfile.mkdtemp(prefix="bench_pictures_"))
    t_end = 0.096
    every = t_end / n_frames
    over = {"time": {"steps_per_period": 100, "warmup_periods": 2, "periods": 1},
            "output": {"snapshots": {"every": every}}}
    api.run(ROOT / "scenes" / "tethered.yaml", over, outdir=out)
    paths = [p for _, p in snapshots.listing(out)]
    snap = snapshots.read(paths[len(paths) // 2])
    # the whole lattice's box plus a tenth (the default frame before issue 28), so that the
    # workload stays the one docs/performance.md measured
    pts = field.lattice_points(snap)
    lo, hi = pts.min(axis=1), pts.max(axis=1)
    pad = 0.1 * float(np.max(hi - lo))
    spec = FieldSpec(plane="xz", depth=(-0.12, 0.0), slices=7, spacing=0.004,
                     extent=((lo[0] - pad, hi[0] + pad), (lo[2] - pad, hi[2] + pad)))
    field.evaluate(snap, spec)                                  # compile
    t0 = time.perf_counter()
    f = field.evaluate(snap, spec)
    t_field = time.perf_counter() - t0
    t0 = time.perf_counter()
    field_figure.draw(f, snap, out / "fig6.png")
    t_fig = time.perf_counter() - t0
    n_pts = f["points"][0].size
    n_seg = field.segments(snap)[2].size
    frames = [view.frame(snapshots.read(p)) for p in paths]
    cam, vmax = view.camera(frames), view.gamma_limit(frames)
    res = {"points": n_pts, "segments": n_seg, "t_field": t_field, "t_fig": t_fig,
           "rows": snap["wake_lines"].shape[1], "frames": len(frames)}
    try:
        gg = render.GGUI((1280, 720), max(len(x.wing) for x in frames),
                         max(len(x.wake) for x in frames))
        bar = render.colourbar(vmax, 720)
        gg.draw(frames[0], cam, vmax, bar)                      # compile
        t0 = time.perf_counter()
        for x in frames:
            gg.draw(x, cam, vmax, bar)
        res["ggui_fps"] = len(frames) / (time.perf_counter() - t0)
        t0 = time.perf_counter()
        render.video(paths, out / "wake.mp4", 30, (1280, 720))
        res["video_fps"] = len(frames) / (time.perf_counter() - t0)
    except render.Unavailable as exc:
        res["ggui"] = str(exc)
    from taichi_flap.viz import render_mpl

    t0 = time.perf_counter()
    for x in frames[:3]:
        render_mpl.draw(x, cam, vmax, (1280, 720))
    res["mpl_fps"] = 3 / (time.perf_counter() - t0)
    return res


def print_pictures(r):
    rule(f"3. Pictures: the tethered butterfly's snapshot ({r['rows']} wake rows, "
         f"{r['segments']} segments, images included in the sum)")
    evals = 2 * r["points"] * r["segments"]
    print(f"Fig. 6 field, 7 slices y = -0.12..0 m at 0.004 m: {r['points']} points, "
          f"{evals:.3g} BS evals: {r['t_field']:.3f} s ({fmt_rate(evals / r['t_field'])} "
          f"evals/s, compile excluded); the figure {r['t_fig']:.2f} s")
    if "ggui" in r:
        print(f"GGUI render: {r['ggui']}")
    else:
        print(f"GGUI offscreen 1280x720, {r['frames']} frames: {r['ggui_fps']:.1f} frames/s "
              f"rendered; the whole video (render + MP4 encoding + reading the snapshots): "
              f"{r['video_fps']:.1f} frames/s")
    print(f"Matplotlib fallback 1280x720: {r['mpl_fps']:.2f} frames/s")


# ---------------------------------------------------------------------- 4. a flapping wing
def bench_flapping(repeats):
    """The wing model's flapping case (scenes/validation/flap_free_wake.yaml, AR 4, 4 x 8
    panels a semispan, a free wake rolled up every step, 121 steps): its loop's wall time in
    this process, where the kernels are compiled already (sections 1-3 compiled most of
    them; the first of the repeats compiles the rest), so the compile time is the first
    run's excess over the best of the rest."""
    from taichi_flap import api

    flap = ROOT / "scenes" / "validation" / "flap_free_wake.yaml"
    times = [api.run(flap).summary["wall_time_s"] for _ in range(repeats + 1)]
    return {"first": times[0], "best": min(times[1:]), "median": statistics.median(times[1:]),
            "compile": times[0] - min(times[1:])}


def print_flapping(r):
    rule("4. The wing model's flapping case (scenes/validation/flap_free_wake.yaml, 121 steps)")
    print(f"run, compiled: {r['best']:.3f} s (best), {r['median']:.3f} s (median); the first "
          f"run {r['first']:.3f} s, so about {r['compile']:.2f} s of it compiling")


# ---------------------------------------------------------------------- main
def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="small sizes, about 20 s")
    ap.add_argument("--gpu", action="store_true",
                    help="run on the GPU (CUDA); compare with a CPU run")
    args = ap.parse_args(argv)
    if args.quick:
        n = m = 2048
        repeats, np_repeats, sym_check = 3, 1, 128
        rows, n_timed = 200, 3
    else:
        n = m = 4096
        repeats, np_repeats, sym_check = 5, 2, 256
        rows, n_timed = 400, 10

    t_start = time.perf_counter()
    print(f"taichi_flap benchmark ({'--quick' if args.quick else 'full'})")
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, {platform.system()} "
          f"{platform.release()}; Python {platform.python_version()}, NumPy {np.__version__}, "
          f"Taichi {'.'.join(map(str, ti.__version__))}, backend {runtime.backend()}, float64")

    bs = bench_biot_savart(n, m, repeats, np_repeats, sym_check)
    steps = [bench_step(True, rows, n_timed), bench_step(False, rows, n_timed)]
    print_steps(steps)
    pics = bench_pictures(10 if args.quick else 20)
    print_pictures(pics)
    flap = bench_flapping(2 if args.quick else 4)
    print_flapping(flap)

    fr, pr = steps
    rule("Summary")
    lines = [
        (f"Biot-Savart (a) sym=0, {bs['n']} x {bs['m']}",
         f"{fmt_rate(bs['r_a'])} evals/s (target >= {TARGET:.1e} on 2 cores: "
         f"{bs['r_a'] / TARGET:.2f} of it)"),
        ("Biot-Savart (a') sym=1",
         f"{fmt_rate(bs['r_s'])} evals/s ({bs['r_s'] / bs['r_a']:.2f} x (a))"),
        ("NumPy reference",
         f"{fmt_rate(bs['r_np'])} evals/s; (a) / NumPy = {bs['r_a'] / bs['r_np']:.1f}"),
        ("layout (b) 1-D fields / (a)", f"{bs['r_b'] / bs['r_a']:.3f}"),
        ("layout (c) (n, 3) ndarrays / (a)", f"{bs['r_c'] / bs['r_a']:.3f}"),
        ("max rel. diff (a) vs NumPy",
         f"{bs['diff_a'][0]:.2e} pointwise, {bs['diff_a'][1]:.2e} normwise "
         f"(sym=1: {bs['diff_s'][0]:.2e})"),
        (f"AR 8 free wake, {rows} rows",
         f"{fr['step']:.4f} s/step (evaluate {fr['eval']:.4f}, advance {fr['adv']:.4f})"),
        (f"AR 8 roll-up sum, {rows} rows",
         f"mixed precision {fr['precision']['mixed']:.4f} s, double "
         f"{fr['precision']['double']:.4f} s; error {fr['precision']['error']:.1e}"),
        (f"AR 8 prescribed wake, {rows} rows",
         f"{pr['step']:.4f} s/step (evaluate {pr['eval']:.4f}, advance {pr['adv']:.4f})"),
        ("Fig. 6 field (paper's density)",
         f"{pics['t_field']:.3f} s for {pics['points']} points (figure {pics['t_fig']:.2f} s)"),
        ("GGUI render 1280x720",
         pics.get("ggui") or f"{pics['ggui_fps']:.1f} frames/s (video with encoding "
                             f"{pics['video_fps']:.1f}); Matplotlib {pics['mpl_fps']:.2f}"),
        ("flapping wing, 121 steps",
         f"{flap['best']:.3f} s compiled (first run {flap['first']:.3f} s)"),
        ("total wall time", f"{time.perf_counter() - t_start:.1f} s"),
    ]
    for label, text in lines:
        print(f"{label + ':':<36} {text}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
