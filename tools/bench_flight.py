"""Seconds per flapping period of the butterfly at the paper's resolution, and where they go.

Both shipped scenes at their own settings: 1000 steps a period, 10 x 4 panels a wing, a
wake row shed every T/20 and kept for two periods. Each runs its two warm-up periods (the
wake then has its full length) and one recorded period, which is timed on its own:

- tethered (scenes/tethered.yaml): every coordinate is prescribed, so modified Euler's
  corrector evaluation would change nothing and the loop makes one evaluation a step;
- free flight (scenes/free_flight.yaml): the thorax is free, two evaluations a step.

Each is run --repeat times (the machine is noisy; the minimum is the figure least disturbed
by other load, the median the typical one). Then one tethered run is split among the Taichi
launches (the kernels' own work and Taichi's handling of their arguments), the LAPACK
solve, the multibody model and the rest. The target is <= 2 s a period on a 2-core
machine; nothing here passes or fails.

    python tools/bench_flight.py [--quick] [--repeat N]     # --quick: 100 steps a period
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from taichi_flap import runtime  # noqa: E402

runtime.ensure()

from taichi_flap import flight, scene  # noqa: E402


def load(name: str, spp: int, warmup: int = 2):
    return scene.load(ROOT / "scenes" / f"{name}.yaml",
                      {"time": {"steps_per_period": spp, "periods": 1, "warmup_periods": warmup}})


def recorded_period_seconds(sc) -> float:
    """Wall time of the recorded period (after the warm-up) of one run of sc."""
    n_warm = sc.warmup_periods * sc.steps_per_period
    marks = {}

    def progress(done, total):
        if done == n_warm:
            marks["start"] = time.perf_counter()
        marks["end"] = time.perf_counter()

    run = flight.run(sc, progress=progress)
    if run.error:
        raise SystemExit(f"{sc.name}: {run.error}")
    return marks["end"] - marks["start"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    spp = 100 if args.quick else 1000
    for name in ("tethered", "free_flight"):      # compile the kernels
        flight.run(load(name, 20, warmup=0))
    sc = load("tethered", spp)
    print(f"butterfly, {spp} steps a period, {sc.ns} spanwise x {sc.nc} chordwise panels a wing, "
          f"{sc.shed_per_period} sheddings a period, wake {sc.wake_periods} periods; "
          f"seconds per recorded period, {args.repeat} runs each (target <= 2):")
    res = {}
    for name, evals in (("tethered", 1), ("free_flight", 2)):
        ts = [recorded_period_seconds(load(name, spp)) for _ in range(args.repeat)]
        res[name] = ts
        print(f"  {name:12s} min {min(ts):5.2f}  median {statistics.median(ts):5.2f}  "
              f"({evals} evaluation{'s' if evals > 1 else ''} a step)")
    ratio = min(res["free_flight"]) / min(res["tethered"])
    print(f"  free flight / tethered (min): {ratio:.2f}")

    sc = load("tethered", spp)
    shares = breakdown(sc)
    total = shares.pop("total")
    print(f"where a tethered run's {total:.2f} s go ({sc.warmup_periods} + {sc.periods} periods, "
          f"functions timed in place):")
    for k, v in shares.items():
        print(f"  {k:44s} {v:6.2f} s  {100 * v / total:5.1f} %")


def breakdown(sc) -> dict:
    """Seconds of one run of sc in the Taichi launches (kernels and argument handling), the
    LAPACK solve, the multibody model and the rest, by wrapping those functions with timers
    for the run (cProfile would inflate the Python side several times over)."""
    from taichi_flap import aero, multibody
    from taichi_flap.kernels import fused
    spent = {"Taichi launches (kernels + argument handling)": 0.0, "LAPACK solve": 0.0,
             "multibody (taichi_flap/multibody.py)": 0.0}
    targets = [(fused, n, "Taichi launches (kernels + argument handling)")
               for n in ("before_solve", "after_solve", "lattice_velocity")]
    targets += [(aero.np.linalg, "solve", "LAPACK solve")]
    targets += [(multibody, n, "multibody (taichi_flap/multibody.py)")
                for n in ("poses", "dynamics_parts", "point_jacobian", "angular_jacobian",
                          "wrench_to_generalised", "solve_partitioned")]
    saved = [(mod, name, getattr(mod, name)) for mod, name, _ in targets]

    depth = dict.fromkeys(spent, 0)

    def timed(fn, key):
        def wrapper(*a, **k):
            if depth[key]:                     # nested (dynamics_parts -> point_jacobian)
                return fn(*a, **k)
            depth[key] += 1
            t0 = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                spent[key] += time.perf_counter() - t0
                depth[key] -= 1
        return wrapper

    for (mod, name, key), (_, _, fn) in zip(targets, saved):
        setattr(mod, name, timed(fn, key))
    try:
        t0 = time.perf_counter()
        recorded_period_seconds(sc)
        total = time.perf_counter() - t0
    finally:
        for mod, name, fn in saved:
            setattr(mod, name, fn)
    return {**spent, "rest (Python and NumPy)": total - sum(spent.values()), "total": total}

if __name__ == "__main__":
    main()
