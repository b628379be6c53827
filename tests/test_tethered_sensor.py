"""The tethered sensor (taichi_flap/butterfly/flight.py) in vacuum, against the momentum balance of the
whole butterfly computed independently of the sensor's code path.

With the air density at zero and gravity on, the thorax held still at the scene's pose, the
only external loads on the butterfly are its weight and the mount's wrench. The sensor reads
the wrench the butterfly applies to the mount with the weight removed, i.e. minus the rate of
change of the butterfly's momentum:
    L = -m a_cm,z,  D = +m a_cm,x  (D along the mainstream, -x_I),
    M = -(dH/dt) . (head-up axis -y_I) = +dH_y/dt,
m the total mass, a_cm the acceleration of the whole centre of mass, H the angular momentum
about the (fixed) thorax centre of mass. Here a_cm comes from multibody.centre_of_mass along
the prescribed motion by central differences in time, and H from the links' centres of mass
and rotations (multibody.poses) with velocities and angular velocities by central
differences in time: no mass matrix, bias vector or Jacobian.
"""
import numpy as np
import pytest

from conftest import SCENES
from taichi_flap import scene
from taichi_flap.butterfly import config, flight
from taichi_flap.butterfly import multibody as mb

H_STEP = 5e-5      # s, the finite-difference step (T / 1920)


@pytest.fixture(scope="module")
def vacuum_run():
    sc = scene.load(SCENES / "tethered.yaml",
                    {"fluid": {"density": 0.0},
                     "time": {"steps_per_period": 200, "periods": 1, "warmup_periods": 0}})
    run = flight.run(sc)
    assert run.error is None
    return sc, run, {c: i for i, c in enumerate(run.columns)}


def q_at(sc, t):
    """The held thorax (the scene's pose) and the joints on their trajectories at t."""
    q = np.zeros(mb.NQ)
    q[:3] = sc.thorax
    for k, name in enumerate(config.JOINTS):
        q[3 + k] = sc.joints[name](t)[0]
    return q


def com_acceleration(sc, t, h):
    c = lambda s: mb.centre_of_mass(sc.model, q_at(sc, s))
    return (c(t + h) - 2.0 * c(t) + c(t - h)) / (h * h)


def angular_momentum_y(sc, t, h):
    """H_y about the thorax centre of mass, both wings (mirror images: the same H_y each):
    sum m (c - p_B) x v + R I R^T w, with v = dc/dt and [w]x = dR/dt R^T by central
    differences."""
    m = sc.model

    def links(s):
        P = mb.poses(m, q_at(sc, s))
        return P.p_B, ((m.thorax, P.c_T, P.R_B, 1.0), (m.abdomen, P.c_A, P.R_A, 1.0),
                       (m.wing, P.c_W, P.R_W, 2.0))

    p_B, now = links(t)
    _, before = links(t - h)
    _, after = links(t + h)
    H = 0.0
    for (link, c, R, k), (_, c0, R0, _), (_, c1, R1, _) in zip(now, before, after):
        v = (c1 - c0) / (2.0 * h)
        W = (R1 - R0) / (2.0 * h) @ R.T
        w = 0.5 * np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]])
        H += k * (link.mass * np.cross(c - p_B, v)[1] + (R @ link.inertia @ R.T @ w)[1])
    return H


def angular_momentum_rate_y(sc, t, h):
    return (angular_momentum_y(sc, t + h, h) - angular_momentum_y(sc, t - h, h)) / (2.0 * h)


def test_vacuum_run_holds_the_thorax_at_the_scenes_pose(vacuum_run):
    sc, run, idx = vacuum_run
    tb = run.table
    for k, c in enumerate(("x", "z", "th_t")):
        assert np.all(tb[:, idx[c]] == sc.thorax[k])
    assert np.all(tb[:, idx["L_aero"]] == 0.0) and np.all(tb[:, idx["M_aero"]] == 0.0)


def test_vacuum_lift_and_drag_are_minus_the_centre_of_mass_momentum_rate(vacuum_run):
    """L = -m a_cm,z and D = m a_cm,x at every recorded step, within 1e-4 of the peak
    reading. The central difference's error is h^2/12 of the fourth derivative, (w h)^2/12
    relative for a harmonic w: 9e-5 for the 10th harmonic of the flapping frequency at
    h = T/1920 (the prescribed joints have 5, the positions' nonlinearity adds more, with
    falling amplitudes); rounding, ~1e-16 * 0.05 m / h^2, is negligible. The step-doubling
    estimate of that error is asserted to be ten times smaller still. A reading with the
    wrong sign of the inertial part, or with the weight left in (m g = 2.3e-3 N), is off by
    the order of the peak. Measured: 5e-6 of the peak in L, 3e-6 in D."""
    sc, run, idx = vacuum_run
    mt = sc.model.total_mass
    tb = run.table
    t = tb[:, idx["t"]]
    a = np.array([com_acceleration(sc, s, H_STEP) for s in t])
    a2 = np.array([com_acceleration(sc, s, 2 * H_STEP) for s in t])
    L, D = tb[:, idx["L"]], tb[:, idx["D"]]
    peak = max(np.abs(L).max(), np.abs(D).max())
    assert peak > 0.3 * mt * sc.model.g                 # the flapping's inertia is large
    fd_error = np.abs(a2 - a).max() / 3.0 * mt         # error of the step-h estimate
    assert fd_error < 1e-5 * peak
    np.testing.assert_allclose(L, -mt * a[:, 2], rtol=0, atol=1e-4 * peak)
    np.testing.assert_allclose(D, mt * a[:, 0], rtol=0, atol=1e-4 * peak)


def test_vacuum_pitching_moment_is_the_angular_momentum_rate(vacuum_run):
    """M (head up) = dH_y/dt about the held thorax centre of mass, with the weight's moment
    removed at every instant (gravity is on: leaving it in would add m g times the centre of
    mass's horizontal offset, 2e-5 N m against a peak of 3.5e-5 N m). Nested central
    differences (velocities, then their rate): twice the single difference's relative
    error, allowed 2e-4 of the peak; the step-doubling estimate asserted ten times smaller.
    Measured: 1e-5 of the peak."""
    sc, run, idx = vacuum_run
    tb = run.table
    t = tb[:, idx["t"]]
    dH = np.array([angular_momentum_rate_y(sc, s, H_STEP) for s in t])
    dH2 = np.array([angular_momentum_rate_y(sc, s, 2 * H_STEP) for s in t])
    M = tb[:, idx["M"]]
    peak = np.abs(M).max()
    assert peak > 1e-6
    assert np.abs(dH2 - dH).max() / 3.0 < 2e-5 * peak
    np.testing.assert_allclose(M, dH, rtol=0, atol=2e-4 * peak)
