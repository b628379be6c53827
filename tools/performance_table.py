"""The current performance table of docs/performance.md, measured and written in place.

    python tools/performance_table.py            # measure, print, rewrite the table
    python tools/performance_table.py --print    # measure and print only

Each row runs a shipped scene as it ships (or as a named override shortens it) through
``taichi_flap.run`` in this process, after one short run that compiles the kernels, and
reports its wall time: seconds per flapping period for the butterfly (its warm-up periods
counted: the wake is built there), the whole run for the wing model's cases. Beside each
time is the same time in units of this machine's reference: the seconds that
``kernels/biot_savart.velocity_at_points`` takes for 1e8 segment evaluations here (4096
targets x 24414 segments, measured in the same run, best of five), so that a row read on
another machine compares once divided by that machine's reference. The machine, the
versions and the commit are written above the table. Nothing here passes or fails.

The table sits between the markers ``<!-- performance_table.py: begin -->`` and
``<!-- performance_table.py: end -->`` of docs/performance.md; the rest of that file is
prose and stays as it is.
"""
from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import taichi_flap  # noqa: E402
from taichi_flap.core import runtime  # noqa: E402

DOC = ROOT / "docs" / "performance.md"
BEGIN, END = "<!-- performance_table.py: begin -->", "<!-- performance_table.py: end -->"
# (what, scene file, overrides, per period)
ROWS = [
    ("tethered, T/200, rows every T/50 (as shipped)", "scenes/tethered.yaml", None, True),
    ("tethered torsion, T/200, rows every T/50 (as shipped)", "scenes/tethered_torsion.yaml",
     None, True),
    ("tethered at the paper's resolution, T/1000, rows every T/20", "scenes/tethered.yaml",
     {"time": {"steps_per_period": 1000}, "wake": {"shed_per_period": 20}}, True),
    ("free flight, T/1000, rows every T/100 (as shipped, 1 recorded period)",
     "scenes/free_flight.yaml", {"time": {"periods": 1}}, True),
    ("periodic flight, T/1000, rows every T/20 (as shipped, 1 recorded period)",
     "scenes/periodic_flight.yaml", {"time": {"periods": 1}}, True),
    ("wing model: flapping plate, free wake (scenes/validation/flap_free_wake.yaml)",
     "scenes/validation/flap_free_wake.yaml", None, False),
    ("wing model: AR 8 impulsive start, free wake (scenes/validation/impulsive_ar8.yaml)",
     "scenes/validation/impulsive_ar8.yaml", None, False),
]


def reference_seconds() -> float:
    """Seconds for 1e8 Biot-Savart evaluations (4096 targets x 24414 segments, random short
    cored segments as tools/bench.py's section 1 makes them), best of five."""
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
    cpu = platform.processor() or "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import taichi as ti

    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT,
                                capture_output=True, text=True).stdout.strip() or "?"
    except OSError:
        commit = "?"
    return (f"{time.strftime('%Y-%m-%d')}, {cpu}, {os.cpu_count()} cores, "
            f"{runtime.backend()} backend with {runtime.threads()} threads; Python "
            f"{platform.python_version()}, NumPy {np.__version__}, Taichi "
            f"{'.'.join(map(str, ti.__version__))}; taichi_flap {taichi_flap.__version__} at "
            f"commit {commit}")


def measure() -> tuple[str, float, list]:
    runtime.ensure("cpu", quiet=True)
    # compile the kernels the rows share, so that no row pays for them
    taichi_flap.run(ROOT / "scenes/tethered.yaml",
                    {"time": {"steps_per_period": 40, "periods": 1, "warmup_periods": 1},
                     "wake": {"shed_per_period": 20}})
    ref = reference_seconds()
    rows = []
    for what, path, over, per_period in ROWS:
        t0 = time.perf_counter()
        res = taichi_flap.run(ROOT / path, over)
        wall = time.perf_counter() - t0
        s = res.summary
        if per_period:
            periods = s["settings"]["periods"] + s["settings"]["warmup_periods"]
            seconds, unit = wall / periods, "s a period"
        else:
            seconds, unit = wall, "s the run"
        rows.append((what, seconds, unit, seconds / ref, res.error))
        print(f"  {what}: {seconds:.3f} {unit} ({seconds / ref:.1f} references)", flush=True)
    return machine(), ref, rows


def table(where: str, ref: float, rows: list) -> str:
    lines = [BEGIN, "",
             f"Measured by `python tools/performance_table.py` on {where}. The reference: "
             f"{ref:.3f} s for 1e8 Biot-Savart evaluations on this machine "
             f"({1e8 / ref:.3g} a second).", "",
             "| run | time | in references |", "|---|---|---|"]
    for what, seconds, unit, refs, error in rows:
        note = f" (stopped: {error})" if error else ""
        lines.append(f"| {what} | {seconds:.3f} {unit}{note} | {refs:.1f} |")
    lines += ["", END]
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--print", action="store_true", help="print only; leave the doc as it is")
    args = ap.parse_args(argv)
    where, ref, rows = measure()
    text = table(where, ref, rows)
    print(text)
    if not args.print:
        doc = DOC.read_text()
        if BEGIN not in doc or END not in doc:
            print(f"error: {DOC} has no {BEGIN} ... {END} markers", file=sys.stderr)
            return 2
        head, rest = doc.split(BEGIN, 1)
        from taichi_flap.core.output import atomic_write

        atomic_write(DOC, head + text + rest.split(END, 1)[1])
    return 0


if __name__ == "__main__":
    sys.exit(main())
