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

How it is computed. One flight step evaluates this model once or twice, on 3-vectors and
3 x 3 matrices, where a NumPy call costs about a microsecond whatever its size: the
kinematics are written out in Python floats (a few hundred flops) and NumPy is called a few
times per function, on whole blocks. poses turns every rotation, joint axis and offset given
in B into I with one product by R_B; dynamics_parts stacks the links' Jacobians into one
matrix G (12, 7) and takes M = G^T D G, h = G^T f with D the links' constant masses and
inertias (computed once per Model). The planar links (thorax, abdomen: they turn about y
only) need three rows each: their velocity along y and their angular velocity about x and
z are zero.

Size: about 400 lines, a third of them this docstring: the model's kinematics, M(q), h(q, qd)
and the partition of eqs. (4)-(5) share the links' constants and frames, and read as one.
"""
from __future__ import annotations

import cmath
import math
from dataclasses import dataclass

import numpy as np

NQ = 7
X, Z, TH_T, TH_A, BETA, ETA, TH = range(NQ)
NAMES = ("x", "z", "th_t", "th_a", "beta", "eta", "th")
_EX, _EY, _EZ = np.eye(3)


def _cross(a, b):
    """Cross product of two 3-vectors as a tuple of Python numbers (a NumPy call costs more
    than the six products)."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _cos_sin(a):
    """cos and sin of a real angle with math (numpy costs ten times more on a scalar), or of a
    complex one (the tests' complex-step derivatives) with cmath."""
    if isinstance(a, complex):
        return cmath.cos(a), cmath.sin(a)
    a = float(a)
    return math.cos(a), math.sin(a)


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
    wing is the left wing (in its frame W); g in m/s^2. Treated as immutable: what the
    dynamics need of it is computed once per Model (its arrays must not be written to)."""

    thorax: Link
    abdomen: Link
    wing: Link
    hinge_A: np.ndarray
    joint_W: np.ndarray
    g: float = 9.80665

    @property
    def total_mass(self) -> float:
        return self.thorax.mass + self.abdomen.mass + 2.0 * self.wing.mass


# Rows of the stacked Jacobian G of dynamics_parts: the thorax's and the abdomen's centre of
# mass velocity (x, z) and angular velocity (y), then the wing's centre of mass velocity
# (x, y, z, in I) and angular velocity (in W, where its inertia is constant).
_ROWS = 12
_T_V, _T_W, _A_V, _A_W, _W_V, _W_W = 0, 2, 3, 5, 6, 9


class _Constants:
    """The state-independent part of dynamics_parts for one Model: the links' offsets as
    Python floats, the diagonal of masses and inertias D (12, 12) of M = G^T D G (the wing
    counted twice), the weights along G's rows (12,) whose projection is dV/dq, and G's
    constant entries."""

    def __init__(self, model: Model):
        T, A, W = model.thorax, model.abdomen, model.wing
        fl = lambda v: tuple(float(x) for x in np.asarray(v, dtype=float).ravel())
        self.com_T, self.com_A, self.com_W = fl(T.com), fl(A.com), fl(W.com)
        self.hinge_A, self.joint_W = fl(model.hinge_A), fl(model.joint_W)
        self.m_T, self.m_A, self.m_W2 = float(T.mass), float(A.mass), 2.0 * float(W.mass)
        I_W = np.asarray(W.inertia, dtype=float)
        self.I_W = tuple(tuple(row) for row in I_W.tolist())
        D = np.zeros((_ROWS, _ROWS))
        D[[0, 1], [0, 1]] = self.m_T
        D[_T_W, _T_W] = T.inertia[1, 1]          # I_yy: R_y keeps e_y, so no rotation
        D[[3, 4], [3, 4]] = self.m_A
        D[_A_W, _A_W] = A.inertia[1, 1]
        D[[6, 7, 8], [6, 7, 8]] = self.m_W2
        D[_W_W:, _W_W:] = 2.0 * I_W
        self.D = D
        self.gravity = np.zeros(_ROWS)
        self.gravity[[1, 4, 8]] = model.g * np.array([self.m_T, self.m_A, self.m_W2])
        G = np.zeros((_ROWS, NQ))
        G[[0, 3, 6], X] = 1.0
        G[[1, 4, 8], Z] = 1.0
        G[[_T_W, _A_W], TH_T] = -1.0
        G[_A_W, TH_A] = 1.0
        self.G0 = G


_CONSTANTS: dict = {}


def _constants(model: Model) -> _Constants:
    """The model's _Constants, cached on its identity (a Model holds arrays: no hash). The
    entry keeps the Model alive, so that its id cannot be reused by another."""
    hit = _CONSTANTS.get(id(model))
    if hit is None or hit[0] is not model:
        if len(_CONSTANTS) >= 64:            # the tests build many models; a run uses one
            _CONSTANTS.clear()
        hit = _CONSTANTS[id(model)] = (model, _Constants(model))
    return hit[1]


@dataclass(frozen=True)
class Poses:
    """Link rotations (3, 3) and origins (3,) in I; wing joint axes u (3, 3) in I (columns:
    beta, eta, th); centres of mass c_T, c_A, c_W (3,); r (3, 5): c_T, p_A, c_A, p_W, c_W
    relative to p_B (columns), in I (the fields above are views of r + p_B)."""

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
    r: np.ndarray


def poses(model: Model, q) -> Poses:
    """Forward kinematics at q (7,). Works with complex q too (used by the tests' complex-step
    derivatives).

    Everything but the thorax's own rotation is first written in B, in Python numbers, as
    one (3, 14) block [R_y(th_a) | R_x(beta) R_z(-eta) R_y(-th) | u_W | offsets], which a
    single product with R_B turns into I."""
    k = _constants(model)
    x, z, th_t, th_a, beta, eta, th = np.asarray(q).tolist()
    ct, st = _cos_sin(th_t)
    ca, sa = _cos_sin(th_a)
    cb, sb = _cos_sin(beta)
    ce, se = _cos_sin(eta)
    ch, sh = _cos_sin(th)
    # the wing's rotation relative to B, R_x(beta) R_z(-eta) R_y(-th) multiplied out (rows)
    W0 = (ce * ch, se, -ce * sh)
    W1 = (-cb * se * ch - sb * sh, cb * ce, cb * se * sh - sb * ch)
    W2 = (-sb * se * ch + cb * sh, sb * ce, sb * se * sh + cb * ch)
    # joint axes in B: beta's e_x of B, eta's -e_z of R_x(beta), th's -e_y of R_x R_z(-eta)
    # (rows of the matrix whose columns are the axes)
    U0, U1, U2 = (1.0, 0.0, -se), (0.0, sb, -cb * ce), (0.0, -cb, -sb * ce)
    # centres of mass in B: the abdomen's R_y(th_a) com_A and the wing's R_loc com_W from
    # their joints
    cA, cW, hA, jW = k.com_A, k.com_W, k.hinge_A, k.joint_W
    a_c = (hA[0] + ca * cA[0] + sa * cA[2], hA[1] + cA[1], hA[2] - sa * cA[0] + ca * cA[2])
    w_c = tuple(jW[i] + Wi[0] * cW[0] + Wi[1] * cW[1] + Wi[2] * cW[2]
                for i, Wi in enumerate((W0, W1, W2)))
    cT = k.com_T
    block = np.array([
        [ca, 0.0, sa, *W0, *U0, cT[0], hA[0], a_c[0], jW[0], w_c[0]],
        [0.0, 1.0, 0.0, *W1, *U1, cT[1], hA[1], a_c[1], jW[1], w_c[1]],
        [-sa, 0.0, ca, *W2, *U2, cT[2], hA[2], a_c[2], jW[2], w_c[2]]])
    R_B = np.array([[ct, 0.0, -st], [0.0, 1.0, 0.0], [st, 0.0, ct]])     # R_y(-th_t)
    inI = R_B.dot(block)
    p_B = np.array([x, 0.0 * x, z])
    r = inI[:, 9:]
    pts = r + p_B[:, None]
    return Poses(R_B, inI[:, 0:3], inI[:, 3:6], p_B, pts[:, 1], pts[:, 3], inI[:, 6:9],
                 pts[:, 0], pts[:, 2], pts[:, 4], r)


def _axes_cross(U, d) -> list:
    """Rows of the (3, 3) matrix whose column k is u_k x d, for U the rows of the matrix of
    the axes u_k (columns: u_k = (a_k, b_k, c_k)) and d a 3-vector (Python numbers)."""
    (a0, a1, a2), (b0, b1, b2), (c0, c1, c2) = U
    x, y, z = d
    return [[b0 * z - c0 * y, b1 * z - c1 * y, b2 * z - c2 * y],
            [c0 * x - a0 * z, c1 * x - a1 * z, c2 * x - a2 * z],
            [a0 * y - b0 * x, a1 * y - b1 * x, a2 * y - b2 * x]]


# the constant entries of the Jacobians of a point and of the angular velocity, per link
_JV0 = np.zeros((3, NQ))
_JV0[:, X] = _EX
_JV0[:, Z] = _EZ
_JW0 = {name: np.zeros((3, NQ)) for name in "BAW"}
for _J in _JW0.values():
    _J[:, TH_T] = -_EY
_JW0["A"][:, TH_A] = _EY


def point_jacobian(P: Poses, link: str, r) -> np.ndarray:
    """J (3, 7) with v(r) = J qd for a point r (3,) in I attached to link "B", "A" or "W"."""
    r = np.asarray(r, dtype=float)
    x, _, z = (r - P.p_B).tolist()
    J = _JV0.copy()
    J[0, TH_T], J[2, TH_T] = -z, x                    # -e_y x d
    if link == "A":
        x, _, z = (r - P.p_A).tolist()
        J[0, TH_A], J[2, TH_A] = z, -x                # e_y x d
    elif link == "W":
        J[:, BETA:] = _axes_cross(P.u_W.tolist(), (r - P.p_W).tolist())
    return J


def angular_jacobian(P: Poses, link: str) -> np.ndarray:
    """J_w (3, 7) with omega = J_w qd for link "B", "A" or "W", in I."""
    J = _JW0[link].copy()
    if link == "W":
        J[:, BETA:] = P.u_W
    return J


def dynamics_parts(model: Model, q, qd, P: Poses | None = None):
    """(M (7, 7), h_inertial (7,), h_gravity (7,)): the mass matrix, the Coriolis and
    centrifugal part of h and its gravity part dV/dq (eq. 2), for the whole butterfly.
    P: the poses at q when the caller has them already.

    h_inertial projects the Newton-Euler bias forces of every link on its Jacobians:
    sum_L J_v^T m a_bias + J_w^T (I alpha_bias + omega x I omega), a_bias and alpha_bias the
    accelerations at qdd = 0. The links' Jacobians at their centres of mass are stacked into
    G (12, 7) (rows: see _ROWS), the bias forces into f (12,): M = G^T D G, h = G^T f and
    dV/dq = G^T (m g along z).
    """
    k = _constants(model)
    P = poses(model, q) if P is None else P
    _, _, wt, qa, qb, qe, qh = np.asarray(qd, dtype=float).tolist()
    rx, ry, rz = P.r.tolist()                 # c_T, p_A, c_A, p_W, c_W less p_B, in I
    U = P.u_W.tolist()
    u0, u1, u2 = ((U[0][j], U[1][j], U[2][j]) for j in range(3))
    R_W = P.R_W
    d = (rx[4] - rx[3], ry[4] - ry[3], rz[4] - rz[3])        # c_W - p_W
    G = k.G0.copy()
    G[0, TH_T], G[1, TH_T] = -rz[0], rx[0]                    # thorax: -e_y x (c_T - p_B)
    G[3, TH_T], G[4, TH_T] = -rz[2], rx[2]                    # abdomen: -e_y x (c_A - p_B)
    G[3, TH_A], G[4, TH_A] = rz[2] - rz[1], rx[1] - rx[2]     # and e_y x (c_A - p_A)
    G[6, TH_T], G[8, TH_T] = -rz[4], rx[4]                    # wing: -e_y x (c_W - p_B)
    G[_W_V:_W_W, BETA:] = _axes_cross(U, d)                   # and u_k x (c_W - p_W)
    G[_W_W:, TH_T] = -R_W[1]                                  # R_W^T (-e_y)
    G[_W_W:, BETA:] = R_W.T.dot(P.u_W)                        # R_W^T u_k

    # bias accelerations (qdd = 0). Thorax and abdomen turn about y: centripetal only,
    # -w^2 d in the x-z plane (their angular bias and gyroscopic moment about y vanish)
    wt2 = wt * wt
    wA2 = (qa - wt) * (qa - wt)
    f = [0.0] * _ROWS
    f[0], f[1] = k.m_T * (-wt2 * rx[0]), k.m_T * (-wt2 * rz[0])
    f[3] = k.m_A * (-wt2 * rx[1] - wA2 * (rx[2] - rx[1]))
    f[4] = k.m_A * (-wt2 * rz[1] - wA2 * (rz[2] - rz[1]))
    # the wing: each joint axis is fixed in the frame before it (beta in B, eta in 1, th in 2)
    w_B = (0.0, -wt, 0.0)
    s0 = (qb * u0[0], qb * u0[1], qb * u0[2])
    s1 = (qe * u1[0], qe * u1[1], qe * u1[2])
    s2 = (qh * u2[0], qh * u2[1], qh * u2[2])
    w1 = (s0[0], s0[1] - wt, s0[2])
    w2 = (w1[0] + s1[0], w1[1] + s1[1], w1[2] + s1[2])
    w = (w2[0] + s2[0], w2[1] + s2[1], w2[2] + s2[2])
    al = [a + b + c for a, b, c in zip(_cross(w_B, s0), _cross(w1, s1), _cross(w2, s2))]
    # the joint's centripetal acceleration about p_B, then the centre of mass's about p_W
    t1, t2 = _cross(al, d), _cross(w, _cross(w, d))
    a_W = (-wt2 * rx[3] + t1[0] + t2[0], t1[1] + t2[1], -wt2 * rz[3] + t1[2] + t2[2])
    f[6], f[7], f[8] = (k.m_W2 * a for a in a_W)
    # I alpha + w x I w in W (R_W^T of the vectors in I)
    Rl = R_W.tolist()
    wW = [Rl[0][i] * w[0] + Rl[1][i] * w[1] + Rl[2][i] * w[2] for i in range(3)]
    aW = [Rl[0][i] * al[0] + Rl[1][i] * al[1] + Rl[2][i] * al[2] for i in range(3)]
    I = k.I_W
    Iw = [I[i][0] * wW[0] + I[i][1] * wW[1] + I[i][2] * wW[2] for i in range(3)]
    gy = _cross(wW, Iw)
    for i in range(3):
        f[_W_W + i] = 2.0 * (I[i][0] * aW[0] + I[i][1] * aW[1] + I[i][2] * aW[2] + gy[i])
    GT = G.T
    return GT.dot(k.D.dot(G)), GT.dot(np.array(f)), GT.dot(k.gravity)


def dynamics(model: Model, q, qd, gravity: bool = True):
    """M (7, 7) and h (7,) of M qdd + h = tau for the whole butterfly, without the air
    (h = h_inertial + dV/dq, or h_inertial alone with gravity=False)."""
    M, h, grav = dynamics_parts(model, q, qd)
    return M, (h + grav if gravity else h)


def _links(model: Model, P: Poses):
    """(link, com, weight): the wing counts twice (both sides)."""
    return ((model.thorax, P.c_T, 1.0), (model.abdomen, P.c_A, 1.0), (model.wing, P.c_W, 2.0))


def potential(model: Model, P: Poses) -> float:
    """Gravitational potential energy at the poses P, J (zero at z = 0)."""
    return model.g * sum(k * link.mass * com[2].item() for link, com, k in _links(model, P))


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
    c = sum(k * link.mass * com for link, com, k in _links(model, P))
    c = c / model.total_mass
    c[1] = 0.0
    return c


def wrench_to_generalised(P: Poses, link: str, force, moment_O) -> np.ndarray:
    """Generalised force (7,) of a load on a link: force (3,) N and its moment about the
    inertial origin moment_O (3,) N m (a panel method's totals). tau = J_v(o)^T F + J_w^T M_o
    with o the link origin and M_o = moment_O - o x F (exact for a rigid link): on x and z
    the force, on a joint angle the moment about a point of its axis along the axis (th_t:
    -e_y at p_B; th_a: e_y at p_A; the wing's: u_W at p_W)."""
    F = np.asarray(force, dtype=float).tolist()
    MO = np.asarray(moment_O, dtype=float).tolist()

    def about(o):
        oF = _cross(o.tolist(), F)
        return (MO[0] - oF[0], MO[1] - oF[1], MO[2] - oF[2])

    tau = [0.0] * NQ
    tau[X], tau[Z] = F[0], F[2]
    tau[TH_T] = -about(P.p_B)[1]
    if link == "A":
        tau[TH_A] = about(P.p_A)[1]
    elif link == "W":
        M_o = about(P.p_W)
        U = P.u_W.tolist()
        for j in range(3):
            tau[BETA + j] = U[0][j] * M_o[0] + U[1][j] * M_o[1] + U[2][j] * M_o[2]
    return np.array(tau)


_PARTITIONS: dict = {}


def _partition(free: np.ndarray):
    """(free, prescribed) coordinate indices of a partition, cached (a run uses two or
    three partitions; np.ix_ costs ten microseconds a call)."""
    key = free.tobytes()
    hit = _PARTITIONS.get(key)
    if hit is None:
        fi, pi = np.flatnonzero(free), np.flatnonzero(~free)
        hit = _PARTITIONS[key] = (fi, pi, fi[:, None])
    return hit


def solve_partitioned(M, h, free, qdd_prescribed, tau_free):
    """Eqs. (3)-(5) for any partition. free: (7,) bool; prescribed coordinates take their
    accelerations from qdd_prescribed, free ones their generalised forces from tau_free
    (zero for a free thorax, a spring-damper torque for passive feathering). h includes
    -tau_air. Returns (qdd (7,), tau (7,)): tau on the prescribed coordinates is the control
    (or constraint) force, eq. (4); on the free ones it is tau_free.
    """
    free = np.asarray(free, dtype=bool)
    qdd = np.where(free, 0.0, np.asarray(qdd_prescribed, dtype=float))
    if free.any():
        fi, pi, fc = _partition(free)
        rhs = np.asarray(tau_free, dtype=float)[fi] - h[fi] - M[fc, pi].dot(qdd[pi])
        qdd[fi] = np.linalg.solve(M[fc, fi], rhs)
    tau = M.dot(qdd) + h
    return qdd, tau
