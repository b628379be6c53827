"""The passive torsion wing of section 5 (eqs. 7-8): the feathering joint as a spring-damper.

Owns the model's numbers and its torque law: the wing's inertia about its feathering axis,
the damping coefficient from a damping ratio, a strip-theory estimate of the air's added
inertia, and tau_theta = tau_ff - G_P (theta - theta_d) - G_D (thetadot - thetadot_d) per
wing. Knows nothing of the air's solver, of scenes, files or Taichi: the flight loop
(taichi_flap.butterfly.flight) supplies the feedforward torque and the state.

The feathering axis is the wing frame's y_W axis through the wing joint (the third joint
axis of taichi_flap.butterfly.multibody, u_W[:, 2]); the twist is e = theta - theta_d, rad, positive
leading edge up. Every torque here is one wing's, N m, about that axis; the multibody's
generalised force on theta is twice it (both wings move together).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

FEEDFORWARDS = ("rigid", "inertial", "none")


@dataclass(frozen=True)
class Torsion:
    """One wing's spring-damper feathering joint (SI).

    stiffness: G_P = K, N m/rad. damping: G_D, N m s/rad. inertia: the wing's own about the
    feathering axis, kg m^2 (pose independent). damping_ratio: the scene's zeta (in vacuum).
    feedforward: "rigid" | "inertial" | "none"; ff_table: for "rigid", the torque tau_ff
    (N m) at the m steps of one period, t = k T / m, k = 0 .. m-1, repeated every period.
    initial_offset, initial_rate: e and e_d at the start of the recording, rad and rad/s;
    the warm-up holds the wing at theta_d + warmup_offset (by default initial_offset), still.
    added_inertia: the strip-theory
    estimate of the air's added inertia about the axis, kg m^2.
    """

    stiffness: float
    damping: float
    inertia: float
    damping_ratio: float
    feedforward: str
    initial_offset: float
    added_inertia: float
    ff_table: tuple = ()
    ff_source: str = ""
    initial_rate: float = 0.0      # e_d at the start of the recording, rad/s
    warmup_offset: float | None = None   # e through the warm-up, rad (None: initial_offset)

    @property
    def held_offset(self) -> float:
        """The twist the warm-up holds, rad: the release jumps from it to initial_offset."""
        return self.initial_offset if self.warmup_offset is None else self.warmup_offset

    @property
    def natural_frequency(self) -> float:
        """sqrt(K / I_theta), rad/s, in vacuum."""
        return math.sqrt(self.stiffness / self.inertia)

    @property
    def added_inertia_ratio(self) -> float:
        return self.added_inertia / self.inertia

    def flex(self, e: float, e_d: float) -> tuple[float, float]:
        """(spring, damper) parts of eq. (8), N m: -G_P e and -G_D e_d for the twist e (rad)
        and its rate e_d (rad/s)."""
        return -self.stiffness * e, -self.damping * e_d

    def rigid_feedforward(self, t: float, period: float) -> float:
        """tau_ff at t (s) from the rigid run's period, linear between its samples."""
        tab = self.ff_table
        m = len(tab)
        s = (t / period) % 1.0 * m
        k = int(round(s))
        if abs(s - k) < 1e-6:    # on a sample (the loop's steps): exactly that sample
            return float(tab[k % m])
        k = int(math.floor(s))
        w = s - k
        return float((1.0 - w) * tab[k % m] + w * tab[(k + 1) % m])

    def summary(self) -> dict:
        """The summary.json block (SI; the in-air values use the added-inertia estimate)."""
        wn = self.natural_frequency
        r = self.added_inertia_ratio
        return {"stiffness": self.stiffness, "damping": self.damping, "inertia": self.inertia,
                "natural_frequency_hz": wn / (2.0 * math.pi),
                "damping_ratio": self.damping_ratio,
                "added_inertia": self.added_inertia, "added_inertia_ratio": r,
                "natural_frequency_in_air_hz": wn / math.sqrt(1.0 + r) / (2.0 * math.pi),
                "damping_ratio_in_air": self.damping_ratio / math.sqrt(1.0 + r),
                "feedforward": self.feedforward, "feedforward_from": self.ff_source or None,
                "initial_offset_deg": math.degrees(self.initial_offset),
                "initial_rate_deg": math.degrees(self.initial_rate)}


def feathering_inertia(wing_link) -> float:
    """The wing's moment of inertia about its feathering axis (y_W through the joint, the
    frame's origin), kg m^2: I_yy about the centre of mass plus m (x_c^2 + z_c^2) (parallel
    axes). wing_link: a multibody.Link in the wing frame."""
    c = np.asarray(wing_link.com, dtype=float)
    return float(wing_link.inertia[1, 1] + wing_link.mass * (c[0] ** 2 + c[2] ** 2))


def damping_coefficient(stiffness: float, damping_ratio: float, inertia: float) -> float:
    """G_D = 2 zeta sqrt(K I), N m s/rad: the damping ratio zeta of the wing alone."""
    return 2.0 * damping_ratio * math.sqrt(stiffness * inertia)


def added_inertia_strip(planform, density: float, n: int = 2000) -> float:
    """The air's added inertia about the feathering axis (the root's x = 0 line, along the
    span), kg m^2, by strip theory: each strip of half chord b whose mid-chord lies x_m aft
    of the axis adds rho pi b^2 (b^2 / 8 + x_m^2) per unit span, the non-circulatory pitch
    inertia of a flat plate (Theodorsen 1935, the alpha'' term rho pi b^4 (1/8 + a^2) with
    a = x_m / b). planform: a wing.Planform, x aft of the root's leading edge. Strip theory
    ignores the tip's relief, so it overestimates a wing of aspect ratio 4 somewhat."""
    y = np.linspace(0.0, planform.semispan, n + 1)
    le = np.interp(y, planform.le[:, 0], planform.le[:, 1])
    te = np.interp(y, planform.te[:, 0], planform.te[:, 1])
    b, xm = 0.5 * (te - le), 0.5 * (te + le)
    f = density * math.pi * b * b * (b * b / 8.0 + xm * xm)
    return float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(y)))
