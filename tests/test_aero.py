"""The solver state (taichi_flap/engine/lattice.py): boundary condition, Kelvin's theorem, symmetry,
the evaluate/advance contract, wake capacity and numerical failures."""
import dataclasses

import numpy as np
import pytest

from taichi_flap import scene
from taichi_flap.core.errors import NumericalError
from taichi_flap.engine import simulate, wing
from taichi_flap.engine.config import AeroConfig
from taichi_flap.engine.lattice import VortexLattice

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
        colloc, colloc_d, normal = vl.panels()
        u = vl.induced_velocity(colloc, res)
        rel = vl.v_inf[:, None] + u - colloc_d
        vn = np.einsum("kp,kp->p", rel, normal)
        assert np.max(np.abs(vn)) < 1e-10 * sc.speed
        vl.advance(res)


def test_kelvin_total_circulation_stays_zero():
    """The segment bookkeeping (a lattice of closed rings): in every strip the bound
    circulation plus all the circulation in the nascent row and the wake sums to zero to
    round-off at every step, while the bound circulation varies by order one. Kelvin's
    theorem proper, from the velocity field, is test_kelvin_and_stokes_from_the_velocity_field."""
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


@pytest.mark.parametrize("loads", ["kutta_joukowski", "normal", "suction_analogy"])
def test_symmetric_half_model_equals_the_full_model(loads):
    """Solving one half with image vortices reproduces the full-span model to 1e-10: total
    force and moment (lateral parts zero) and each panel's circulation, through a free-wake
    flapping run (the roll-up's sum in double precision: in mixed, float32 rounding breaks
    the full model's symmetry at about 1e-9), in every load model. The flapping half wing's
    root lies on the mirror plane with its normal tilted: its root edge carries no net
    vorticity (its image cancels it), which the normal models must see (kernels/loads.py's
    ON_MIRROR; taken as a free edge it adds a force the full model does not have)."""
    double = {**BASE["wake"], "rollup_precision": "double"}
    sc_h, vl_h, X_h = make(wake=double, loads=loads)
    full = {**BASE, "wake": double, "loads": loads,
            "wing": {**BASE["wing"], "symmetric": False,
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
    """With room for 4 rows, the wake keeps the 4 newest (their strengths are the last four
    trailing-edge circulations, newest first) and they move with the flow."""
    sc, vl, X_W = make(wake={"free": False, "shed_every": 1, "rows": 4})
    te = []
    for n in range(9):
        res = vl.evaluate(*sc.motion.place(X_W, n * sc.dt))
        vl.advance(res)
        te.append(res.gamma[(sc.nc - 1) * sc.ns:])
    lines, strengths = vl.wake_geometry()
    np.testing.assert_array_equal(strengths, np.array(te[::-1][:4]))
    # prescribed wake: material lines one freestream step apart
    dx = np.diff(lines[0, 1:, 0])
    np.testing.assert_allclose(dx, sc.speed * sc.dt, rtol=1e-12)


def circulation_around(vl, res, x0, x1, z0, z1, y, n=64):
    """Line integral of the induced velocity around the rectangle [x0, x1] x [z0, z1] in the
    plane y, right-handed about +y (Gauss-Legendre, n points a side)."""
    s, w = np.polynomial.legendre.leggauss(n)
    total = 0.0
    for (xa, za), (xb, zb) in [((x0, z1), (x1, z1)), ((x1, z1), (x1, z0)),
                               ((x1, z0), (x0, z0)), ((x0, z0), (x0, z1))]:
        pts = np.stack([xa + (xb - xa) * (s + 1) / 2, np.full(n, y), za + (zb - za) * (s + 1) / 2])
        u = vl.induced_velocity(pts, res)
        total += 0.5 * np.sum(w * (u[0] * (xb - xa) + u[2] * (zb - za)))
    return total


def test_kelvin_and_stokes_from_the_velocity_field():
    """Kelvin's theorem seen in the flow itself: the circulation of the induced velocity round
    a loop in a strip's mid-plane is the bound circulation of that strip when the loop holds
    the wing section only, and zero when it holds the wing and all of its wake (heaving wing,
    prescribed wake, after 12 steps). Tolerance 1e-5: the loop passes 0.2 m from the shed
    line and the trailing edge, and a Rosenhead-Moore core of radius r holds the fraction
    r^2 / (rho^2 + r^2) of a vortex's circulation outside radius rho, 2.5e-7 here with
    r = 0.1 mm (with a 5 mm core it would be 6e-4, which is why the core is small here)."""
    d = {**BASE, "motion": {"kind": "heave", "alpha_deg": 4.0, "amplitude": 0.2,
                            "reduced_frequency": 0.3},
         "time": {"dt": 0.8, "duration": 12.0}, "wake": {"free": False, "core_radius": 1e-4}}
    sc = scene.parse(d)
    vl, X_W = simulate.build(sc)
    for n in range(12):
        res = vl.evaluate(*sc.motion.place(X_W, n * sc.dt))
        vl.advance(res)
    res = vl.evaluate(*sc.motion.place(X_W, 12 * sc.dt))
    y = 0.5 * (X_W[1, 0, 1] + X_W[1, 0, 2])           # mid-plane of strip 1
    bound = res.gamma[(sc.nc - 1) * sc.ns + 1]
    z = sc.motion.state(12 * sc.dt)[4]
    te = 0.5 * np.cos(0.07)                           # trailing edge x (chord 0.5, alpha 4 deg)
    gap = 0.25 * sc.speed * sc.dt                     # the shed line sits this far behind it
    wing_only = circulation_around(vl, res, -0.3, te + 0.5 * gap, z - 0.3, z + 0.3, y, n=128)
    assert wing_only == pytest.approx(bound, rel=1e-5)
    lines, _ = vl.wake_geometry()
    everything = circulation_around(vl, res, -0.3, lines[0].max() + 0.5, -1.5, 1.5, y, n=128)
    assert abs(everything) < 1e-5 * abs(bound)


def test_panel_forces_sum_to_the_whole_wing():
    """The totals are the per-panel sums with the mirrored half added: twice the x and z
    components, no side force."""
    sc, vl, X_W = make()
    res = vl.evaluate(*sc.motion.place(X_W, 0.1))
    F = res.force_panel.sum(axis=1)
    np.testing.assert_allclose(res.force, [2 * F[0], 0.0, 2 * F[2]], rtol=1e-13)
    M = res.moment_panel.sum(axis=1)
    np.testing.assert_allclose(res.moment, [0.0, 2 * M[1], 0.0], atol=1e-13 * abs(M[1]))


@pytest.mark.parametrize("one_launch", [True, False])
def test_non_finite_geometry_is_a_numerical_error_naming_the_step(one_launch):
    """A non-finite vertex stops the evaluation with an error that names the step, in the
    one-launch evaluation of a small wing (its solve in the kernel) as in the two-launch one
    around LAPACK."""
    sc, vl, X_W = make()
    vl.one_launch = one_launch
    for n in range(3):
        vl.advance(vl.evaluate(*sc.motion.place(X_W, n * sc.dt)))
    X, Xd = sc.motion.place(X_W, 3 * sc.dt)
    X[2, 1, 1] = np.nan
    with pytest.raises(NumericalError, match="step 3.*non-finite"):
        vl.evaluate(X, Xd)


def test_one_launch_evaluation_equals_the_two_launches_around_lapack():
    """A small wing's evaluation is one launch with its dense solve inside the kernel
    (fused.evaluate_small, Gaussian elimination with partial pivoting); it gives the
    two-launch path's circulation and panel loads to round-off, with a developed free wake,
    its images and a moving wing, and a degenerate wing (every vertex at one point) stops both
    with the same error."""
    sc, vl, X_W = make()
    assert vl.one_launch           # 15 panels, on the CPU
    for n in range(8):
        X, Xd = sc.motion.place(X_W, n * sc.dt)
        vl.one_launch = False
        two = vl.evaluate(X, Xd)
        vl.one_launch = True
        one = vl.evaluate(X, Xd)
        for a, b in ((one.gamma, two.gamma), (one.force_panel, two.force_panel),
                     (one.moment_panel, two.moment_panel)):
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-13 * np.abs(b).max())
        vl.advance(one)
    messages = []
    for one_launch in (True, False):
        vl.one_launch = one_launch
        with pytest.raises(NumericalError) as err:
            vl.evaluate(np.zeros_like(X), Xd)
        messages.append(str(err.value))
    assert messages[0] == messages[1]


def test_grid_of_the_wrong_shape_is_rejected():
    cfg = AeroConfig(nc=2, ns=3, rho=1.0, v_inf=(1.0, 0.0, 0.0), dt=0.1, core_radius=0.01,
                          wake_rows=10)
    vl = VortexLattice(cfg)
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


def multi_rate(vl, far_every, near_rows=1):
    """A fresh lattice of vl's configuration whose far wake is summed every far_every steps
    (the multi-rate sum of taichi_flap/engine/lattice.py)."""
    return VortexLattice(dataclasses.replace(vl.cfg, far_every=far_every,
                                                  near_rows=near_rows))


FAR = {"time": {"dt": 0.005, "duration": 0.8}, "wake": {"free": True, "shed_every": 8}}


def test_far_wake_summed_in_parts_is_the_whole_wake():
    """The far rows are a sub-lattice of their own: at every step where a multi-rate lattice
    sums them (steps 1, 5, 9, ... for far_every 4) its loads are those of a lattice that
    sums the whole wake on the same state, to round-off, through 20 sheddings and a wake
    held to 5 rows (the oldest dropped); and a checkpoint continues it bit for bit."""
    sc, vl, X_W = make(**{**FAR, "wake": {**FAR["wake"], "rows": 5}})
    part, whole = multi_rate(vl, 4), multi_rate(vl, 1)
    checked = 0
    for n in range(sc.steps):
        X, Xd = sc.motion.place(X_W, n * sc.dt)
        if n == 60:
            copy = multi_rate(vl, 4)
            copy.restore(part.state())
        res = part.evaluate(X, Xd)
        assert (res.far_wake is not None) == ((n - 1) % 4 == 0)
        if res.far_wake is not None and part.n_rows > 1:
            whole.restore(part.state())
            ref = whole.evaluate(X, Xd)
            np.testing.assert_allclose(res.force_panel, ref.force_panel, rtol=0,
                                       atol=1e-12 * np.abs(ref.force_panel).max())
            checked += 1
        if n >= 60:
            again = copy.evaluate(X, Xd)
            np.testing.assert_array_equal(again.force_panel, res.force_panel)
            copy.advance(again)
        part.advance(res)
    assert checked >= 30 and part.n_rows == 5


def test_far_wake_extrapolation_is_second_order_in_its_interval():
    """Between its sums the far wake's velocity is extrapolated linearly in time, so the
    change of the loads against the whole wake summed every step falls as the square of the
    interval: 4 times for each halving (measured: 7.7 and 4.2 from 8 to 4 to 2 steps, with
    relative errors 6e-2, 1.5e-2, 1.9e-3). A shedding that took the previous sum of the old
    far rows (not of the rows far after it) makes it first order (ratios 1.6 and 1.0)."""
    sc, vl, X_W = make(**FAR)

    def forces(far_every):
        lat = multi_rate(vl, far_every, near_rows=2)
        out = []
        for n in range(sc.steps):
            res = lat.evaluate(*sc.motion.place(X_W, n * sc.dt))
            out.append(res.force)
            lat.advance(res)
        return np.array(out)

    ref = forces(1)
    err = [np.abs(forces(k) - ref).max() / np.abs(ref).max() for k in (8, 4, 2)]
    assert err[0] < 0.1
    assert err[0] / err[1] > 3.0 and err[1] / err[2] > 3.0, err


def test_far_every_must_divide_the_shedding_interval():
    _, vl, _ = make(**FAR)
    with pytest.raises(ValueError, match="far_every"):
        multi_rate(vl, 3)
    with pytest.raises(ValueError, match="near_rows"):
        multi_rate(vl, 4, near_rows=0)
