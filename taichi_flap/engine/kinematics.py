"""Prescribed rigid motions of a single wing (the ``wing`` model).

Aero frame A (the wind tunnel): x_A downstream along the freestream, z_A up, y_A to the right
wing tip. At rest the wing frame W coincides with A (root leading edge at the origin). The
motion places a wing-frame point r_W at

    r_A(t) = R_y(alpha(t)) (R_x(+-beta(t)) r_W - p_W) + p_W + h(t) e_z,

where p_W = (pivot * c_root, 0, 0) is the pitch axis, R_y(alpha) rotates nose up for alpha > 0
(trailing edge down), and R_x(beta) flaps the right half (y_W > 0) tip up about the root chord
line for beta > 0; the left half (y_W < 0) takes R_x(-beta), as a butterfly's wings do.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

KINDS = ("steady", "impulsive", "heave", "pitch", "flap")


@dataclass(frozen=True)
class WingMotion:
    """A prescribed motion. Angles in rad, lengths in m, frequencies in rad/s.

    kind: one of KINDS. alpha: incidence (mean incidence for pitch). heave: h(t) = h_amp
    sin(omega t). pitch: alpha(t) = alpha + a_amp sin(omega t) about x = pivot. flap:
    beta(t) = b_amp sin(omega t).
    """

    kind: str
    alpha: float = 0.0
    omega: float = 0.0
    h_amp: float = 0.0
    a_amp: float = 0.0
    b_amp: float = 0.0
    pivot: float = 0.0

    @property
    def periodic(self) -> bool:
        return self.kind in ("heave", "pitch", "flap")

    @property
    def period(self) -> float:
        return 2.0 * math.pi / self.omega if self.periodic else math.inf

    def signal(self, t: float) -> float:
        """The motion's own coordinate (h in m, alpha or beta in rad) against which the phase
        of the loads is reported."""
        s = math.sin(self.omega * t)
        return {"heave": self.h_amp * s, "pitch": self.alpha + self.a_amp * s,
                "flap": self.b_amp * s}.get(self.kind, self.alpha)

    def state(self, t: float):
        """(alpha, alpha_dot, beta, beta_dot, h, h_dot) at time t."""
        s, c = math.sin(self.omega * t), math.cos(self.omega * t)
        w = self.omega
        alpha, ad, beta, bd, h, hd = self.alpha, 0.0, 0.0, 0.0, 0.0, 0.0
        if self.kind == "heave":
            h, hd = self.h_amp * s, self.h_amp * w * c
        elif self.kind == "pitch":
            alpha, ad = self.alpha + self.a_amp * s, self.a_amp * w * c
        elif self.kind == "flap":
            beta, bd = self.b_amp * s, self.b_amp * w * c
        return alpha, ad, beta, bd, h, hd

    def place(self, X_W: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Vertex positions X_A (m) and velocities Xd_A (m/s) at t, both (3, ...) like X_W."""
        alpha, ad, beta, bd, h, hd = self.state(t)
        side = np.where(X_W[1] < 0.0, -1.0, 1.0)
        cb, sb = np.cos(side * beta), np.sin(side * beta)
        # flap about the root chord line (x_W axis)
        f = np.stack([X_W[0], cb * X_W[1] - sb * X_W[2], sb * X_W[1] + cb * X_W[2]])
        fd = np.stack([np.zeros_like(X_W[0]), side * bd * (-sb * X_W[1] - cb * X_W[2]),
                       side * bd * (cb * X_W[1] - sb * X_W[2])])
        # pitch about the pivot line x = pivot, z = 0
        ca, sa = math.cos(alpha), math.sin(alpha)
        dx, dz = f[0] - self.pivot, f[2]
        X = np.stack([self.pivot + ca * dx + sa * dz, f[1], -sa * dx + ca * dz + h])
        Xd = np.stack([ca * fd[0] + sa * fd[2] + ad * (-sa * dx + ca * dz),
                       fd[1],
                       -sa * fd[0] + ca * fd[2] + ad * (-ca * dx - sa * dz) + hd])
        return X, Xd

    def root_leading_edge(self, t: float) -> np.ndarray:
        """Position (3,) of the root leading edge (wing-frame origin) at t, m."""
        X, _ = self.place(np.zeros((3, 1)), t)
        return X[:, 0]
