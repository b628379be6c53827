"""The vortex-lattice engine against classical results (the scenes in scenes/validation/).

Reference values are copied here with their sources; the project's tests never read files
outside the repository.
"""
import math

import numpy as np
import pytest
from scipy.special import hankel2

from conftest import SCENES, run_scene

# Converged linear vortex-lattice CL_alpha (per rad) of flat rectangular wings, and Katz &
# Plotkin's Program 13 with 4 x 13 panels per semispan. Source: taichi_flap reference notes
# (shared/reference/uvlm.md, table 1), computed by horseshoe VLM converged to 4 digits (cosine
# spacing, 32-256 strips) and by running Program 13 (Katz & Plotkin, Low-Speed Aerodynamics,
# 2nd ed., 2001).
CONVERGED_CLA = {1: 1.460, 2: 2.474, 4: 3.612, 8: 4.586}
KP13_4x13_CLA = {1: 1.503, 2: 2.538, 4: 3.691, 8: 4.669}


@pytest.mark.parametrize("ar", [1, 2, 4, 8])
def test_steady_lift_slope_matches_the_converged_lattice(ar):
    """Steady flat plates at 5 deg (4 x 16 cosine panels per semispan, run until CL changes by
    < 1e-4 per chord): CL/alpha within 1 % of the converged lattice value (the issue asks 3 %;
    measured -0.3 to -0.4 %, from below as a finite wake should)."""
    run = run_scene(SCENES / "validation" / f"steady_ar{ar}.yaml")
    st = run.summary["steady"]
    assert st["converged"]
    assert st["CL_alpha_per_rad"] == pytest.approx(CONVERGED_CLA[ar], rel=0.01)
    assert st["CL_alpha_per_rad"] < CONVERGED_CLA[ar]


@pytest.mark.parametrize("ar", [1, 8])
def test_uniform_katz_plotkin_mesh_reproduces_program_13(ar):
    """With Katz & Plotkin's uniform 4 x 13 mesh the steady CL/alpha is within 1 % of their
    Program 13 (measured +0.2 % at AR 8, -0.4 % at AR 1): the coarse-mesh error of the
    converged value comes from the mesh, not from the solver."""
    run = run_scene(SCENES / "validation" / f"steady_ar{ar}.yaml",
                    {"wing": {"panels": {"chordwise": 4, "spanwise": 13, "spacing": "uniform"}}})
    assert run.summary["steady"]["CL_alpha_per_rad"] == pytest.approx(KP13_4x13_CLA[ar], rel=0.01)


# Katz & Plotkin Program 16, impulsive start of the AR 8 rectangular wing at 5 deg, 4 x 13
# panels per semispan, U dt / c = 1/16, free wake: CL at every fourth step (Ut/c = 0, 0.25,
# ..., 9.75). Source: shared/reference/kp_ar8_cl.csv (computed by running the published
# Program 16 source; it reproduces the book's reference log).
KP16_AR8 = [2.1928, 0.3075, 0.3156, 0.3263, 0.3361, 0.3445, 0.3518, 0.3580, 0.3633, 0.3679,
            0.3719, 0.3754, 0.3785, 0.3811, 0.3835, 0.3856, 0.3875, 0.3891, 0.3906, 0.3920,
            0.3932, 0.3942, 0.3952, 0.3961, 0.3969, 0.3976, 0.3983, 0.3989, 0.3994, 0.3999,
            0.4004, 0.4008, 0.4012, 0.4015, 0.4019, 0.4022, 0.4025, 0.4027, 0.4030, 0.4032]


@pytest.fixture(scope="module")
def impulsive_ar8():
    return run_scene(SCENES / "validation" / "impulsive_ar8.yaml")


def test_impulsive_start_follows_katz_plotkin(impulsive_ar8):
    """CL(Ut/c) of the AR 8 impulsive start within 3 % of Program 16 at every Ut/c >= 0.5
    (measured: within 0.3 % from Ut/c = 0.5 on, 0.85 % on the first step)."""
    tb = impulsive_ar8.table
    assert tb.shape[0] == 161
    ut_c = tb[:, 1]               # U = 1 m/s, c = 1 m in the scene
    for m, ref in enumerate(KP16_AR8):
        n = 4 * m
        assert ut_c[n] == pytest.approx(0.25 * m)
        if ut_c[n] >= 0.5:
            assert tb[n, 2] == pytest.approx(ref, rel=0.03), f"Ut/c = {ut_c[n]}"


def test_impulsive_start_has_the_added_mass_spike(impulsive_ar8):
    """The sudden start's first step carries the added-mass impulse rho dGamma/dt A: CL there is
    several times the next step's, and within 3 % of Program 16's 2.1928 (measured -0.85 %;
    with the unsteady term's sign reversed it would be negative)."""
    cl = impulsive_ar8.table[:, 2]
    assert cl[0] > 5.0 * cl[1] > 0.0
    assert cl[0] == pytest.approx(KP16_AR8[0], rel=0.03)


def theodorsen_plunge(k: float) -> complex:
    """CL / (h0/b) for plunge h = h0 exp(i omega t), h up, reduced frequency k = omega b / U:
    CL = pi k^2 - 2 pi i k C(k), C(k) = H1(k) / (H1(k) + i H0(k)), H = Hankel functions of the
    second kind (Theodorsen 1935; Bisplinghoff, Ashley & Halfman 1955, eq. 5-310)."""
    C = hankel2(1, k) / (hankel2(1, k) + 1j * hankel2(0, k))
    return math.pi * k ** 2 - 2j * math.pi * k * C


def test_theodorsen_helper_reproduces_the_tabulated_function():
    """C(k) = F + iG against the classical table of Theodorsen's function (F = 0.8319,
    G = -0.1723 at k = 0.1; F = 0.5979, G = -0.1507 at k = 0.5; e.g. Bisplinghoff, Ashley &
    Halfman 1955), and the plunge lift assembled from it: |CL|/(h0/b) = sqrt((pi k^2 + 2 pi k G)^2
    + (2 pi k F)^2) = 0.5283 and 1.9042."""
    for k, F, G, mag in ((0.1, 0.8319, -0.1723, 0.5283), (0.5, 0.5979, -0.1507, 1.9042)):
        cl = theodorsen_plunge(k)
        C = (cl - math.pi * k ** 2) / (-2j * math.pi * k)
        assert C.real == pytest.approx(F, abs=1e-4) and C.imag == pytest.approx(G, abs=1e-4)
        assert abs(cl) == pytest.approx(mag, abs=1e-4)


@pytest.mark.parametrize("k", [0.1, 0.5])
def test_heaving_wing_follows_theodorsen(k):
    """A heaving wing of aspect ratio 60 (h0 = 0.02 c; k = 0.1: 4 x 16 cosine panels per
    semispan, 40 steps a period; k = 0.5: 8 x 16, 50 steps a period; prescribed wake): the
    first harmonic of CL over the third period within 5 % in amplitude and 5 deg in phase of
    Theodorsen (measured: -2.4 %, +0.4 deg at k = 0.1; +2.1 %, -0.9 deg at k = 0.5)."""
    run = run_scene(SCENES / "validation" / f"heave_k{k}.yaml")
    ref = theodorsen_plunge(k) * 0.02 / 0.5            # h0/b = 0.02 c / (c/2)
    assert run.summary["CL_amplitude"] == pytest.approx(abs(ref), rel=0.05)
    assert run.summary["CL_phase_deg"] == pytest.approx(math.degrees(np.angle(ref)), abs=5.0)


def test_heave_approaches_theodorsen_as_the_aspect_ratio_grows():
    """Theodorsen is the 2D limit: at k = 0.1 the amplitude error shrinks from aspect ratio 20
    to 60 (measured -7.3 % to -2.4 %), the finite-wing downwash fading."""
    ref = abs(theodorsen_plunge(0.1)) * 0.04
    err = {}
    for ar in (20.0, 60.0):
        run = run_scene(SCENES / "validation" / "heave_k0.1.yaml",
                        {"wing": {"planform": {"aspect_ratio": ar}}})
        err[ar] = abs(run.summary["CL_amplitude"] / ref - 1.0)
    assert err[60.0] < 0.5 * err[20.0]


def test_flapping_wing_with_free_wake_becomes_periodic():
    """A wing flapping +-30 deg at k = 0.5 with a free wake, 3 periods of 40 steps: every value
    finite, and after two periods CL, CD and Cm repeat from one period to the next within 2 %
    of their peak (measured 0.05 %)."""
    run = run_scene(SCENES / "validation" / "flap_free_wake.yaml")
    tb = run.table
    assert run.error is None and np.all(np.isfinite(tb))
    m = 40
    assert tb.shape[0] >= 3 * m
    for col in (2, 3, 5):
        p2, p3 = tb[m:2 * m, col], tb[2 * m:3 * m, col]
        assert np.max(np.abs(p3 - p2)) <= 0.02 * np.max(np.abs(p3))
    # flapping makes thrust: the mean CD over the last period is negative
    assert run.summary["last_period_mean"]["CD"] < 0.0
