"""Figures of a butterfly run (matplotlib, offscreen): like the paper's Fig. 5 (tethered:
joint angles and the sensor's L, D, M over the last period, total beside aerodynamic),
Figs. 7-8 (free flight: side view of the thorax path with the body and wings drawn at
the start of each period, the pitch and its rate with the departure marked, the joint
angles beside their desired trajectories, a torsion wing's twist) and Fig. 15 (runs
compared). Reads a run's arrays; knows nothing of Taichi."""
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
    write_free_flight_figure(outdir / "free_flight.png", sc, run.columns, tb)


# a joint's colour in every figure, and its label
_JOINTS = (("beta", r"flapping $\beta$", "C0"), ("eta", r"lead-lag $\eta$", "C1"),
           ("th", r"feathering $\theta$", "C2"), ("th_a", r"abdomen $\theta_a$", "C3"))


def _side_view(ax, sc, q) -> None:
    """The butterfly at generalised coordinates q (x, z, th_t, th_a, beta, eta, th; m, rad)
    in the x-z plane: the body's axis from head to abdomen tip (blue) and the left wing's
    outline projected on the plane (red, filled)."""
    from ..engine import wing

    P = mb.poses(sc.model, q)
    head = P.p_B + P.R_B @ np.array([7.5e-3, 0, 0])
    tail = P.p_A + P.R_A @ np.array([-20e-3, 0, 0])
    ax.plot([head[0], P.p_A[0], tail[0]], [head[2], P.p_A[2], tail[2]], "b-", lw=1.6,
            solid_capstyle="round")
    X_P = wing.mesh(sc.planform, 1, 6)[0]        # (3, 2, 7) in the planform frame, x aft
    X_W = np.stack([-X_P[0], X_P[1], X_P[2]])    # W has the chord along -x_W (coupled.wing_mesh)
    rim_W = np.concatenate([X_W[:, 0, :], X_W[:, 1, ::-1]], axis=1)   # leading, trailing edge
    rim_I = P.p_W[:, None] + P.R_W @ rim_W
    ax.fill(rim_I[0], rim_I[2], facecolor=(1.0, 0.3, 0.3, 0.35), edgecolor="r", lw=0.8)


def write_free_flight_figure(path, sc, cols, tb) -> None:
    """free_flight.png, like the paper's Figs. 7-8 (and, for a torsion wing, its twist):
    (a) the thorax path in the x-z plane with the butterfly drawn at the start of every
    period; (b) the thorax pitch th_t against t beside its orbit (the first period repeated,
    butterfly.departure), with the departure marked when the flight departs; (c) the pitch
    rate; (d) the joint angles, each with its desired trajectory dotted (the prescribed
    joints follow theirs exactly; a torsion wing's theta does not); (e) for a torsion wing
    the twist theta - theta_d. tb: the run's rows, columns cols (records.columns)."""
    from ..butterfly import departure
    from ..engine import trajectory

    idx = {c: i for i, c in enumerate(cols)}
    t, T = tb[:, idx["t"]], sc.period
    x, z, pitch = tb[:, idx["x"]], tb[:, idx["z"]], tb[:, idx["th_t"]]
    dep = departure.departure(t, z, pitch, T, departure.height_limit(sc))
    torsion = sc.torsion is not None
    heights = [1.3, 1.0, 0.8, 1.2] + ([0.8] if torsion else [])
    fig = plt.figure(figsize=(9.0, 10.0 if torsion else 8.8), layout="constrained")
    gs = fig.add_gridspec(len(heights), 1, height_ratios=heights)
    ax_path = fig.add_subplot(gs[0])
    ax = [fig.add_subplot(gs[k]) for k in range(1, len(heights))]
    for a in ax[1:]:
        a.sharex(ax[0])
    # (a) the path, the butterfly at t = 0, T, 2T, ...
    ax_path.plot(x, z, "k-", lw=0.8)
    starts = np.searchsorted(t, np.arange(0.0, t[-1] + 1e-9 * T, T) - 1e-9 * T)
    for n in starts[starts < t.size]:
        _side_view(ax_path, sc, np.array([tb[n, idx[c]] for c in
                                          ("x", "z", "th_t", "th_a", "beta", "eta", "th")]))
        ax_path.annotate(f"{t[n] / T:.0f}T", (x[n], z[n]), xytext=(0, -22),
                         textcoords="offset points", ha="center", fontsize=8)
    if dep["departed"]:
        k = int(np.searchsorted(t, dep["t_departure_s"]))
        ax_path.plot(x[k], z[k], "mx", ms=10, mew=2)
        ax_path.annotate("departure", (x[k], z[k]), xytext=(6, 6), textcoords="offset points",
                         color="m", fontsize=8)
    ax_path.set_aspect("equal", adjustable="box")
    ax_path.set_xlabel("x, m")
    ax_path.set_ylabel("z, m")
    ax_path.set_title("(a) side view: the thorax centre's path (black) and the butterfly at "
                      "the start of each period, body blue, left wing red (like Fig. 7)",
                      fontsize=9, loc="left")
    # (b) pitch beside the orbit, (c) its rate
    p_o = departure.orbit(t, z, pitch, T)(t)[1]
    ax[0].plot(t, np.degrees(pitch), "k-", lw=1.0, label=r"thorax pitch $\theta_t$")
    ax[0].plot(t, np.degrees(p_o), "--", color="0.6", lw=0.8,
               label="orbit: the first period repeated")
    ax[0].set_ylabel(r"$\theta_t$, deg")
    ax[0].margins(y=0.2)                       # room for the rule's line at the top
    ax[1].plot(t, np.degrees(tb[:, idx["th_t_d"]]), "k-", lw=0.8)
    ax[1].set_ylabel(r"$\dot\theta_t$, deg/s")
    rule = dep["rule"]
    if dep["departed"]:
        for a in ax[:2]:
            a.axvline(dep["t_departure_s"], color="m", lw=1.2)
        what = (f"departs at t = {dep['t_departure_s']:.3f} s "
                f"({dep['periods_on_orbit']:.2f} periods, by {dep['by']})")
    else:
        what = (f"no departure in {dep['periods_on_orbit']:.1f} periods (largest pitch "
                f"deviation {dep['max_dpitch_deg']:.2f} deg)")
    ax[0].set_title(f"(b) thorax pitch, (c) its rate: {what}", fontsize=9, loc="left")
    ax[0].text(0.99, 0.97, f"departure: pitch {rule['pitch_deg']:.0f} deg or height "
               f"{rule['height_m'] * 1e3:.0f} mm off the orbit", transform=ax[0].transAxes,
               ha="right", va="top", fontsize=8, color="0.4")
    ax[0].legend(fontsize=8, loc="lower left", ncol=2)
    # (d) joints: solid as flown, dotted as desired
    desired = trajectory.Stacked(sc.joints[name] for name, _, _ in _JOINTS).angles(t)
    for (name, label, colour), want in zip(_JOINTS, desired):
        ax[2].plot(t, np.degrees(tb[:, idx[name]]), color=colour, lw=1.4, label=label)
        ax[2].plot(t, np.degrees(want), ":", color="k", lw=0.8)
    ax[2].plot([], [], ":", color="k", lw=0.8, label="desired")
    ax[2].set_ylabel("joint angle, deg")
    lo, hi = np.degrees(desired.min()), np.degrees(desired.max())
    ax[2].set_ylim(lo - 0.05 * (hi - lo), hi + 0.35 * (hi - lo))       # room for the legend
    ax[2].legend(fontsize=8, ncol=5, loc="upper center")
    ax[2].set_title("(d) joint angles as flown (solid) and desired (dotted), like Fig. 8 (b)",
                    fontsize=9, loc="left")
    if torsion:
        ax[3].plot(t, np.degrees(tb[:, idx["th"]] - tb[:, idx["th_des"]]), "C2-", lw=1.0)
        ax[3].axhline(0.0, color="0.7", lw=0.5)
        ax[3].set_ylabel(r"$\theta - \theta_d$, deg")
        ax[3].set_title("(e) the torsion wing's passive twist", fontsize=9, loc="left")
    for k, a in enumerate(ax):
        for n in range(1, int(t[-1] / T + 1e-9) + 1):
            a.axvline(n * T, color="0.85", lw=0.5, zorder=0)
        if k < len(ax) - 1:
            a.tick_params(labelbottom=False)
    ax[-1].set_xlabel("t, s (grey lines: period ends)")
    wing = "passive torsion wing" if torsion else "rigid wing"
    fig.suptitle(f"{sc.name}: free flight, {wing}, T = {T * 1e3:.0f} ms", fontsize=11)
    save_png(fig, path)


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
