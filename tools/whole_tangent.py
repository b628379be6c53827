"""The whole flight's response to a body perturbation, carried along the flight (issue 27,
item 2): how it depends on the difference step, the wake's length, its core and the shedding
rate, and whether the orbit is a fixed point of the whole state's period map.

    python tools/whole_tangent.py [--periods 4] [--only NAME,...] [--workers 2]
                                  [-o runs/whole_tangent]
    python tools/whole_tangent.py --newton [--coarse]

Each variant is scenes/periodic_flight.yaml (or its torsion wing,
scenes/periodic_flight_torsion.yaml) with a few keys set (VARIANTS below), flown in double
precision with the direct sum. studies/full_state.tangent_along carries the body's
four unit departures at the section (just after the first recorded step) along the flight:
Phi_n, the body's departure after n periods (in the body's scales: rad, c / T, 1 / T; with
torsion also the twist and its rate), its dominant eigenvalue's modulus and that to the power 1 / n (the growth a period). A variant
that changes the wake (its length, core, shedding) flies a different flight from the same
release, not a periodic one: the question is whether the body's response keeps its size.

--newton measures the whole map's fixed-point residual P(s0) - s0 at the section (body,
lines and circulations, the stored velocities) and takes one Newton step on it, (J - I) d =
-(P(s0) - s0) by GMRES with finite-difference products (one flight each): how many products
the solve takes, and the residual at s0 + d. --coarse: 100 steps a period.

Writes OUTDIR/whole_tangent.csv (one row per variant and period; a run replaces the variants
it runs and keeps the others) and prints the table. A variant whose flight fails keeps the
periods before it.
"""
from __future__ import annotations

import argparse
import csv
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
SCENE = str(ROOT / "scenes" / "periodic_flight.yaml")
TORSION = str(ROOT / "scenes" / "periodic_flight_torsion.yaml")
K_PAPER, CHORD = 6.0e-4, 0.0262          # N m/rad (section 5); the mean chord, m


def _torsion(factor: float, zeta: float) -> dict:
    return {"torsion": {"stiffness": factor * K_PAPER, "damping_ratio": zeta}}


# name: (what changes, scene, overrides, the tangent's difference step in the primary norm)
VARIANTS = {
    "shipped": ("the shipped scene", SCENE, {}, 1e-4),
    "step_1e-3": ("difference step 1e-3", SCENE, {}, 1e-3),
    "step_1e-5": ("difference step 1e-5", SCENE, {}, 1e-5),
    "step_1e-6": ("difference step 1e-6", SCENE, {}, 1e-6),
    "wake_1": ("wake kept 1 period (shipped 2)", SCENE, {"wake": {"periods": 1}}, 1e-4),
    "wake_3": ("wake kept 3 periods", SCENE,
               {"wake": {"periods": 3}, "time": {"warmup_periods": 3}}, 1e-4),
    "core_0.1": ("wake core 0.1 c (shipped 0.05 c)", SCENE,
                 {"wake": {"core_radius": 0.1 * CHORD}}, 1e-4),
    "shed_40": ("40 rows shed a period (shipped 20)", SCENE,
                {"wake": {"shed_per_period": 40}}, 1e-4),
    # three points of the stability map (tools/stability_map.py), its body block beside
    "torsion_K": ("torsion K, zeta 0.7 (map: 0.66)", TORSION, _torsion(1.0, 0.7), 1e-4),
    "torsion_4K": ("torsion 4 K, zeta 0.7 (map: 1.24)", TORSION, _torsion(4.0, 0.7), 1e-4),
    "torsion_K/4": ("torsion K / 4, zeta 0.1 (map: -3.47)", TORSION, _torsion(0.25, 0.1),
                    1e-4),
}


def tangent_rows(name, ex, periods: int) -> list[dict]:
    from taichi_flap.studies import full_state as fs

    what, path, over, h = VARIANTS[name]
    t = fs.tangent_along(path, ex, over or None, periods, h)
    if t["error"] is not None:
        print(f"{name}: stopped in {t['error'][:200]}", flush=True)
    rows = []
    for p in t["periods"]:
        lam = abs(complex(*p["eigenvalues"][0]))
        phi = np.array(p["body_response"])
        rows.append({"variant": name, "change": what, "period": p["period"],
                     "dominant_abs": lam, "growth_per_period": p["growth_per_period"][0],
                     "norm": float(np.linalg.norm(phi, 2)), "wall_s": t["wall_s"]})
    return rows


def newton(ex, coarse: bool) -> int:
    from scipy.sparse.linalg import LinearOperator, gmres

    from taichi_flap.studies import full_state as fs

    over = {"time": {"steps_per_period": 100}} if coarse else None
    sc, template, lay, s0 = fs.orbit_section(SCENE, over)
    mask = fs.primary(lay)
    threads = getattr(ex, "threads", None)

    def P(v):
        return fs.period_map((SCENE, over, v, template, lay, threads))

    def parts(r) -> str:
        return (f"body {np.linalg.norm(r[:lay.n_body]):.3g}, lines and circulations "
                f"{np.linalg.norm(r[mask][lay.n_body:]):.3g}, stored velocities "
                f"{np.linalg.norm(r[~mask]):.3g}")

    t0 = time.perf_counter()
    p0 = P(s0)
    r = p0 - s0
    print(f"P(s0) - s0 in the state's scales: {parts(r)}")
    h, products = 1e-6, [0]

    def jv(v):
        products[0] += 1
        n = np.linalg.norm(v[mask])
        return n * (P(s0 + h * v / n) - p0) / h - v if n > 0 else np.zeros_like(v)

    history = []
    d, _ = gmres(LinearOperator((lay.size, lay.size), matvec=jv, dtype=float), -r,
                 restart=200, maxiter=1, rtol=1e-3, callback=history.append,
                 callback_type="pr_norm")
    print(f"GMRES: {products[0]} products, relative residual {history[-1]:.2g}; the step "
          f"d: {parts(d)}")
    try:
        print(f"P(s0 + d) - (s0 + d): {parts(P(s0 + d) - (s0 + d))}")
    except RuntimeError as exc:
        print(f"P(s0 + d): the flight failed: {str(exc)[:200]}")
    print(f"({time.perf_counter() - t0:.0f} s)")
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--periods", type=int, default=4)
    ap.add_argument("--only", default="", help="variants, comma-separated (default: all)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--newton", action="store_true", help="the fixed-point residual and one "
                    "Newton step, instead of the variants")
    ap.add_argument("--coarse", action="store_true", help="--newton: 100 steps a period")
    ap.add_argument("-o", "--out", default=str(ROOT / "runs" / "whole_tangent"))
    args = ap.parse_args(argv)
    from taichi_flap.core.output import write_csv
    from taichi_flap.studies import runner

    if args.newton:
        return newton(runner.InProcess(), args.coarse)
    names = [n for n in args.only.split(",") if n] or list(VARIANTS)
    unknown = [n for n in names if n not in VARIANTS]
    if unknown:
        print(f"error: --only: unknown variants {unknown}; expected some of {list(VARIANTS)}",
              file=sys.stderr)
        return 2
    ex = runner.executor_for(args.workers)
    out = Path(args.out)
    # the variants run before and not now are kept: a run replaces the variants it runs
    rows = []
    if (out / "whole_tangent.csv").exists():
        with open(out / "whole_tangent.csv", newline="") as f:
            rows = [r for r in csv.DictReader(f)
                    if r["variant"] in VARIANTS and r["variant"] not in names]
        for r in rows:
            for k in ("period",):
                r[k] = int(r[k])
            for k in ("dominant_abs", "growth_per_period", "norm", "wall_s"):
                r[k] = float(r[k])
    try:
        for name in names:
            got = tangent_rows(name, ex, args.periods)
            rows += got
            print(f"{name:10s} " + "  ".join(f"{r['dominant_abs']:.4g} ({r['growth_per_period']:.3f})"
                                             for r in got) +
                  (f"   {got[0]['wall_s']:.0f} s" if got else ""), flush=True)
    finally:
        ex.close()
    out.mkdir(parents=True, exist_ok=True)
    rows.sort(key=lambda r: (list(VARIANTS).index(r["variant"]), r["period"]))
    names = [n for n in VARIANTS if any(r["variant"] == n for r in rows)]
    write_csv(out / "whole_tangent.csv", rows, ["variant", "change", "period", "dominant_abs",
                                                "growth_per_period", "norm", "wall_s"])
    periods = max(r["period"] for r in rows)
    print("| variant | " + " | ".join(f"n = {n}" for n in range(1, periods + 1)) + " |")
    print("|---|" + "---|" * periods)
    for name in names:
        got = [r for r in rows if r["variant"] == name]
        print(f"| {VARIANTS[name][0]} | " + " | ".join(
            f"{r['dominant_abs']:.3g} ({r['growth_per_period']:.2f})" for r in got) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
