"""The Fig. 6 picture of a flow field: arrows of the induced velocity (relative to the
mainstream) at the lattice points of every slice, overlaid through the depth as the paper
draws them, with the wing and body outlines at that instant, a scale arrow and axes in m.
Matplotlib, offscreen; reads the arrays of taichi_flap.viz.field and a snapshot, knows nothing
of Taichi."""
from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import PathPatch  # noqa: E402
from matplotlib.path import Path  # noqa: E402

from .plots import save_png  # noqa: E402

_MIRROR = np.array([1.0, -1.0, 1.0])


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


def draw(field: dict, snap: dict, path, title: str | None = None) -> int:
    """Write the Fig. 6 figure of ``field`` (taichi_flap.viz.field.evaluate) at the snapshot
    ``snap`` to ``path`` (PNG, atomically; its "arrows" text chunk holds the arrow count) and
    return the number of arrows (slices x n1 x n2)."""
    a, b, c = (int(k) for k in field["axes"])
    names = "xyz"
    P, V = field["points"], field["velocity"]
    n_slices = P.shape[1]
    speed = np.hypot(V[a], V[b]).reshape(-1)
    spacing = (float(field["u"][1] - field["u"][0]) if field["u"].size > 1
               else float(field["v"][1] - field["v"][0]) if field["v"].size > 1 else 1.0)
    v_ref = float(np.percentile(speed, 90)) if speed.size and np.any(speed > 0) else 1.0
    v_ref = v_ref if v_ref > 0 else 1.0
    length = 1.2 * spacing / v_ref            # m of arrow per m/s: v_ref spans 1.2 spacings
    # the scale arrow: a round speed near the strongest arrows (the 99th percentile)
    key = _round_speed(max(float(np.percentile(speed, 99)), v_ref) if speed.size else v_ref)
    w_in = 9.0
    h_in = max(3.0, min(9.0, w_in * np.ptp(field["v"]) / max(np.ptp(field["u"]), 1e-30) + 1.2))
    fig, ax = plt.subplots(figsize=(w_in, h_in))
    fig.subplots_adjust(left=0.09, right=0.88 if n_slices > 1 else 0.97, bottom=0.1, top=0.9)
    cmap = matplotlib.colormaps["viridis"]
    d = field["depth"]
    for k in range(n_slices):
        colour = cmap((d[k] - d[0]) / (d[-1] - d[0])) if n_slices > 1 else "k"
        # add_artist, not add_patch: the limits are set below, and add_patch would walk
        # every segment of the path to update them (seconds for 1e4 arrows)
        ax.add_artist(PathPatch(arrows(P[a, k].reshape(-1), P[b, k].reshape(-1),
                                      length * V[a, k].reshape(-1),
                                      length * V[b, k].reshape(-1)),
                                fill=False, edgecolor=colour, lw=0.6))
    if n_slices > 1:
        sm = matplotlib.cm.ScalarMappable(matplotlib.colors.Normalize(d[0], d[-1]), cmap)
        cax = fig.add_axes([0.9, 0.1, 0.02, 0.8])
        fig.colorbar(sm, cax=cax).set_label(f"{names[c]}, m (slice)")
    # the scale arrow above the plot's top right corner, in axes-fraction placement
    x0, x1 = field["u"][0] - spacing, field["u"][-1] + spacing
    y1 = field["v"][-1] + spacing
    kx, ky = x1 - 0.18 * (x1 - x0), y1 + 0.5 * spacing
    ax.add_artist(PathPatch(arrows(np.array([kx]), np.array([ky]), np.array([length * key]),
                                   np.zeros(1)), fill=False, edgecolor="k", lw=0.8,
                            clip_on=False))
    ax.text(kx + length * key + 0.7 * spacing, ky, f"{key:g} m/s", fontsize=8, va="center",
            clip_on=False)
    wing = snap["wing"]
    outlines = [wing_outline(wing)]
    if snap["symmetric"]:
        outlines.append(_MIRROR[:, None] * outlines[0])
    for o in outlines:
        ax.plot(o[a], o[b], "r-", lw=1.2)
    for centre, R, s in zip(snap["body_centre"], snap["body_rotation"], snap["body_axes"]):
        e = ellipsoid_silhouette(centre, R, s, (a, b))
        ax.fill(e[0], e[1], color="0.35", alpha=0.8, lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlim(field["u"][0] - spacing, field["u"][-1] + spacing)
    ax.set_ylim(field["v"][0] - spacing, field["v"][-1] + spacing)
    ax.set_xlabel(f"{names[a]}, m")
    ax.set_ylabel(f"{names[b]}, m")
    d = field["depth"]
    fig.suptitle(title or (f"induced velocity relative to the mainstream, t = {field['t']:.4f} s,"
                           f" {d.size} slices {names[c]} = {d[0]:.3g} .. {d[-1]:.3g} m (like "
                           "Fig. 6)"), fontsize=9)
    n = int(P[0].size)
    save_png(fig, path, {"arrows": str(n)})
    return n
