"""Prescribed wing motions (taichi_flap/engine/kinematics.py): velocities are the time derivatives
of the positions, and the angles move the wing the way their signs say."""
import math

import numpy as np
import pytest

from taichi_flap.engine import kinematics, wing

MOTIONS = [
    kinematics.WingMotion("steady", alpha=0.1),
    kinematics.WingMotion("heave", alpha=0.05, omega=3.0, h_amp=0.2),
    kinematics.WingMotion("pitch", alpha=0.05, omega=2.0, a_amp=0.3, pivot=0.25),
    kinematics.WingMotion("flap", alpha=0.1, omega=5.0, b_amp=0.6),
]


@pytest.mark.parametrize("m", MOTIONS, ids=lambda m: m.kind)
def test_velocity_is_the_derivative_of_position(m):
    """Xd equals the central difference of X to O(h^2) (h = 1e-5 s), for both halves."""
    X_W, _ = wing.mesh(wing.rectangle(4.0, 1.0), 3, 6, full_span=True)
    t, h = 0.37, 1e-5
    X1, _ = m.place(X_W, t - h)
    X2, _ = m.place(X_W, t + h)
    _, Xd = m.place(X_W, t)
    np.testing.assert_allclose(Xd, (X2 - X1) / (2 * h), rtol=0, atol=1e-7)


def test_positive_alpha_is_nose_up_and_positive_beta_lifts_both_tips():
    X_W, _ = wing.mesh(wing.rectangle(4.0, 1.0), 1, 2, full_span=True)
    X, _ = kinematics.WingMotion("steady", alpha=0.2).place(X_W, 0.0)
    np.testing.assert_allclose(X[2, 0], 0.0, atol=1e-15)          # leading edge stays put
    np.testing.assert_allclose(X[2, 1], -math.sin(0.2))           # trailing edge goes down
    m = kinematics.WingMotion("flap", omega=1.0, b_amp=0.5)
    X, _ = m.place(X_W, math.pi / 2)                  # beta = +0.5 rad
    tips = X[2, 0, [0, -1]]
    np.testing.assert_allclose(tips, 2.0 * math.sin(0.5))


def test_motion_preserves_lengths():
    """Rigid motions: distances between vertices are unchanged."""
    X_W, _ = wing.mesh(wing.rectangle(4.0, 1.0), 2, 4)
    for m in MOTIONS:
        X, _ = m.place(X_W, 0.8)
        d0 = np.linalg.norm(X_W[:, 1:] - X_W[:, :-1], axis=0)
        d1 = np.linalg.norm(X[:, 1:] - X[:, :-1], axis=0)
        np.testing.assert_allclose(d1, d0, rtol=1e-12)
