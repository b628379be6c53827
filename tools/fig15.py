"""Fig. 15, measured: the periodic flight with rigid wings and with passive torsion wings
(the same desired joints), flown for 10 periods each, and how long each stays on the orbit.

    python tools/fig15.py [--rigid scenes/periodic_flight.yaml]
                          [--torsion scenes/periodic_flight_torsion.yaml]
                          [--periods 10] [-o runs/fig15] [--workers 2]

Departure (taichi_flap/butterfly/departure.py; docs/butterfly.md, "Periodic flight"): the
first time the thorax pitch differs from the orbit's by more than 30 deg, or its height from
the orbit's by more than one wing length (y_tip, the wing's tip from the body axis), where
the orbit is the rigid flight's first recorded period repeated. The periods flown before
departure are t_departure / T (all of them when the flight never departs).

Writes OUTDIR/rigid/ and OUTDIR/torsion/ (each run's outputs), OUTDIR/fig15.png (the x-z
path, the pitch, the pitch acceleration and the feathering angle, like Fig. 15 (a)-(d)),
OUTDIR/fig15_window.png (the pitch acceleration over 0.5-0.75 s, Fig. 15 (d)'s window) and
OUTDIR/fig15.json; prints the table.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

PAPER = {"rigid": "departs after about 4 periods",
         "torsion": "flies about 4 periods more than the rigid wing"}


def _fly(path: str, periods: int, folder: str, threads: int):
    from taichi_flap import api
    from taichi_flap.studies.runner import set_threads

    set_threads(threads)

    res = api.run(path, {"time": {"periods": periods}}, outdir=folder, quiet=True, overwrite=True)
    return res.columns, res.table, res.error, res.summary["wall_time_s"]


def _arrays(cols, table):
    """A run's (t, z, pitch), each (rows,): s, m, rad."""
    idx = {c: i for i, c in enumerate(cols)}
    return table[:, idx["t"]], table[:, idx["z"]], table[:, idx["th_t"]]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rigid", default=str(ROOT / "scenes" / "periodic_flight.yaml"))
    ap.add_argument("--torsion", default=str(ROOT / "scenes" / "periodic_flight_torsion.yaml"))
    ap.add_argument("--periods", type=int, default=10)
    ap.add_argument("-o", "--out", default=str(ROOT / "runs" / "fig15"))
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args(argv)
    from taichi_flap.viz import plots
    from taichi_flap import scene
    from taichi_flap.butterfly import departure
    from taichi_flap.core.output import atomic_write
    from taichi_flap.studies import runner

    out = Path(args.out)
    sc = scene.load(args.rigid)
    T = sc.period
    y_tip = departure.height_limit(sc)
    cases = {"rigid": args.rigid, "torsion": args.torsion}
    ex = runner.ProcessPool(args.workers)
    futs = {ex.submit(_fly, p, args.periods, str(out / k), ex.threads): k
            for k, p in cases.items()}
    runs = {}
    for f in ex.as_completed(list(futs)):
        runs[futs[f]] = f.result()
    ex.close()
    ref = departure.orbit(*_arrays(*runs["rigid"][:2]), T)
    doc = {"periods_flown": args.periods, "period_s": T,
           "departure": {"pitch_deg": math.degrees(departure.PITCH_LIMIT), "height_m": y_tip},
           "paper": PAPER}
    print(f"{'model':<9} {'periods on the orbit':>21} {'departs by':>11} {'wall s':>8}  paper")
    for k in ("rigid", "torsion"):
        cols, table, err, wall = runs[k]
        d = departure.departure(*_arrays(cols, table), T, y_tip, ref)
        d["error"], d["wall_s"] = err, wall
        doc[k] = d
        by = d.get("by", "-") if d["departed"] else "never"
        print(f"{k:<9} {d['periods_on_orbit']:>21.2f} {by:>11} {wall:>8.0f}  {PAPER[k]}")
        print("  largest pitch deviation from the orbit in each period, deg: "
              + ", ".join(f"{x:.2f}" for x in d["max_dpitch_deg_per_period"]))
    labels = [("rigid wing", *runs["rigid"][:2]), ("passive torsion", *runs["torsion"][:2])]
    plots.write_comparison(out / "fig15.png", labels)
    _window(out / "fig15_window.png", labels)
    atomic_write(out / "fig15.json", json.dumps(doc, indent=2, default=float) + "\n")
    print(f"wrote {out}/fig15.png, fig15_window.png, fig15.json")
    return 0


def _window(path, runs, lo: float = 0.5, hi: float = 0.75):
    from taichi_flap.viz.plots import plt, save_png

    fig, ax = plt.subplots(figsize=(7.0, 3.2))
    for label, cols, tb in runs:
        idx = {c: i for i, c in enumerate(cols)}
        t = tb[:, idx["t"]]
        if t.size < 3:
            continue
        acc = np.gradient(tb[:, idx["th_t_d"]], t)
        sel = (t >= lo) & (t <= hi)
        ax.plot(t[sel], acc[sel], lw=1.0, label=label)
    ax.set_xlabel("t, s")
    ax.set_ylabel(r"$\ddot\theta_t$, rad/s$^2$")
    ax.set_title("pitch acceleration over 0.5-0.75 s (Fig. 15 (d))")
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_png(fig, path)


if __name__ == "__main__":
    sys.exit(main())
