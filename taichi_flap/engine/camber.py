"""Camber lines and time-varying camber surfaces of a wing (NumPy; no Taichi, no YAML).

Owns the shape of a cambered wing: its height z_c(x, y, t) above the flat plate, in the
planform frame P of engine/wing.py (x aft along the chord from the root leading edge, y along
the span, z up: dorsal for the butterfly), and the samples of it the geometry kernel takes
(kernels/geometry.py): height, rate and slopes at the lattice's ring vertices, collocation
points and panel centres. Must not place the wing (that is the motion's or the multibody's
job) nor touch the lattice.

Kinds (x = chord fraction xi from the local leading edge, heights in chord fractions of the
local chord c(y), so z_c = c(y) zeta(xi)):

- ``parabolic``: zeta = 4 h xi (1 - xi), h = ``height`` (the arc's height over its chord,
  h / c); thin-airfoil zero-lift angle -2 h rad;
- ``naca4``: the NACA four-digit mean line of maximum ``max`` (m, a chord fraction) at
  ``position`` (p, a chord fraction in (0, 1)), zeta = m / p^2 (2 p xi - xi^2) for xi < p,
  m / (1 - p)^2 (1 - 2 p + 2 p xi - xi^2) after (Abbott & von Doenhoff 1959, sec. 6.4);
- ``two_plane``: the paper's airfoil (Senda et al., sec. 4.2, Fig. 11). Two planes, the same at
  every span station, meet along a fold: a straight line in the flat wing's plane from the
  chord fraction ``fold`` [root, tip] of the root chord to that of the tip chord. The front
  plane holds the fold and turns by ``front`` (rad) about it, the leading edge down for
  front > 0; the rear plane turns by ``rear``, the trailing edge down for rear > 0 (both > 0:
  convex upward). Each section is the rational quadratic Bezier curve (a conic) tangent to the
  front plane at the leading edge and to the rear plane at the trailing edge, with the
  control point where the two planes cross the section (on the fold) and the weight
  ``sharpness`` w: w = 1 a parabola, w > 1 a hyperbola whose apex nears the fold as w grows.
  The edges lie on their planes, so they move off the flat plate by the plane's height there;
  when the planes coincide the wing is a flat plate (turned about the fold).

Any parameter is a Fourier series in time (trajectory.Fourier: mean, cos, sin; a plain number
is a constant). The rate dz_c/dt and the slopes dz_c/dx, dz_c/dy are exact to rounding: every
shape is an analytic function of x, y and its parameters, evaluated with a complex step
(Squire & Trapp 1998): f'(a) = Im f(a + i e) / e, e = 1e-30.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import trajectory

KINDS = {"parabolic": ("height",), "naca4": ("max", "position"),
         "two_plane": ("front", "rear", "fold_root", "fold_tip", "sharpness")}
_STEP = 1e-30        # the complex step


@dataclass(frozen=True)
class Camber:
    """A camber surface: ``kind`` (KINDS) and its parameters, name -> trajectory.Fourier
    (chord fractions; angles in rad; sharpness dimensionless)."""

    kind: str
    params: dict

    @property
    def varies(self) -> bool:
        """Whether any parameter changes in time."""
        return any(f.cos or f.sin for f in self.params.values())

    def values(self, t: float) -> tuple[dict, dict]:
        """The parameters and their rates at t: two dicts name -> float."""
        v, r = {}, {}
        for name, f in self.params.items():
            v[name], r[name], _ = f(t)
        return v, r

    def extremes(self, name: str) -> tuple[float, float]:
        """(min, max) of a parameter over its period."""
        f = self.params[name]
        if not (f.cos or f.sin):
            return f.mean, f.mean
        # 16 samples per period of the highest harmonic at least: none is seen only at its zeros
        return f.extremes(max(2000, 16 * max(len(f.cos), len(f.sin))))


def summary(cam: Camber | None) -> dict | None:
    """A camber for summary.json: kind and each parameter's series (SI: chord fractions, rad),
    or None for a flat plate."""
    if cam is None:
        return None
    return {"kind": cam.kind, "params": {k: {"mean": f.mean, "cos": list(f.cos),
                                             "sin": list(f.sin), "period": f.period}
                                         for k, f in cam.params.items()}}


def constant(value: float, period: float = 1.0) -> trajectory.Fourier:
    """A parameter that does not change."""
    return trajectory.Fourier(float(value), (), (), period)


def _interp(y, yp, fp):
    """Piecewise-linear interpolation of fp (k,) over increasing yp (k,) at y, analytic in y
    (complex y allowed: the segment is chosen by the real part; the ends extrapolate)."""
    idx = np.clip(np.searchsorted(yp, np.real(y), side="right") - 1, 0, len(yp) - 2)
    slope = (fp[idx + 1] - fp[idx]) / (yp[idx + 1] - yp[idx])
    return fp[idx] + slope * (y - yp[idx])


def _section(kind: str, xi, p: dict, fold_xi=None, cos_sweep=None):
    """zeta(xi) of one kind (chord fractions), analytic in xi and the parameters."""
    if kind == "parabolic":
        return 4.0 * p["height"] * xi * (1.0 - xi)
    if kind == "naca4":
        m, pp = p["max"], p["position"]
        front = m / pp ** 2 * (2.0 * pp * xi - xi ** 2)
        rear = m / (1.0 - pp) ** 2 * ((1.0 - 2.0 * pp) + 2.0 * pp * xi - xi ** 2)
        return np.where(np.real(xi) < np.real(pp), front, rear)
    # two_plane: the conic through P0 = (0, a0), P1 = (xf, 0), P2 = (1, a2), weight w
    xf, w = fold_xi, p["sharpness"]
    a0 = -np.tan(p["front"]) * cos_sweep * xf
    a2 = -np.tan(p["rear"]) * cos_sweep * (1.0 - xf)
    # x(tau) = xi: Bernstein coefficients -xi, w (xf - xi), 1 - xi of the numerator
    b0, b1, b2 = -xi, w * (xf - xi), 1.0 - xi
    qa, qb, qc = b0 - 2.0 * b1 + b2, 2.0 * (b1 - b0), b0
    root = np.sqrt(qb * qb - 4.0 * qa * qc)
    # the root in [0, 1] without cancellation: qb >= 0 for xi <= xf, and x(tau) is monotone
    q = -0.5 * (qb + np.where(np.real(qb) >= 0.0, root, -root))
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = qc / q
        t2 = q / qa
    tau = np.where((np.real(t1) >= -1e-12) & (np.real(t1) <= 1.0 + 1e-12), t1, t2)
    u = 1.0 - tau
    den = u * u + 2.0 * w * tau * u + tau * tau
    return (u * u * a0 + tau * tau * a2) / den


class Sampler:
    """The camber of one lattice, sampled for the geometry kernel.

    X_P: (3, nc+1, ns+1) the flat mesh in the planform frame (wing.mesh: i chordwise from the
    leading edge, j spanwise), s_frac (ns,) the collocation points' spanwise fractions;
    planform: the wing.Planform the mesh was made from (the two-plane fold's root and tip
    chords); sign: +1 when the kernel's flat normal is +z_P (a grid with i along +x, j along +y in a
    right-handed placement: the wing model), -1 when the placement mirrors the chord (the
    butterfly's wing frame has the chord along -x_W, so the kernel's normal is -z_P).

    The planform seen here is the mesh's own: leading edge and chord linear between its
    stations, so that a sample sits on the lattice it is for.
    """

    def __init__(self, camber: Camber, X_P: np.ndarray, s_frac, sign: float = 1.0,
                 planform=None):
        self.camber = camber
        self.sign = float(sign)
        nc, ns = X_P.shape[1] - 1, X_P.shape[2] - 1
        self.nc, self.ns = nc, ns
        y = X_P[1, 0]                                   # the stations, root to tip (or -s..s)
        order = np.argsort(np.abs(y), kind="stable")
        ay, keep = np.unique(np.abs(y)[order], return_index=True)
        le, c = X_P[0, 0][order][keep], (X_P[0, nc] - X_P[0, 0])[order][keep]
        if ay[0] > 0.0:
            # a full span of an odd strip count: the strip across the root has its edges'
            # leading edge and chord all the way (the lattice is linear between its vertices)
            ay, le, c = np.r_[0.0, ay], np.r_[le[0], le], np.r_[c[0], c]
        self.y_st, self.le_st, self.c_st = ay, le, c
        # the two-plane fold's ends: on the outline's own root and tip chords (a straight line
        # in the wing frame, as the scene checks it), or the mesh's end stations
        if planform is not None:
            s = planform.semispan
            self._fold_ends = (float(planform.x_le(0.0)), float(planform.chord(0.0)),
                               float(planform.x_le(s)), float(planform.chord(s)), s)
        else:
            self._fold_ends = (le[0], c[0], le[-1], c[-1], ay[-1])
        # the kernel's points in P (kernels/geometry.py): ring vertices, collocation points,
        # centres; their (x, y)
        i0 = np.minimum(np.arange(nc + 1), nc - 1)
        w = np.where(np.arange(nc + 1) < nc, 0.25, 1.0)[:, None]
        ring = X_P[:2, i0] + w * (X_P[:2, i0 + 1] - X_P[:2, i0])
        left = 0.25 * X_P[:2, :-1, :-1] + 0.75 * X_P[:2, 1:, :-1]
        right = 0.25 * X_P[:2, :-1, 1:] + 0.75 * X_P[:2, 1:, 1:]
        s = np.asarray(s_frac, float)[None, None, :]
        col = (1.0 - s) * left + s * right
        cen = 0.25 * (X_P[:2, :-1, :-1] + X_P[:2, 1:, :-1] + X_P[:2, :-1, 1:] + X_P[:2, 1:, 1:])
        self.x = np.concatenate([ring[0].ravel(), col[0].ravel(), cen[0].ravel()])
        self.y = np.concatenate([ring[1].ravel(), col[1].ravel(), cen[1].ravel()])
        self.n_ring = (nc + 1) * (ns + 1)
        self.n_pan = nc * ns
        # what sample evaluates, made once: four stacked copies of the points (the heights,
        # then the complex steps in time, x and y), their planform, the step of each copy
        n, e = self.x.size, _STEP
        self._x = np.concatenate([self.x, self.x, self.x + 1j * e, self.x])
        self._y = np.concatenate([self.y, self.y, self.y, self.y + 1j * e])
        self._geo = self.planform(self._y)
        self._t_step = np.zeros(4 * n)
        self._t_step[n:2 * n] = e
        # the parameters as one stacked series (one period: a camber's series share it)
        names = list(camber.params)
        periods = {f.period for f in camber.params.values() if f.cos or f.sin}
        period = periods.pop() if len(periods) == 1 else 1.0
        self._names = names
        self._stack = None if periods else trajectory.Stacked(
            trajectory.Fourier(f.mean, f.cos, f.sin, period) for f in camber.params.values())
        self._last = (None, None)

    def planform(self, y):
        """(|y|, leading edge x, chord) at span stations y (m), analytic in y."""
        ay = np.where(np.real(y) < 0.0, -y, y)
        return ay, _interp(ay, self.y_st, self.le_st), _interp(ay, self.y_st, self.c_st)

    def height(self, x, y, p: dict, geo=None):
        """z_c (m, +z_P) at wing-frame points (x, y) for parameter values p; analytic in all.
        geo: planform(y), when known."""
        ay, le, c = self.planform(y) if geo is None else geo
        xi = (x - le) / c
        kind = self.camber.kind
        if kind != "two_plane":
            return c * _section(kind, xi, p)
        # the fold: a straight line x_f(y) between its chord fractions at the root and tip
        le0, c0, le1, c1, s = self._fold_ends
        xf0 = le0 + p["fold_root"] * c0
        xf1 = le1 + p["fold_tip"] * c1
        tan_sweep = (xf1 - xf0) / s
        cos_sweep = 1.0 / np.sqrt(1.0 + tan_sweep * tan_sweep)
        fold_xi = (xf0 + tan_sweep * ay - le) / c
        return c * _section(kind, xi, p, fold_xi, cos_sweep)

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(cz_ring (2, nc+1, ns+1), cz_pan (5, nc*ns)) at t, along the kernel's normal
        (kernels/geometry.py): heights m, rates m/s, slopes. The last sample is kept: a step's
        corrector and the next step's predictor (and a torsion wing's iterations) share t."""
        if self._last[0] == t:
            return self._last[1]
        p, rate = self.values(t)
        n, e = self.x.size, _STEP
        h = self.height(self._x, self._y, {k: v + 1j * self._t_step * rate[k]
                                           for k, v in p.items()}, self._geo)
        z = np.real(h[:n])
        zt, zx, zy = (np.imag(h[k * n:(k + 1) * n]) / e for k in (1, 2, 3))
        nr, npn = self.n_ring, self.n_pan
        sg = self.sign
        cz_ring = sg * np.stack([z[:nr], zt[:nr]]).reshape(2, self.nc + 1, self.ns + 1)
        col = slice(nr, nr + npn)
        cz_pan = sg * np.stack([z[col], zt[col], zx[col], zy[col], z[nr + npn:]])
        cz_ring.flags.writeable = cz_pan.flags.writeable = False    # the kept sample is shared
        self._last = (t, (cz_ring, cz_pan))
        return cz_ring, cz_pan

    def values(self, t: float) -> tuple[dict, dict]:
        """The parameters and their rates at t (Camber.values, as one stacked series)."""
        if self._stack is None:
            return self.camber.values(t)
        v, r, _ = self._stack(t)
        return dict(zip(self._names, v.tolist())), dict(zip(self._names, r.tolist()))
