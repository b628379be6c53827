"""Where the free flight's sensitivity to its initial state comes from (issue 27, item 1):
the growth of a tiny perturbation of the release, period by period, under each numerical
parameter of the wake, and the precision of the roll-up's sum over a long flight.

    python tools/wake_sensitivity.py                    # every study below, about 10 min
    python tools/wake_sensitivity.py --only base core   # some of them
    python tools/wake_sensitivity.py --periods 8 --workers 2

The orbit is scenes/periodic_flight.yaml (released from its own wake: it warms up on
thorax.warmup_path). Every flight here sums the roll-up in double precision with the direct
sum (no mixed precision, no treecode), unless a study varies that. A pair of flights shares
the warm-up to the bit; the second is released with its pitch raised by eps rad (default
1e-9), the first at the orbit's state, and both fly --periods periods. At the end of each
period the tool prints |d pitch| / eps, the amplification so far, and the growth factor of
that period; the "body" column is the 4-state body-block map's leading |mu| to compare
with (studies/stability.py: 1.36 at the shipped resolution). A study varies one thing:

- amplitude: eps from 1e-12 to 1e-3 rad (the linear range: the amplification is the same);
- core: the wake's core radius at shedding, 0.025, 0.05 (shipped) and 0.1 mean chords;
- growth: Squire's core growth (shipped) against a fixed core;
- rollup: the roll-up evaluated 100, 200 (shipped: every fifth step, extrapolated in
  between) and 1000 times a period (every step: no extrapolation);
- far: the far wake at the wing summed every step against the shipped multi-rate sums;
- shed: rows shed 20 (shipped) and 40 times a period;
- length: the wake kept 1, 1.5, 2 (shipped) and 3 periods;
- step: T/2000 steps against the shipped T/1000;
- delta: Squire's eddy-viscosity factor delta 10 against the shipped 1 (cores grow faster).

``precision`` flies the orbit itself in the shipped mixed precision and in double for
--long periods (default 10) and prints the pitch difference at each period's end and the
first period after which it exceeds 0.1 deg.
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "scenes" / "periodic_flight.yaml"
DOUBLE = {"wake": {"rollup_precision": "double", "method": "direct"}}
STUDIES = {
    "base": [("shipped settings, double", {})],
    "core": [(f"core {f} c", {"wake": {"core_radius": f * 0.0262}}) for f in (0.025, 0.1)],
    "growth": [("fixed core (no Squire growth)", {"wake": {"core_growth": "none"}})],
    "rollup": [(f"{n} roll-ups a period", {"wake": {"rollups_per_period": n}})
               for n in (100, 1000)],
    "far": [("whole wake summed every step", {"wake": {"far_sums_per_period": 1000}})],
    "shed": [("40 rows a period", {"wake": {"shed_per_period": 40}})],
    "length": [(f"wake {p} periods", {"wake": {"periods": p}}) for p in (1, 1.5, 3)],
    "step": [("T/2000 steps", {"time": {"steps_per_period": 2000}})],
    "delta": [("Squire's delta 10 (cores grow 10 times faster)", {"wake": {"squire_delta": 10.0}})],
}
AMPLITUDES = (1e-12, 1e-9, 1e-6, 1e-3)


def fly(job) -> dict:
    """A worker's flight: (overrides, pitch offset at the release in rad, periods, threads)
    -> the state (th_t, xd, zd, th_t_d) at the end of every period, the wall time."""
    overrides, eps, periods, threads = job
    from taichi_flap.studies import runner

    runner.set_threads(threads)
    from taichi_flap import scene
    from taichi_flap.butterfly import flight
    from taichi_flap.core import runtime

    sc = scene.load(SCENE, scene.merge(overrides, {"time": {"periods": periods}}))
    runtime.ensure(sc.arch, quiet=True)
    if eps:
        th = (sc.thorax[0], sc.thorax[1], sc.thorax[2] + eps)
        sc = dataclasses.replace(sc, thorax=th)
    t0 = time.perf_counter()
    res = flight.run(sc)
    cols = {c: i for i, c in enumerate(res.columns)}
    m = sc.steps_per_period
    ends = [res.table[k * m] for k in range(1, periods + 1) if k * m < res.table.shape[0]]
    return {"states": [[float(r[cols[c]]) for c in ("th_t", "xd", "zd", "th_t_d")]
                       for r in ends],
            "error": res.error, "wall_s": time.perf_counter() - t0}


def report(name: str, eps: float, ref: dict, per: dict) -> list[float]:
    d = [abs(p[0] - r[0]) for p, r in zip(per["states"], ref["states"])]
    amp = [x / eps for x in d]
    growth = [amp[0]] + [amp[k] / amp[k - 1] if amp[k - 1] > 0 else math.nan
                         for k in range(1, len(amp))]
    print(f"{name} (eps {eps:g} rad{'; ' + per['error'] if per['error'] else ''})")
    print("  period      " + "".join(f"{k + 1:>10d}" for k in range(len(amp))))
    print("  |dpitch|/eps" + "".join(f"{a:10.3g}" for a in amp))
    print("  growth      " + "".join(f"{g:10.3g}" for g in growth))
    return amp


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", nargs="+", choices=list(STUDIES) + ["amplitude", "precision"])
    ap.add_argument("--periods", type=int, default=6)
    ap.add_argument("--long", type=int, default=10, help="periods of the precision study")
    ap.add_argument("--eps", type=float, default=1e-9)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    from taichi_flap.scene import merge
    from taichi_flap.studies import runner

    chosen = args.only or list(STUDIES) + ["amplitude", "precision"]
    ex = runner.executor_for(args.workers)
    threads = getattr(ex, "threads", None)
    jobs = {}
    for study in chosen:
        if study in STUDIES:
            for name, over in STUDIES[study]:
                over = merge(DOUBLE, over)
                jobs[(study, name, 0.0)] = (over, 0.0, args.periods, threads)
                jobs[(study, name, args.eps)] = (over, args.eps, args.periods, threads)
        elif study == "amplitude":
            jobs[("amplitude", "reference", 0.0)] = (DOUBLE, 0.0, args.periods, threads)
            for eps in AMPLITUDES:
                jobs[("amplitude", "reference", eps)] = (DOUBLE, eps, args.periods, threads)
        else:
            jobs[("precision", "double", 0.0)] = (DOUBLE, 0.0, args.long, threads)
            jobs[("precision", "mixed", 0.0)] = ({}, 0.0, args.long, threads)
    t0 = time.perf_counter()
    futures = {ex.submit(fly, job): key for key, job in jobs.items()}
    out = {}
    for fut in ex.as_completed(list(futures)):
        out[futures[fut]] = fut.result()
    ex.close()
    print(f"{len(jobs)} flights in {time.perf_counter() - t0:.0f} s "
          f"({args.workers} workers, {threads or 'all'} threads each)\n")
    for study in chosen:
        if study in STUDIES:
            for name, _ in STUDIES[study]:
                report(f"[{study}] {name}", args.eps, out[(study, name, 0.0)],
                       out[(study, name, args.eps)])
        elif study == "amplitude":
            for eps in AMPLITUDES:
                report(f"[amplitude] eps {eps:g}", eps, out[("amplitude", "reference", 0.0)],
                       out[("amplitude", "reference", eps)])
        else:
            a, b = out[("precision", "double", 0.0)], out[("precision", "mixed", 0.0)]
            d = [math.degrees(abs(p[0] - q[0])) for p, q in zip(a["states"], b["states"])]
            first = next((k + 1 for k, x in enumerate(d) if x > 0.1), None)
            print("[precision] mixed against double, |d pitch| deg at each period's end:")
            print("  " + " ".join(f"{x:.3g}" for x in d))
            print(f"  first past 0.1 deg: {'period ' + str(first) if first else 'none'} "
                  f"of {len(d)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
