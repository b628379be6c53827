"""What a scene's ``output:`` block asks of a run beyond its time series: snapshots of the
vortex system, Fig. 6 flow fields, a video and ParaView files (docs/scenes.md). Frozen
configuration only, SI units; ``scene`` fills it, the time loops and ``api`` read it."""
from __future__ import annotations

from dataclasses import dataclass

PLANES = ("xz", "yz", "xy")


@dataclass(frozen=True)
class FieldSpec:
    """A stack of parallel planes of arrows (Fig. 6).

    plane: the arrows' plane ("xz", "yz" or "xy"); its normal is the remaining axis.
    depth: (lo, hi) along the normal, m, of the first and last of ``slices`` planes (None:
    for the normal y of a symmetric lattice the image side, from minus the butterfly's
    largest |y| to 0, as Fig. 6 shows the half opposite the solved wing; else the box).
    extent: ((lo, hi) or
    None) for the plane's first and second axis, m (None: the butterfly's surroundings, the
    box of its wing and body plus a margin: taichi_flap.viz.field.grid). spacing: between
    the arrows' lattice points, m (None: a 60th of the larger extent). times: when (s from
    the recording's start) a run draws the field (each also a snapshot time).
    """

    plane: str = "xz"
    depth: tuple[float, float] | None = None
    slices: int = 7
    spacing: float | None = None
    extent: tuple = (None, None)
    times: tuple[float, ...] = ()

    @property
    def axes(self) -> tuple[int, int, int]:
        """(first in-plane axis, second, normal) as 0, 1, 2 for x, y, z."""
        a, b = ("xyz".index(c) for c in self.plane)
        return a, b, 3 - a - b


@dataclass(frozen=True)
class VideoSpec:
    """A video of the snapshots (every ``every`` s of the run), at fps frames/s of
    size = (width, height) pixels."""

    fps: int = 30
    every: float | None = None
    size: tuple[int, int] = (1280, 720)


@dataclass(frozen=True)
class OutputOptions:
    """snapshot_times: every time (s) a snapshot is taken (those asked for, the field's and
    the video's together); field, video: None when not asked for; vtk: .vtp/.pvd files."""

    snapshot_times: tuple[float, ...] = ()
    field: FieldSpec | None = None
    video: VideoSpec | None = None
    vtk: bool = False
