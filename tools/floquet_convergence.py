"""The Floquet multipliers of a periodic flight under refinement: the shipped orbit's
dominant multipliers (|mu| > 0.1) at the scene's step and finite-difference step, with the
step dt halved, and with the finite-difference step halved.

    python tools/floquet_convergence.py [scenes/periodic_flight.yaml] [--workers 2]
                                        [-o runs/floquet_convergence.json]

Prints each dominant multiplier of the base case and its relative change under each
refinement (matched to the nearest multiplier of the refined case). Exit status 1 when a
change exceeds 5 % (the acceptance of issue 11), else 0.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

LIMIT = 0.05


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene", nargs="?", default=str(ROOT / "scenes" / "periodic_flight.yaml"))
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--fd-step", type=float, default=1e-3)
    ap.add_argument("-o", "--out", default=str(ROOT / "runs" / "floquet_convergence.json"))
    args = ap.parse_args(argv)
    from taichi_flap import scene
    from taichi_flap.core.output import atomic_write
    from taichi_flap.studies import runner, stability

    base = scene.load(args.scene)
    spp = base.steps_per_period
    cases = {"base": ({}, args.fd_step),
             "dt/2": ({"time": {"steps_per_period": 2 * spp}}, args.fd_step),
             "fd/2": ({}, 0.5 * args.fd_step)}
    ex = runner.executor_for(args.workers)
    res = {}
    for name, (over, fd) in cases.items():
        sc = scene.load(args.scene, over or None)
        res[name] = stability.multipliers_of(sc, ex, fd)
        print(f"{name}: {res[name]['wall_s']:.0f} s", flush=True)
    ex.close()
    mu = {k: np.array([complex(*m["mu"]) for m in v["modes"]]) for k, v in res.items()}
    worst = 0.0
    rows = []
    for m in (complex(*d["mu"]) for d in res["base"]["dominant"]):
        row = {"mu": [m.real, m.imag], "abs": abs(m)}
        for k in ("dt/2", "fd/2"):
            other = mu[k][np.argmin(np.abs(mu[k] - m))]
            rel = abs(other - m) / abs(m)
            row[k] = {"mu": [other.real, other.imag], "relative_change": rel}
            worst = max(worst, rel)
        rows.append(row)
        print(f"mu = {m.real:+.4f}{m.imag:+.4f}j (|mu| {abs(m):.4f}): change "
              f"{100 * row['dt/2']['relative_change']:.2f} % with dt/2, "
              f"{100 * row['fd/2']['relative_change']:.2f} % with the step/2")
    doc = {"scene": args.scene, "dominant": rows, "worst_relative_change": worst,
           "limit": LIMIT, "cases": res}
    atomic_write(args.out, json.dumps(doc, indent=2) + "\n")
    print(f"worst change {100 * worst:.2f} % (limit {100 * LIMIT:.0f} %); wrote {args.out}")
    return 0 if worst <= LIMIT else 1


if __name__ == "__main__":
    sys.exit(main())
