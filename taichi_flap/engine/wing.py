"""Wing planforms and their panel meshes (NumPy; no Taichi, no YAML).

Planform frame (of the y >= 0 half: the right wing in the wing model's tunnel frame, the left
wing of the butterfly, whose frame has y to the left): origin at the root leading edge, x aft
along the root chord, y outward along the span, z up. A planform is the half-wing outline given as
two polylines, leading edge x_le(y) and trailing edge x_te(y), both from the root (y = 0) to
the tip (y = semispan); chord c(y) = x_te - x_le > 0 everywhere. Meshes are (3, nc+1, ns+1)
vertex grids: i chordwise from the leading edge (uniform), j spanwise from the root.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Planform:
    """Half-wing outline: le, te are (k, 2) arrays of [y, x] points in m, y increasing from
    0 to the semispan (both polylines share their end stations)."""

    le: np.ndarray
    te: np.ndarray

    @property
    def semispan(self) -> float:
        return float(self.le[-1, 0])

    def x_le(self, y):
        return np.interp(y, self.le[:, 0], self.le[:, 1])

    def chord(self, y):
        return np.interp(y, self.te[:, 0], self.te[:, 1]) - self.x_le(y)

    @property
    def half_area(self) -> float:
        """Area of one half wing, m^2 (exact for the polylines)."""
        ys = np.union1d(self.le[:, 0], self.te[:, 0])
        return float(np.trapezoid(self.chord(ys), ys))

    @property
    def mean_chord(self) -> float:
        """Area over span, m (the same for the half and the whole wing)."""
        return self.half_area / self.semispan


def rectangle(aspect_ratio: float, chord: float) -> Planform:
    """Rectangular wing of the given aspect ratio (whole span / chord) and chord (m)."""
    s = 0.5 * aspect_ratio * chord
    return Planform(le=np.array([[0.0, 0.0], [s, 0.0]]), te=np.array([[0.0, chord], [s, chord]]))


def _points(value, name: str) -> np.ndarray:
    """A (k >= 2, 2) float array of [y, x] points, or ValueError (numbers only: no text, no
    integers too large for a float)."""
    try:
        p = np.asarray(value)
    except (ValueError, TypeError, OverflowError):
        p = None                                   # ragged, or not numbers
    if (p is None or p.dtype.kind not in "iuf" or p.ndim != 2 or p.shape[1] != 2
            or p.shape[0] < 2):
        raise ValueError(f"{name} must be a list of at least two [y, x] points (numbers, m)")
    return p.astype(float)


def outline(leading_edge, trailing_edge) -> Planform:
    """Planform from [y, x] polylines (m), shifted in x so that the root leading edge is the
    origin; raises ValueError with a reason if it is not a valid outline (see the module
    docstring)."""
    le = _points(leading_edge, "leading_edge")
    te = _points(trailing_edge, "trailing_edge")
    for name, p in (("leading_edge", le), ("trailing_edge", te)):
        if not np.all(np.isfinite(p)):
            raise ValueError(f"{name} has a non-finite value")
        if p[0, 0] != 0.0 or np.any(np.diff(p[:, 0]) <= 0):
            raise ValueError(f"{name} must start at y = 0 and have increasing y")
    if le[-1, 0] != te[-1, 0]:
        raise ValueError("leading_edge and trailing_edge must end at the same tip y")
    # the wing frame's origin is the root leading edge
    x0 = le[0, 1]
    le, te = le - [0.0, x0], te - [0.0, x0]
    pf = Planform(le, te)
    ys = np.union1d(le[:, 0], te[:, 0])
    if np.any(pf.chord(ys) <= 0):
        raise ValueError("the chord (trailing_edge x - leading_edge x) must be > 0 at every "
                         "station")
    return pf


def span_stations(semispan: float, ns: int, spacing: str) -> tuple[np.ndarray, np.ndarray]:
    """Spanwise stations y_j (ns+1,) from root to tip, and the collocation fraction of each
    strip (ns,). "cosine" clusters towards the tip, y = s sin(phi), phi uniform in [0, pi/2]
    (the half of a full-span cosine mesh), with collocation at the cosine-angle midpoints; this
    keeps the spanwise error second order."""
    if spacing == "uniform":
        return np.linspace(0.0, semispan, ns + 1), np.full(ns, 0.5)
    if spacing == "cosine":
        phi = np.linspace(0.0, 0.5 * np.pi, ns + 1)
        y = semispan * np.sin(phi)
        y[0], y[-1] = 0.0, semispan
        yc = semispan * np.sin(0.5 * (phi[1:] + phi[:-1]))
        return y, (yc - y[:-1]) / np.diff(y)
    raise ValueError(f"unknown spacing {spacing!r}")


def mesh(pf: Planform, nc: int, ns: int, spacing: str = "uniform",
         full_span: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Flat vertex grid X_W (3, nc+1, ns+1) in the wing frame and the collocation fractions.

    full_span=False meshes the right half (y from 0 to the semispan) with ns strips; True
    meshes the whole wing from -semispan to +semispan with ns strips, mirror-symmetric (an even
    ns puts a grid line on the root)."""
    if full_span:
        if ns % 2 == 0:
            yh, fh = span_stations(pf.semispan, ns // 2, spacing)
            y = np.concatenate([-yh[::-1], yh[1:]])
            frac = np.concatenate([1.0 - fh[::-1], fh])
        else:
            if spacing == "cosine":
                th = np.linspace(np.pi, 0.0, ns + 1)
                y = pf.semispan * np.cos(th)
                frac = (pf.semispan * np.cos(0.5 * (th[1:] + th[:-1])) - y[:-1]) / np.diff(y)
            else:
                y = np.linspace(-pf.semispan, pf.semispan, ns + 1)
                frac = np.full(ns, 0.5)
    else:
        y, frac = span_stations(pf.semispan, ns, spacing)
    ay = np.abs(y)
    x0 = pf.x_le(ay)
    c = pf.chord(ay)
    s = np.linspace(0.0, 1.0, nc + 1)
    X = np.zeros((3, nc + 1, ns + 1))
    X[0] = x0[None, :] + s[:, None] * c[None, :]
    X[1] = y[None, :]
    return X, frac
