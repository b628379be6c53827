"""The wing time loop (taichi_flap/engine/simulate.py): coefficients, steady convergence, period
statistics."""
import math

import numpy as np
import pytest

from taichi_flap import scene
from taichi_flap.engine import simulate

STEADY = {
    "name": "s", "model": "wing", "fluid": {"density": 1.0, "speed": 1.0},
    "wing": {"planform": {"kind": "rectangle", "aspect_ratio": 20.0, "chord": 1.0},
             "panels": {"chordwise": 8, "spanwise": 12, "spacing": "cosine"}},
    "motion": {"kind": "steady", "alpha_deg": 5.0},
    "time": {"dt": 0.5, "duration": 400.0},
    "wake": {"free": False, "core_radius": 1.0e-4},
}


def test_flat_plate_pitching_moment_about_the_leading_edge_is_a_quarter_of_the_lift():
    """Thin-airfoil theory: a flat plate's centre of pressure is at the quarter chord, so
    Cm_LE = -CL/4 (nose down). A steady AR 20 plate: Cm/CL within 3 % of -0.25 (measured
    -0.2465)."""
    s = simulate.run_wing(scene.parse(STEADY)).summary
    assert s["steady"]["converged"]
    assert s["final"]["Cm"] / s["final"]["CL"] == pytest.approx(-0.25, rel=0.03)


def test_moment_reference_is_the_root_leading_edge_wherever_the_outline_starts():
    """The same rectangle given as an outline whose polylines start at x = 0.5 m: the mesh is
    placed with its root leading edge at the origin, so CL and Cm are unchanged."""
    d = {**STEADY, "wing": {**STEADY["wing"], "panels": {"chordwise": 4, "spanwise": 6}},
         "time": {"dt": 0.5, "duration": 6.0}}
    a = simulate.run_wing(scene.parse(d)).table
    shifted = {**d, "wing": {**d["wing"], "planform": {
        "kind": "outline", "leading_edge": [[0.0, 0.5], [10.0, 0.5]],
        "trailing_edge": [[0.0, 1.5], [10.0, 1.5]]}}}
    b = simulate.run_wing(scene.parse(shifted)).table
    np.testing.assert_allclose(b[:, 2:6], a[:, 2:6], rtol=1e-12, atol=1e-14)


def test_steady_run_at_zero_lift_converges():
    """At zero incidence CL stays 0; the convergence test must still stop the run."""
    d = {**STEADY, "motion": {"kind": "steady", "alpha_deg": 0.0}}
    s = simulate.run_wing(scene.parse(d)).summary
    assert s["steady"]["converged"] and s["steps"] < 10


def test_first_harmonic_recovers_amplitude_and_phase():
    """y = 0.3 + 2 cos(w t - 0.7) sampled over one period: mean 0.3, amplitude 2, phase -0.7."""
    w = 2.0
    t = np.linspace(0.0, 2 * math.pi / w, 41)[:-1]
    mean, amp, ph = simulate.first_harmonic(t, 0.3 + 2.0 * np.cos(w * t - 0.7), w)
    assert (mean, amp, ph) == pytest.approx((0.3, 2.0, -0.7), abs=1e-12)
