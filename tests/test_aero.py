"""The solver state (taichi_flap/aero.py): boundary condition, Kelvin's theorem, symmetry,
the evaluate/advance contract, wake capacity and numerical failures."""
import numpy as np
import pytest

from taichi_flap import aero, kinematics, scene, simulate, wing
from taichi_flap.errors import NumericalError

BASE = {
    "name": "t", "model": "wing", "fluid": {"density": 1.2, "speed": 2.0},
    "wing": {"planform": {"kind": "rectangle", "aspect_ratio": 4.0, "chord": 0.5},
             "panels": {"chordwise": 3, "spanwise": 5}, "symmetric": True},
    "motion": {"kind": "flap", "alpha_deg": 4.0, "amplitude_deg": 25.0, "frequency": 1.2},
    "time": {"dt": 0.02, "duration": 0.3},
    "wake": {"free": True, "shed_every": 2},
}


def make(**over):
    d = {**BASE, **over}
    sc = scene.parse(d)
    vl, X_W = simulate.build(sc)
    return sc, vl, X_W


def test_no_flow_through_the_wing_at_the_collocation_points():
    """After a solve, the normal velocity of the air relative to the wing, freestream +
    induced (from the independent velocity query) - motion, vanishes at every collocation
    point, also with a developed free wake and images."""
    sc, vl, X_W = make()
    for n in range(12):
        X, Xd = sc.motion.place(X_W, n * sc.dt)
        res = vl.evaluate(X, Xd)
        u = vl.induced_velocity(vl.colloc, res)
        rel = vl.v_inf[:, None] + u - vl.colloc_d
        vn = np.einsum("kp,kp->p", rel, vl.normal)
        assert np.max(np.abs(vn)) < 1e-10 * sc.speed
        vl.advance(res)


def test_kelvin_total_circulation_stays_zero():
    """Kelvin's theorem for a start from rest: in every strip the bound circulation plus all
    the circulation in the nascent row and the wake is zero to round-off at every step, while
    the bound circulation itself varies by order one over the flapping."""
    sc, vl, X_W = make()
    bounds = []
    for n in range(sc.steps):
        X, Xd = sc.motion.place(X_W, n * sc.dt)
        vl.advance(vl.evaluate(X, Xd))
        bound, free = vl.strip_circulation()
        assert np.max(np.abs(bound + free)) <= 1e-12 * np.max(np.abs(bound))
        bounds.append(bound)
    bounds = np.array(bounds)
    assert np.ptp(bounds[:, 0]) > 0.2 * np.max(np.abs(bounds[:, 0]))


def test_shed_rows_carry_the_trailing_edge_circulation_of_their_shedding():
    """Each shedding freezes the trailing-edge circulation of that step into the newest wake
    row (the Kutta condition), and older rows keep theirs."""
    sc, vl, X_W = make()
    te_history = []
    for n in range(sc.steps):
        X, Xd = sc.motion.place(X_W, n * sc.dt)
        res = vl.evaluate(X, Xd)
        vl.advance(res)
        if n % sc.shed_every == 0:
            te_history.append(res.gamma[(sc.nc - 1) * sc.ns:].copy())
    _, strengths = vl.wake_geometry()
    np.testing.assert_array_equal(strengths, np.array(te_history[::-1]))


def test_symmetric_half_model_equals_the_full_model():
    """Solving one half with image vortices reproduces the full-span model to 1e-10: total
    force and moment (lateral parts zero) and each panel's circulation, through a free-wake
    flapping run."""
    sc_h, vl_h, X_h = make()
    full = {**BASE, "wing": {**BASE["wing"], "symmetric": False,
                             "panels": {"chordwise": 3, "spanwise": 10}}}
    sc_f = scene.parse(full)
    vl_f, X_f = simulate.build(sc_f)
    for n in range(10):
        t = n * sc_h.dt
        rh = vl_h.evaluate(*sc_h.motion.place(X_h, t))
        rf = vl_f.evaluate(*sc_f.motion.place(X_f, t))
        scale = np.max(np.abs(rf.force))
        np.testing.assert_allclose(rh.force, rf.force, rtol=0, atol=1e-10 * scale)
        np.testing.assert_allclose(rh.moment, rf.moment, rtol=0,
                                   atol=1e-10 * np.max(np.abs(rf.moment)))
        g_right = rf.gamma.reshape(3, 10)[:, 5:].ravel()
        np.testing.assert_allclose(rh.gamma, g_right, rtol=0, atol=1e-10 * np.max(np.abs(g_right)))
        assert abs(rf.force[1]) < 1e-10 * scale
        vl_h.advance(rh)
        vl_f.advance(rf)


def test_evaluate_changes_no_state():
    """evaluate() is a pure trial: a second geometry in between does not alter the result
    for the first, bit for bit; advance() is what changes the next result."""
    sc, vl, X_W = make()
    for n in range(5):
        vl.advance(vl.evaluate(*sc.motion.place(X_W, n * sc.dt)))
    a = vl.evaluate(*sc.motion.place(X_W, 5 * sc.dt))
    vl.evaluate(*sc.motion.place(X_W, 7.3 * sc.dt))
    b = vl.evaluate(*sc.motion.place(X_W, 5 * sc.dt))
    np.testing.assert_array_equal(a.gamma, b.gamma)
    np.testing.assert_array_equal(a.force_panel, b.force_panel)
    vl.advance(a)
    c = vl.evaluate(*sc.motion.place(X_W, 5 * sc.dt))
    assert not np.array_equal(a.gamma, c.gamma)


def test_wake_capacity_drops_the_oldest_rows():
    """With room for 4 rows, the wake keeps the 4 newest and moves with the flow."""
    sc, vl, X_W = make(wake={"free": False, "shed_every": 1, "rows": 4})
    for n in range(9):
        vl.advance(vl.evaluate(*sc.motion.place(X_W, n * sc.dt)))
    lines, strengths = vl.wake_geometry()
    assert strengths.shape == (4, sc.ns)
    # prescribed wake: material lines one freestream step apart, newest nearest the wing
    dx = np.diff(lines[0, 1:, 0])
    np.testing.assert_allclose(dx, sc.speed * sc.dt, rtol=1e-12)


def test_panel_forces_sum_to_the_half_wing_and_moment_transfers():
    """The totals are the per-panel sums (mirrored half added when symmetric), and the moment
    about a point follows M_P = M_O - r_P x F."""
    sc, vl, X_W = make()
    res = vl.evaluate(*sc.motion.place(X_W, 0.1))
    F = res.force_panel.sum(axis=1)
    np.testing.assert_allclose(res.force, [2 * F[0], 0.0, 2 * F[2]], rtol=1e-13)
    p = np.array([0.3, -0.2, 0.1])
    np.testing.assert_allclose(res.moment_about(p), res.moment - np.cross(p, res.force),
                               rtol=1e-13)


def test_non_finite_geometry_is_a_numerical_error_naming_the_step():
    """A non-finite vertex stops the evaluation with an error that names the step."""
    sc, vl, X_W = make()
    for n in range(3):
        vl.advance(vl.evaluate(*sc.motion.place(X_W, n * sc.dt)))
    X, Xd = sc.motion.place(X_W, 3 * sc.dt)
    X[2, 1, 1] = np.nan
    with pytest.raises(NumericalError, match="step 3"):
        vl.evaluate(X, Xd)


def test_grid_of_the_wrong_shape_is_rejected():
    cfg = aero.AeroConfig(nc=2, ns=3, rho=1.0, v_inf=(1.0, 0.0, 0.0), dt=0.1, core_radius=0.01)
    vl = aero.VortexLattice(cfg)
    X, _ = wing.mesh(wing.rectangle(2.0, 1.0), 3, 3)
    with pytest.raises(ValueError, match="vertex grid"):
        vl.evaluate(X, np.zeros_like(X))


def test_far_field_of_the_wing_decays():
    """Far from wing and wake the induced velocity falls off (at least as 1/r^2: a closed
    vortex system has no net circulation)."""
    sc, vl, X_W = make()
    for n in range(6):
        vl.advance(vl.evaluate(*sc.motion.place(X_W, n * sc.dt)))
    p1 = np.array([[0.0], [0.0], [20.0]])
    p2 = np.array([[0.0], [0.0], [40.0]])
    v1 = np.linalg.norm(vl.induced_velocity(p1))
    v2 = np.linalg.norm(vl.induced_velocity(p2))
    assert v2 < v1 / 4 * 1.2
