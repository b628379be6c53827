"""The flow field of a snapshot: induced velocity at a lattice of points (the paper's Fig. 6).

Owns the arrows' lattice (parallel planes through a depth range) and the evaluation: the
snapshot's segments are built by the solver's own kernel (kernels/lattice.py) and summed at
the points by its own Biot-Savart kernel (kernels/biot_savart.py, parallel over points, the
same on the CPU and a GPU), with the same Rosenhead-Moore cores and the images in y = 0 of a
symmetric lattice. The points carry no core of their own, like the wing's collocation
points. The velocity is the induced one, without the freestream: the velocity relative to
the mainstream, as Fig. 6 plots it. Knows nothing of files or plotting beyond ``write``.

Frames and units: the snapshot's aero frame (taichi_flap/files/snapshots.py), m and m/s.
"""
from __future__ import annotations

import io
import math
from dataclasses import dataclass

import numpy as np

from ..core.output import atomic_write, write_npz
from ..files.output_options import FieldSpec

MAX_POINTS = 2_000_000
PAD = 0.75              # the default frame's margin, in the butterfly's (or wing's) size
_MIRROR = np.array([1.0, -1.0, 1.0])


class FieldError(ValueError):
    """A field request that gives no points, or too many."""


def segments(snap: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The segment table (a, b (3, m) m; g (m,) m^2/s; c2 (m,) m^2) of a snapshot's whole
    lattice (wing, nascent row, wake), built by the solver's kernel."""
    from ..core import runtime
    from ..kernels import lattice

    runtime.ensure()
    ring, ns = snap["ring"], snap["ring"].shape[2] - 1
    nc, n = ring.shape[1] - 1, snap["wake_lines"].shape[1]
    cap = max(n, 1)                                   # a kernel argument cannot be empty
    lines = np.zeros((3, cap, ns + 1))
    lines[:, :n] = snap["wake_lines"]
    wg = np.zeros((cap, ns))
    wg[:n] = snap["wake_gamma"]
    c2 = np.zeros(nc + 2 + cap)
    c2[:nc + 2 + n] = snap["line_c2"]
    m = lattice.segment_count(nc + 1 + n, ns)
    a, b, g, sc2 = np.zeros((3, m)), np.zeros((3, m)), np.zeros(m), np.zeros(m)
    lattice.build_segments(np.ascontiguousarray(ring, dtype=float),
                           np.ascontiguousarray(snap["gamma"], dtype=float).reshape(-1),
                           np.ascontiguousarray(snap["shed_line"], dtype=float), lines, wg, c2,
                           0, nc + 1 + n, a, b, g, sc2)
    return a, b, g, sc2


def velocity(points, seg, symmetric: bool, point_c2=None) -> np.ndarray:
    """Velocity (3, N), m/s, at points (3, N), m, of the segment table ``seg`` = (a, b, g,
    c2), with its images in y = 0 when symmetric. point_c2: (N,) the points' own cores
    squared, m^2 (None: points without one, like the field's)."""
    from ..core import runtime
    from ..kernels import biot_savart

    runtime.ensure()
    pts = np.ascontiguousarray(points, dtype=float).reshape(3, -1)
    a, b, g, c2 = seg
    out = np.zeros_like(pts)
    if pts.shape[1] == 0 or g.size == 0:
        return out
    partial = np.zeros(biot_savart.SCRATCH_SHAPE)
    c2_pt = (np.zeros(pts.shape[1]) if point_c2 is None
             else np.ascontiguousarray(np.broadcast_to(point_c2, pts.shape[1]), dtype=float))
    biot_savart.velocity_at_points(pts, c2_pt, pts.shape[1],
                                   np.ascontiguousarray(a), np.ascontiguousarray(b),
                                   np.ascontiguousarray(g), np.ascontiguousarray(c2), g.size,
                                   1 if symmetric else 0, out, partial)
    return out


def lattice_points(snap: dict) -> np.ndarray:
    """Every vertex of a snapshot (3, k), m, with the mirror images when symmetric."""
    pts = np.concatenate([snap["wing"].reshape(3, -1), snap["ring"].reshape(3, -1),
                          snap["shed_line"].reshape(3, -1), snap["wake_lines"].reshape(3, -1),
                          np.asarray(snap["body_centre"]).reshape(-1, 3).T], axis=1)
    if snap["symmetric"]:
        pts = np.concatenate([pts, _MIRROR[:, None] * pts], axis=1)
    return pts


def body_points(snap: dict) -> np.ndarray:
    """The wing's vertices and the body's ellipsoids' boxes (3, k), m, with the mirror
    images when symmetric: what the default field frames."""
    parts = [snap["wing"].reshape(3, -1)]
    for centre, s in zip(np.asarray(snap["body_centre"]).reshape(-1, 3),
                         np.asarray(snap["body_axes"]).reshape(-1, 3)):
        r = float(np.max(s))
        parts.append(np.stack([centre - r, centre + r], axis=1))
    pts = np.concatenate(parts, axis=1)
    if snap["symmetric"]:
        pts = np.concatenate([pts, _MIRROR[:, None] * pts], axis=1)
    return pts


@dataclass(frozen=True)
class Grid:
    """The arrows' lattice: ``axes`` (a, b, normal) as 0..2 for x, y, z; coordinates ``u``
    (n1,) along a, ``v`` (n2,) along b and ``depth`` (slices,) along the normal, m."""

    axes: tuple[int, int, int]
    u: np.ndarray
    v: np.ndarray
    depth: np.ndarray

    @property
    def points(self) -> np.ndarray:
        """(3, slices, n1, n2), m."""
        a, b, c = self.axes
        D, U, V = np.meshgrid(self.depth, self.u, self.v, indexing="ij")
        p = np.empty((3,) + D.shape)
        p[a], p[b], p[c] = U, V, D
        return p


def grid(spec: FieldSpec, snap: dict) -> Grid:
    """The lattice of ``spec`` for a snapshot; FieldError when it has no points or more than
    MAX_POINTS. Defaults (module FieldSpec): the in-plane extents frame the butterfly (or
    the wing): the box of its wing and body (images included) padded by PAD times its size,
    not the whole wake; the depth is that box's image side, -max|y| to 0, along y of a
    symmetric lattice, else the box."""
    a, b, c = spec.axes
    pts = body_points(snap)
    lo, hi = pts.min(axis=1), pts.max(axis=1)
    pad = PAD * float(np.max(hi - lo))
    box = [(lo[k] - pad, hi[k] + pad) for k in range(3)]
    ext = [spec.extent[0] or box[a], spec.extent[1] or box[b]]
    spacing = spec.spacing or max(e[1] - e[0] for e in ext) / 60.0
    if not (spacing > 0 and spec.slices >= 1):
        raise FieldError(f"the field needs a spacing > 0 and one slice or more (got spacing "
                         f"{spacing:.6g} m, {spec.slices} slices)")
    if spec.depth is not None:
        depth = spec.depth
    elif c == 1 and snap["symmetric"]:
        depth = (-float(np.max(np.abs(pts[1]))), 0.0)
    else:
        depth = (lo[c], hi[c])
    counts = []
    for e in ext:
        if not e[0] < e[1]:
            raise FieldError(f"the field's plane has no points: the range [{e[0]:.6g}, "
                             f"{e[1]:.6g}] m is empty")
        counts.append(math.floor((e[1] - e[0]) / spacing + 1e-9) + 1)
    total = counts[0] * counts[1] * spec.slices          # counted before anything is made
    if total > MAX_POINTS:
        raise FieldError(f"the field would have {total:.3g} points, more than {MAX_POINTS}: "
                         "choose a larger spacing or fewer slices")
    axis = [e[0] + spacing * np.arange(n) for e, n in zip(ext, counts)]
    d = np.linspace(depth[0], depth[1], spec.slices)
    return Grid((a, b, c), axis[0], axis[1], d)


def evaluate(snap: dict, spec: FieldSpec) -> dict:
    """The field of ``spec`` at a snapshot: ``points`` and ``velocity`` (3, slices, n1, n2),
    m and m/s (induced: relative to the mainstream), with the grid's coordinates and the
    snapshot's time."""
    g = grid(spec, snap)
    p = g.points
    vel = velocity(p.reshape(3, -1), segments(snap), bool(snap["symmetric"])).reshape(p.shape)
    return {"t": float(snap["t"]), "plane": spec.plane, "axes": np.array(g.axes),
            "u": g.u, "v": g.v, "depth": g.depth, "points": p, "velocity": vel}


def stem(t: float) -> str:
    """The file stem of the field at t: field_<t in s with 6 decimals>."""
    return f"field_{t:.6f}"


def write(folder, field: dict) -> tuple:
    """field_T.npz (the arrays of ``evaluate``) and field_T.csv (one row a point: slice, x, y,
    z in m, vx, vy, vz in m/s) in ``folder``, atomically; their paths."""
    from pathlib import Path

    folder = Path(folder)
    name = stem(field["t"])
    write_npz(folder / f"{name}.npz", field)
    p, v = field["points"].reshape(3, -1), field["velocity"].reshape(3, -1)
    s = np.repeat(np.arange(field["points"].shape[1]), p.shape[1] // field["points"].shape[1])
    text = io.StringIO()
    text.write("slice,x,y,z,vx,vy,vz\n")
    np.savetxt(text, np.column_stack([s, p.T, v.T]), delimiter=",",
               fmt=["%d"] + ["%.10g"] * 6)
    atomic_write(folder / f"{name}.csv", text.getvalue())
    return folder / f"{name}.npz", folder / f"{name}.csv"
