"""The butterfly's time loop: tethered (wind tunnel, thorax on a force sensor) and free
flight, multibody dynamics coupled to the vortex lattice, modified Euler (sec. 2.6).

Owns the coupling: wing geometry from the link poses, generalised aerodynamic forces from the
panel loads, the partition of eqs. (4)-(5), sensor readings, and what is recorded. Knows
nothing of files (``output``) or of Taichi (``aero`` drives the kernels).

Frames: the inertial frame I of taichi_flap.multibody (x forward, z up, y left) is also the
aero frame: the vortex lattice solves the left wing (y >= 0) with images in y = 0, in a
mainstream v_inf = (-U, 0, 0) (U = 0 in free flight: still air).

Sensor (tethered): the force and moment the butterfly applies to the thorax mount, about the
thorax centre of mass, with the weight removed: S = -(tau_cont1 - dV/dq1) = tau_air1 -
(M12 qdd2 + h1_inertial) (eq. 4). The weight's moment is removed at every instant, not as a
fixed tare: it varies by about 3 % of the mean M as the wings and abdomen move. L = S_z (up), D = -S_x (along the mainstream), M = S_th
(head up). The aerodynamic part is tau_air1; the rest is inertial.
"""
from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np

from . import aero, camber, integrate, multibody as mb, trajectory, wing
from .errors import NumericalError
from .health import HealthError
from .monitor import Monitor, checkpoint_entries, loop_state, restore_loop

JOINTS = ("th_a", "beta", "eta", "th")


@dataclass(frozen=True)
class ButterflyScene:
    """A ``model: butterfly`` scene (SI units, angles in rad)."""

    name: str
    file: str
    mode: str                      # "tethered" | "free"
    model: mb.Model
    planform: wing.Planform
    nc: int
    ns: int
    spacing: str
    density: float
    speed: float                   # tunnel mainstream, m/s (free flight: 0)
    viscosity: float               # kinematic, m^2/s
    joints: dict                   # name -> trajectory.Fourier
    period: float
    steps_per_period: int
    periods: int                   # recorded periods
    warmup_periods: int
    shed_per_period: int
    wake_periods: float
    core_radius: float             # a wake line's core when shed, m
    shed_offset: float
    thorax: tuple                  # (x, z, th_t) at the start of the recording
    thorax_rates: tuple            # (xd, zd, th_t_d)
    arch: str
    raw: dict
    vortex: object                 # scene.VortexModel: cores, roll-up, load model
    torsion: object = None         # torsion.Torsion: a passive feathering joint, or rigid
    camber: object = None          # camber.Camber: a time-varying camber, or None (flat)
    output: object = None          # output_options.OutputOptions (None: none asked for)
    warmup_path: object = None     # trajectory.ThoraxPath of a free flight's warm-up, or None

    @property
    def dt(self) -> float:
        return self.period / self.steps_per_period

    @property
    def steps(self) -> int:
        """Steps in all, warm-up included."""
        return (self.warmup_periods + self.periods) * self.steps_per_period + 1


# th_des: theta_d, rad; tau_th: one wing's feathering joint torque, N m; P_joints: the
# power of the prescribed joints' torques, both wings (the feathering's too unless it is a
# torsion joint), W; P_air: the air's power on the butterfly, W; E: kinetic plus potential
# energy, J. Torsion: eq. (8)'s parts of tau_th (one wing, N m) and their powers (both, W).
COLUMNS_COMMON = ("step", "t", "x", "z", "th_t", "xd", "zd", "th_t_d",
                  "th_a", "beta", "eta", "th", "th_des", "tau_th", "P_joints", "P_air", "E")
COLUMNS_TETHERED = ("L", "D", "M", "L_aero", "D_aero", "M_aero")
# free flight: the generalised force (N, N, N m on x, z, th_t, gravity included) that holds
# the thorax on its path: zero once it is released (run(..., hold=True) keeps it held)
COLUMNS_FREE = ("F_hold_x", "F_hold_z", "M_hold")
COLUMNS_TORSION = ("tau_ff", "tau_spring", "tau_damper", "P_ff", "P_spring", "P_damper")
UNITS = {"step": "-", "t": "s", "x": "m", "z": "m", "th_t": "rad", "xd": "m/s", "zd": "m/s",
         "th_t_d": "rad/s", "th_a": "rad", "beta": "rad", "eta": "rad", "th": "rad",
         "th_des": "rad", "tau_th": "N m", "P_joints": "W", "P_air": "W", "E": "J",
         "L": "N", "D": "N", "M": "N m", "L_aero": "N", "D_aero": "N", "M_aero": "N m",
         "F_hold_x": "N", "F_hold_z": "N", "M_hold": "N m", "tau_ff": "N m",
         "tau_spring": "N m", "tau_damper": "N m", "P_ff": "W", "P_spring": "W",
         "P_damper": "W"}


@dataclass
class FlightRun:
    scene: ButterflyScene
    columns: tuple
    table: np.ndarray
    summary: dict = field(default_factory=dict)
    error: str | None = None
    last: dict | None = None       # the last recorded evaluation (Coupled.last): q, qd, ...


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
        cfg = aero.AeroConfig(
            nc=sc.nc, ns=sc.ns, rho=sc.density, v_inf=(-sc.speed, 0.0, 0.0), dt=sc.dt,
            core_radius=sc.core_radius, symmetric=True, shed_every=steps_shed, free_wake=True,
            wake_rows=max(1, int(round(sc.wake_periods * sc.shed_per_period))),
            span_fraction=tuple(frac), shed_offset=sc.shed_offset,
            **sc.vortex.aero_options())
        self.vl = aero.VortexLattice(cfg) if sc.density > 0.0 else None
        # the camber is given in the planform frame P (z dorsal); W has the chord along -x_W,
        # so the kernel's flat normal is -z_W = -z_P: sign -1. The multibody keeps the flat
        # plate's inertia (as the paper does: the camber is a prescribed shape of the surface)
        self.shape = None if sc.camber is None else camber.Sampler(
            sc.camber, wing.mesh(sc.planform, sc.nc, sc.ns, sc.spacing)[0], frac, sign=-1.0,
            planform=sc.planform)
        self.joints = trajectory.Stacked(sc.joints[name] for name in JOINTS)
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

    def _air(self, t, P, qd):
        """tau_air (7,): both wings' generalised aerodynamic force, the lattice's loads and the
        left wing's panel vertices X (3, nc+1, ns+1) in I, m."""
        if self.vl is None:
            return np.zeros(mb.NQ), None, None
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
        q, qd, qdd_p, desired = self.prescribed(t, q, qd)
        P = mb.poses(self.sc.model, q)
        tau_air, loads, X = self._air(t, P, qd)
        M, h_nograv, h_grav = mb.dynamics_parts(self.sc.model, q, qd, P)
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
    """The snapshot's body keys (taichi_flap/snapshots.py): thorax and abdomen as the uniform
    ellipsoids of the preset (taichi_flap/butterfly.py), centres and axes in I."""
    from . import butterfly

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


def run(sc: ButterflyScene, progress=None, coupling: str | None = None,
        recorder=None, hold: bool = False, monitor=None,
        resume: dict | None = None) -> FlightRun:
    """Warm-up periods (thorax held: moving with its starting velocity from its starting
    state, or on the scene's warm-up path; joints on their trajectories, so that the wake
    forms), then the recorded periods: the
    thorax stays held when tethered and is released in free flight, and a passive torsion
    wing's feathering joint is released, at theta_d + initial_offset with e_d =
    initial_rate (the scene's torsion block).

    coupling: "heun", the paper's modified Euler with the air's loads of each stage (loose:
    unstable for a torsion wing whose added inertia is near its own); "strong", its
    corrector iterated to convergence (integrate.trapezoidal); None: strong with a torsion
    wing, heun otherwise. A "rigid" feedforward without a table first runs the rigid scene
    for one recorded period (the same warm-up) and takes its feathering torque.
    recorder: a snapshots.Recorder that takes the snapshots it wants of the recording.
    hold: a free flight's thorax stays on its warm-up path through the recording too (its
    F_hold columns then say what force would hold it there: the trim of the mean forces).
    monitor: a monitor.Monitor called after every step but the last (it streams the rows
    and checkpoints; when it says stop, the run ends there with ``interrupted`` in its
    summary). resume: the loop's state of a checkpoint (a monitor's state()): the run
    continues bitwise as the run that wrote it would have (the rigid feedforward is the
    checkpoint's, not run again).
    """
    if coupling not in (None, "heun", "strong"):
        raise ValueError(f"coupling: expected 'heun' or 'strong', got {coupling!r}")
    tors = sc.torsion
    strong = (coupling or ("strong" if tors is not None else "heun")) == "strong"
    pre_run = 0.0
    ff = None
    if resume is not None and "loop.ff_table" in resume:
        with checkpoint_entries():
            pre_run = float(resume["loop.pre_run_s"])
            ff = tuple(resume["loop.ff_table"].tolist())
    elif tors is not None and tors.feedforward == "rigid" and not tors.ff_table:
        # the rigid run integrated as the torsion run will be (a free thorax's path depends
        # on the integrator at O(dt^2)), so that undisturbed the two fly the same
        ff, rigid = rigid_feedforward(sc, strong, monitor and Monitor(stop=monitor.stop))
        if ff is None:
            stopped = rigid.summary["interrupted"]       # stopped in it: nothing to resume
            out = FlightRun(sc, columns(sc), np.zeros((0, len(columns(sc)))), error=None
                            if stopped else f"the rigid run for the feedforward failed: "
                            f"{rigid.error}")
            out.summary = summarise(sc, out.table, out.columns, 0.0, out.error)
            out.summary["interrupted"] = stopped
            return out
        pre_run = rigid.summary["wall_time_s"]
    if ff is not None:
        sc = dataclasses.replace(sc, torsion=dataclasses.replace(
            tors, ff_table=ff, ff_source="computed"))
        tors = sc.torsion
    t_wall = time.perf_counter()
    cp = Coupled(sc, recorder)
    dt = sc.dt
    n_warm = sc.warmup_periods * sc.steps_per_period
    n_rec = sc.periods * sc.steps_per_period + 1
    cols = columns(sc)
    table = np.zeros((n_rec, len(cols)))
    # free flight releases the thorax (eq. 5: tau_cont1 = 0); the joints stay prescribed,
    # except a torsion wing's feathering
    free_rec = np.zeros(mb.NQ, bool)
    if sc.mode == "free" and not hold:
        free_rec[:3] = True
    if tors is not None:
        free_rec[mb.TH] = True
    q = np.zeros(mb.NQ)
    qd = np.zeros(mb.NQ)
    q[:3], qd[:3] = held_thorax(sc, -n_warm * dt)       # where the warm-up starts
    if tors is not None:
        # the warm-up holds the wing at theta_d + offset, so that the release is no jump of
        # the geometry (a jump would go through Coupled.rebase)
        q[mb.TH] = tors.held_offset
    error = None
    done = first = 0
    total = n_warm + n_rec
    a_next = None                  # a strong step's last evaluation: the next step's first
    # the least squares of the coupling weigh a thorax speed like the rate of turn that
    # moves the wing's mean chord as fast
    scale = np.ones(mb.NQ)
    scale[:2] = 1.0 / sc.planform.mean_chord
    iterations = []
    wall_before = 0.0
    if resume is not None:
        done, wall_before = restore_loop(resume, table, cp.vl)
        with checkpoint_entries():
            first = int(resume["loop.next_step"])
            q, qd = resume["loop.q"].copy(), resume["loop.qd"].copy()
            iterations = resume["loop.iterations"].astype(int).tolist()
            cp.steps = int(resume["loop.committed"])
            a_time = float(resume["loop.a_time"]) if "loop.a_time" in resume else None
        if a_time is not None:
            # the strong step's last evaluation (the next step's first, its loads and record),
            # made again at the same time and state against the same committed lattice
            a_next = cp.accel(a_time, q, qd, free_rec, keep=True)
    wall = lambda: wall_before + time.perf_counter() - t_wall
    health = None if cp.vl is None else cp.vl.health
    if health is not None:
        health.origin, health.origin_t = n_warm, n_warm * dt
    partial = lambda: summarise(sc, table[:done], cols, wall(), None, health)
    ff_state = {} if not pre_run else {"ff_table": np.array(tors.ff_table),
                                       "pre_run_s": pre_run}

    def state():
        # a strong step's last evaluation is made again on resume, at its time (a held
        # thorax's state is overwritten after it: resume is for the scenes' runs, not
        # hold=True)
        more = {"a_time": a_time} if a_next is not None else {}
        return loop_state(table, done, wall(), cp.vl, next_step=n + 1, q=q.copy(),
                          qd=qd.copy(), iterations=np.array(iterations, int),
                          committed=cp.steps, **ff_state, **more)

    interrupted = False
    for n in range(first, total):
        t = (n - n_warm) * dt                  # the recording starts at t = 0
        recording = n >= n_warm
        free = free_rec if recording else np.zeros(mb.NQ, bool)
        if not free[:3].any():
            q[:3], qd[:3] = held_thorax(sc, t)
        if n == n_warm and free.any():
            # the release: the recording starts at the scene's state (a free thorax's, a
            # torsion wing's twist and its rate)
            held = (q.copy(), qd.copy())
            if free[:3].any():
                q[:3], qd[:3] = sc.thorax, sc.thorax_rates
            if tors is not None:
                q[mb.TH], qd[mb.TH] = tors.initial_offset, tors.initial_rate
            if not (np.array_equal(q, held[0]) and np.array_equal(qd, held[1])):
                try:
                    cp.rebase(t, held, (q, qd))
                except NumericalError as exc:
                    error = f"step 0 (t = 0 s, the release): {exc.what}"
                    break
        try:
            if n == total - 1:
                # the last recorded state: evaluate it (or take the strong step's last
                # evaluation of it) and stop; a step beyond would never be recorded
                if not (strong and a_next is not None and free.any()):
                    cp.accel(t, q, qd, free, keep=True)
                record = cp.last
                if recorder is not None and recorder.wants(n - n_warm):
                    cp.commit()                # for the snapshot's wake velocity
                q_new, qd_new = q, qd
            elif not free.any():
                # everything prescribed: the corrector's evaluation would change nothing
                cp.accel(t, q, qd, free, keep=True)
                record = cp.last
                cp.commit()
                q_new, qd_new = q.copy(), qd.copy()
            elif strong:
                a0 = a_next if a_next is not None else cp.accel(t, q, qd, free, keep=True)
                record = cp.last
                cp.commit()
                stage = lambda tt, qq, vv: cp.accel(tt, qq, vv, free, keep=True)
                try:
                    q_new, qd_new, a_next, k = integrate.trapezoidal(stage, t, q, qd, a0, dt,
                                                                     free, scale)
                except RuntimeError as exc:
                    raise NumericalError(cp.steps, t, str(exc)) from None
                a_time = t + dt                # not always (n + 1 - n_warm) dt to the bit
                iterations.append(k)
            else:
                q_new, qd_new, _ = integrate.heun(_Stages(cp, free), t, q, qd, dt,
                                                  between=cp.commit)
                record = cp.last               # the first stage's, kept
            if not free[:3].any():
                q_new[:3], qd_new[:3] = held_thorax(sc, t + dt)
        except NumericalError as exc:
            error = _failure(exc, n - n_warm, t)
            break
        if recording:
            table[n - n_warm] = record_row(sc, n - n_warm, t, record)
            done = n - n_warm + 1
            if (health is not None and not hold and done > 1
                    and (done - 1) % sc.steps_per_period == 0):
                # the period just closed: its energy balance (taichi_flap/health.py)
                bal = energy_balance(sc, table[done - 1 - sc.steps_per_period:done], cols)
                rel = bal["relative_residual"]
                try:
                    health.check("energy", abs(rel) if rel is not None else 0.0,
                                 n_warm + done - 1, t + health.origin_t)
                except NumericalError as exc:
                    error = _failure(exc, done - 1, t)
                    break
        q, qd = q_new, qd_new
        if progress is not None:
            progress(n + 1, total)
        if monitor is not None and n + 1 < total and monitor(done, table, partial, state):
            interrupted = True
            break
    table = table[:done]
    out = FlightRun(sc, cols, table, error=error,
                    last=dict(record) if done and error is None and not interrupted else None)
    out.summary = summarise(sc, table, cols, wall(), error, health)
    out.summary["interrupted"] = interrupted
    if pre_run:
        out.summary["torsion"]["feedforward_run_s"] = pre_run
    if iterations:
        out.summary["coupling_iterations"] = {"mean": float(np.mean(iterations)),
                                              "max": int(np.max(iterations))}
    return out


def _failure(exc: NumericalError, step: int, t: float) -> str:
    """The run's error message for a numerical failure at the loop's recorded step and time
    (a health limit names its own: a jump is judged a step late)."""
    if isinstance(exc, HealthError):
        step, t = exc.step, exc.t
    return f"step {step} (t = {t:.6g} s, counted from the start of the recording): {exc.what}"


def rigid_feedforward(sc: ButterflyScene, strong: bool, monitor=None):
    """A torsion scene's rigid feedforward: (the rigid wing's feathering torque tau_th at the
    m steps of its first recorded period, N m, or None when that run failed or was stopped
    by ``monitor``; the rigid run). The rigid run has the same warm-up and is integrated as
    the torsion run will be (strong: the strongly coupled step), since a free thorax's path
    depends on the integrator at O(dt^2)."""
    rigid = run(dataclasses.replace(sc, torsion=None, periods=1),
                coupling="strong" if strong else "heun", monitor=monitor)
    m = sc.steps_per_period
    if rigid.error is not None or rigid.table.shape[0] < m:
        return None, rigid
    return tuple(float(v) for v in rigid.table[:m, rigid.columns.index("tau_th")]), rigid


class _Stages:
    """The accelerations for one Heun step: the first evaluation (at the step's start) keeps
    its loads, to commit and record; the second (the corrector's) does not."""

    def __init__(self, cp: Coupled, free):
        self.cp, self.free, self.first = cp, free, True

    def __call__(self, t, q, qd):
        keep, self.first = self.first, False
        return self.cp.accel(t, q, qd, self.free, keep=keep)


def columns(sc: ButterflyScene) -> tuple:
    return (COLUMNS_COMMON + (COLUMNS_TETHERED if sc.mode == "tethered" else COLUMNS_FREE)
            + (COLUMNS_TORSION if sc.torsion is not None else ()))


def record_row(sc: ButterflyScene, step: int, t: float, last: dict) -> list:
    """One timeseries row (columns(sc)) from a kept evaluation at t."""
    q, qd, tau = last["q"], last["qd"], last["tau"]
    joints = slice(mb.TH_A, mb.TH if sc.torsion is not None else mb.NQ)
    P_joints = float(tau[joints] @ qd[joints])
    P_air = float(last["tau_air"] @ qd)
    E = 0.5 * float(qd @ last["M"] @ qd) + mb.potential(sc.model, last["P"])
    ql, qd_th = q.tolist(), float(qd[mb.TH])          # Python floats: no NumPy scalars
    row = [step, t, *ql[:3], *qd[:3].tolist(), *ql[3:], float(last["desired"][0]),
           0.5 * float(tau[mb.TH]), P_joints, P_air, E]
    if sc.mode == "tethered":
        ldm, ldm_air = sensor(last)
        row += ldm.tolist() + ldm_air.tolist()
    else:
        row += tau[:3].tolist()
    if sc.torsion is not None:
        parts = last["parts"] or (0.0, 0.0, 0.0)
        row += [*parts, *(2.0 * p * qd_th for p in parts)]
    return row


def dimensionless(sc: ButterflyScene) -> dict:
    """The paper's numbers (sec. 2.6) from the actual kinematics: C_beta is half the peak to
    peak of beta, f = 1/T; mean tip speed 4 C_beta f y_tip, maximum 2 pi C_beta f y_tip,
    Re = 4 C_beta f y_tip^2 / nu, St = 4 C_beta f y_tip / U, Fr = 4 C_beta f sqrt(y_tip / g)."""
    lo, hi = sc.joints["beta"].extremes()
    c_beta = 0.5 * (hi - lo)
    f = 1.0 / sc.period
    y = sc.planform.semispan + abs(sc.model.joint_W[1])      # y_tip: from the body axis
    mean_tip = 4.0 * c_beta * f * y
    return {"C_beta_deg": math.degrees(c_beta), "mean_tip_speed": mean_tip,
            "max_tip_speed": 2.0 * math.pi * c_beta * f * y, "Re": mean_tip * y / sc.viscosity,
            "St": mean_tip / sc.speed if sc.speed > 0 else None,
            "Fr": 4.0 * c_beta * f * math.sqrt(y / sc.model.g) if sc.model.g > 0 else None}


def cycle_statistics(y: np.ndarray, phase: np.ndarray) -> dict:
    """Mean, extremes and first harmonic of one period's samples y (N or N m) at phases
    t/T in [0, 1) (0: the recording's start, beta at the top of the stroke): max and min with
    their phases, and the first harmonic y ~ mean + amp1 cos(2 pi (phase - phase1))."""
    from .simulate import first_harmonic

    i, j = int(np.argmax(y)), int(np.argmin(y))
    _, amp, ph = first_harmonic(phase, y, 2.0 * math.pi)
    return {"mean": float(y.mean()), "max": float(y[i]), "max_phase": float(phase[i]),
            "min": float(y[j]), "min_phase": float(phase[j]), "amp1": amp,
            "phase1": float((-ph / (2.0 * math.pi)) % 1.0)}


def energy_balance(sc, table, cols) -> dict:
    """Work of each torque over the recording, J (trapezoidal rule over the steps), against
    the change of the mechanical energy: delta_E = W_joints + W_air (+ W_ff + W_spring +
    W_damper of a torsion joint); residual = delta_E - the sum; relative_residual: residual
    over the sum of the works' magnitudes. A held thorax does no work (it does not move; in
    the tunnel it is still), a free one has no actuator."""
    idx = {c: i for i, c in enumerate(cols)}
    t = table[:, idx["t"]]
    work = lambda c: float(np.sum(0.5 * (table[1:, idx[c]] + table[:-1, idx[c]]) * np.diff(t)))
    names = ("joints", "air") + (("ff", "spring", "damper") if sc.torsion is not None else ())
    W = {k: work("P_" + k) for k in names}
    dE = float(table[-1, idx["E"]] - table[0, idx["E"]])
    res = dE - sum(W.values())
    gross = sum(abs(v) for v in W.values())
    return {"work": W, "delta_E": dE, "residual": res,
            "relative_residual": res / gross if gross > 0 else None}


def summarise(sc, table, cols, wall, error, health=None) -> dict:
    """summary.json of a butterfly run; health: the run's health.Health (None: no lattice)."""
    idx = {c: i for i, c in enumerate(cols)}
    out = {"name": sc.name, "model": "butterfly", "mode": sc.mode, "steps": int(table.shape[0]),
           "wall_time_s": round(wall, 3), "error": error,
           "health": None if health is None else health.summary(),
           "seconds_per_period": round(wall / (sc.periods + sc.warmup_periods), 3),
           "settings": {"period": sc.period, "dt": sc.dt, "steps_per_period": sc.steps_per_period,
                        "shed_per_period": sc.shed_per_period, "wake_periods": sc.wake_periods,
                        "warmup_periods": sc.warmup_periods, "periods": sc.periods,
                        "speed": sc.speed, "density": sc.density,
                        "panels": {"chordwise": sc.nc, "spanwise": sc.ns},
                        "core_radius": sc.core_radius, "shed_offset": sc.shed_offset,
                        "camber": camber.summary(sc.camber), **sc.vortex.summary()},
           "dimensionless": dimensionless(sc)}
    m = sc.steps_per_period
    if sc.mode == "tethered" and table.shape[0] >= m + 1:
        last = table[-m - 1:-1]
        phase = (last[:, idx["t"]] % sc.period) / sc.period
        out["loads"] = {}
        for k in ("L", "D", "M"):
            out[f"mean_{k}"] = float(last[:, idx[k]].mean())
            out[f"aero_mean_{k}"] = float(last[:, idx[k + "_aero"]].mean())
            out["loads"][k] = cycle_statistics(last[:, idx[k]], phase)
        out["peak_L"] = out["loads"]["L"]["max"]
        out["peak_L_phase"] = out["loads"]["L"]["max_phase"]
        L, La = last[:, idx["L"]], last[:, idx["L_aero"]]
        peak = np.max(np.abs(L))
        out["inertial_peak_fraction_L"] = float(np.max(np.abs(L - La)) / peak) if peak else None
    if table.shape[0] >= 2:
        out["energy"] = energy_balance(sc, table, cols)
    if sc.torsion is not None:
        out["torsion"] = sc.torsion.summary()
        twist = table[:, idx["th"]] - table[:, idx["th_des"]]
        out["torsion"]["max_abs_twist_deg"] = (float(np.degrees(np.max(np.abs(twist))))
                                               if twist.size else None)
    if sc.mode == "free":
        states = []
        for k in range(0, table.shape[0], m):
            r = table[k]
            states.append({"t": float(r[1]), **{c: float(r[idx[c]]) for c in
                                                ("x", "z", "th_t", "xd", "zd", "th_t_d")}})
        out["period_states"] = states
    return out
