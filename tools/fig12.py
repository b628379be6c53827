"""Fig. 12, computed: the tethered butterfly's L, D and M with flat wings and with the
time-varying camber wing (section 4.3), over the last recorded period, downstroke shaded; and
how the bending-against-flat differences move when the panels, the step and the shedding are
refined.

    python tools/fig12.py [--flat scenes/tethered.yaml] [--bending scenes/tethered_camber.yaml]
                          [--refine] [--workers 2] [-o runs/fig12]

Both scenes must share everything but the camber. --refine adds the pairs with the panels
doubled both ways (8 x 20), the step five times finer (T/1000) and the shedding doubled (a
row every T/100), each from the shipped level (T/200, a row every T/50). Writes OUTDIR/fig12.png, OUTDIR/fig12.json (the means per
level) and prints the table: mean L, D (mN) and M (uN m) flat and bending, and bending minus
flat, beside the paper's three columns (experiment, flat, bending; Senda et al., sec. 4.3).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

# Senda et al., sec. 4.3: mean L, D (N) and M (N m) per flapping cycle
PAPER = {"experiment": (2.4e-3, -2.5e-3, -0.056e-3), "flat": (0.3e-3, -2.9e-3, -0.006e-3),
         "bending": (1.1e-3, -3.5e-3, -0.013e-3)}
LEVELS = {
    "shipped": {},
    "panels 8 x 20": {"wing": {"panels": {"chordwise": 8, "spanwise": 20}}},
    "steps T/1000": {"time": {"steps_per_period": 1000},
                     "wake": {"rollups_per_period": 200, "far_sums_per_period": 200}},
    "rows every T/100": {"wake": {"shed_per_period": 100}},
}


def _fly(job):
    """(level, which, path, overrides, threads) -> (level, which, t/T, beta, L, D, M)."""
    level, which, path, over, threads = job
    from taichi_flap.butterfly import flight
    from taichi_flap import scene
    from taichi_flap.studies.runner import set_threads

    set_threads(threads)
    sc = scene.load(path, over)
    run = flight.run(sc)
    if run.error:
        raise RuntimeError(f"{which} at {level}: {run.error}")
    cols = {c: i for i, c in enumerate(run.columns)}
    tb = run.table
    t = tb[:, cols["t"]]
    last = t >= t[-1] - sc.period + 0.5 * sc.dt
    s = lambda c: tb[last, cols[c]]                                     # noqa: E731
    return level, which, (t[last] - t[last][0]) / sc.period, s("beta"), s("L"), s("D"), s("M")


def downstrokes(phase, beta):
    """[(start, end)] of t/T where beta falls (the downstroke)."""
    falling = np.gradient(beta, phase) < 0.0
    spans, start = [], None
    for p, f in zip(phase, falling):
        if f and start is None:
            start = p
        if not f and start is not None:
            spans.append((start, p))
            start = None
    if start is not None:
        spans.append((start, phase[-1]))
    return spans


def figure(curves, out: Path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(7.0, 7.5), sharex=True)
    phase, beta = curves["flat"][0], curves["flat"][1]
    for ax, k, label, scale in zip(axes, (2, 3, 4), ("L, mN", "D, mN", "M, uN m"),
                                   (1e3, 1e3, 1e6)):
        for a, b in downstrokes(phase, beta):
            ax.axvspan(a, b, color="0.9", lw=0)
        for which, style in (("flat", "k--"), ("bending", "C3-")):
            c = curves[which]
            ax.plot(c[0], scale * c[k], style, lw=1.3, label=f"{which} wings")
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.set_ylabel(label)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[0].set_title("Tethered butterfly, flat against bending wings (downstroke shaded)",
                      fontsize=10)
    axes[-1].set_xlabel("t / T")
    fig.tight_layout()
    tmp = out.with_name(out.stem + ".tmp.png")
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    tmp.replace(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--flat", default=str(ROOT / "scenes" / "tethered.yaml"))
    ap.add_argument("--bending", default=str(ROOT / "scenes" / "tethered_camber.yaml"))
    ap.add_argument("--refine", action="store_true")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("-o", "--outdir", default=str(ROOT / "runs" / "fig12"))
    args = ap.parse_args(argv)
    from taichi_flap.studies import runner

    levels = LEVELS if args.refine else {"shipped": {}}
    ex = runner.ProcessPool(args.workers)
    jobs = [(lv, which, path, over, ex.threads) for lv, over in levels.items()
            for which, path in (("flat", args.flat), ("bending", args.bending))]
    try:
        results = [f.result() for f in [ex.submit(_fly, job) for job in jobs]]
    finally:
        ex.close()
    out = Path(args.outdir)
    out.mkdir(parents=True, exist_ok=True)
    means, curves = {}, {}
    for level, which, phase, beta, L, D, M in results:
        means.setdefault(level, {})[which] = [float(np.mean(v)) for v in (L, D, M)]
        if level == "shipped":
            curves[which] = (phase, beta, L, D, M)
    figure(curves, out / "fig12.png")
    # the paper's reading (sec. 4.3): more lift in the downstroke, less drag late in the upstroke
    phase, beta = curves["flat"][0], curves["flat"][1]
    (a, b), = downstrokes(phase, beta)[:1]
    parts = {"downstroke": (phase >= a) & (phase < b), "upstroke": (phase >= b),
             "upstroke, 1st half": (phase >= b) & (phase < b + 0.5 * (1.0 - b)),
             "upstroke, 2nd half": phase >= b + 0.5 * (1.0 - b)}
    split = {}
    for part, sel in parts.items():
        split[part] = {which: [float(np.mean(v[sel])) for v in curves[which][2:]]
                       for which in ("flat", "bending")}
        f, g = split[part]["flat"], split[part]["bending"]
        print(f"{part:<20} mean L {1e3 * f[0]:.3f} -> {1e3 * g[0]:.3f} mN, D {1e3 * f[1]:.3f} -> "
              f"{1e3 * g[1]:.3f} mN (flat -> bending)")
    print(f"(the downstroke: t/T {a:.3f} to {b:.3f})")
    peak = {w: float(np.max(curves[w][2])) for w in ("flat", "bending")}
    print(f"peak L {1e3 * peak['flat']:.2f} -> {1e3 * peak['bending']:.2f} mN")
    print(f"{'level':<18} {'':<8} {'L, mN':>8} {'D, mN':>8} {'M, uN m':>9}")
    for level, m in means.items():
        diff = [b - f for b, f in zip(m["bending"], m["flat"])]
        for which, v in (("flat", m["flat"]), ("bending", m["bending"]), ("b - f", diff)):
            print(f"{level:<18} {which:<8} {1e3 * v[0]:8.3f} {1e3 * v[1]:8.3f} "
                  f"{1e6 * v[2]:9.2f}")
    for which, v in PAPER.items():
        print(f"{'paper':<18} {which:<8} {1e3 * v[0]:8.3f} {1e3 * v[1]:8.3f} "
              f"{1e6 * v[2]:9.2f}")
    text = json.dumps({"means_N_Nm": means, "phase_means_N_Nm": split, "peak_L_N": peak,
                       "paper_N_Nm": PAPER}, indent=1)
    tmp = out / "fig12.json.tmp"
    tmp.write_text(text)
    tmp.replace(out / "fig12.json")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
