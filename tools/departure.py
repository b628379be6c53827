"""The finite-amplitude departure of issue 27, item 3: ensembles of perturbed flights from the
periodic orbit, rigid wing against passive torsion wing, and the distribution of the periods
each flies before it departs.

    python tools/departure.py [--amplitudes 0.01,0.1,0.3,1] [--periods 12] [--workers 2]
                              [-o runs/departure]

Each wing's scene (scenes/periodic_flight.yaml, scenes/periodic_flight_torsion.yaml) warms up
once, on the orbit's path, to the release (studies/stability.release_of); from there the
unperturbed flight and flights released with the pitch moved by +-A (A in --amplitudes, deg:
from about the orbit's own residual, 0.009 deg, up to a degree) resume and fly --periods
periods. A flight departs when its pitch differs from the unperturbed flight's by more than
30 deg, or its height by more than one wing length (y_tip, 0.049 m): the rule of
taichi_flap/butterfly/departure.py (docs/periodic.md), here against the same wing's unperturbed flight, so that what is measured
is the perturbation's growth and not the two integrators' difference (the torsion wing's
strong coupling against the rigid wing's modified Euler). Also given: the periods until the
pitch difference first exceeds 3 and 10 deg.

Writes OUTDIR/departure.csv (one row per flight) and OUTDIR/departure.json, and prints, per
wing and amplitude, the periods to 3, 10 deg and to departure ("> N": not within --periods).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from taichi_flap.butterfly.departure import PITCH_LIMIT, height_limit  # noqa: E402

SCENES = {"rigid": ROOT / "scenes" / "periodic_flight.yaml",
          "torsion": ROOT / "scenes" / "periodic_flight_torsion.yaml"}
LEVELS_DEG = (3.0, 10.0)


def _numbers(text: str) -> list[float]:
    return [float(x) for x in text.split(",") if x.strip()]


def fly(job):
    """A worker: the flight released at map state s from the release checkpoint, ``periods``
    periods, stopped once it departs from ``ref`` ((rows, 2): pitch, z of the unperturbed
    flight; None: fly them all). Returns (t, pitch, z) of the rows flown, each (rows,)."""
    sc, template, s, periods, ref, limit_z, threads = job
    from taichi_flap.butterfly import records
    from taichi_flap.studies import stability

    cols = {c: i for i, c in enumerate(records.columns(sc))}

    def monitor(rows, table, partial, state):
        if ref is None or rows > len(ref):
            return False
        row = table[rows - 1]
        return bool(abs(row[cols["th_t"]] - ref[rows - 1, 0]) > PITCH_LIMIT
                    or abs(row[cols["z"]] - ref[rows - 1, 1]) > limit_z)

    res = stability.resumed_flight(sc, template, s, periods, monitor, threads)
    tab = res.table
    return tab[:, cols["t"]], tab[:, cols["th_t"]], tab[:, cols["z"]]


def first_time(t, dev, limit, T) -> float | None:
    """The first time (in periods) that dev exceeds limit; None if never."""
    k = np.nonzero(dev > limit)[0]
    return float(t[k[0]] / T) if k.size else None


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--amplitudes", type=_numbers, default=[0.01, 0.1, 0.3, 1.0],
                    help="pitch perturbations at the release, deg (each flown + and -)")
    ap.add_argument("--periods", type=int, default=12)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--wings", default="rigid,torsion")
    ap.add_argument("-o", "--out", default=str(ROOT / "runs" / "departure"))
    args = ap.parse_args(argv)
    from taichi_flap import scene
    from taichi_flap.core.output import atomic_write, write_csv
    from taichi_flap.studies import runner, stability

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    ex = runner.executor_for(args.workers)
    threads = getattr(ex, "threads", None)
    rows, doc = [], {"amplitudes_deg": args.amplitudes, "periods": args.periods,
                     "departure": {"pitch_deg": math.degrees(PITCH_LIMIT)}, "wings": {}}
    for wing in args.wings.split(","):
        t0 = time.perf_counter()
        sc, template, s0 = stability.release_of(scene.load(SCENES[wing]), ex)
        T = sc.period
        y_tip = height_limit(sc)
        t, p_ref, z_ref = ex.submit(fly, (sc, template, s0, args.periods, None, y_tip,
                                          threads)).result()
        ref = np.stack([p_ref, z_ref], axis=1)
        jobs = {}
        for a in args.amplitudes:
            for sign in (1.0, -1.0):
                s = s0.copy()
                s[0] += sign * math.radians(a)
                jobs[ex.submit(fly, (sc, template, s, args.periods, ref, y_tip, threads))] = \
                    sign * a
        got = {}
        for fut in ex.as_completed(list(jobs)):
            got[jobs[fut]] = fut.result()
        per = []
        for a in sorted(got, key=lambda v: (abs(v), -v)):
            tt, p, z = got[a]
            n = len(tt)
            dp = np.abs(p - p_ref[:n])
            dz = np.abs(z - z_ref[:n])
            gone = first_time(tt, np.maximum(dp / PITCH_LIMIT, dz / y_tip), 1.0, T)
            row = {"wing": wing, "pitch_perturbation_deg": a,
                   "periods_to_3deg": first_time(tt, dp, math.radians(LEVELS_DEG[0]), T),
                   "periods_to_10deg": first_time(tt, dp, math.radians(LEVELS_DEG[1]), T),
                   "periods_to_departure": gone,
                   "departed_by": None if gone is None else (
                       "pitch" if np.any(dp > PITCH_LIMIT) else "height"),
                   "largest_pitch_deviation_deg": float(np.degrees(dp.max())),
                   "periods_flown": float(tt[-1] / T)}
            rows.append(row)
            per.append(row)
            fmt = lambda v: f"{v:6.2f}" if v is not None else f"> {args.periods:3d}"
            print(f"{wing:8s} {a:+7.3f} deg: 3 deg after {fmt(row['periods_to_3deg'])}, "
                  f"10 deg after {fmt(row['periods_to_10deg'])}, departs after "
                  f"{fmt(gone)} periods", flush=True)
        doc["wings"][wing] = {"scene": str(SCENES[wing]), "y_tip_m": y_tip, "flights": per,
                              "wall_s": round(time.perf_counter() - t0, 1)}
        print(f"{wing}: {doc['wings'][wing]['wall_s']:.0f} s", flush=True)
    ex.close()
    write_csv(out / "departure.csv", rows)
    atomic_write(out / "departure.json", json.dumps(doc, indent=2) + "\n")
    print(f"wrote {out / 'departure.csv'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
