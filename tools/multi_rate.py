"""How far the multi-rate wake sum (taichi_flap/engine/lattice.py) moves a butterfly run, and its time.

Runs a shipped scene (two warm-up periods, one recorded, its own resolution) with the whole
wake summed at the wing every step (wake.far_sums_per_period = steps_per_period), then
with each (far_sums_per_period, near_periods) asked, and prints, for each, the seconds of
the whole run (the first includes compiling) and the largest change of each load column
(or, in free flight, of the thorax's state) over the recorded period as a fraction of its
largest magnitude, and the change of L's, D's and M's means as a fraction of their mean
magnitude. Free flight is run for one recorded period: over its second the somersault
amplifies any change, rounding included, to order one (docs/periodic.md).

    python tools/multi_rate.py [SCENE] [FAR:NEAR ...]    # default: tethered 200:0.4 200:0.1
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from taichi_flap import scene  # noqa: E402
from taichi_flap.butterfly import flight

COLUMNS = ("L", "D", "M", "x", "z", "th_t", "xd", "zd", "th_t_d", "th", "tau_th")


def run(name: str, far: int, near: float):
    sc = scene.load(ROOT / "scenes" / f"{name}.yaml",
                    {"time": {"periods": 1}, "wake": {"far_sums_per_period": far,
                                                      "near_periods": near}})
    t0 = time.perf_counter()
    r = flight.run(sc)
    if r.error is not None:
        raise SystemExit(f"{name} at {far}:{near}: {r.error}")
    return sc, r, time.perf_counter() - t0


def main(argv):
    name = argv[0] if argv and ":" not in argv[0] else "tethered"
    cases = [tuple(a.split(":")) for a in argv if ":" in a] or [("200", "0.4"), ("200", "0.1")]
    spp = scene.load(ROOT / "scenes" / f"{name}.yaml").steps_per_period
    sc, ref, secs = run(name, spp, 0.4)
    cols = list(ref.columns)
    print(f"{name}: {sc.steps_per_period} steps a period, whole wake every step: {secs:.1f} s")
    for far, near in cases:
        _, r, secs = run(name, int(far), float(near))
        d = np.abs(r.table - ref.table).max(axis=0) / (np.abs(ref.table).max(axis=0) + 1e-300)
        text = " ".join(f"{c} {d[cols.index(c)]:.1e}" for c in COLUMNS if c in cols)
        means = []
        for c in ("L", "D", "M"):
            if c in cols:
                new, old = r.table[:, cols.index(c)], ref.table[:, cols.index(c)]
                means.append(f"{c} {abs(new.mean() - old.mean()) / np.abs(old).mean():.1e}")
        means = " ".join(means)
        print(f"  {far} sums a period, near {near} T: {secs:.1f} s; max change / max: {text}"
              + (f"; mean change / mean: {means}" if means else ""))


if __name__ == "__main__":
    main(sys.argv[1:])
