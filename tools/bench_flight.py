"""Seconds per flapping period of the butterfly at the paper's resolution, and where they go.

Both shipped scenes at the paper's settings (not their own, which issue 25 measured:
T/200 and rows every T/50 tethered, T/1000 and rows every T/100 in free flight): 1000 steps
a period, 10 x 4 panels a wing, a wake row shed every T/20 and kept for two periods, the wake rolled up (the whole lattice's
velocity at every wake vertex and at the trailing edge) wake.rollups_per_period times a
period (the butterfly's default: 200, every fifth step; extrapolated in between), the
scenes' cores and load model (the header prints them). Each runs its two warm-up periods
(the wake then has its full length) and one recorded period, which is timed on its own:

- tethered (scenes/tethered.yaml): every coordinate is prescribed, so modified Euler's
  corrector evaluation would change nothing and the loop makes one evaluation a step;
- free flight (scenes/free_flight.yaml): the thorax is free, two evaluations a step;
- the passive torsion scenes (scenes/tethered_torsion.yaml, free_flight_torsion.yaml): the
  feathering joint is free and strongly coupled, about three evaluations a step; their
  ratio to the rigid scene is printed (the rigid run a `rigid` feedforward computes first is
  not timed).

Each is run --repeat times (the machine is noisy; the minimum is the figure least disturbed
by other load, the median the typical one). Then the recorded period of one run of each
scene is split, by wrapping the functions below with timers for that run (each line is the
time spent in its functions less that in the other lines' functions they call, so the
lines add up to the period): the Taichi launches of the evaluations (fused.evaluate_small
for the butterfly's 40 panels, its solve inside, a launch bound once by kernels/prepared.py,
so nearly all of it is the kernel's own work; before_solve and after_solve for a larger
wing, plain calls with Taichi's handling of their arguments), the LAPACK solves
(the multibody model's small ones only, for a small wing), the rest of VortexLattice.evaluate, the roll-up's launch
(fused.lattice_velocity_mixed, or lattice_velocity in double precision, bound too, or the
treecode) and the rest of engine/wake.rollup, the rest of
VortexLattice.advance (shedding, the wake's convection), the multibody model and the rest
(the flight loop, kinematics, recording). The targets (issue 10, on the project's quiet
2-core reference machine) are <= 0.3 s a period tethered and <= 0.6 s in free flight;
nothing here passes or fails.

    python tools/bench_flight.py [--quick] [--repeat N] [--gpu]   # --quick: 100 steps a period
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from taichi_flap.core import runtime  # noqa: E402

runtime.ensure("gpu" if "--gpu" in sys.argv[1:] else "cpu")   # --gpu: see tools/bench.py

import numpy as np  # noqa: E402

from taichi_flap import scene  # noqa: E402
from taichi_flap.butterfly import flight  # noqa: E402


def load(name: str, spp: int, warmup: int = 2):
    return scene.load(ROOT / "scenes" / f"{name}.yaml",
                      {"time": {"steps_per_period": spp, "periods": 1, "warmup_periods": warmup},
                       "wake": {"shed_per_period": 20, "rollups_per_period": min(200, spp)}})


def recorded_period_seconds(sc, at_start=None) -> float:
    """Wall time of the recorded period (after the warm-up) of one run of sc; at_start() is
    called when it begins."""
    n_warm = sc.warmup_periods * sc.steps_per_period
    marks = {}

    def progress(done, total):
        if done == n_warm:
            if at_start is not None:
                at_start()
            marks["start"] = time.perf_counter()
        marks["end"] = time.perf_counter()

    run = flight.run(sc, progress=progress)
    if run.error:
        raise SystemExit(f"{sc.name}: {run.error}")
    recorded_period_seconds.last = run
    return marks["end"] - marks["start"]


def describe(sc) -> str:
    """The numerical settings that set the cost: resolution, shedding, roll-up, cores, loads."""
    spp = sc.steps_per_period
    vx = getattr(sc, "vortex", None)
    text = (f"{spp} steps a period, {sc.ns} spanwise x {sc.nc} chordwise panels a wing, "
            f"{sc.shed_per_period} sheddings a period, wake {sc.wake_periods} periods")
    if vx is None:                       # a version without the vortex model
        return text + f", roll-up at each shedding, core {sc.core_radius:.3g} m"
    chord = sc.planform.mean_chord
    every = "every step" if vx.rollup_every == 1 else f"every {vx.rollup_every} steps"
    return (text + f", {spp // vx.rollup_every} roll-ups a period ({every}), "
            f"shed core {sc.core_radius / chord:.3g} mean chords "
            f"({vx.growth} growth), bound core {vx.bound_core:.2g} m, {vx.loads} loads")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--gpu", action="store_true", help="run on the GPU (CUDA)")
    args = ap.parse_args()
    spp = 100 if args.quick else 1000
    for name in ("tethered", "free_flight"):      # compile the kernels
        flight.run(load(name, 20, warmup=0))
    sc = load("tethered", spp)
    print(f"butterfly on {runtime.backend()} ({runtime.threads() or 'GPU'} threads), "
          f"{describe(sc)};")
    print(f"seconds per recorded period, {args.repeat} runs each (targets: tethered <= 0.3, "
          f"free flight <= 0.6 on the reference machine):")
    res = {}
    for name, evals in (("tethered", 1), ("free_flight", 2)):
        ts = [recorded_period_seconds(load(name, spp)) for _ in range(args.repeat)]
        res[name] = ts
        print(f"  {name:12s} min {min(ts):5.2f}  median {statistics.median(ts):5.2f}  "
              f"({evals} evaluation{'s' if evals > 1 else ''} a step; runs: "
              f"{', '.join(f'{t:.2f}' for t in ts)})")
    ratio = min(res["free_flight"]) / min(res["tethered"])
    print(f"  free flight / tethered (min): {ratio:.2f}")
    for name, rigid in (("tethered_torsion", "tethered"), ("free_flight_torsion", "free_flight")):
        ts = [recorded_period_seconds(load(name, spp)) for _ in range(args.repeat)]
        it = recorded_period_seconds.last.summary.get("coupling_iterations", {})
        print(f"  {name:20s} min {min(ts):5.2f}  median {statistics.median(ts):5.2f}  "
              f"({it.get('mean', 0):.2f} evaluations a step, strongly coupled); "
              f"/ {rigid} (min): {min(ts) / min(res[rigid]):.2f}")

    for name in ("tethered", "free_flight"):
        sc = load(name, spp)
        shares, calls = breakdown(sc)
        total = shares.pop("total")
        print(f"where the recorded period of a {name} run goes ({total:.2f} s, "
              f"{sc.steps_per_period} steps; functions timed in place):")
        for k, v in shares.items():
            n = calls.get(k)
            per = f"{n:6d} calls, {1e3 * v / n:7.3f} ms a call" if n else ""
            print(f"  {k:56s} {v:6.2f} s  {100 * v / total:5.1f} %  {per}")
        rollup = sum(v for k, v in shares.items() if k.startswith("roll-up"))
        print(f"  {'(the roll-up in all: its two lines)':56s} {rollup:6.2f} s  "
              f"{100 * rollup / total:5.1f} %")


EVAL_LAUNCHES = "Taichi launches of the evaluations (evaluate_small or before/after_solve)"
LAPACK = "LAPACK solves (np.linalg.solve)"
EVAL_REST = "VortexLattice.evaluate, the rest (Python, NumPy)"
ROLLUP_LAUNCH = "roll-up launch (fused.lattice_velocity(_mixed) or the treecode)"
ROLLUP_REST = "roll-up, the rest of engine/wake.rollup (NumPy)"
ADVANCE_REST = "VortexLattice.advance, the rest (shedding, convection)"
MULTIBODY = "multibody (taichi_flap/butterfly/multibody.py)"
REST = "rest (flight loop, kinematics, recording)"


def breakdown(sc) -> tuple[dict, dict]:
    """Seconds of the recorded period of one run of sc in each line of the module docstring,
    by wrapping those functions with timers for the run (cProfile would inflate the Python
    side several times over), and the number of calls of each line's functions. A line gets
    the time of its functions less that of the other lines' functions called from them
    (VortexLattice.evaluate less its launches and solve, and so on), so that the lines add up
    to the period. Functions a version of the package lacks are skipped."""
    from taichi_flap.butterfly import multibody
    from taichi_flap.engine import wake
    from taichi_flap.engine.lattice import VortexLattice as VL
    from taichi_flap.kernels import fused
    targets = [(fused, n, EVAL_LAUNCHES)
               for n in ("evaluate_small", "before_solve", "after_solve")]
    targets += [(np.linalg, "solve", LAPACK)]   # multibody's 3 x 3 (free flight) too
    targets += [(VL, "evaluate", EVAL_REST)]
    targets += [(fused, n, ROLLUP_LAUNCH) for n in ("lattice_velocity", "lattice_velocity_mixed")]
    from taichi_flap.kernels import treecode
    targets += [(treecode.SegmentTree, "velocity", ROLLUP_LAUNCH)]
    targets += [(wake, "rollup", ROLLUP_REST)]
    targets += [(VL, "advance", ADVANCE_REST)]
    targets += [(multibody, n, MULTIBODY)
                for n in ("poses", "dynamics_parts", "point_jacobian", "angular_jacobian",
                          "wrench_to_generalised", "solve_partitioned")]
    try:                    # the bound launches (kernels/prepared.py), by their kernel
        from taichi_flap.kernels import prepared
    except ImportError:     # a version before them
        pass
    else:                   # (a bound kernel must stay unwrapped)
        bound = ("evaluate_small", "lattice_velocity", "lattice_velocity_mixed")
        rollups = [getattr(fused, n) for n in bound[1:] if hasattr(fused, n)]
        targets = [t for t in targets if not (t[0] is fused and t[1] in bound)]
        targets += [(prepared.Prepared, "__call__",
                     lambda self, *a, **k: ROLLUP_LAUNCH
                     if self._kernel in rollups else EVAL_LAUNCHES)]
    targets = [t for t in targets if hasattr(t[0], t[1])]
    saved = [(mod, name, getattr(mod, name)) for mod, name, _ in targets]
    keys = [EVAL_LAUNCHES, LAPACK, EVAL_REST, ROLLUP_LAUNCH, ROLLUP_REST, ADVANCE_REST,
            MULTIBODY]
    spent = dict.fromkeys(keys, 0.0)
    calls = dict.fromkeys(keys, 0)
    depth = dict.fromkeys(keys, 0)
    stack = []          # per active wrapper: the time spent in the wrappers it called

    def timed(fn, line):
        def wrapper(*a, **k):
            key = line(*a, **k) if callable(line) else line
            if depth[key]:          # nested in the same line (dynamics_parts -> point_jacobian)
                return fn(*a, **k)
            depth[key] += 1
            stack.append(0.0)
            t0 = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                elapsed = time.perf_counter() - t0
                spent[key] += elapsed - stack.pop()
                calls[key] += 1
                depth[key] -= 1
                if stack:
                    stack[-1] += elapsed
        return wrapper

    at_start = {}

    def start():            # the warm-up's share is left out
        at_start.update(spent=dict(spent), calls=dict(calls))

    for (mod, name, key), (_, _, fn) in zip(targets, saved):
        setattr(mod, name, timed(fn, key))
    try:
        total = recorded_period_seconds(sc, at_start=start)
    finally:
        for mod, name, fn in saved:
            setattr(mod, name, fn)
    spent = {k: v - at_start["spent"][k] for k, v in spent.items()}
    calls = {k: v - at_start["calls"][k] for k, v in calls.items()}
    return {**spent, REST: total - sum(spent.values()), "total": total}, calls


if __name__ == "__main__":
    main()
