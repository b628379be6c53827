"""What a 3D picture of a snapshot shows, shared by both renderers (render.py with Taichi
GGUI, render_mpl.py with Matplotlib) so that they draw the same view: the wings as quads,
the wake (nascent row included) as quads with their circulation, thorax and abdomen as
ellipsoids, both halves of a symmetric lattice, and a camera that follows the body.
NumPy only: knows nothing of Taichi, files or plotting.

Frame: the snapshot's aero frame (taichi_flap/files/snapshots.py), m; z is up in every picture.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# the colours both renderers draw with (RGB in [0, 1])
BACKGROUND = (1.0, 1.0, 1.0)
WING_COLOUR = (0.85, 0.55, 0.15)
BODY_COLOUR = (0.3, 0.3, 0.35)


_MIRROR = np.array([1.0, -1.0, 1.0])
# the camera looks at the body from ahead, the left (the solved wing's side) and above
VIEW_DIRECTION = np.array([0.35, 1.0, 0.5]) / np.linalg.norm([0.35, 1.0, 0.5])
FOV_DEG = 40.0


def grid_quads(grid: np.ndarray) -> np.ndarray:
    """The quads (k, 4, 3) of a vertex grid (3, n+1, m+1), k = n*m, row-major, vertices in
    the order (i, j), (i, j+1), (i+1, j+1), (i+1, j)."""
    g = np.moveaxis(np.asarray(grid, float), 0, -1)
    q = np.stack([g[:-1, :-1], g[:-1, 1:], g[1:, 1:], g[1:, :-1]], axis=2)
    return q.reshape(-1, 4, 3)


def wake_grid(snap: dict) -> tuple[np.ndarray, np.ndarray]:
    """The wake's vertex lines (3, n+2, ns+1) from the trailing edge (the nascent row, then
    the shed rows) and the rings' circulations (n+1, ns), m and m^2/s."""
    ring, gamma = snap["ring"], np.asarray(snap["gamma"])
    lines = np.concatenate([ring[:, -1:, :], snap["shed_line"][:, None, :],
                            snap["wake_lines"]], axis=1)
    g = np.concatenate([gamma.reshape(ring.shape[1] - 1, -1)[-1:], snap["wake_gamma"]], axis=0)
    return lines, g


@dataclass(frozen=True)
class Frame:
    """One picture's geometry, m: wing quads (k, 4, 3); wake quads (m, 4, 3) with their
    circulation (m,), m^2/s; the bodies as (centre (3,), axes R (3, 3), semi-axes (3,));
    the point the camera looks at (3,); the time, s."""

    wing: np.ndarray
    wake: np.ndarray
    wake_gamma: np.ndarray
    bodies: tuple
    target: np.ndarray
    t: float


def frame(snap: dict) -> Frame:
    """The Frame of a snapshot (both halves when it is symmetric). The camera looks at the
    thorax's centre, or the wing's centroid without a body."""
    wing = grid_quads(snap["wing"])
    lines, g = wake_grid(snap)
    wake, wg = grid_quads(lines), g.reshape(-1)
    if snap["symmetric"]:
        wing = np.concatenate([wing, wing * _MIRROR])
        wake = np.concatenate([wake, wake * _MIRROR])
        wg = np.concatenate([wg, wg])
    bodies = tuple(zip(snap["body_centre"], snap["body_rotation"], snap["body_axes"]))
    target = (np.asarray(snap["body_centre"][0], float) if len(bodies)
              else wing.reshape(-1, 3).mean(axis=0))
    return Frame(wing, wake, wg, bodies, target, float(snap["t"]))


@dataclass(frozen=True)
class Camera:
    """One video's camera: it looks at each frame's target plus ``offset`` (3,), m, from
    ``distance`` m along VIEW_DIRECTION, so that it follows the body."""

    offset: np.ndarray
    distance: float

    def look_at(self, f: Frame) -> np.ndarray:
        return f.target + self.offset

    def eye(self, f: Frame) -> np.ndarray:
        return self.look_at(f) + self.distance * VIEW_DIRECTION


def camera(frames) -> Camera:
    """A camera for a set of frames: it looks at the body plus the mean offset of the centre
    of the box of wings and wake from it (so it follows the body), from a distance at which the view holds every wing vertex and
    three quarters of the wake's, at most ten times the wings' reach from the body."""
    reach = max(float(np.max(np.linalg.norm(f.wing.reshape(-1, 3) - f.target, axis=1)))
                for f in frames) or 1.0
    boxes = []
    for f in frames:
        pts = np.concatenate([f.wing.reshape(-1, 3), f.wake.reshape(-1, 3)])
        boxes.append(0.5 * (pts.min(axis=0) + pts.max(axis=0)) - f.target)
    offset = np.mean(boxes, axis=0)
    far = 0.0
    for f in frames:
        pts = np.concatenate([f.wing.reshape(-1, 3), f.wake.reshape(-1, 3)])
        d = np.linalg.norm(pts - (f.target + offset), axis=1)
        far = max(far, float(np.percentile(d, 75)), float(np.max(d[:f.wing.size // 3])))
    tan = math.tan(math.radians(FOV_DEG) / 2.0)
    return Camera(offset, min(1.1 * far / tan, 10.0 * reach))


def gamma_limit(frames) -> float:
    """The colour scale's half range, m^2/s: the 99th percentile of |wake circulation| over
    all frames (one violent frame would otherwise wash out the rest; beyond it the colours
    saturate)."""
    g = [np.abs(f.wake_gamma) for f in frames if f.wake_gamma.size]
    v = float(np.percentile(np.concatenate(g), 99)) if g else 0.0
    return v if v > 0 else 1.0


def ellipsoid_mesh(n_lat: int = 12, n_lon: int = 24) -> tuple[np.ndarray, np.ndarray]:
    """A unit sphere: vertices (k, 3) and triangles (m, 3) of indices into them."""
    th = np.linspace(0.0, math.pi, n_lat + 1)
    ph = np.linspace(0.0, 2.0 * math.pi, n_lon + 1)
    T, P = np.meshgrid(th, ph, indexing="ij")
    v = np.stack([np.sin(T) * np.cos(P), np.sin(T) * np.sin(P), np.cos(T)], axis=-1)
    idx = np.arange(v.shape[0] * v.shape[1]).reshape(v.shape[:2])
    a, b, c, d = idx[:-1, :-1], idx[:-1, 1:], idx[1:, 1:], idx[1:, :-1]
    tri = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3),
                          np.stack([a, c, d], -1).reshape(-1, 3)])
    return v.reshape(-1, 3), tri


def quad_normals(quads: np.ndarray) -> np.ndarray:
    """Unit normals (4k, 3) of quads (k, 4, 3), each quad's (from its diagonals) given to its
    four vertices; zero for a degenerate quad."""
    n = np.cross(quads[:, 2] - quads[:, 0], quads[:, 3] - quads[:, 1])
    size = np.linalg.norm(n, axis=1, keepdims=True)
    n = np.divide(n, size, out=np.zeros_like(n), where=size > 0)
    return np.repeat(n, 4, axis=0)


def ellipsoid_normals(unit: np.ndarray, body) -> np.ndarray:
    """Unit normals (k, 3) of the unit sphere's vertices placed as a body: R (u / s)."""
    _, R, s = body
    n = (unit / np.asarray(s)) @ np.asarray(R).T
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def place_ellipsoid(unit: np.ndarray, body) -> np.ndarray:
    """The unit sphere's vertices (k, 3) placed as a body (centre, R, semi-axes), m."""
    centre, R, s = body
    return np.asarray(centre) + (unit * np.asarray(s)) @ np.asarray(R).T


def wake_colours(gamma: np.ndarray, vmax: float) -> np.ndarray:
    """RGB (k, 3) in [0, 1] of circulations on the coolwarm map over -vmax..vmax."""
    import matplotlib

    return matplotlib.colormaps["coolwarm"](0.5 + 0.5 * np.clip(gamma / vmax, -1, 1))[:, :3]
