"""The butterfly's time loop: tethered (wind tunnel, thorax on a force sensor) and free
flight, the multibody dynamics coupled to the vortex lattice (butterfly/coupled.py), stepped
by modified Euler (sec. 2.6) or its corrector iterated to convergence.

Owns the order of things in a run, as docs/method.md tells it: the rigid feedforward of a
torsion wing first, then the warm-up (thorax held, joints on their trajectories, so that the
wake forms), the release at the start of the recording, and every step its evaluation, the
lattice's commit, the integration and the record (butterfly/records.py), with the run's
health checked at each closed period and the monitor (core/monitor.py) asked after every step.
Knows nothing of files or of Taichi.

Frames and the force sensor: butterfly/coupled.py.
"""
from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

import numpy as np

from ..core.errors import NumericalError
from ..core.health import HealthError
from ..core.monitor import Monitor, checkpoint_entries, loop_state, restore_loop
from . import integrate, multibody as mb
from .config import ButterflyScene
from .coupled import Coupled, Stages, held_thorax
from .records import columns, energy_balance, record_row, summarise


@dataclass
class FlightRun:
    scene: ButterflyScene
    columns: tuple
    table: np.ndarray
    summary: dict = field(default_factory=dict)
    error: str | None = None
    last: dict | None = None       # the last recorded evaluation (Coupled.last): q, qd, ...


def run(sc: ButterflyScene, progress=None, coupling: str | None = None,
        recorder=None, hold: bool = False, monitor=None,
        resume: dict | None = None) -> FlightRun:
    """Warm-up periods (thorax held: moving with its starting velocity from its starting
    state, or on the scene's warm-up path; joints on their trajectories, so that the wake
    forms), then the recorded periods: the thorax stays held when tethered and is released in
    free flight, and a passive torsion wing's feathering joint is released, at theta_d +
    initial_offset with e_d = initial_rate (the scene's torsion block).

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
    strong = (coupling or ("strong" if sc.torsion is not None else "heun")) == "strong"
    sc, pre_run, failed = _with_feedforward(sc, strong, monitor, resume)
    if failed is not None:
        return failed
    fl = _Flight(sc, recorder, strong, hold, pre_run)
    if resume is not None:
        fl.restore(resume)
    interrupted = False
    for n in range(fl.first, fl.total):
        fl.n = n
        t = (n - fl.n_warm) * fl.dt                # the recording starts at t = 0
        free = fl.free_at(n, t)
        if n == fl.n_warm and free.any() and not fl.release(t, free):
            break
        if not fl.step(n, t, free) or not fl.record(n, t):
            break
        if progress is not None:
            progress(n + 1, fl.total)
        if monitor is not None and n + 1 < fl.total and monitor(fl.done, fl.table, fl.partial,
                                                                 fl.state):
            interrupted = True
            break
    return fl.result(interrupted)


def _with_feedforward(sc: ButterflyScene, strong: bool, monitor, resume):
    """(scene, seconds of the rigid run, None), the scene with its torsion wing's rigid
    feedforward table filled in (from the checkpoint, or by running the rigid scene first);
    or (scene, 0, the FlightRun to return) when that rigid run failed or was stopped."""
    tors = sc.torsion
    pre_run, ff = 0.0, None
    if resume is not None and "loop.ff_table" in resume:
        with checkpoint_entries():
            pre_run = float(resume["loop.pre_run_s"])
            ff = tuple(resume["loop.ff_table"].tolist())
    elif tors is not None and tors.feedforward == "rigid" and not tors.ff_table:
        # the rigid run integrated as the torsion run will be (a free thorax's path depends
        # on the integrator at O(dt^2)), so that undisturbed the two fly the same
        # the rigid run only watches the monitor's stop (a plain function has none)
        watch = monitor and Monitor(stop=getattr(monitor, "stop", None))
        ff, rigid = rigid_feedforward(sc, strong, watch)
        if ff is None:
            stopped = rigid.summary["interrupted"]       # stopped in it: nothing to resume
            out = FlightRun(sc, columns(sc), np.zeros((0, len(columns(sc)))), error=None
                            if stopped else f"the rigid run for the feedforward failed: "
                            f"{rigid.error}")
            out.summary = summarise(sc, out.table, out.columns, 0.0, out.error)
            out.summary["interrupted"] = stopped
            return sc, 0.0, out
        pre_run = rigid.summary["wall_time_s"]
    if ff is not None:
        sc = dataclasses.replace(sc, torsion=dataclasses.replace(
            tors, ff_table=ff, ff_source="computed"))
    return sc, pre_run, None


class _Flight:
    """One run's loop state: the coupled system, the multibody state (q, qd) of the step
    about to be taken, the recorded table, the strong coupling's carried evaluation, and the
    error that ended the run (None). Each method is one part of a step; one returning False
    has set ``error`` and the loop stops there."""

    def __init__(self, sc: ButterflyScene, recorder, strong: bool, hold: bool, pre_run: float):
        self.sc, self.recorder, self.strong, self.hold = sc, recorder, strong, hold
        self.t_wall = time.perf_counter()
        self.cp = Coupled(sc, recorder)
        self.dt = sc.dt
        self.n_warm = sc.warmup_periods * sc.steps_per_period
        n_rec = sc.periods * sc.steps_per_period + 1
        self.cols = columns(sc)
        self.table = np.zeros((n_rec, len(self.cols)))
        tors = sc.torsion
        # free flight releases the thorax (eq. 5: tau_cont1 = 0); the joints stay prescribed,
        # except a torsion wing's feathering
        self.free_rec = np.zeros(mb.NQ, bool)
        if sc.mode == "free" and not hold:
            self.free_rec[:3] = True
        if tors is not None:
            self.free_rec[mb.TH] = True
        self.q = np.zeros(mb.NQ)
        self.qd = np.zeros(mb.NQ)
        self.q[:3], self.qd[:3] = held_thorax(sc, -self.n_warm * self.dt)   # the warm-up's start
        if tors is not None:
            # the warm-up holds the wing at theta_d + offset, so that the release is no jump
            # of the geometry (a jump would go through Coupled.rebase)
            self.q[mb.TH] = tors.held_offset
        self.error = None
        self.done = self.first = self.n = 0
        self.total = self.n_warm + n_rec
        self.a_next = None         # a strong step's last evaluation: the next step's first
        self.a_time = None
        # the least squares of the coupling weigh a thorax speed like the rate of turn that
        # moves the wing's mean chord as fast
        self.scale = np.ones(mb.NQ)
        self.scale[:2] = 1.0 / sc.planform.mean_chord
        self.iterations = []
        self.wall_before = 0.0
        self.health = None if self.cp.vl is None else self.cp.vl.health
        if self.health is not None:
            self.health.origin, self.health.origin_t = self.n_warm, self.n_warm * self.dt
        self.pre_run = pre_run
        self.ff_state = {} if not pre_run else {"ff_table": np.array(tors.ff_table),
                                                "pre_run_s": pre_run}
        self.last_record = None

    def wall(self) -> float:
        return self.wall_before + time.perf_counter() - self.t_wall

    def partial(self) -> dict:
        return summarise(self.sc, self.table[:self.done], self.cols, self.wall(), None,
                         self.health)

    def state(self) -> dict:
        """The loop's checkpoint: a strong step's last evaluation is made again on resume, at
        its time (a held thorax's state is overwritten after it: resume is for the scenes'
        runs, not hold=True)."""
        more = {"a_time": self.a_time} if self.a_next is not None else {}
        return loop_state(self.table, self.done, self.wall(), self.cp.vl, next_step=self.n + 1,
                          q=self.q.copy(), qd=self.qd.copy(),
                          iterations=np.array(self.iterations, int), committed=self.cp.steps,
                          **self.ff_state, **more)

    def restore(self, resume: dict) -> None:
        """Continue from a checkpoint's loop state (``state``)."""
        self.done, self.wall_before = restore_loop(resume, self.table, self.cp.vl)
        with checkpoint_entries():
            self.first = int(resume["loop.next_step"])
            self.q, self.qd = resume["loop.q"].copy(), resume["loop.qd"].copy()
            self.iterations = resume["loop.iterations"].astype(int).tolist()
            self.cp.steps = int(resume["loop.committed"])
            self.a_time = float(resume["loop.a_time"]) if "loop.a_time" in resume else None
        if self.a_time is not None:
            # the strong step's last evaluation (the next step's first, its loads and record),
            # made again at the same time and state against the same committed lattice
            self.a_next = self.cp.accel(self.a_time, self.q, self.qd, self.free_rec, keep=True)

    def free_at(self, n: int, t: float) -> np.ndarray:
        """The coordinates free at step n (none over the warm-up); a held thorax put on its
        path at t."""
        free = self.free_rec if n >= self.n_warm else np.zeros(mb.NQ, bool)
        if not free[:3].any():
            self.q[:3], self.qd[:3] = held_thorax(self.sc, t)
        return free

    def release(self, t: float, free) -> bool:
        """The release: the recording starts at the scene's state (a free thorax's, a torsion
        wing's twist and its rate), the circulation rebased when that is a jump."""
        q, qd, tors = self.q, self.qd, self.sc.torsion
        held = (q.copy(), qd.copy())
        if free[:3].any():
            q[:3], qd[:3] = self.sc.thorax, self.sc.thorax_rates
        if tors is not None:
            q[mb.TH], qd[mb.TH] = tors.initial_offset, tors.initial_rate
        if not (np.array_equal(q, held[0]) and np.array_equal(qd, held[1])):
            try:
                self.cp.rebase(t, held, (q, qd))
            except NumericalError as exc:
                self.error = f"step 0 (t = 0 s, the release): {exc.what}"
                return False
        return True

    def step(self, n: int, t: float, free) -> bool:
        """One step from (q, qd) at t: evaluate, commit the lattice, integrate (modified Euler,
        or the strong coupling's iterated corrector); the evaluation at t kept to record."""
        cp, q, qd, dt = self.cp, self.q, self.qd, self.dt
        try:
            if n == self.total - 1:
                # the last recorded state: evaluate it (or take the strong step's last
                # evaluation of it) and stop; a step beyond would never be recorded
                if not (self.strong and self.a_next is not None and free.any()):
                    cp.accel(t, q, qd, free, keep=True)
                record = cp.last
                if self.recorder is not None and self.recorder.wants(n - self.n_warm):
                    cp.commit()                # for the snapshot's wake velocity
                q_new, qd_new = q, qd
            elif not free.any():
                # everything prescribed: the corrector's evaluation would change nothing
                cp.accel(t, q, qd, free, keep=True)
                record = cp.last
                cp.commit()
                q_new, qd_new = q.copy(), qd.copy()
            elif self.strong:
                a0 = self.a_next if self.a_next is not None else cp.accel(t, q, qd, free,
                                                                          keep=True)
                record = cp.last
                cp.commit()
                stage = lambda tt, qq, vv: cp.accel(tt, qq, vv, free, keep=True)
                try:
                    q_new, qd_new, self.a_next, k = integrate.trapezoidal(
                        stage, t, q, qd, a0, dt, free, self.scale)
                except RuntimeError as exc:
                    raise NumericalError(cp.steps, t, str(exc)) from None
                self.a_time = t + dt           # not always (n + 1 - n_warm) dt to the bit
                self.iterations.append(k)
            else:
                q_new, qd_new, _ = integrate.heun(Stages(cp, free), t, q, qd, dt,
                                                  between=cp.commit)
                record = cp.last               # the first stage's, kept
            if not free[:3].any():
                q_new[:3], qd_new[:3] = held_thorax(self.sc, t + dt)
        except NumericalError as exc:
            self.error = _failure(exc, n - self.n_warm, t)
            return False
        self.last_record = record
        self.q_new, self.qd_new = q_new, qd_new
        return True

    def record(self, n: int, t: float) -> bool:
        """The step's row in the recording, and at each closed period its energy balance
        (core/health.py); then the state moves on to the step's end."""
        sc, health = self.sc, self.health
        if n >= self.n_warm:
            self.table[n - self.n_warm] = record_row(sc, n - self.n_warm, t, self.last_record)
            self.done = done = n - self.n_warm + 1
            if (health is not None and not self.hold and done > 1
                    and (done - 1) % sc.steps_per_period == 0):
                bal = energy_balance(sc, self.table[done - 1 - sc.steps_per_period:done],
                                     self.cols)
                rel = bal["relative_residual"]
                try:
                    health.check("energy", abs(rel) if rel is not None else 0.0,
                                 self.n_warm + done - 1, t + health.origin_t)
                except NumericalError as exc:
                    self.error = _failure(exc, done - 1, t)
                    return False
        self.q, self.qd = self.q_new, self.qd_new
        return True

    def result(self, interrupted: bool) -> FlightRun:
        sc, done = self.sc, self.done
        table = self.table[:done]
        ok = done and self.error is None and not interrupted
        out = FlightRun(sc, self.cols, table, error=self.error,
                        last=dict(self.last_record) if ok else None)
        out.summary = summarise(sc, table, self.cols, self.wall(), self.error, self.health)
        out.summary["interrupted"] = interrupted
        if self.pre_run:
            out.summary["torsion"]["feedforward_run_s"] = self.pre_run
        if self.iterations:
            out.summary["coupling_iterations"] = {"mean": float(np.mean(self.iterations)),
                                                  "max": int(np.max(self.iterations))}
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
