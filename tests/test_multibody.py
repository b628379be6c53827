"""The multibody model (taichi_flap/butterfly/multibody.py) against an independent derivation from
positions and energy, conservation laws and closed forms."""
import numpy as np
import pytest

from taichi_flap.butterfly import integrate
from taichi_flap.butterfly import multibody as mb


def model(seed=0, g=9.80665):
    """A butterfly-like model with random (but plausible) sizes, offsets and inertias."""
    rng = np.random.default_rng(seed)

    def link(m, size):
        A = rng.standard_normal((3, 3))
        I = A @ A.T * m * size ** 2 * 0.05 + np.eye(3) * m * size ** 2 * 0.02
        return mb.Link(m, rng.uniform(-size, size, 3) * 0.5, I)

    return mb.Model(thorax=link(0.095e-3, 7.5e-3), abdomen=link(0.105e-3, 10e-3),
                    wing=link(0.019e-3, 25e-3), hinge_A=np.array([-7.5e-3, 0.0, 0.5e-3]),
                    joint_W=np.array([1.5e-3, 0.0, 3.0e-3]), g=g)


def random_state(rng):
    q = rng.uniform(-1.0, 1.0, mb.NQ) * np.array([0.05, 0.05, 1, 1, 1.2, 0.5, 0.7])
    qd = rng.uniform(-1.0, 1.0, mb.NQ) * np.array([2.0, 2.0, 30, 40, 80, 40, 60])
    return q, qd


# ---- an independent derivation: kinetic energy from positions by complex-step derivatives
def _vee(S):
    return np.array([S[2, 1], S[0, 2], S[1, 0]])


def kinetic_from_positions(m: mb.Model, q, qd, eps=1e-30):
    """K = sum 1/2 m |v|^2 + 1/2 w.I.w with v = d/dt c(q + t qd), Rdot = d/dt R(q + t qd) by
    the complex step (exact to rounding), w from Rdot R^T."""
    Pc = mb.poses(m, q + 1j * eps * qd)
    P = mb.poses(m, q)
    K = 0.0
    for link, R, Rc, c, k in ((m.thorax, P.R_B, Pc.R_B, Pc.c_T, 1.0),
                              (m.abdomen, P.R_A, Pc.R_A, Pc.c_A, 1.0),
                              (m.wing, P.R_W, Pc.R_W, Pc.c_W, 2.0)):
        v = c.imag / eps
        w = _vee((Rc.imag / eps) @ R.T)
        K += k * (0.5 * link.mass * v @ v + 0.5 * w @ (R @ link.inertia @ R.T) @ w)
    return K


def mass_matrix_from_energy(m, q):
    """M from K's Hessian in qd (K is quadratic: polarisation is exact)."""
    E = np.eye(mb.NQ)
    k1 = np.array([kinetic_from_positions(m, q, E[i]) for i in range(mb.NQ)])
    M = np.diag(2.0 * k1)
    for i in range(mb.NQ):
        for j in range(i + 1, mb.NQ):
            M[i, j] = M[j, i] = kinetic_from_positions(m, q, E[i] + E[j]) - k1[i] - k1[j]
    return M


def dM_dq(m, q, k, d=1e-3):
    """dM/dq_k by Richardson-extrapolated central differences (error O(d^4))."""
    e = np.eye(mb.NQ)[k]
    D = lambda s: (mass_matrix_from_energy(m, q + s * e) - mass_matrix_from_energy(m, q - s * e)) / (2 * s)
    return (4.0 * D(d / 2) - D(d)) / 3.0


def bias_from_lagrange(m, q, qd):
    """h = d/dt(dK/dqd) - dK/dq + dV/dq at qdd = 0: sum_k dM/dq_k qd_k qd - 1/2 qd.dM/dq.qd
    + g sum m dz/dq (complex step on the potential)."""
    dM = [dM_dq(m, q, k) for k in range(mb.NQ)]
    h = sum(dM[k] * qd[k] for k in range(mb.NQ)) @ qd
    h -= 0.5 * np.array([qd @ dM[i] @ qd for i in range(mb.NQ)])
    for i in range(mb.NQ):
        Pc = mb.poses(m, q + 1j * 1e-30 * np.eye(mb.NQ)[i])
        V = m.g * (m.thorax.mass * Pc.c_T[2] + m.abdomen.mass * Pc.c_A[2]
                   + 2 * m.wing.mass * Pc.c_W[2])
        h[i] += V.imag / 1e-30
    return h


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_mass_matrix_is_symmetric_positive_definite(seed):
    rng = np.random.default_rng(seed)
    m = model(seed)
    for _ in range(5):
        q, qd = random_state(rng)
        M, _ = mb.dynamics(m, q, qd)
        np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-15 * np.abs(M).max())
        assert np.linalg.eigvalsh(M).min() > 0.0


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_mass_matrix_and_bias_agree_with_the_lagrangian_from_positions(seed):
    """M and h of the Newton-Euler projection equal M = d2K/dqd2 and the Euler-Lagrange
    h = d/dt(dK/dqd) - dK/dq + dV/dq of K built from link positions and rotations alone,
    to 1e-8 relative."""
    rng = np.random.default_rng(10 + seed)
    m = model(seed)
    q, qd = random_state(rng)
    M, h = mb.dynamics(m, q, qd)
    np.testing.assert_allclose(M, mass_matrix_from_energy(m, q), rtol=0,
                               atol=1e-8 * np.abs(M).max())
    ref = bias_from_lagrange(m, q, qd)
    np.testing.assert_allclose(h, ref, rtol=0, atol=1e-8 * np.abs(ref).max())


def free_accel(m, gravity=False):
    free = np.ones(mb.NQ, bool)

    def accel(t, q, qd):
        M, h = mb.dynamics(m, q, qd, gravity=gravity)
        return mb.solve_partitioned(M, h, free, np.zeros(mb.NQ), np.zeros(mb.NQ))[0]
    return accel


def test_energy_is_conserved_with_second_order_error():
    """All joints free, no air, no gravity, no torque: the kinetic energy is conserved; the
    modified Euler error after 0.05 s falls about 4x (3 to 5) when dt halves."""
    m = model(3)
    q0, qd0 = random_state(np.random.default_rng(5))
    qd0 *= 0.2
    E0 = mb.energy(m, q0, qd0, gravity=False)
    errors = []
    for dt in (1e-4, 5e-5):
        q, qd = q0.copy(), qd0.copy()
        for n in range(int(round(0.05 / dt))):
            q, qd, _ = integrate.heun(free_accel(m), n * dt, q, qd, dt)
        errors.append(abs(mb.energy(m, q, qd, gravity=False) - E0) / E0)
    assert errors[0] < 1e-3
    assert 3.0 < errors[0] / errors[1] < 5.0


def flapping(t):
    """Prescribed joint angles, rates and accelerations (smooth sinusoids)."""
    w = 2 * np.pi * 10.4
    amp = np.array([0.0, 0.0, 0.0, 0.5, 1.0, 0.2, 0.3])
    ph = np.array([0, 0, 0, np.pi, 0.0, 0.5, 1.5])
    return (amp * np.sin(w * t + ph), amp * w * np.cos(w * t + ph),
            -amp * w * w * np.sin(w * t + ph))


def momenta(m, q, qd):
    """Linear momentum (x, z) and angular momentum about the centre of mass (y) of the whole
    butterfly (both wings), from the link velocities."""
    P = mb.poses(m, q)
    c = mb.centre_of_mass(m, q)
    p = np.zeros(3)
    H = 0.0
    for name, link, R, com, k in (("B", m.thorax, P.R_B, P.c_T, 1.0),
                                  ("A", m.abdomen, P.R_A, P.c_A, 1.0),
                                  ("W", m.wing, P.R_W, P.c_W, 2.0)):
        v = mb.point_jacobian(P, name, com) @ qd
        w = mb.angular_jacobian(P, name) @ qd
        p += k * link.mass * v
        H += k * (link.mass * np.cross(com - c, v)[1] + (R @ link.inertia @ R.T @ w)[1])
    return p[[0, 2]], H


def test_flapping_in_vacuum_keeps_the_centre_of_mass_and_zero_momentum():
    """No air, no gravity, prescribed flapping, free thorax starting with zero momentum: the
    centre of mass stays put and linear and angular momentum stay zero, to the integrator's
    second order (the errors fall about 4x when dt halves), while the thorax pitches and
    moves in reaction."""
    m = model(4)
    free = np.array([True, True, True, False, False, False, False])

    def accel(t, q, qd):
        qp, qdp, qddp = flapping(t)
        q = np.where(free, q, qp)
        qd = np.where(free, qd, qdp)
        M, h = mb.dynamics(m, q, qd, gravity=False)
        return mb.solve_partitioned(M, h, free, qddp, np.zeros(mb.NQ))[0]

    drift = []
    for dt in (1e-4, 5e-5):
        qp, qdp, _ = flapping(0.0)
        q = qp.copy()
        qd = qdp.copy()
        # start with zero total momentum: solve for the thorax rates
        M, _ = mb.dynamics(m, q, qd, gravity=False)
        qd[:3] = -np.linalg.solve(M[:3, :3], M[:3, 3:] @ qd[3:])
        c0 = mb.centre_of_mass(m, q)
        P = mb.poses(m, q)
        v_wing = mb.point_jacobian(P, "W", P.c_W) @ qd
        w_wing = mb.angular_jacobian(P, "W") @ qd
        p_ref = m.wing.mass * np.linalg.norm(v_wing)           # one wing's momentum
        H_ref = np.linalg.norm(P.R_W @ m.wing.inertia @ P.R_W.T @ w_wing)
        assert np.allclose(momenta(m, q, qd)[0], 0.0, atol=1e-12 * p_ref)
        for n in range(int(round(0.096 / dt))):
            t = n * dt
            q, qd, _ = integrate.heun(accel, t, q, qd, dt)
            qp, qdp, _ = flapping(t + dt)
            q[~free], qd[~free] = qp[~free], qdp[~free]
        p, H = momenta(m, q, qd)
        drift.append(np.array([*(mb.centre_of_mass(m, q) - c0)[[0, 2]], *p, H]))
        assert abs(q[mb.TH_T]) > 1e-3 or abs(qd[mb.TH_T]) > 1e-2      # it does react
    d0, d1 = (np.abs(d) for d in drift)
    # scales: the wing's span, one wing's linear and angular momentum
    scale = np.array([0.05, 0.05, p_ref, p_ref, H_ref])
    assert np.all(d0 < 1e-3 * scale)
    ratio = d0 / d1
    assert np.all((ratio > 3.0) & (ratio < 5.5)), ratio


def test_gravity_alone_is_free_fall():
    """No flapping (joints held still), free thorax at rest: it falls at g without turning."""
    m = model(5)
    q, _ = random_state(np.random.default_rng(7))
    M, h = mb.dynamics(m, q, np.zeros(mb.NQ))
    free = np.array([True, True, True, False, False, False, False])
    qdd, _ = mb.solve_partitioned(M, h, free, np.zeros(mb.NQ), np.zeros(mb.NQ))
    np.testing.assert_allclose(qdd[:3], [0.0, -m.g, 0.0], atol=1e-12 * m.g)


def test_tethered_thorax_force_is_the_momentum_rate_plus_weight():
    """Thorax held (eq. 4), no air: the force the mount applies equals the rate of change of
    the whole body's linear momentum plus its weight; the momentum rate is taken here from
    centre-of-mass positions by finite differences in time along the prescribed motion."""
    m = model(6)
    t0 = 0.013
    held = np.array([0.01, -0.02, 0.4, 0, 0, 0, 0])

    def state(t):
        qp, qdp, qddp = flapping(t)
        return np.where(np.arange(mb.NQ) < 3, held, qp), np.where(np.arange(mb.NQ) < 3, 0.0, qdp), \
            np.where(np.arange(mb.NQ) < 3, 0.0, qddp)

    q, qd, qdd = state(t0)
    M, h = mb.dynamics(m, q, qd)
    _, tau = mb.solve_partitioned(M, h, np.zeros(mb.NQ, bool), qdd, np.zeros(mb.NQ))
    d = 1e-4
    c = lambda t: mb.centre_of_mass(m, state(t)[0])
    acc = lambda s: (c(t0 + s) - 2 * c(t0) + c(t0 - s)) / s ** 2
    a = (4 * acc(d / 2) - acc(d)) / 3
    F = m.total_mass * (a + np.array([0.0, 0.0, m.g]))
    np.testing.assert_allclose(tau[[mb.X, mb.Z]], F[[0, 2]], rtol=0, atol=1e-6 * np.abs(F).max())


def test_generalised_force_equals_virtual_work_of_the_loads():
    """Forces F_p at points r_p on the wing (and a couple) give tau_k = sum_p F_p . dr_p/dq_k:
    the virtual work under a perturbation of each coordinate (complex-step derivatives of the
    points' positions), to 1e-10."""
    m = model(7)
    rng = np.random.default_rng(8)
    q, _ = random_state(rng)
    r_W = rng.uniform(-0.02, 0.04, (5, 3))                  # points in the wing frame
    F = rng.standard_normal((5, 3)) * 1e-3
    P = mb.poses(m, q)
    r_I = P.p_W + r_W @ P.R_W.T
    F_tot = F.sum(axis=0)
    M_O = np.cross(r_I, F).sum(axis=0)
    tau = mb.wrench_to_generalised(P, "W", F_tot, M_O)
    ref = np.zeros(mb.NQ)
    for k in range(mb.NQ):
        Pc = mb.poses(m, q + 1j * 1e-30 * np.eye(mb.NQ)[k])
        dr = (Pc.p_W + r_W @ Pc.R_W.T).imag / 1e-30
        ref[k] = np.sum(F * dr)
    np.testing.assert_allclose(tau, ref, rtol=0, atol=1e-10 * np.abs(ref).max())


# ---- the frame conventions of the module docstring, as point positions (the butterfly preset)
def _preset():
    from taichi_flap.butterfly import preset as butterfly
    return butterfly.parantica_sita()


def _point(P, link, r):
    """Position in I of a point r (3,) given in the frame of link "B", "A" or "W"."""
    R, o = {"B": (P.R_B, P.p_B), "A": (P.R_A, P.p_A), "W": (P.R_W, P.p_W)}[link]
    return o + R @ np.asarray(r, dtype=float)


def _q(**angles_deg):
    q = np.zeros(mb.NQ)
    for k, v in angles_deg.items():
        q[mb.NAMES.index(k)] = np.radians(v)
    return q


def test_thorax_pitch_is_head_up_positive():
    """th_t = +30 deg: the head end of the thorax, (l_t, 0, 0) in B, is 30 deg above the
    horizontal ahead of the thorax centre; the abdomen hinge at the rear end is below it; the
    dorsal axis z_B leans back (x < 0)."""
    m = _preset()
    lt = 7.5e-3
    P = mb.poses(m, _q(th_t=30.0))
    head = _point(P, "B", [lt, 0.0, 0.0])
    c, s = np.cos(np.radians(30.0)), np.sin(np.radians(30.0))
    np.testing.assert_allclose(head, [lt * c, 0.0, lt * s], rtol=0, atol=1e-15)
    assert head[2] > P.p_B[2] + 3e-3
    np.testing.assert_allclose(P.p_A, [-lt * c, 0.0, -lt * s], rtol=0, atol=1e-15)
    assert P.p_A[2] < P.p_B[2] - 3e-3
    dorsal = _point(P, "B", [0.0, 0.0, 1.0]) - P.p_B
    np.testing.assert_allclose(dorsal, [-s, 0.0, c], rtol=0, atol=1e-15)


def test_abdomen_angle_positive_lifts_the_abdomen_tip():
    """th_a = +20 deg: the abdomen tip, 20 mm aft of the hinge (-20 mm, 0, 0) in A, rises
    20 sin 20 deg mm above the hinge (thorax level); with the thorax pitched, it moves to the
    dorsal side of the body axis."""
    m = _preset()
    la = 20e-3
    P = mb.poses(m, _q(th_a=20.0))
    tip = _point(P, "A", [-la, 0.0, 0.0])
    a = np.radians(20.0)
    np.testing.assert_allclose(tip - P.p_A, [-la * np.cos(a), 0.0, la * np.sin(a)],
                               rtol=0, atol=1e-15)
    P = mb.poses(m, _q(th_t=30.0, th_a=20.0))
    tip = _point(P, "A", [-la, 0.0, 0.0])
    z_B = P.R_B[:, 2]
    assert (tip - P.p_A) @ z_B == pytest.approx(la * np.sin(a), rel=1e-12)


def test_flapping_positive_raises_the_wing_tip():
    """beta = +25 deg: a point 45 mm out along the span (0, 45 mm, 0) in W rises 45 sin 25 deg
    mm above the wing joint (thorax level), and stays on the left (y > 0); with the thorax
    pitched, it is on the dorsal side."""
    m = _preset()
    s_ = 45e-3
    b = np.radians(25.0)
    P = mb.poses(m, _q(beta=25.0))
    tip = _point(P, "W", [0.0, s_, 0.0])
    np.testing.assert_allclose(tip - P.p_W, [0.0, s_ * np.cos(b), s_ * np.sin(b)],
                               rtol=0, atol=1e-15)
    P = mb.poses(m, _q(th_t=30.0, beta=25.0))
    tip = _point(P, "W", [0.0, s_, 0.0])
    assert (tip - P.p_W) @ P.R_B[:, 2] == pytest.approx(s_ * np.sin(b), rel=1e-12)


def test_feathering_positive_raises_the_leading_edge():
    """th = +15 deg: the chord runs aft from the leading edge at the joint along -x_W, so a
    trailing-edge point (-c, 0, 0) in W goes c sin 15 deg below the leading edge (nose up), and
    a point ahead of the feathering axis would go up."""
    m = _preset()
    c = 25e-3
    a = np.radians(15.0)
    P = mb.poses(m, _q(th=15.0))
    te = _point(P, "W", [-c, 0.0, 0.0])
    le = _point(P, "W", [0.0, 0.0, 0.0])
    np.testing.assert_allclose(le, P.p_W, rtol=0, atol=1e-15)
    np.testing.assert_allclose(te - le, [-c * np.cos(a), 0.0, -c * np.sin(a)], rtol=0,
                               atol=1e-15)
    ahead = _point(P, "W", [c, 0.0, 0.0])
    assert ahead[2] > le[2] + 0.2 * c
    P = mb.poses(m, _q(th_t=30.0, th=15.0))
    te = _point(P, "W", [-c, 0.0, 0.0])
    assert (te - P.p_W) @ P.R_B[:, 2] == pytest.approx(-c * np.sin(a), rel=1e-12)


def test_lead_lag_positive_moves_the_tip_forward():
    """eta = +10 deg: the span point (0, 45 mm, 0) in W moves 45 sin 10 deg mm forward (+x_I,
    towards the head) of the joint; with the thorax pitched, forward along the body axis."""
    m = _preset()
    s_ = 45e-3
    e = np.radians(10.0)
    P = mb.poses(m, _q(eta=10.0))
    tip = _point(P, "W", [0.0, s_, 0.0])
    np.testing.assert_allclose(tip - P.p_W, [s_ * np.sin(e), s_ * np.cos(e), 0.0], rtol=0,
                               atol=1e-15)
    P = mb.poses(m, _q(th_t=30.0, eta=10.0))
    tip = _point(P, "W", [0.0, s_, 0.0])
    assert (tip - P.p_W) @ P.R_B[:, 0] == pytest.approx(s_ * np.sin(e), rel=1e-12)
