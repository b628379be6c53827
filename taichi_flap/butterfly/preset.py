"""The butterfly preset `parantica_sita` (Senda et al., Table 1) and the default kinematics.

Owns numbers, not methods: masses and sizes from Table 1, and the choices the paper leaves
open (wing outline, inertias, joint positions, joint trajectories), each stated here. SI
units; the multibody frames are those of taichi_flap.butterfly.multibody.

Table 1: M = 0.238e-3 kg; thorax m_Bt = 0.095e-3 kg, 2 l_Bt = 15 mm, 2 w_Bt = 8 mm; abdomen
m_Ba = 0.105e-3 kg, 2 l_Ba = 20 mm, w_Ba = 5 mm; each wing m_W = 0.019e-3 kg, y_tip =
0.049 m, S_W = 1.18e-3 m^2 (one wing, fore and hind together: AR = (2 y_tip)^2 / (2 S_W) =
4.07). Choices (not in the paper):
- thorax: a uniform ellipsoid of semi-axes 7.5 x 4 x 4 mm, centred on the thorax frame;
- abdomen: a uniform ellipsoid of semi-axes 10 x 2.5 x 2.5 mm hinged at its front end, the
  hinge at the thorax's rear end (-7.5, 0, 0) mm;
- wing joint: on the thorax's side, 1 mm ahead of, 4 mm beside (w_Bt) and 3 mm above the
  thorax centre; the wing reaches y_tip = 49 mm from the body axis, so the outline spans
  45 mm from its root. (A joint on the symmetry plane would let lead-lag swing the root's
  trailing edge through the mirror plane of the half model, where it meets its own image.)
- wing: a uniform thin plate of the outline below, its root leading edge at the joint. The
  outline is butterfly-like (fore wing swept forward at the leading edge, the hind wing
  filling the root), with a 6 mm tip chord so the tip panels keep an area; its x coordinates
  are scaled so that the area is exactly S_W.
"""
from __future__ import annotations

import math

import numpy as np

from ..engine import trajectory, wing
from . import multibody

M_THORAX, M_ABDOMEN, M_WING = 0.095e-3, 0.105e-3, 0.019e-3
THORAX_AXES = (7.5e-3, 4.0e-3, 4.0e-3)
ABDOMEN_AXES = (10.0e-3, 2.5e-3, 2.5e-3)
Y_TIP = 0.049
S_WING = 1.18e-3
HINGE_A = np.array([-7.5e-3, 0.0, 0.0])
JOINT_W = np.array([1.0e-3, 4.0e-3, 3.0e-3])

# outline shape (y, x) in mm, x aft from the root leading edge, before scaling to S_WING
_Y = [0.0, 10.0, 20.0, 30.0, 40.0, 49.0]          # stretched to the wing's length
_LE = [0.0, -4.0, -5.0, -4.0, -1.0, 4.0]
_TE = [30.0, 34.0, 33.0, 29.0, 22.0, 12.0]


def planform() -> wing.Planform:
    """The left wing's outline from its root: [y, x] polylines (m), area S_WING, length
    Y_TIP - JOINT_W[1]."""
    y = np.asarray(_Y) * (Y_TIP - JOINT_W[1]) / _Y[-1]
    raw = wing.outline(np.c_[y, _LE * np.array(1e-3)], np.c_[y, _TE * np.array(1e-3)])
    k = S_WING / raw.half_area
    return wing.outline(np.c_[raw.le[:, 0], raw.le[:, 1] * k], np.c_[raw.te[:, 0], raw.te[:, 1] * k])


def _ellipsoid(m, a, b, c) -> np.ndarray:
    return m / 5.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])


def plate(pf: wing.Planform, mass: float, n: int = 200) -> multibody.Link:
    """A uniform thin plate of the outline in the wing frame (chord along -x_W): centre of
    mass and inertia about it by midpoint quadrature on an n x n mesh (error ~1/n^2)."""
    X, _ = wing.mesh(pf, n, n)
    P = np.stack([-X[0], X[1], X[2]])                      # planform (x aft) -> wing frame
    d1 = P[:, 1:, 1:] - P[:, :-1, :-1]
    d2 = P[:, :-1, 1:] - P[:, 1:, :-1]
    dA = 0.5 * np.linalg.norm(np.cross(d1, d2, axis=0), axis=0)
    r = 0.25 * (P[:, 1:, 1:] + P[:, :-1, :-1] + P[:, :-1, 1:] + P[:, 1:, :-1])
    w = mass * dA / dA.sum()
    com = np.einsum("ij,kij->k", w, r) / mass
    d = r - com[:, None, None]
    I = np.einsum("ij,ij->", w, np.einsum("kij,kij->ij", d, d)) * np.eye(3) \
        - np.einsum("ij,kij,lij->kl", w, d, d)
    return multibody.Link(mass, com, I)


def parantica_sita(g: float = 9.80665) -> multibody.Model:
    """The multibody model of Table 1 with the choices in the module docstring."""
    return multibody.Model(
        thorax=multibody.Link(M_THORAX, np.zeros(3), _ellipsoid(M_THORAX, *THORAX_AXES)),
        abdomen=multibody.Link(M_ABDOMEN, np.array([-ABDOMEN_AXES[0], 0.0, 0.0]),
                               _ellipsoid(M_ABDOMEN, *ABDOMEN_AXES)),
        wing=plate(planform(), M_WING), hinge_A=HINGE_A, joint_W=JOINT_W, g=g)


def warped_cosine(top_deg, bottom_deg, period, reversal, harmonics=5) -> trajectory.Fourier:
    """A cosine-like stroke from top (t = 0) to bottom at t = reversal and back, as a Fourier
    series: the phase runs uniformly over each half stroke (a reconstruction of the paper's
    "cosine-like curve" with a 57 % downstroke; its measured data are not published)."""
    mean, amp = 0.5 * (top_deg + bottom_deg), 0.5 * (top_deg - bottom_deg)

    def f(t):
        t = t % period
        ph = math.pi * t / reversal if t < reversal else \
            math.pi * (1.0 + (t - reversal) / (period - reversal))
        return math.radians(mean + amp * math.cos(ph))
    return trajectory.fit(f, period, harmonics)


def bending(down_deg, up_deg, period, reversal, harmonics=5) -> trajectory.Fourier:
    """A two-plane camber angle (rad) through a stroke, as a Fourier series: convex upward
    through the downstroke (down_deg sin(pi t / reversal), from the stroke's top at t = 0 to
    the reversal), flat at the reversal, convex downward through the upstroke (-up_deg sin of
    its own phase) and flat again at the top. A reconstruction of the paper's description of
    Figs. 9-10 (sec. 4.1: peeled convex upward from the start of the downstroke, almost flat at
    the reversal, convex downward in the upstroke); its measured shapes are not published."""

    def f(t):
        t = t % period
        if t < reversal:
            return math.radians(down_deg * math.sin(math.pi * t / reversal))
        return -math.radians(up_deg * math.sin(math.pi * (t - reversal) / (period - reversal)))
    return trajectory.fit(f, period, harmonics)
