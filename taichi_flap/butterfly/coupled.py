"""The coupling of the butterfly's multibody dynamics to the vortex lattice: at a trial state,
the wing's geometry from the link poses, the lattice's loads as generalised forces, the
partition of eqs. (4)-(5) into the accelerations of the free coordinates and the torques of
the prescribed ones, and the force sensor's readings. Knows nothing of time stepping
(butterfly/flight.py), files or Taichi (the engine drives the kernels).

Frames: the inertial frame I of butterfly/multibody.py (x forward, z up, y left) is also the
aero frame: the vortex lattice solves the left wing (y >= 0) with images in y = 0, in a
mainstream v_inf = (-U, 0, 0) (U = 0 in free flight: still air).

Sensor (tethered): the force and moment the butterfly applies to the thorax mount, about the
thorax centre of mass, with the weight removed: S = -(tau_cont1 - dV/dq1) = tau_air1 -
(M12 qdd2 + h1_inertial) (eq. 4). The weight's moment is removed at every instant, not as a
fixed tare: it varies by about 3 % of the mean M as the wings and abdomen move. L = S_z (up),
D = -S_x (along the mainstream), M = S_th (head up). The aerodynamic part is tau_air1; the rest is inertial.
"""
from __future__ import annotations

import numpy as np

from ..core.errors import NumericalError
from ..engine import camber, trajectory, wing
from ..engine.config import AeroConfig
from ..engine.lattice import VortexLattice
from . import multibody as mb
from .config import JOINTS, ButterflyScene


def wing_mesh(sc: ButterflyScene):
    """Panel vertices of the left wing in its frame W (3, nc+1, ns+1) (chord along -x_W) and
    the spanwise collocation fractions."""
    X_P, frac = wing.mesh(sc.planform, sc.nc, sc.ns, sc.spacing)
    return np.stack([-X_P[0], X_P[1], X_P[2]]), frac


class Coupled:
    """Multibody + vortex lattice for one scene: accelerations at a trial state, commits.

    The state (q, qd) handed in and out is the multibody's (7,) coordinates, except that with
    a passive torsion wing its theta slot holds the twist e = theta - theta_d (and e_d): the
    desired motion is analytic, only the departure from it is integrated, so a wing that
    follows theta_d keeps e = 0 to rounding. In vacuum (density 0) there is no lattice.
    """

    def __init__(self, sc: ButterflyScene, recorder=None):
        self.sc = sc
        self.recorder = recorder       # snapshots.Recorder, or None
        self.n_warm = sc.warmup_periods * sc.steps_per_period
        self.X_W, frac = wing_mesh(sc)
        steps_shed = sc.steps_per_period // sc.shed_per_period
        cfg = AeroConfig(
            nc=sc.nc, ns=sc.ns, rho=sc.density, v_inf=(-sc.speed, 0.0, 0.0), dt=sc.dt,
            core_radius=sc.core_radius, symmetric=True, shed_every=steps_shed, free_wake=True,
            wake_rows=max(1, int(round(sc.wake_periods * sc.shed_per_period))),
            span_fraction=tuple(frac), shed_offset=sc.shed_offset,
            **sc.vortex.aero_options())
        self.vl = VortexLattice(cfg) if sc.density > 0.0 else None
        # the camber is given in the planform frame P (z dorsal); W has the chord along -x_W,
        # so the kernel's flat normal is -z_W = -z_P: sign -1. The multibody keeps the flat
        # plate's inertia (as the paper does: the camber is a prescribed shape of the surface)
        self.shape = None if sc.camber is None else camber.Sampler(
            sc.camber, wing.mesh(sc.planform, sc.nc, sc.ns, sc.spacing)[0], frac, sign=-1.0,
            planform=sc.planform)
        self.joints = trajectory.Stacked(sc.joints[name] for name in JOINTS)
        # tethered with rigid wings: every coordinate is prescribed and periodic, so the
        # body's kinematics, dynamics and the wing's geometry at a step depend on its phase
        # alone; each phase's is computed once, at its canonical time p dt (issue 29)
        self.phases = {} if sc.mode == "tethered" and sc.torsion is None else None
        self.steps = 0                 # committed steps
        self.pending = None            # loads of the last kept evaluation
        self.last = {}

    def prescribed(self, t, q, qd):
        """The multibody's q, qd at t (the joints from their trajectories, theta_d + e for a
        torsion wing), the trajectories' qdd, and theta_d's (angle, rate)."""
        q, qd = q.copy(), qd.copy()
        qdd = np.zeros(mb.NQ)
        e, e_d = q[mb.TH], qd[mb.TH]
        q[3:], qd[3:], qdd[3:] = self.joints(t)
        desired = (q[mb.TH], qd[mb.TH])
        if self.sc.torsion is not None:
            q[mb.TH] += e
            qd[mb.TH] += e_d
        return q, qd, qdd, desired

    def _wing(self, t, P, qd):
        """The left wing's panel vertices X and their velocities Xd (3, nc+1, ns+1) in I, m
        and m/s, at the poses P and rates qd (NumericalError where it crosses y = 0)."""
        v_o = mb.point_jacobian(P, "W", P.p_W).dot(qd)
        wx, wy, wz = mb.angular_jacobian(P, "W").dot(qd).tolist()
        d = P.R_W.dot(self.X_W.reshape(3, -1))                         # from the joint
        w_cross = np.array([[0.0, -wz, wy], [wz, 0.0, -wx], [-wy, wx, 0.0]])
        X = (d + P.p_W[:, None]).reshape(self.X_W.shape)
        Xd = (w_cross.dot(d) + v_o[:, None]).reshape(self.X_W.shape)    # v_o + w x d
        y_min = float(X[1].min())
        if y_min < 0.0:
            raise NumericalError(self.steps, t, "the wing crosses the symmetry plane y = 0 "
                                 f"(y = {y_min:.3g} m): reduce lead-lag or feathering")
        return X, Xd

    def _air(self, t, P, qd, wing_state=None):
        """tau_air (7,): both wings' generalised aerodynamic force, the lattice's loads and the
        left wing's panel vertices X (3, nc+1, ns+1) in I, m. wing_state: (X, Xd) when
        already known (self._wing)."""
        if self.vl is None:
            return np.zeros(mb.NQ), None, None
        X, Xd = wing_state if wing_state is not None else self._wing(t, P, qd)
        loads = self.vl.evaluate(X, Xd, None if self.shape is None else self.shape.sample(t))
        # both wings: the right one adds the same generalised force in planar coordinates
        return 2.0 * mb.wrench_to_generalised(P, "W", loads.force_panel.sum(axis=1),
                                              loads.moment_panel.sum(axis=1)), loads, X

    def rebase(self, t, held, released):
        """A release that jumps: the body leaves the warm-up's held state (q, qd) for a
        different state at t (a perturbed initial condition, or a warm-up path that ends off
        the scene's state). The perturbed state carries its own bound circulation, so the
        jump is not an impulse: the circulation history is shifted by the difference of the
        two states' circulations at t, and the first step's dGamma/dt is the held flight's.
        The wake is not touched: it is the one the warm-up shed."""
        if self.vl is None:
            return
        gammas = []
        for q, qd in (held, released):
            q, qd, _, _ = self.prescribed(t, q, qd)
            _, loads, _ = self._air(t, mb.poses(self.sc.model, q), qd)
            gammas.append(loads.gamma)
        self.vl.gamma_prev += gammas[1] - gammas[0]

    def _feedforward(self, t, q, qd, qdd_p, desired, free, M, h):
        """tau_ff of eq. (7) for one wing, N m (torsion.FEEDFORWARDS). "inertial": the torque
        that makes the wing follow theta_d in vacuum at this thorax state: the partitioned
        solve with theta prescribed and no air, at the desired pose."""
        kind = self.sc.torsion.feedforward
        if kind == "none":
            return 0.0
        if kind == "rigid":
            return self.sc.torsion.rigid_feedforward(t, self.sc.period)
        if q[mb.TH] != desired[0] or qd[mb.TH] != desired[1]:
            q, qd = q.copy(), qd.copy()
            q[mb.TH], qd[mb.TH] = desired
            M, hi, hg = mb.dynamics_parts(self.sc.model, q, qd)
            h = hi + hg
        rigid = free.copy()
        rigid[mb.TH] = False
        _, tau = mb.solve_partitioned(M, h, rigid, qdd_p, np.zeros(mb.NQ))
        return 0.5 * float(tau[mb.TH])

    def accel(self, t, q, qd, free, keep: bool):
        """The state's acceleration (7,) at (t, q, qd) (e_dd in the theta slot of a torsion
        wing); keep=True stores the loads for the next commit and the record."""
        body = self._phase(t, q, qd) if self.phases is not None else self._body(t, q, qd)
        q, qd, qdd_p, desired, P, M, h_nograv, h_grav, wing_state = body
        tau_air, loads, X = self._air(t, P, qd, wing_state)
        tau_free = np.zeros(mb.NQ)
        parts = None
        tors = self.sc.torsion
        if tors is not None and free[mb.TH]:
            ff = self._feedforward(t, q, qd, qdd_p, desired, free, M, h_nograv + h_grav)
            spring, damper = tors.flex(q[mb.TH] - desired[0], qd[mb.TH] - desired[1])
            parts = (ff, spring, damper)
            tau_free[mb.TH] = 2.0 * (ff + spring + damper)
        qdd, tau = mb.solve_partitioned(M, h_nograv + h_grav - tau_air, free, qdd_p, tau_free)
        if not np.isfinite(qdd).all():
            raise NumericalError(self.steps, t, "non-finite acceleration")
        if keep:
            self.pending = loads
            self.last = dict(q=q, qd=qd, qdd=qdd, tau=tau, tau_air=tau_air, M=M,
                             h_inertial=h_nograv, P=P, desired=desired, parts=parts, X=X)
        if self.sc.torsion is not None:
            qdd = qdd.copy()
            qdd[mb.TH] -= qdd_p[mb.TH]          # the twist's: e_dd = theta_dd - theta_d_dd
        return qdd

    def _body(self, t, q, qd):
        """Everything of a step but the air: the prescribed state (q, qd, qdd_p, desired),
        its poses, M and h's parts and the wing's geometry (X, Xd; None in vacuum)."""
        q, qd, qdd_p, desired = self.prescribed(t, q, qd)
        P = mb.poses(self.sc.model, q)
        M, h_nograv, h_grav = mb.dynamics_parts(self.sc.model, q, qd, P)
        wing_state = self._wing(t, P, qd) if self.vl is not None else None
        return q, qd, qdd_p, desired, P, M, h_nograv, h_grav, wing_state

    def _phase(self, t, q, qd):
        """_body of a fully prescribed step by its phase: computed at the phase's canonical
        time p dt (p = round(t / dt) mod steps a period) the first time and reused after. A function of the phase alone, so a resumed run reuses what the uninterrupted
        one did, bit for bit; against computing at t itself the trajectories differ by the
        rounding of t, and the loads by what the free wake makes of it (2e-10 of their
        range after two warm-up periods, 6e-8 within the next: tests/test_flight.py)."""
        n = self.sc.steps_per_period
        p = int(round(t / self.sc.dt)) % n
        if p not in self.phases:
            self.phases[p] = self._body(p * self.sc.dt, q, qd)
        return self.phases[p]

    def commit(self):
        """Commit the kept evaluation (a snapshot of it first when the recorder wants one)."""
        if self.vl is not None and self.recorder is not None:
            last = self.last
            self.recorder.commit(self.steps - self.n_warm, self.vl, self.pending, last["X"],
                                 lambda: body_ellipsoids(self.sc, last["P"], last["q"]))
        elif self.vl is not None:
            self.vl.advance(self.pending)
        self.steps += 1


def body_ellipsoids(sc: ButterflyScene, P, q) -> dict:
    """The snapshot's body keys (taichi_flap/files/snapshots.py): thorax and abdomen as the uniform
    ellipsoids of the preset (taichi_flap/butterfly/preset.py), centres and axes in I."""
    from . import preset as butterfly

    return {"body_centre": np.stack([P.p_B + P.R_B @ sc.model.thorax.com,
                                     P.p_A + P.R_A @ sc.model.abdomen.com]),
            "body_rotation": np.stack([P.R_B, P.R_A]),
            "body_axes": np.array([butterfly.THORAX_AXES, butterfly.ABDOMEN_AXES]),
            "q": np.asarray(q, float).copy()}


def held_thorax(sc: ButterflyScene, t: float) -> tuple[np.ndarray, np.ndarray]:
    """Where the thorax is held at t: (q (3,), qd (3,)) of (x, z, th_t), m, rad, m/s, rad/s
    in I. Tethered: still at the scene's thorax. Free flight's warm-up (t < 0): on the
    scene's warm-up path when it has one, else moving at the starting velocity."""
    if sc.mode != "free":
        return np.array(sc.thorax, float), np.zeros(3)
    if sc.warmup_path is not None:
        return sc.warmup_path(t)
    v0 = np.array(sc.thorax_rates, float)
    return np.array(sc.thorax, float) + v0 * t, v0


def sensor(last) -> tuple[np.ndarray, np.ndarray]:
    """(L, D, M) total and aerodynamic, from the stored evaluation at the recorded time."""
    qdd, M, hi, ta = last["qdd"], last["M"], last["h_inertial"], last["tau_air"]
    S = (ta[:3] - (M[:3] @ qdd + hi[:3])).tolist()
    A = ta[:3].tolist()
    return np.array([S[mb.Z], -S[mb.X], S[mb.TH_T]]), np.array([A[mb.Z], -A[mb.X], A[mb.TH_T]])


class Stages:
    """The accelerations for one Heun step: the first evaluation (at the step's start) keeps
    its loads, to commit and record; the second (the corrector's) does not."""

    def __init__(self, cp: Coupled, free):
        self.cp, self.free, self.first = cp, free, True

    def __call__(self, t, q, qd):
        keep, self.first = self.first, False
        return self.cp.accel(t, q, qd, self.free, keep=keep)
