"""Benchmark of the Barnes-Hut treecode (kernels/treecode.py) against the direct Biot-Savart
sum (kernels/biot_savart.py): where it wins, by how much, and its error (issue 10).

Run from the repository root:

    python tools/bench_tree.py            # N up to 1e5 segments, a few minutes on 2 cores
    python tools/bench_tree.py --quick    # N up to 2e4

Case: a rolled-up vortex wake (tests/sheets.py's rolled_up_sheet: ring rows behind a
semispan, the outboard part wound round a tip vortex, cores growing with age), N segments,
the targets its own vertices with their cores (about N/2, the roll-up case), symmetric = 1
(the images in y = 0, as the solver runs a half model). Both sums are run once first
(compilation excluded) and the best of some repeats is reported; the tree's time includes
its build (Morton sort, moments) every call, as the solver would rebuild it. "ratio" is
direct / tree from the same run; "err" is max |v_tree - v_direct| / max |v_direct|; "mixed"
the direct sum in mixed precision (the roll-up's default, kernels/biot_savart.py), its
ratio mixed / tree and its error against the double sum. Then the
error and time against theta at 2e4 segments. Timings vary on a shared machine; compare the
ratios. Nothing here passes or fails on a time.
"""
import argparse
import os
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from taichi_flap.core import runtime  # noqa: E402

runtime.ensure()

from taichi_flap.kernels import biot_savart as bs  # noqa: E402
from taichi_flap.kernels import treecode as tc  # noqa: E402
from sheets import rolled_up_sheet  # noqa: E402

from bench import best_of  # noqa: E402  (tools/bench.py's timer)

SCRATCH = np.zeros(bs.SCRATCH_SHAPE)
NS = 50  # strips


def case(n_seg):
    """The sheet with about n_seg segments (NS strips, rows to match)."""
    nr = max(2, round((n_seg - NS) / (2 * NS + 1)))
    return rolled_up_sheet(nr, NS)


def run(n_seg, tree, theta, repeats, sym=1, direct_repeats=None):
    (sa, sb, sg, sc), pts, pc2 = case(n_seg)
    m, n = sg.size, pts.shape[1]
    vd = np.zeros((3, n))
    vt = np.zeros((3, n))
    f_d = lambda: bs.velocity_at_points(pts, pc2, n, sa, sb, sg, sc, m, sym, vd,  # noqa: E731
                                        SCRATCH)
    f_t = lambda: tree.velocity(pts, pc2, n, sa, sb, sg, sc, m, sym, vt, theta)  # noqa: E731
    vm = np.zeros((3, n))
    t32 = bs.mixed_scratch(n, m)
    f_m = lambda: bs.velocity_at_points_mixed(pts, pc2, n, sa, sb, sg, sc, m, sym, vm,  # noqa: E731
                                              SCRATCH, *t32)
    f_d()
    f_t()
    f_m()
    t_d = best_of(f_d, direct_repeats or repeats)
    t_t = best_of(f_t, repeats)
    t_m = best_of(f_m, direct_repeats or repeats)
    scale = np.abs(vd).max()
    err = float(np.abs(vt - vd).max() / scale)
    err_m = float(np.abs(vm - vd).max() / scale)
    c = tree.counts.mean(axis=0)
    return m, n, t_d, t_t, err, c, t_m, err_m


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="sizes up to 2e4 only")
    args = ap.parse_args()
    sizes = [2000, 5000, 10000, 20000] if args.quick else [2000, 5000, 10000, 20000, 50000,
                                                            100000]
    tree = tc.SegmentTree()
    print(f"treecode: order {tree.order}, leaf {tree.leaf}, theta {tree.theta}, core factor "
          f"{tree.core_factor}; Taichi CPU, {os.cpu_count()} threads, float64; symmetric = 1")
    print()
    hdr = (f"{'N seg':>7} {'targets':>7} {'direct s':>9} {'tree s':>8} {'ratio':>6} "
           f"{'err':>8} {'direct/pt':>9} {'far/pt':>6} {'mixed s':>8} {'ratio':>6} "
           f"{'err':>8}")
    print(hdr)
    print("-" * len(hdr))
    crossover = {"double": None, "mixed": None}
    prev = None
    for n_seg in sizes:
        rep = 3 if n_seg <= 20000 else 1
        m, n, t_d, t_t, err, c, t_m, err_m = run(n_seg, tree, tree.theta, rep)
        for name, t in (("double", t_d), ("mixed", t_m)):
            if crossover[name] is None and t > t_t:
                crossover[name] = (prev, m)
        prev = m
        print(f"{m:>7} {n:>7} {t_d:>9.3f} {t_t:>8.3f} {t_d / t_t:>6.2f} {err:>8.1e} "
              f"{c[0]:>9.0f} {c[1]:>6.0f} {t_m:>8.3f} {t_m / t_t:>6.2f} {err_m:>8.1e}",
              flush=True)
    for name, cross in crossover.items():
        against = f"against the {name} direct sum"
        if cross is None:
            print(f"crossover {against}: the tree did not win at these sizes")
        elif cross[0] is None:
            print(f"crossover {against}: the tree wins from the smallest size on "
                  f"({cross[1]} segments)")
        else:
            print(f"crossover {against}: between {cross[0]} and {cross[1]} segments")
    print()
    print("error and time against theta, 2e4 segments (ratio: direct / tree, same run)")
    hdr = f"{'theta':>6} {'tree s':>8} {'ratio':>6} {'err':>8} {'direct/pt':>9} {'far/pt':>6}"
    print(hdr)
    print("-" * len(hdr))
    for theta in (0.3, 0.5, 0.7):
        m, n, t_d, t_t, err, c, _, _ = run(20000, tree, theta, 3,
                                           direct_repeats=1 if theta > 0.3 else 2)
        print(f"{theta:>6.2f} {t_t:>8.3f} {t_d / t_t:>6.2f} {err:>8.1e} {c[0]:>9.0f} "
              f"{c[1]:>6.0f}", flush=True)


if __name__ == "__main__":
    main()
