"""The shed line under reversed trailing-edge flow, measured (docs/converge.md, docs/method.md "The free
wake"; tests/test_wake.py asserts the first row at 200 steps a period):

    python tools/shed_reversal.py [STEPS_PER_PERIOD] [SHED_PER_PERIOD ...]

Flies scenes/tumble.yaml (the untrimmed free flight: it pitches up and over, and its trailing
edge moves edge-first through the air in its second period) at STEPS_PER_PERIOD (default 200)
with rows shed SHED_PER_PERIOD times a period (default 20, 40, 100 and every step), and prints
for each: the energy balance's residual over the two periods (of the gross work), the
health's largest condition number of the influence matrix (over its first) and largest jump
of max|Gamma| (over its neighbouring steps'), the thorax pitch after the first and the
second period, and the wall time. kernels/geometry.py keeps the shed line off the wing by
dropping the upstream part of its travel along the last ring's chord; what it drops vanishes
with the shedding interval, so the pitch after the first period converges at first order in
the interval to every-step shedding's. (The second period's pitch, after a somersault,
depends on the last digits of everything and is not a convergence measure.)
"""
from __future__ import annotations

import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main(argv=None) -> int:
    from taichi_flap.butterfly import flight
    from taichi_flap import scene

    argv = sys.argv[1:] if argv is None else argv
    spp = int(argv[0]) if argv else 200
    rates = [int(a) for a in argv[1:]] or [20, 40, 100, spp]
    print(f"scenes/tumble.yaml at {spp} steps a period")
    print("rows/period  energy residual  cond/first  Gamma jump  pitch T (deg)  pitch 2T (deg)"
          "  wall (s)")
    pitch = {}
    for rate in rates:
        sc = scene.load(ROOT / "scenes" / "tumble.yaml",
                        {"time": {"steps_per_period": spp}, "wake": {"shed_per_period": rate}})
        t0 = time.perf_counter()
        run = flight.run(sc)
        wall = time.perf_counter() - t0
        s = run.summary
        if run.error:
            print(f"{rate:11d}  failed: {run.error}")
            continue
        h = s["health"]
        th = [math.degrees(p["th_t"]) for p in s["period_states"]]
        pitch[rate] = th[1]
        print(f"{rate:11d}  {s['energy']['relative_residual']:15.2e}  "
              f"{h['condition']['largest']:10.3f}  {h['circulation_jump']['largest']:10.3f}  "
              f"{th[1]:13.2f}  {th[2]:14.2f}  {wall:8.1f}")
    finest = max(pitch)
    if len(pitch) > 1:
        print(f"pitch after the first period minus that of {finest} rows a period:",
              ", ".join(f"{r}: {pitch[r] - pitch[finest]:+.2f} deg" for r in pitch if r != finest))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
