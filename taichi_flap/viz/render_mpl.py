"""The Matplotlib fallback of render.py: the same view (taichi_flap.viz.view) drawn with
mplot3d where no Vulkan device exists. Slower than GGUI (a few frames a second), but it
runs everywhere Matplotlib does. Knows nothing of Taichi."""
from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

from . import view  # noqa: E402


def draw(f: view.Frame, cam: view.Camera, vmax: float, size) -> np.ndarray:
    """The frame as RGB uint8 (height, width, 3) of size = (width, height) pixels."""
    w, h = (int(x) for x in size)
    dpi = 100
    fig = plt.figure(figsize=(w / dpi, h / dpi), dpi=dpi, facecolor=view.BACKGROUND)
    ax = fig.add_axes([0.0, 0.0, 0.88, 1.0], projection="3d")
    ax.set_facecolor(view.BACKGROUND)
    d = view.VIEW_DIRECTION
    ax.view_init(elev=math.degrees(math.asin(d[2])), azim=math.degrees(math.atan2(d[1], d[0])))
    half = 0.6 * cam.distance * math.tan(math.radians(view.FOV_DEG) / 2.0)
    ax.set_proj_type("persp", focal_length=1.0 / math.tan(math.radians(view.FOV_DEG) / 2.0))
    o = f.target + cam.offset
    if len(f.wake):
        ax.add_collection3d(Poly3DCollection(f.wake - o, facecolors=view.wake_colours(
            f.wake_gamma, vmax), edgecolors="none", alpha=0.85))
    if len(f.wing):
        ax.add_collection3d(Poly3DCollection(f.wing - o, facecolors=view.WING_COLOUR,
                                             edgecolors=(0.5, 0.3, 0.1), linewidths=0.3,
                                             shade=True))
    unit, tri = view.ellipsoid_mesh(8, 16)
    for b in f.bodies:
        v = view.place_ellipsoid(unit, b) - o
        ax.add_collection3d(Poly3DCollection(v[tri], facecolors=view.BODY_COLOUR,
                                             edgecolors=view.BODY_COLOUR, linewidths=0.2,
                                             shade=True))
    for set_lim in (ax.set_xlim, ax.set_ylim, ax.set_zlim):
        set_lim(-half, half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_axis_off()
    cax = fig.add_axes([0.9, 0.35, 0.02, 0.5])
    sm = matplotlib.cm.ScalarMappable(matplotlib.colors.Normalize(-vmax, vmax), "coolwarm")
    cb = fig.colorbar(sm, cax=cax)
    cb.ax.tick_params(labelsize=7)
    cax.set_title("wake Γ, m²/s", fontsize=7)
    fig.text(0.01, 0.97, f"t = {f.t:.4f} s", fontsize=9)
    fig.canvas.draw()
    rgb = np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()
    plt.close(fig)
    return rgb
