"""The stability map of issue 27, item 6: the dominant Floquet multiplier of the periodic
flight with the passive torsion wing over its torsional stiffness K (a factor of the
measured 6.0e-4 N m/rad) and damping ratio zeta, with the wing's in-air natural frequency
against the flapping frequency.

    python tools/stability_map.py [--k-factors 0.25,0.5,1,2,4] [--zetas 0.1,0.35,0.7,1.1,1.5]
                                  [--workers 2] [-o runs/stability_map]

Every point is scenes/periodic_flight_torsion.yaml with torsion.stiffness and
torsion.damping_ratio set: the rigid orbit's joints, warm-up and rigid feedforward (the
rigid wing's feathering torque, computed once: it does not depend on K or zeta), so that
undisturbed every point flies the same orbit, the rigid one, with zero twist. Its map is the
body block (studies/stability.py: pitch, xd, zd, pitch rate, twist and twist rate, central
differences of one period from the orbit's wake, the warm-up flown once per point). The
rigid wing's body block is the reference (`floquet scenes/periodic_flight.yaml`).

Writes OUTDIR/stability_map.csv (one row per point: K, K / K_paper, zeta, the in-air
natural frequency and damping ratio, f_n,air / f, and the four largest multipliers) and
OUTDIR/stability_map.png (|mu| over log2(K / K_paper) and zeta, the |mu| = 1 contour, the
rigid wing's |mu| on the colour bar and f_n,air / f on a top axis) and OUTDIR/rigid.json (the
rigid wing's block); prints the table. --plot-only redraws the figure from the CSV.
"""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import csv
import io
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
RIGID = ROOT / "scenes" / "periodic_flight.yaml"
TORSION = ROOT / "scenes" / "periodic_flight_torsion.yaml"
MODES = 4


def _numbers(text: str) -> list[float]:
    return [float(x) for x in text.split(",") if x.strip()]


def point(sc0, table, factor: float, zeta: float):
    """The torsion scene at K = factor K_paper and zeta (loaded, so that the damper G_D =
    2 zeta sqrt(K I) follows), with the shared feedforward table."""
    import dataclasses

    from taichi_flap import scene

    sc = scene.load(TORSION, {"torsion": {"stiffness": factor * sc0.torsion.stiffness,
                                          "damping_ratio": zeta}})
    return dataclasses.replace(sc, torsion=dataclasses.replace(
        sc.torsion, ff_table=table, ff_source="computed"))


def figure(path: Path, rows: list[dict], factors, zetas, rigid_abs: float, flap_hz: float,
           k_paper: float, zeta_paper: float) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    A = np.array([[next(r["mu1_abs"] for r in rows if r["K_factor"] == f and r["zeta"] == z)
                   for f in factors] for z in zetas])
    x = np.log2(np.asarray(factors))
    if len(zetas) == 1:
        return _line(path, rows, factors, zetas[0], rigid_abs, flap_hz, k_paper)
    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    # a log scale centred on |mu| = 1: growth and decay by the same factor look alike
    span = max(abs(math.log(A.min())), abs(math.log(A.max())), abs(math.log(rigid_abs)))
    pc = ax.pcolormesh(x, zetas, A, shading="nearest", cmap="coolwarm",
                       norm=LogNorm(vmin=math.exp(-span), vmax=math.exp(span)))
    if A.min() < 1.0 < A.max():
        cs = ax.contour(x, zetas, A, levels=[1.0], colors="k", linewidths=1.5)
        ax.clabel(cs, fmt="|mu| = 1", fontsize=8)
    for i, z in enumerate(zetas):
        for j, f in enumerate(factors):
            ax.annotate(f"{A[i, j]:.2f}", (x[j], z), xytext=(0, -11), textcoords="offset points",
                        ha="center", va="center", fontsize=8)
    ax.plot([0.0], [zeta_paper], "k*", ms=11, label="the paper's K and zeta")
    ax.set_xlabel("log2(K / K_paper), K_paper = %.1e N m/rad" % k_paper)
    ax.set_ylabel("damping ratio zeta (in vacuum)")
    cb = fig.colorbar(pc, ax=ax)
    cb.set_label("dominant |mu| (body block)")
    cb.ax.axhline(rigid_abs, color="k", lw=2)
    cb.ax.text(1.1, rigid_abs, " rigid", transform=cb.ax.get_yaxis_transform(), va="center",
               fontsize=8)
    # the in-air natural frequency over the flapping frequency, on a top axis: it scales as
    # sqrt(K)
    ratio = {r["K_factor"]: r["fn_air_over_f"] for r in rows}
    top = ax.secondary_xaxis("top")
    top.set_xticks(x)
    top.set_xticklabels([f"{ratio[f]:.2f}" for f in factors])
    top.set_xlabel(f"f_n,air / f (f = {flap_hz:.2f} Hz)")
    ax.legend(loc="lower right", fontsize=8)
    _save(fig, path)


def _save(fig, path: Path) -> None:
    """The figure as a PNG at path, written atomically, and closed."""
    import matplotlib.pyplot as plt

    from taichi_flap.core.output import atomic_write

    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    atomic_write(path, buf.getvalue())


def _line(path: Path, rows: list[dict], factors, zeta: float, rigid_abs: float,
          flap_hz: float, k_paper: float) -> None:
    """One damping ratio: the dominant multiplier (signed when it is real) against
    f_n,air / f, the grid's K values on a top axis."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    by = {r["K_factor"]: r for r in rows if r["zeta"] == zeta}
    ratio = np.array([by[f]["fn_air_over_f"] for f in factors])
    mu = np.array([by[f]["mu1_re"] if by[f]["mu1_im"] == 0.0 else by[f]["mu1_abs"]
                   for f in factors])
    fig, ax = plt.subplots(figsize=(7.0, 4.2))
    ax.plot(ratio, mu, "o-", color="C3", label="dominant mu (signed when real, else |mu|)")
    for v, lab in ((1.0, "|mu| = 1"), (-1.0, None)):
        ax.axhline(v, color="k", lw=0.8, ls="--", label=lab)
    ax.axhline(rigid_abs, color="0.5", lw=1.0, label=f"rigid wing, |mu| = {rigid_abs:.3f}")
    for h in np.arange(np.ceil(ratio.min() * 2) / 2, ratio.max(), 0.5):
        ax.axvline(h, color="0.85", lw=0.8, zorder=0)
    ax.set_xlabel(f"f_n,air / f (f = {flap_hz:.2f} Hz)")
    ax.set_ylabel("dominant multiplier (body block)")
    top = ax.secondary_xaxis("top")
    top.set_xticks(ratio)
    top.set_xticklabels([f"{f:g}" for f in factors], fontsize=8)
    top.set_xlabel(f"K / K_paper (K_paper = {k_paper:.1e} N m/rad), zeta = {zeta:g}")
    ax.legend(loc="lower right", fontsize=8)
    _save(fig, path)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--k-factors", type=_numbers, default=[0.25, 0.5, 1.0, 2.0, 4.0])
    ap.add_argument("--zetas", type=_numbers, default=[0.1, 0.35, 0.7, 1.1, 1.5])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("-o", "--out", default=str(ROOT / "runs" / "stability_map"))
    ap.add_argument("--plot-only", action="store_true",
                    help="redraw OUTDIR/stability_map.png from its CSV (no flights)")
    args = ap.parse_args(argv)
    from taichi_flap import scene
    from taichi_flap.core.output import atomic_write, write_csv
    from taichi_flap.studies import runner, stability
    from taichi_flap.studies.period_map import feedforward_table

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    sc0 = scene.load(TORSION)
    if args.plot_only:
        with open(out / "stability_map.csv") as fh:
            rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(fh)]
        rigid_abs = float(json.loads((out / "rigid.json").read_text())["modes"][0]["abs"])
        figure(out / "stability_map.png", rows, sorted({r["K_factor"] for r in rows}),
               sorted({r["zeta"] for r in rows}), rigid_abs, 1.0 / sc0.period,
               sc0.torsion.stiffness, sc0.torsion.damping_ratio)
        return 0
    t0 = time.perf_counter()
    ex = runner.Metered(runner.executor_for(args.workers))
    rigid = stability.multipliers_of(scene.load(RIGID), ex)
    rigid_abs = rigid["modes"][0]["abs"]
    atomic_write(out / "rigid.json", json.dumps(rigid, indent=2) + "\n")
    mus = ", ".join(f"{m['abs']:.4f}" for m in rigid["modes"])
    print(f"rigid wing: |mu| {mus} ({rigid['wall_s']:.0f} s)", flush=True)
    table = ex.submit(feedforward_table, (sc0, getattr(ex, "threads", None))).result()
    grid = [(f, z) for z in args.zetas for f in args.k_factors]
    rows = []
    print(" K/K_paper  zeta   f_n,air/f  zeta_air   |mu| (4 largest)                 wall s")
    # the points at once, each in a thread of this process that submits its flights to the
    # one pool: one point's serial part (its warm-up) then overlaps another's differences,
    # and no worker waits for a point to finish (one point at a time left a worker idle
    # while each warm-up ran)
    concurrent = max(1, ex.workers or 1) if not isinstance(ex.inner, runner.InProcess) else 1
    with cf.ThreadPoolExecutor(max_workers=concurrent) as threads:
        def one(fz):
            sc = point(sc0, table, *fz)
            return sc, stability.multipliers_of(sc, ex)

        for (f, z), (sc, block) in zip(grid, threads.map(one, grid)):
            info = sc.torsion.summary()
            row = {"K": sc.torsion.stiffness, "K_factor": f, "zeta": z,
                   "fn_air_hz": info["natural_frequency_in_air_hz"],
                   "fn_air_over_f": info["natural_frequency_in_air_hz"] * sc.period,
                   "zeta_air": info["damping_ratio_in_air"], "wall_s": block["wall_s"]}
            for i, m in enumerate(block["modes"][:MODES], start=1):
                row.update({f"mu{i}_re": m["mu"][0], f"mu{i}_im": m["mu"][1],
                            f"mu{i}_abs": m["abs"]})
            rows.append(row)
            mus = ", ".join(f"{m['abs']:.4f}" for m in block["modes"][:MODES])
            print(f" {f:9.3g}  {z:4.2f}  {row['fn_air_over_f']:9.3f}  {row['zeta_air']:8.3f}"
                  f"   {mus:32s} {block['wall_s']:6.0f}", flush=True)
            write_csv(out / "stability_map.csv", rows)   # after every point
    ex.close()
    print(runner.busy_line(ex.report()) or "", flush=True)
    figure(out / "stability_map.png", rows, args.k_factors, args.zetas, rigid_abs,
           1.0 / sc0.period, sc0.torsion.stiffness, sc0.torsion.damping_ratio)
    print(f"rigid |mu| {rigid_abs:.4f}; wrote {out / 'stability_map.csv'} and "
          f"{out / 'stability_map.png'} ({time.perf_counter() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
