"""The Fig. 6 picture of a flow field: arrows of the induced velocity (relative to the
mainstream) at the lattice points, one panel a slice through the depth (the paper overlays
them; apart, the deep ones stay readable), with the wing and body outlines at that instant,
a key and axes in m.
Matplotlib, offscreen; reads the arrays of taichi_flap.viz.field and a snapshot, knows nothing
of Taichi."""
from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch, PathPatch  # noqa: E402
from matplotlib.path import Path  # noqa: E402

from .plots import save_png  # noqa: E402

_MIRROR = np.array([1.0, -1.0, 1.0])
CAP = 4.0              # the longest arrow, lattice spacings
MAX_PANELS = 8         # more slices than this: this many of them, evenly through the depth


def wing_outline(wing: np.ndarray) -> np.ndarray:
    """The closed perimeter (3, k) of a panel-vertex grid (3, nc+1, ns+1): leading edge,
    tip, trailing edge, root."""
    return np.concatenate([wing[:, 0, :], wing[:, 1:, -1], wing[:, -1, -2::-1],
                           wing[:, -2::-1, 0]], axis=1)


def ellipsoid_silhouette(centre, R, semi_axes, axes2, n: int = 72) -> np.ndarray:
    """The outline (2, n) of an ellipsoid (centre (3,), axes the columns of R, semi-axes (3,))
    projected onto the coordinate plane of axes2 = (a, b): the ellipse of the projected
    covariance P R diag(s^2) R^T P^T, exact for any orientation."""
    A = R @ np.diag(np.square(semi_axes)) @ R.T
    S = A[np.ix_(axes2, axes2)]
    L = np.linalg.cholesky(S + 1e-30 * np.eye(2))
    s = np.linspace(0.0, 2.0 * math.pi, n)
    return np.asarray(centre)[list(axes2), None] + L @ np.stack([np.cos(s), np.sin(s)])


def arrows(x, y, dx, dy, head: float = 0.3, angle_deg: float = 25.0) -> Path:
    """One compound path of arrows from (x, y) to (x + dx, y + dy) (all (n,), data units):
    each a shaft and a two-stroke head of ``head`` times its length. One path for them all
    draws thousands of arrows in the time Matplotlib's quiver builds a few hundred."""
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    tx, ty = x + dx, y + dy
    bx, by = -head * dx, -head * dy                 # from the tip back along the shaft
    v = np.empty((x.size, 5, 2))
    v[:, 0] = np.c_[x, y]
    v[:, 1] = np.c_[tx, ty]
    v[:, 2] = np.c_[tx + c * bx - s * by, ty + s * bx + c * by]
    v[:, 3] = np.c_[tx, ty]
    v[:, 4] = np.c_[tx + c * bx + s * by, ty - s * bx + c * by]
    codes = np.tile(np.array([Path.MOVETO, Path.LINETO, Path.LINETO, Path.MOVETO,
                              Path.LINETO], np.uint8), x.size)
    return Path(v.reshape(-1, 2), codes)


def _round_speed(v: float) -> float:
    """1, 2 or 5 times a power of ten, at or below v (> 0)."""
    e = math.floor(math.log10(v))
    for m in (5.0, 2.0, 1.0):
        if m * 10.0 ** e <= v:
            return m * 10.0 ** e
    return 10.0 ** e


def _mainstream(v_inf) -> str:
    """The mainstream in words: its speed and direction in the snapshot's frame."""
    v = np.asarray(v_inf, dtype=float)
    speed = float(np.linalg.norm(v))
    if speed == 0.0:
        return "still air (no mainstream): the arrows are the air's velocity"
    k = int(np.argmax(np.abs(v)))
    along = f"{'-' if v[k] < 0 else '+'}{'xyz'[k]}" if abs(v[k]) > 0.999 * speed else \
        "(" + ", ".join(f"{c:.3g}" for c in v) + ") m/s"
    return f"mainstream {speed:.3g} m/s along {along}"


def draw(field: dict, snap: dict, path, title: str | None = None) -> int:
    """Write the Fig. 6 figure of ``field`` (taichi_flap.viz.field.evaluate) at the snapshot
    ``snap`` to ``path`` (PNG, atomically; its text chunks hold the counts of arrows,
    panels and capped arrows) and return the number of arrows (slices x n1 x n2).

    One panel a slice (at most MAX_PANELS, evenly through the depth; the numbers hold them
    all), all on one arrow scale (a round speed near the 90th percentile of the
    in-plane speed spans one lattice spacing); arrows longer than CAP spacings, the near
    field of a vortex line, are drawn at that length in orange, so that none crosses its
    neighbours; every arrow is clipped to its panel. The outlines at that instant: the wing
    (the solved wing and its mirror image coincide in an xz view) and the body's ellipsoids.
    The key names the mainstream (the arrows are relative to it: the induced velocity)."""
    a, b, c = (int(k) for k in field["axes"])
    names = "xyz"
    d = field["depth"]
    shown = np.unique(np.linspace(0, d.size - 1, min(d.size, MAX_PANELS)).round().astype(int))
    P, V = field["points"][:, shown], field["velocity"][:, shown]
    n_slices = shown.size
    speed = np.hypot(V[a], V[b])
    spacing = (float(field["u"][1] - field["u"][0]) if field["u"].size > 1
               else float(field["v"][1] - field["v"][0]) if field["v"].size > 1 else 1.0)
    positive = speed[speed > 0]
    key = _round_speed(float(np.percentile(positive, 90))) if positive.size else 1.0
    length = spacing / key                 # m of arrow per m/s: the key spans one spacing
    over = speed * length > CAP * spacing
    shrink = np.where(over, CAP * spacing / np.maximum(speed * length, 1e-300), 1.0)
    x0, x1 = field["u"][0] - spacing, field["u"][-1] + spacing
    y0, y1 = field["v"][0] - spacing, field["v"][-1] + spacing
    cols = 1 if n_slices == 1 else 2
    rows = -(-n_slices // cols)
    w_in = 6.4 if cols == 1 else 10.0
    # a panel's height at its width less the axis labels' share, and room for the key
    panel_h = 0.85 * (w_in / cols) * (y1 - y0) / (x1 - x0)
    fig, axes = plt.subplots(rows, cols, figsize=(w_in, min(20.0, rows * panel_h + 1.3)),
                             squeeze=False, sharex=True, sharey=True, layout="constrained")
    wing = snap["wing"]
    outline = wing_outline(wing)
    bodies = [ellipsoid_silhouette(centre, R, s_, (a, b)) for centre, R, s_ in
              zip(snap["body_centre"], snap["body_rotation"], snap["body_axes"])]
    for k, ax in enumerate(axes.flat):
        if k >= n_slices:
            ax.set_axis_off()
            continue
        for sel, colour in ((~over[k], "k"), (over[k], "tab:orange")):
            if not np.any(sel):
                continue
            f = (length * shrink[k])[sel]
            # add_artist, not add_patch: the limits are set below, and add_patch would walk
            # every segment of the path to update them (seconds for 1e4 arrows); add_artist
            # clips the arrows to the panel
            ax.add_artist(PathPatch(arrows(P[a, k][sel], P[b, k][sel], f * V[a, k][sel],
                                           f * V[b, k][sel]),
                                    fill=False, edgecolor=colour, lw=0.5))
        for o in ([outline, _MIRROR[:, None] * outline] if snap["symmetric"] else [outline]):
            ax.plot(o[a], o[b], "r-", lw=1.2)
        for e in bodies:
            ax.fill(e[0], e[1], color="0.35", alpha=0.8, lw=0.8)
        ax.set_aspect("equal")
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_title(f"{names[c]} = {d[shown[k]]:.3g} m", fontsize=9)
        if k % cols == 0:
            ax.set_ylabel(f"{names[b]}, m")
        if k >= n_slices - cols:
            ax.set_xlabel(f"{names[a]}, m")
            ax.tick_params(labelbottom=True)
    handles = [Line2D([], [], color="k", lw=0.8, label=f"induced velocity: one spacing "
                      f"({spacing * 1e3:.3g} mm) is {key:g} m/s"),
               Line2D([], [], color="tab:orange", lw=0.8,
                      label=f"faster than {CAP * key:g} m/s, drawn at that length"),
               Line2D([], [], color="r", lw=1.2, label="wing outline (projected)")]
    if bodies:
        handles.append(Patch(color="0.35", alpha=0.8, label="thorax and abdomen"))
    fig.legend(handles=handles, loc="outside lower center", ncol=2, fontsize=8,
               frameon=False)
    where = (f"{names[c]} = {d[0]:.3g} m" if d.size == 1 else
             f"{d.size} slices {names[c]} = {d[0]:.3g} .. {d[-1]:.3g} m"
             + (f" ({n_slices} shown)" if n_slices < d.size else ""))
    fig.suptitle(title or (f"{snap['name']}: t = {field['t']:.4f} s, {where}; "
                           f"{_mainstream(snap['v_inf'])} (like Fig. 6)"),
                 fontsize=10)
    n = int(field["points"][0].size)
    save_png(fig, path, {"arrows": str(n), "panels": str(n_slices),
                         "capped": str(int(over.sum()))})
    return n
