"""Seconds per flapping period of the butterfly, the table of docs/performance.md, and where
a period's time goes.

    python tools/bench_flight.py [--quick] [--repeat N] [--baseline DIR] [--write]
                                 [--breakdown] [--ptera PYTHON] [--gpu]

Each row is a shipped scene at a stated resolution: its warm-up periods (the wake then has
its full length) and one recorded period, which is timed alone (the wall time from the
progress call that ends the warm-up to the last one). Every run is a fresh process, so that
no run inherits another's heap, caches or thread pool, with Taichi's offline cache warm (one
unmeasured run of each row first). Rows:

- tethered and free flight at the paper's resolution (1000 steps a period, a wake row every
  T/20, kept two periods, rolled up 200 times a period; scenes/tethered.yaml,
  scenes/free_flight.yaml with those pinned), and each as it ships (tethered T/200 with rows
  every T/50; free flight T/1000, rows every T/100, 100 roll-ups);
- the passive torsion scenes (scenes/tethered_torsion.yaml, free_flight_torsion.yaml) at
  the paper's resolution: the feathering joint is free and strongly coupled, about three
  evaluations a step (the rigid run a `rigid` feedforward computes first is not timed).

Columns: the seconds a recorded period (min and median of --repeat runs), the evaluations of
the lattice a second in the median run (VortexLattice.evaluate calls over the period's
time), and the period in units of the machine's probe: the time of 1e8 Biot-Savart
evaluations of kernels/biot_savart.velocity_at_points (4096 targets x 24414 random short
cored segments, best of five, measured in this process before the rows), so that a row read
on another machine compares once divided by that machine's probe.

--baseline DIR runs every measurement twice, alternating this checkout and the one at DIR
(a `git worktree add DIR REV`; imported as tools/same_loads.py does), and adds the ratios
new / old of the min and of the median: these machines drift by tens of per cent within
minutes, so only ratios measured in one run compare. --write rewrites the table between
the markers of docs/performance.md. --breakdown splits the recorded period of one tethered
and one free-flight run by function (below). --ptera PYTHON (an interpreter that imports
pterasoftware; by default this one, when it does) adds the row of tools/ptera_case.py: the
same flapping wing in both programs, each a fresh process, start-up included.

The breakdown wraps these functions with timers for one run (each line is the time spent in
its functions less that in the other lines' functions they call, so the lines add up to the
period): the Taichi launches of the evaluations (fused.evaluate_small for the butterfly's 40
panels, its solve inside, a launch bound once by kernels/prepared.py, so nearly all of it
is the kernel's own work; before_solve and after_solve for a larger wing), the LAPACK
solves (the multibody model's small ones only, for a small wing), the rest of
VortexLattice.evaluate, the roll-up's launch (fused.lattice_velocity_mixed, or
lattice_velocity in double precision, bound too, or the treecode) and the rest of
engine/wake.rollup, the rest of VortexLattice.advance (shedding, the wake's convection), the
multibody model and the rest (the flight loop, kinematics, recording). Nothing here passes
or fails.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "performance.md"
BEGIN, END = "<!-- bench_flight.py: begin -->", "<!-- bench_flight.py: end -->"
PAPER = {"time": {"steps_per_period": 1000}, "wake": {"shed_per_period": 20,
                                                      "rollups_per_period": 200}}
QUICK = {"time": {"steps_per_period": 100}, "wake": {"shed_per_period": 20,
                                                     "rollups_per_period": 100}}
# (row, scene, overrides: None = as shipped, "paper" = PAPER (QUICK with --quick)); the
# resolution column is read from the scene as it ran
ROWS = [
    ("tethered", "tethered", "paper"),
    ("tethered as shipped", "tethered", None),
    ("free flight", "free_flight", "paper"),
    ("free flight as shipped", "free_flight", None),
    ("tethered torsion", "tethered_torsion", "paper"),
    ("free flight torsion", "free_flight_torsion", "paper"),
]
ONE_PERIOD = {"time": {"periods": 1}}


def overrides(kind, quick: bool) -> dict:
    """A row's scene overrides: one recorded period, at the row's resolution."""
    from copy import deepcopy

    over = deepcopy(ONE_PERIOD)
    if kind == "paper":
        res = QUICK if quick else PAPER
        over["time"].update(res["time"])
        over["wake"] = dict(res["wake"])
    elif quick:
        over["time"]["steps_per_period"] = 100
        over["wake"] = {"rollups_per_period": 100}
    return over


WORKER = """
import json, sys, time
sys.path.insert(0, {tools!r})
code = {code!r}
if code:
    from same_loads import _use_checkout
    from pathlib import Path
    _use_checkout(Path(code))
else:
    sys.path.insert(0, {root!r})
from taichi_flap.core import runtime
runtime.ensure({arch!r}, quiet=True)
from taichi_flap import scene
from taichi_flap.butterfly import flight
from taichi_flap.engine.lattice import VortexLattice as VL
sc = scene.load({path!r}, json.loads({over!r}))
n_warm = sc.warmup_periods * sc.steps_per_period
marks, count = {{}}, [0, 0]
evaluate = VL.evaluate
def counted(self, *a, **k):
    count[0] += 1
    return evaluate(self, *a, **k)
VL.evaluate = counted
def progress(done, total):
    now = time.perf_counter()
    if done == n_warm:
        marks["start"] = now
        count[1] = count[0]
    marks["end"] = now
run = flight.run(sc, progress=progress)
vx = sc.vortex
res = (f"T/{{sc.steps_per_period}}, rows T/{{sc.shed_per_period}}, "
       f"{{sc.steps_per_period // vx.rollup_every}} roll-ups"
       + (f", far wake every {{vx.far_every}} steps" if vx.far_every > 1 else ""))
print(json.dumps({{"period_s": marks["end"] - marks["start"],
                  "evaluations": count[0] - count[1], "error": run.error,
                  "resolution": res}}))
"""


def measure_once(scene_name: str, over: dict, code: str | None, arch: str) -> dict:
    """One run of a row in a fresh process: {period_s, evaluations, error, resolution}."""
    src = WORKER.format(tools=str(ROOT / "tools"), code=code, root=str(ROOT), arch=arch,
                        path=str(ROOT / "scenes" / f"{scene_name}.yaml"),
                        over=json.dumps(over))
    out = subprocess.run([sys.executable, "-c", src], capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"{scene_name} ({code or 'this checkout'}) failed:\n"
                         f"{out.stderr[-2000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def probe_seconds() -> float:
    """Seconds for 1e8 Biot-Savart evaluations (4096 targets x 24414 random short cored
    segments, as tools/bench.py's section 1 makes them), best of five."""
    import numpy as np
    from taichi_flap.kernels.biot_savart import SCRATCH_SHAPE, velocity_at_points

    n, m = 4096, 24414
    rng = np.random.default_rng(12345)
    pts = rng.uniform(-1.0, 1.0, (3, n))
    seg_a = rng.uniform(-1.0, 1.0, (3, m))
    seg_b = seg_a + 0.05 * rng.uniform(-1.0, 1.0, (3, m))
    seg_g = rng.normal(size=m)
    seg_c2 = rng.uniform(0.002, 0.02, m) ** 2
    pt_c2 = np.zeros(n)
    out, scratch = np.zeros((3, n)), np.zeros(SCRATCH_SHAPE)
    run = lambda: velocity_at_points(pts, pt_c2, n, seg_a, seg_b, seg_g, seg_c2, m, 0, out,  # noqa: E731
                                     scratch)
    run()
    best = float("inf")
    for _ in range(5):
        t0 = time.perf_counter()
        run()
        best = min(best, time.perf_counter() - t0)
    return best * 1e8 / (n * m)


def machine() -> str:
    """The date, CPU, cores, backend, versions and commit of this run."""
    import numpy as np
    import taichi as ti
    import taichi_flap
    from taichi_flap.core import runtime

    cpu = platform.processor() or "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT,
                                capture_output=True, text=True).stdout.strip() or "?"
    except OSError:
        commit = "?"
    threads = runtime.threads()
    return (f"{time.strftime('%Y-%m-%d')}, {cpu}, {os.cpu_count()} cores, "
            f"{runtime.backend()} backend" + (f" with {threads} threads" if threads else "")
            + f"; Python {platform.python_version()}, NumPy {np.__version__}, Taichi "
            f"{'.'.join(map(str, ti.__version__))}; taichi_flap {taichi_flap.__version__} at "
            f"commit {commit}")


def ptera_python(arg: str | None) -> str | None:
    """The interpreter of the PteraSoftware row: --ptera's, or this one when it imports
    pterasoftware; None: no such row."""
    if arg:
        return arg
    import importlib.util

    return sys.executable if importlib.util.find_spec("pterasoftware") else None


def fmt_ratio(new: float, old: float) -> str:
    return f"{new / old:.2f}" if old > 0 else "-"


def commit_of(checkout: str) -> str:
    """The short commit of a checkout ("?" when git cannot say)."""
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=checkout,
                              capture_output=True, text=True).stdout.strip() or "?"
    except OSError:
        return "?"


def table(where: str, probe: float, rows: list, baseline: str | None, ptera,
          command: str) -> str:
    """The markdown table (with the markers) of measured rows; baseline: the other
    checkout's commit, or None."""
    head = ["row", "resolution", "s a period, min / median", "evaluations a second",
            "period in probes"]
    if baseline:
        head += ["new / old, min", "new / old, median"]
    lines = [BEGIN, "",
             f"Measured by `{command}` on {where}"
             + (f", every run alternated with one of commit {baseline} (new / old)"
                if baseline else "")
             + f". The probe: {probe:.3f} s for 1e8 Biot-Savart evaluations on this machine "
             f"({1e8 / probe:.3g} a second).", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [r["row"], r["resolution"], f"{r['min']:.3f} / {r['median']:.3f}",
                 f"{r['evals_per_s']:.0f}", f"{r['median'] / probe:.2f}"]
        if baseline:
            cells += [fmt_ratio(r["min"], r["old_min"]), fmt_ratio(r["median"], r["old_median"])]
        lines.append("| " + " | ".join(cells) + " |")
    if ptera:
        lines += ["", ptera]
    lines += ["", END]
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="100 steps a period")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--baseline", metavar="DIR", help="a checkout to alternate with")
    ap.add_argument("--write", action="store_true", help="rewrite docs/performance.md's table")
    ap.add_argument("--breakdown", action="store_true", help="where a period's time goes")
    ap.add_argument("--ptera", metavar="PYTHON", help="an interpreter with pterasoftware")
    ap.add_argument("--rows", help="comma-separated row numbers (from 1) to run")
    ap.add_argument("--gpu", action="store_true", help="run on the GPU (CUDA)")
    args = ap.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    from taichi_flap.core import runtime

    arch = "gpu" if args.gpu else "cpu"
    runtime.ensure(arch, quiet=True)
    baseline = str(Path(args.baseline).resolve()) if args.baseline else None
    rows = ROWS if not args.rows else [ROWS[int(i) - 1] for i in args.rows.split(",")]
    probe = probe_seconds()
    where = machine()
    print(f"{where}\nprobe: {probe:.3f} s for 1e8 Biot-Savart evaluations", flush=True)
    codes = [None] + ([baseline] if baseline else [])
    for _, name, kind in rows:              # fill the offline cache of each version
        for code in codes:
            measure_once(name, overrides(kind, True), code, arch)
    measured = []
    for row, name, kind in rows:
        over = overrides(kind, args.quick)
        runs = {code: [] for code in codes}
        for _ in range(args.repeat):
            for code in codes:
                r = measure_once(name, over, code, arch)
                if r["error"]:
                    raise SystemExit(f"{row}: {r['error']}")
                runs[code].append(r)
        new = [r["period_s"] for r in runs[None]]
        med = sorted(runs[None], key=lambda r: r["period_s"])[len(new) // 2]
        m = {"row": row, "resolution": med["resolution"],
             "min": min(new), "median": statistics.median(new),
             "evals_per_s": med["evaluations"] / med["period_s"]}
        line = (f"  {row:24s} min {m['min']:6.3f}  median {m['median']:6.3f} s a period, "
                f"{m['evals_per_s']:6.0f} evaluations/s, {m['median'] / probe:5.2f} probes")
        if baseline:
            old = [r["period_s"] for r in runs[baseline]]
            m.update(old_min=min(old), old_median=statistics.median(old))
            line += (f"; old min {m['old_min']:6.3f} median {m['old_median']:6.3f}, new / old "
                     f"{fmt_ratio(m['min'], m['old_min'])} / "
                     f"{fmt_ratio(m['median'], m['old_median'])}")
        print(line, flush=True)
        measured.append(m)
    ptera = None
    py = ptera_python(args.ptera)
    if py:
        import ptera_case

        ptera = ptera_case.compare(py, repeat=args.repeat)
        print(ptera, flush=True)
    command = "python tools/bench_flight.py " + " ".join(
        a for a in (argv if argv is not None else sys.argv[1:]))
    text = table(where, probe, measured, commit_of(baseline) if baseline else None, ptera,
                 command.strip())
    print(text)
    if args.write:
        doc = DOC.read_text()
        if BEGIN not in doc or END not in doc:
            print(f"error: {DOC} has no {BEGIN} ... {END} markers", file=sys.stderr)
            return 2
        from taichi_flap.core.output import atomic_write

        head, rest = doc.split(BEGIN, 1)
        atomic_write(DOC, head + text + rest.split(END, 1)[1])
    if args.breakdown:
        from taichi_flap import scene

        for name in ("tethered", "free_flight"):
            sc = scene.load(ROOT / "scenes" / f"{name}.yaml", overrides("paper", args.quick))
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
    return 0


def recorded_period_seconds(sc, at_start=None) -> float:
    """Wall time of the recorded period (after the warm-up) of one run of sc in this
    process; at_start() is called when it begins."""
    from taichi_flap.butterfly import flight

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
    return marks["end"] - marks["start"]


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
    import numpy as np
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
    sys.exit(main())
