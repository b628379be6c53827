"""Figures of a butterfly run (matplotlib, offscreen): like the paper's Fig. 5 (tethered:
joint angles and the sensor's L, D, M over the last period, total beside aerodynamic),
Figs. 7-8 (free flight: side view of the thorax path with the body and wings drawn at
intervals, and the feathering theta beside theta_d) and Fig. 15 (runs compared). Reads a
run's arrays; knows nothing of Taichi."""
from __future__ import annotations

import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..butterfly import multibody as mb  # noqa: E402
from ..core.output import atomic_write  # noqa: E402


def save_png(fig, path, metadata: dict | None = None):
    """The figure as a PNG at path, atomically (110 dpi; metadata: PNG text chunks), closed."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, metadata=metadata)
    plt.close(fig)
    atomic_write(path, buf.getvalue())


def write_flight_figures(outdir, run) -> None:
    sc, tb = run.scene, run.table
    idx = {c: i for i, c in enumerate(run.columns)}
    t = tb[:, idx["t"]]
    if sc.mode == "tethered":
        m = min(sc.steps_per_period + 1, tb.shape[0])
        sel = slice(tb.shape[0] - m, tb.shape[0])
        fig, ax = plt.subplots(4, 1, figsize=(6.4, 8.4), sharex=True)
        for name, label in (("th_a", r"$\theta_a$"), ("beta", r"$\beta$"), ("eta", r"$\eta$"),
                            ("th", r"$\theta$")):
            line, = ax[0].plot(t[sel], np.degrees(tb[sel, idx[name]]), label=label)
        ax[0].plot(t[sel], np.degrees(tb[sel, idx["th_des"]]), ":", color=line.get_color(),
                   label=r"$\theta_d$")
        ax[0].set_ylabel("joint angle, deg")
        ax[0].legend(ncol=5, fontsize=8)
        for a, (k, unit, f) in zip(ax[1:], (("L", "mN", 1e3), ("D", "mN", 1e3),
                                            ("M", "mN m", 1e3))):
            a.plot(t[sel], f * tb[sel, idx[k]], label="total")
            a.plot(t[sel], f * tb[sel, idx[k + "_aero"]], "--", label="aerodynamic")
            a.axhline(0.0, color="0.7", lw=0.5)
            a.set_ylabel(f"{k}, {unit}")
            a.legend(fontsize=8)
        ax[-1].set_xlabel("t, s")
        fig.suptitle(f"{sc.name}: tethered, U = {sc.speed} m/s (like Fig. 5)")
        save_png(fig, outdir / "tethered.png")
        return
    fig, (ax, ax_th) = plt.subplots(2, 1, figsize=(8.0, 6.4),
                                    gridspec_kw={"height_ratios": [2.0, 1.0]})
    ax_th.plot(t, np.degrees(tb[:, idx["th"]]), label=r"$\theta$")
    ax_th.plot(t, np.degrees(tb[:, idx["th_des"]]), ":", label=r"$\theta_d$")
    ax_th.set_xlabel("t, s")
    ax_th.set_ylabel("feathering, deg")
    ax_th.legend(fontsize=8)
    ax.plot(tb[:, idx["x"]], tb[:, idx["z"]], "k-", lw=0.8, label="thorax centre")
    every = max(1, sc.steps_per_period // 8)
    span = sc.planform.semispan
    for n in range(0, tb.shape[0], every):
        q = np.array([tb[n, idx[c]] for c in ("x", "z", "th_t", "th_a", "beta", "eta", "th")])
        P = mb.poses(sc.model, q)
        head = P.p_B + P.R_B @ np.array([7.5e-3, 0, 0])
        tail = P.p_A + P.R_A @ np.array([-20e-3, 0, 0])
        ax.plot([head[0], P.p_A[0], tail[0]], [head[2], P.p_A[2], tail[2]], "b-", lw=1.5)
        tip = P.p_W + P.R_W @ np.array([0.0, span, 0.0])
        te = P.p_W + P.R_W @ np.array([-sc.planform.chord(0.0), 0.0, 0.0])
        ax.plot([P.p_W[0], tip[0]], [P.p_W[2], tip[2]], "r-", lw=1.0)
        ax.plot([P.p_W[0], te[0]], [P.p_W[2], te[2]], "r:", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x, m")
    ax.set_ylabel("z, m")
    ax.set_title(f"{sc.name}: free flight, side view (like Figs. 7-8); "
                 f"body blue, wing span red, root chord dotted")
    save_png(fig, outdir / "free_flight.png")


def write_comparison(path, runs) -> None:
    """Two or more butterfly runs overlaid the way the paper's Fig. 15 compares the rigid and
    the torsion wing: the thorax's x-z path, its pitch th_t and pitch acceleration (the
    central difference of the recorded rate th_t_d, rad/s^2) over t, and the feathering
    angle theta (solid) beside theta_d (dotted). runs: (label, columns, table) each, the
    columns and rows of a run's timeseries.csv."""
    fig, ax = plt.subplots(2, 2, figsize=(10.0, 7.0))
    for label, cols, tb in runs:
        idx = {c: i for i, c in enumerate(cols)}
        t = tb[:, idx["t"]]
        line, = ax[0, 0].plot(tb[:, idx["x"]], tb[:, idx["z"]], lw=1.0, label=label)
        colour = line.get_color()
        ax[0, 1].plot(t, np.degrees(tb[:, idx["th_t"]]), color=colour, lw=1.0)
        rate = tb[:, idx["th_t_d"]]
        if t.size >= 3:
            ax[1, 0].plot(t, np.gradient(rate, t), color=colour, lw=0.8)
        ax[1, 1].plot(t, np.degrees(tb[:, idx["th"]]), color=colour, lw=1.0)
        if "th_des" in idx:
            ax[1, 1].plot(t, np.degrees(tb[:, idx["th_des"]]), ":", color=colour, lw=1.0)
    ax[0, 0].set_xlabel("x, m")
    ax[0, 0].set_ylabel("z, m")
    ax[0, 0].set_aspect("equal", adjustable="datalim")
    ax[0, 0].legend(fontsize=8)
    ax[0, 1].set_ylabel(r"thorax pitch $\theta_t$, deg")
    ax[1, 0].set_ylabel(r"$\ddot\theta_t$, rad/s$^2$")
    ax[1, 1].set_ylabel(r"feathering $\theta$ (solid), $\theta_d$ (dotted), deg")
    for a in (ax[0, 1], ax[1, 0], ax[1, 1]):
        a.set_xlabel("t, s")
    fig.suptitle("thorax path, pitch, pitch acceleration and feathering (like Fig. 15)")
    fig.tight_layout()
    save_png(fig, path)
