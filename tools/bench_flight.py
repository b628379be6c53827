"""Seconds per flapping period of the butterfly at the paper's resolution, and where they go.

The tethered scene (scenes/tethered.yaml): 1000 steps a period, modified Euler (two
evaluations a step), 10 x 4 panels per wing, a wake row shed every T/20 and kept for two
periods. It runs the warm-up periods (the wake then has its full length) and times one more
period, first plainly, then under cProfile to split the time among Taichi kernels (the
kernels' own work), Taichi's argument handling around each launch, the multibody model and
the rest. The target is <= 2 s a period on a 2-core machine; nothing here passes or fails.

    python tools/bench_flight.py [--quick]      # --quick: 100 steps a period
"""
from __future__ import annotations

import argparse
import cProfile
import pstats
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from taichi_flap import runtime  # noqa: E402

runtime.ensure()

from taichi_flap import flight, scene  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    spp = 100 if args.quick else 1000
    over = {"time": {"steps_per_period": spp, "periods": 1, "warmup_periods": 2}}
    sc = scene.load(ROOT / "scenes" / "tethered.yaml", over)
    flight.run(scene.load(ROOT / "scenes" / "tethered.yaml",
                          {"time": {"steps_per_period": 20, "periods": 1, "warmup_periods": 0}}))
    t0 = time.perf_counter()
    run = flight.run(sc)
    wall = time.perf_counter() - t0
    per_period = wall / (sc.warmup_periods + sc.periods)
    prof = cProfile.Profile()
    sc1 = scene.load(ROOT / "scenes" / "tethered.yaml",
                     {"time": {"steps_per_period": spp, "periods": 1, "warmup_periods": 0}})
    prof.enable()
    flight.run(sc1)
    prof.disable()
    st = pstats.Stats(prof)
    total = st.total_tt
    groups = {"Taichi kernels (launch_kernel)": 0.0, "Taichi argument handling": 0.0,
              "multibody": 0.0, "NumPy / rest": 0.0}
    for (file, _, fn), (_, _, tt, _, _) in st.stats.items():
        if fn.endswith("launch_kernel}") or "taichi_python.launch_kernel" in fn:
            groups["Taichi kernels (launch_kernel)"] += tt
        elif "taichi" in file and "taichi_flap" not in file:
            groups["Taichi argument handling"] += tt
        elif file.endswith("multibody.py"):
            groups["multibody"] += tt
        else:
            groups["NumPy / rest"] += tt
    print(f"tethered butterfly, {spp} steps a period, {sc.nc} x {sc.ns} panels per wing, "
          f"{sc.shed_per_period} sheddings a period, wake {sc.wake_periods} periods")
    print(f"seconds per flapping period: {per_period:.2f} (target <= 2 on 2 cores; "
          f"{wall:.1f} s for {sc.warmup_periods + sc.periods} periods)")
    print(f"profile of one period (under cProfile, {total:.2f} s):")
    for k, v in groups.items():
        print(f"  {k:34s} {v:6.2f} s  {100 * v / total:5.1f} %")
    print(f"mean L = {run.summary['mean_L']:.3e} N (a check that the run is the real one)")


if __name__ == "__main__":
    main()
