"""The butterfly as a planar, bilaterally symmetric rigid multibody system (NumPy only).

Owns the kinematics of the four links, the mass matrix M(q), the bias vector h(q, qd) of
eqs. (1)-(3) of Senda et al., the Jacobians that turn link loads into generalised forces,
and the partitioned solve of eqs. (4)-(5). Knows nothing of the air (it receives loads),
of scenes, files or Taichi.

Frames (right-handed). Inertial frame I: x_I horizontal, forward (the flight direction;
in the wind tunnel the mainstream blows along -x_I), z_I up, y_I to the butterfly's left;
gravity is -g z_I. Thorax frame B: origin at the thorax centre of mass, x_B along the body
axis towards the head, z_B dorsal, y_B to the left.

        z_B (dorsal)                        wing joint j_W (left wing: y_B > 0)
         ^                                     o---------> y_W (span, left wing)
         |       head                           \\
    <----+----x_B                                \\ the chord runs aft, along -x_W
   abdomen hinge h_A at (-l_t, 0, 0)              \\ (W is parallel to B at rest)

Generalised coordinates q = [x, z, th_t, th_a, beta, eta, th] (m, m, rad x 5):
- x, z: position of the thorax centre of mass in I;
- th_t: thorax pitch, head up positive: R_B = R_y(-th_t), so x_B = (cos th_t, 0, sin th_t);
- th_a: abdomen angle about y_B at the hinge h_A, abdomen tip up (dorsal) positive:
  R_A = R_B R_y(th_a); the abdomen axis points aft, x_A-negative;
- beta (flapping), eta (lead-lag), th (feathering) of the left wing, in this order:
  R_W = R_B R_x(beta) R_z(-eta) R_y(-th): beta > 0 raises the tip, eta > 0 moves the tip
  forward (towards the head), th > 0 raises the leading edge (nose-up feathering). The right
  wing is the mirror image (y -> -y) and moves with the same angles.
Each link frame's origin is its joint (the thorax: its centre of mass). At rest every link
frame is parallel to B. The wing lies in its x_W-y_W plane, the root leading edge at the
joint, the chord running aft (-x_W) and the span along +y_W.

Because the model and its motion are mirror-symmetric, the right wing contributes to M, h
and the generalised forces exactly what the left one does: it is counted twice.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

NQ = 7
X, Z, TH_T, TH_A, BETA, ETA, TH = range(NQ)
NAMES = ("x", "z", "th_t", "th_a", "beta", "eta", "th")
_EX, _EY, _EZ = np.eye(3)


def _cross(a, b):
    """Cross product of two 3-vectors (np.cross costs ten times more at this size)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def _cos_sin(a):
    """cos and sin of a real angle with math (numpy costs ten times more on a scalar), or of a
    complex one (the tests' complex-step derivatives) with numpy."""
    if isinstance(a, complex):
        return np.cos(a), np.sin(a)
    a = float(a)
    return math.cos(a), math.sin(a)


def rot_x(a):
    c, s = _cos_sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a):
    c, s = _cos_sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a):
    c, s = _cos_sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class Link:
    """mass kg; com (3,) m and inertia (3, 3) kg m^2 about the centre of mass, both in the
    link's own frame."""

    mass: float
    com: np.ndarray
    inertia: np.ndarray


@dataclass(frozen=True)
class Model:
    """The four links and where they join. hinge_A, joint_W: (3,) in the thorax frame B, m.
    wing is the left wing (in its frame W); g in m/s^2."""

    thorax: Link
    abdomen: Link
    wing: Link
    hinge_A: np.ndarray
    joint_W: np.ndarray
    g: float = 9.80665

    @property
    def total_mass(self) -> float:
        return self.thorax.mass + self.abdomen.mass + 2.0 * self.wing.mass


@dataclass(frozen=True)
class Poses:
    """Link rotations (3, 3) and origins (3,) in I; wing joint axes u (3, 3) in I (columns:
    beta, eta, th); centres of mass c_T, c_A, c_W (3,)."""

    R_B: np.ndarray
    R_A: np.ndarray
    R_W: np.ndarray
    p_B: np.ndarray
    p_A: np.ndarray
    p_W: np.ndarray
    u_W: np.ndarray
    c_T: np.ndarray
    c_A: np.ndarray
    c_W: np.ndarray


def poses(model: Model, q) -> Poses:
    """Forward kinematics at q (7,). Works with complex q too (used by the tests' complex-step
    derivatives)."""
    q = np.asarray(q)
    R_B = rot_y(-q[TH_T])
    p_B = np.array([q[X], 0.0 * q[X], q[Z]])
    R_A = R_B @ rot_y(q[TH_A])
    p_A = p_B + R_B @ model.hinge_A
    R1 = R_B @ rot_x(q[BETA])
    R2 = R1 @ rot_z(-q[ETA])
    R_W = R2 @ rot_y(-q[TH])
    p_W = p_B + R_B @ model.joint_W
    u_W = np.stack([R_B @ _EX, -(R1 @ _EZ), -(R2 @ _EY)], axis=1)
    return Poses(R_B, R_A, R_W, p_B, p_A, p_W, u_W, p_B + R_B @ model.thorax.com,
                 p_A + R_A @ model.abdomen.com, p_W + R_W @ model.wing.com)


def point_jacobian(P: Poses, link: str, r) -> np.ndarray:
    """J (3, 7) with v(r) = J qd for a point r (3,) in I attached to link "B", "A" or "W"."""
    r = np.asarray(r, dtype=float)
    J = np.zeros((3, NQ))
    J[:, X] = _EX
    J[:, Z] = _EZ
    d = r - P.p_B
    J[:, TH_T] = (-d[2], 0.0, d[0])                   # -e_y x d
    if link == "A":
        d = r - P.p_A
        J[:, TH_A] = (d[2], 0.0, -d[0])               # e_y x d
    elif link == "W":
        d = r - P.p_W
        for k in range(3):
            J[:, BETA + k] = _cross(P.u_W[:, k], d)
    return J


def angular_jacobian(P: Poses, link: str) -> np.ndarray:
    """J_w (3, 7) with omega = J_w qd for link "B", "A" or "W", in I."""
    J = np.zeros((3, NQ))
    J[:, TH_T] = -_EY
    if link == "A":
        J[:, TH_A] = _EY
    elif link == "W":
        J[:, BETA:] = P.u_W
    return J


def _bias(P: Poses, qd):
    """Angular velocities and the accelerations at zero qdd ("bias") of the three moving
    frames: (omega, alpha_bias, a_bias of the link origin) for B, A, W, all in I."""
    w_B = -qd[TH_T] * _EY
    a_origin_A = _cross(w_B, _cross(w_B, P.p_A - P.p_B))
    a_origin_W = _cross(w_B, _cross(w_B, P.p_W - P.p_B))
    w_A = w_B + qd[TH_A] * _EY
    alpha_A = _cross(w_B, qd[TH_A] * _EY)
    # wing: each joint axis is fixed in the frame before it (beta in B, eta in 1, th in 2)
    w1 = w_B + qd[BETA] * P.u_W[:, 0]
    alpha = _cross(w_B, qd[BETA] * P.u_W[:, 0])
    w2 = w1 + qd[ETA] * P.u_W[:, 1]
    alpha = alpha + _cross(w1, qd[ETA] * P.u_W[:, 1])
    w_W = w2 + qd[TH] * P.u_W[:, 2]
    alpha_W = alpha + _cross(w2, qd[TH] * P.u_W[:, 2])
    return ((w_B, np.zeros(3), np.zeros(3)), (w_A, alpha_A, a_origin_A),
            (w_W, alpha_W, a_origin_W))


def _links(model: Model, P: Poses):
    """(name, link, R, origin, com, weight): the wing counts twice (both sides)."""
    return (("B", model.thorax, P.R_B, P.p_B, P.c_T, 1.0),
            ("A", model.abdomen, P.R_A, P.p_A, P.c_A, 1.0),
            ("W", model.wing, P.R_W, P.p_W, P.c_W, 2.0))


def dynamics_parts(model: Model, q, qd, P: Poses | None = None):
    """(M (7, 7), h_inertial (7,), h_gravity (7,)): the mass matrix, the Coriolis and
    centrifugal part of h and its gravity part dV/dq (eq. 2), for the whole butterfly.
    P: the poses at q when the caller has them already.

    h_inertial projects the Newton-Euler bias forces of every link on its Jacobians:
    sum_L J_v^T m a_bias + J_w^T (I alpha_bias + omega x I omega), a_bias and alpha_bias the
    accelerations at qdd = 0.
    """
    q = np.asarray(q, dtype=float)
    qd = np.asarray(qd, dtype=float)
    P = poses(model, q) if P is None else P
    M = np.zeros((NQ, NQ))
    h = np.zeros(NQ)
    grav = np.zeros(NQ)
    for (name, link, R, origin, com, k), (w, alpha, a0) in zip(_links(model, P), _bias(P, qd)):
        Jv = point_jacobian(P, name, com)
        Jw = angular_jacobian(P, name)
        I_w = R @ link.inertia @ R.T
        M += k * (link.mass * Jv.T @ Jv + Jw.T @ I_w @ Jw)
        d = com - origin
        a_bias = a0 + _cross(alpha, d) + _cross(w, _cross(w, d))
        h += k * (link.mass * Jv.T @ a_bias + Jw.T @ (I_w @ alpha + _cross(w, I_w @ w)))
        grav += k * link.mass * model.g * Jv[2]
    return M, h, grav


def dynamics(model: Model, q, qd, gravity: bool = True):
    """M (7, 7) and h (7,) of M qdd + h = tau for the whole butterfly, without the air
    (h = h_inertial + dV/dq, or h_inertial alone with gravity=False)."""
    M, h, grav = dynamics_parts(model, q, qd)
    return M, (h + grav if gravity else h)


def potential(model: Model, P: Poses) -> float:
    """Gravitational potential energy at the poses P, J (zero at z = 0)."""
    return model.g * sum(k * link.mass * com[2] for _, link, _, _, com, k in _links(model, P))


def energy(model: Model, q, qd, gravity: bool = True) -> float:
    """Kinetic plus potential energy, J (zero potential at z = 0)."""
    M, _ = dynamics(model, q, qd, gravity=False)
    E = 0.5 * float(qd @ M @ qd)
    if gravity:
        E += potential(model, poses(model, q))
    return E


def centre_of_mass(model: Model, q) -> np.ndarray:
    """Centre of mass (3,) of the whole butterfly in I, m (y = 0 by symmetry)."""
    P = poses(model, q)
    c = sum(k * link.mass * com for _, link, _, _, com, k in _links(model, P))
    c = c / model.total_mass
    c[1] = 0.0
    return c


def wrench_to_generalised(P: Poses, link: str, force, moment_O) -> np.ndarray:
    """Generalised force (7,) of a load on a link: force (3,) N and its moment about the
    inertial origin moment_O (3,) N m (a panel method's totals). tau = J_v(o)^T F + J_w^T M_o
    with o the link origin and M_o = moment_O - o x F (exact for a rigid link)."""
    origin = {"B": P.p_B, "A": P.p_A, "W": P.p_W}[link]
    F = np.asarray(force, dtype=float)
    M_o = np.asarray(moment_O, dtype=float) - _cross(origin, F)
    return point_jacobian(P, link, origin).T @ F + angular_jacobian(P, link).T @ M_o


def solve_partitioned(M, h, free, qdd_prescribed, tau_free):
    """Eqs. (3)-(5) for any partition. free: (7,) bool; prescribed coordinates take their
    accelerations from qdd_prescribed, free ones their generalised forces from tau_free
    (zero for a free thorax, a spring-damper torque for passive feathering). h includes
    -tau_air. Returns (qdd (7,), tau (7,)): tau on the prescribed coordinates is the control
    (or constraint) force, eq. (4); on the free ones it is tau_free.
    """
    free = np.asarray(free, dtype=bool)
    pres = ~free
    qdd = np.where(free, 0.0, np.asarray(qdd_prescribed, dtype=float))
    if free.any():
        rhs = np.asarray(tau_free, dtype=float)[free] - h[free] - M[np.ix_(free, pres)] @ qdd[pres]
        qdd[free] = np.linalg.solve(M[np.ix_(free, free)], rhs)
    tau = M @ qdd + h
    return qdd, tau
