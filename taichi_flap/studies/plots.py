"""The figure of a convergence study (matplotlib, offscreen), drawn from convergence.json's
mapping: one row per metric; left, the metric against h (log x) with the extrapolated value
dashed; right, |phi - phi_ext| against h on log-log axes with the fitted slope in the legend
(successive differences where there is no extrapolated value)."""
from __future__ import annotations

import io
import textwrap

import numpy as np

from ..core.output import atomic_write

_XLABEL = {"count": "h = N_finest / N", "truncation": "h = L_finest / L (wake length)",
           "interval": "h = value / finest value", "parameter": "value / smallest value"}


def _flags(a: dict) -> list:
    out = []
    if a["study"] == "sensitivity":        # no extrapolation: only the trend matters
        return ["NON-MONOTONE"] if a.get("non_monotone") else []
    if a.get("classification") in ("oscillatory", "divergent"):
        out.append(a["classification"].upper())
    if a.get("in_asymptotic_range") is False:
        out.append("NOT IN THE ASYMPTOTIC RANGE")
    if a.get("non_monotone"):
        out.append("NON-MONOTONE")
    return out


def _row_title(m: str, a: dict) -> str:
    if a["study"] == "sensitivity":
        sp = a.get("spread") or {}
        rel = sp.get("relative")
        text = f"{m}: sensitivity, spread {sp.get('max_minus_min', float('nan')):.3g}"
        return text + (f" ({100 * rel:.3g} %)" if rel is not None else "")
    text = f"{m}: {a.get('classification') or 'two levels'}"
    if a.get("R") is not None:
        text += f" (R = {a['R']:.3g})"
    if a.get("observed_order") is not None:
        text += f", p = {a['observed_order']:.3g}"
    if a.get("extrapolated") is not None:
        text += f", ext = {a['extrapolated']:.6g}"
    if a.get("gci_fine") is not None:
        text += f", GCI {100 * a['gci_fine']:.3g} %"
    return text


def _h_ticks(ax, h):
    """Ticks at the levels' h only (log axes over a small range otherwise fill with labelled
    minor ticks, slow to lay out)."""
    from matplotlib.ticker import FixedLocator, NullLocator

    hs = np.unique(h[np.isfinite(h)])
    if hs.size:
        ax.xaxis.set_major_locator(FixedLocator(hs))
        ax.set_xticklabels([f"{x:.3g}" for x in hs])
    ax.xaxis.set_minor_locator(NullLocator())


def write_convergence_figure(path, doc: dict) -> None:
    """convergence.png (atomically) for a study document (study.document)."""
    from matplotlib.figure import Figure

    metrics = doc["metrics"]
    kind = doc["refinement"]["kind"]
    n = max(1, len(metrics))
    fig = Figure(figsize=(10.0, 3.2 * n + 0.8))
    axes = fig.subplots(n, 2, squeeze=False)
    if not metrics:
        axes[0, 0].text(0.5, 0.5, "no metric values", ha="center", va="center")
    flags_all = []
    first_title_lines = 1
    for row, (m, a) in enumerate(metrics.items()):
        left, right = axes[row]
        h = np.array([np.nan if x is None else x for x in a["h"]], float)
        phi = np.array([np.nan if x is None else x for x in a["values"]], float)
        ok = np.isfinite(h) & np.isfinite(phi)
        h, phi = h[ok], phi[ok]
        left.semilogx(h, phi, "o-", color="C0", label=m)
        ext = a.get("extrapolated")
        if ext is not None:
            left.axhline(ext, color="C3", ls="--", lw=1.0, label=f"extrapolated {ext:.6g}")
        left.set_xlabel(_XLABEL.get(kind, "h"))
        left.set_ylabel(m)
        flags = _flags(a)
        if flags:
            flags_all.append(f"{m}: {', '.join(f.lower() for f in flags)}")
        title = _row_title(m, a) + ("\nWARNING: " + ", ".join(flags) if flags else "")
        left.set_title(title, fontsize=9, color="C3" if flags else "black")
        if row == 0:
            first_title_lines = title.count("\n") + 1
        left.legend(fontsize=8)
        if ext is not None and h.size:
            err = np.abs(phi - ext)
            pos = err > 0
            right.loglog(h[pos], err[pos], "o", color="C0", label="|phi - phi_ext|")
            p = a.get("observed_order")
            h1 = h.min()
            e1 = abs(phi[np.argmin(h)] - ext)
            if p is not None and e1 > 0:
                hh = np.geomspace(h1, h.max(), 50)
                right.loglog(hh, e1 * (hh / h1) ** p, "--", color="C3",
                             label=f"fitted slope p = {p:.3g}")
            right.set_ylabel("|phi - phi_ext|")
        elif h.size >= 2:
            d = np.abs(np.diff(phi))            # coarse -> fine pairs, at the finer h
            pos = d > 0
            right.loglog(h[1:][pos], d[pos], "s", color="C1",
                         label="|successive differences|")
            right.set_ylabel("|phi_i - phi_(i-1)|")
        right.set_xlabel(_XLABEL.get(kind, "h"))
        for ax in (left, right):
            _h_ticks(ax, h)
        if right.get_legend_handles_labels()[0]:
            right.legend(fontsize=8)
        right.grid(True, which="both", lw=0.3)
        left.grid(True, which="both", lw=0.3)
    others = [v["key"] for v in doc["varied"][1:]]
    head = (f"{doc['name']}: {doc['study']} study in {doc['refinement']['key']}"
            + (f" (h), with {', '.join(others)}" if others else "")
            + f"; {len(doc['levels'])} levels")
    if doc["study"] == "sensitivity":
        head += " - a physical parameter: no converged value is claimed"
    lines = [head]
    if flags_all:
        lines += textwrap.wrap("WARNING: " + "; ".join(flags_all), 110)
    fig.set_figheight(fig.get_figheight() + 0.25 * len(lines))
    fig.suptitle("\n".join(lines), fontsize=10, color="C3" if flags_all else "black")
    # room for the title's lines (about 0.2 in each at 10 pt) and the first row's own title
    top = 1.0 - (0.35 + 0.25 * len(lines) + 0.2 * first_title_lines) / fig.get_figheight()
    fig.subplots_adjust(left=0.11, right=0.98, bottom=0.6 / fig.get_figheight(), top=top,
                        wspace=0.3, hspace=0.8)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    atomic_write(path, buf.getvalue())


def write_search_figure(path, rounds, start, found) -> None:
    """search.png: left, J at each iteration's point (log y), the rounds one after another;
    right, the joint angles over one period of the found scene (solid) beside the starting
    guess (dashed), like Fig. 8 (b)-(c). rounds: the summary's round blocks (their
    "history"); start, found: butterfly scenes."""
    from ..viz.plots import plt, save_png
    from ..engine.trajectory import Stacked

    fig, ax = plt.subplots(1, 2, figsize=(11.0, 4.2))
    k0 = 0
    for r in rounds:
        h = r["history"]
        if h:
            ax[0].semilogy(np.arange(k0, k0 + len(h)), h, "o-", ms=3, lw=1.0,
                           label=f"round {r['round']} ({r['warmup']})")
            k0 += len(h)
    ax[0].set_xlabel("iteration (all rounds)")
    ax[0].set_ylabel("J, eq. (6)")
    ax[0].legend(fontsize=8)
    t = np.linspace(0.0, found.period, 400)
    for name, colour in (("beta", "C0"), ("th_a", "C1"), ("th", "C2"), ("eta", "C3")):
        for sc, style, label in ((found, "-", name), (start, "--", None)):
            angle = Stacked([sc.joints[name]]).angles(t)[0]
            ax[1].plot(t, np.degrees(angle), style, color=colour, lw=1.2, label=label)
    ax[1].set_xlabel("t, s")
    ax[1].set_ylabel("joint angle, deg (solid found, dashed start)")
    ax[1].legend(fontsize=8)
    fig.suptitle("the periodic-orbit search: cost and joint trajectories (like Fig. 8)")
    fig.tight_layout()
    save_png(fig, path)
