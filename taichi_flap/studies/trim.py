"""A search for a periodic orbit as a bounded nonlinear least-squares problem, with its
finite-difference Jacobian evaluated in parallel and every evaluation logged (resumable).

Owns the generic machinery of section 3.1: parameters scaled to [0, 1] by their bounds,
SciPy's trust-region least squares ('trf') on a residual vector whose squared norm is the
cost, forward-difference Jacobian columns submitted together to an executor
(taichi_flap.studies.runner: a process pool, one process, or a Dask cluster), and the log
``search.csv`` (one row per evaluation) from which an interrupted search resumes: a search
started again replays the same deterministic iterations, taking every evaluation already in
the log instead of running it. Knows nothing of butterflies (taichi_flap.studies.periodic
builds the problem) or of Taichi.

Why least squares and not a quasi-Newton minimiser of J: near a periodic orbit the cost is
a sum of squares that vanish together, so Gauss-Newton steps converge in a few iterations
from one Jacobian each (n + 1 evaluations), whereas BFGS would build its Hessian from many
gradients at the same price each.
"""
from __future__ import annotations

import csv
import io
import json
import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

LOG = "search.csv"
FAILED = 1.0e3          # each residual of a failed evaluation: the trust region shrinks


@dataclass(frozen=True)
class Problem:
    """What a search needs.

    names: the parameters (n,); lower, upper: their bounds (n,), in their own units; start:
    the starting guess (n,). job(w) builds, in this process, the picklable argument of
    evaluate(job) (a module-level function, run by a worker) that returns the outputs (a
    dict of numbers, with "error": None or a message). residuals(outputs) -> (m,) whose
    squared norm is the cost, size: m. outputs: the keys of the outputs to log. fd_step: the
    forward-difference step, a fraction of each parameter's range. converged(outputs):
    True stops the search there (e.g. every residual within its tolerance). stall: the
    search stops once an iteration lowers J by less than this fraction of it (0: never),
    for a stage that only brings the search near an orbit and then hands over."""

    names: tuple
    lower: np.ndarray
    upper: np.ndarray
    start: np.ndarray
    job: Callable[[np.ndarray], Any]
    evaluate: Callable[[Any], dict]
    residuals: Callable[[dict], np.ndarray]
    size: int
    outputs: tuple
    fd_step: float = 1.0e-3
    converged: Callable[[dict], bool] | None = None
    stall: float = 0.0

    def w(self, u: np.ndarray) -> np.ndarray:
        return self.lower + np.asarray(u, float) * (self.upper - self.lower)

    def u(self, w: np.ndarray) -> np.ndarray:
        return (np.asarray(w, float) - self.lower) / (self.upper - self.lower)


@dataclass
class Evaluation:
    index: int
    round: int
    kind: str               # "point" (a trial point) or "fd" (a Jacobian column)
    u: tuple
    outputs: dict
    wall_s: float
    resumed: bool = False
    warmup: str = ""

    @property
    def key(self) -> tuple:
        return (self.round, self.warmup, self.u)


class Log:
    """search.csv: eval, round, warmup (a digest of what else the round's evaluations
    depend on, e.g. its warm-up path), kind, u.<name> (the scaled parameters, exact: with
    round and warmup the key of a resumed evaluation), <name> (in the parameters' units),
    the outputs, J, wall_s. signature: a digest of the fixed problem (the scene, the
    bounds, the step), kept beside the log in <log>.json: a log of another problem is
    refused."""

    def __init__(self, path: Path | None, names, outputs, signature: str = ""):
        self.path, self.names, self.outputs = path, tuple(names), tuple(outputs)
        self.header = (["eval", "round", "warmup", "kind"] + [f"u.{n}" for n in self.names]
                       + list(self.names) + list(self.outputs) + ["error", "J", "wall_s"])
        self.signature = signature
        self.known: dict = {}
        if path is None:
            return
        meta = path.with_suffix(".json")
        if path.exists():
            try:
                old = json.loads(meta.read_text()).get("signature")
            except (OSError, ValueError, AttributeError):
                old = None
            if old != signature:
                raise ValueError(f"{path}: the log of another search (another scene, bounds "
                                 "or step); give another output folder")
            self._read()
        else:
            from ..core.output import atomic_write

            atomic_write(meta, json.dumps({"signature": signature,
                                           "columns": self.header}) + "\n")

    def _read(self):
        with open(self.path, "rb") as fh:
            lines = fh.read().split(b"\n")
        head = lines[0].decode().split(",") if lines else []
        if head != self.header:
            raise ValueError(f"{self.path}: the log of another search (its columns differ); "
                             "give another output folder")
        good = len(lines[0]) + 1               # bytes of complete rows
        for raw in lines[1:-1]:                # the last piece follows the last newline
            row = next(csv.reader([raw.decode()]), [])
            if len(row) != len(self.header):
                break
            d = dict(zip(self.header, row))
            u = tuple(float(d[f"u.{n}"]) for n in self.names)
            out = {k: float(d[k]) if d[k] != "" else math.nan for k in self.outputs}
            out["error"] = d["error"] or None
            ev = Evaluation(int(d["eval"]), int(d["round"]), d["kind"], u, out,
                            float(d["wall_s"]), resumed=True, warmup=d["warmup"])
            self.known[ev.key] = ev
            good += len(raw) + 1
        # a torn last row (an interrupted write) is cut off: its evaluation runs again
        with open(self.path, "r+b") as fh:
            fh.truncate(good)

    def add(self, ev: Evaluation, w, J: float):
        self.known[ev.key] = ev
        if self.path is None:
            return
        new = not self.path.exists() or self.path.stat().st_size == 0
        buf = io.StringIO()
        wr = csv.writer(buf, lineterminator="\n")
        if new:
            wr.writerow(self.header)
        wr.writerow([ev.index, ev.round, ev.warmup, ev.kind] + [repr(float(x)) for x in ev.u]
                    + [repr(float(x)) for x in w]
                    + [_cell(ev.outputs.get(k)) for k in self.outputs]
                    + [ev.outputs.get("error") or "", repr(float(J)), f"{ev.wall_s:.3f}"])
        # one appended line per evaluation, flushed: an interrupt loses at most the ones
        # still running
        with open(self.path, "a", newline="") as fh:
            fh.write(buf.getvalue())
            fh.flush()
            os.fsync(fh.fileno())


def _cell(v) -> str:
    if v is None:
        return ""
    return repr(float(v))


@dataclass
class Outcome:
    """A search's end: the best evaluation (least J), its parameters w and residuals, J,
    the iterations (Jacobians), the evaluations (run and resumed), why it stopped and the
    J of each iteration's point."""

    best: Evaluation
    w: np.ndarray
    residuals: np.ndarray
    J: float
    iterations: int
    evaluations: int
    resumed: int
    status: str
    history: list = field(default_factory=list)


class _Stop(Exception):
    pass


class _Stalled(Exception):
    pass


class Search:
    """One round of a search (round: a label that keys its evaluations in the log)."""

    def __init__(self, problem: Problem, executor, log: Log, round_: int = 0,
                 progress: Callable[[str], None] | None = None, warmup: str = ""):
        self.p, self.ex, self.log, self.round = problem, executor, log, round_
        self.warmup = warmup
        self.progress = progress
        self.t0 = time.perf_counter()
        self.iterations = 0
        self.history: list = []
        self.best: Evaluation | None = None
        self.best_J = math.inf
        self.seen: set = set()          # the distinct evaluations used
        self.from_log: set = set()      # those of them found in the log

    @property
    def count(self) -> int:
        return len(self.seen)

    @property
    def resumed(self) -> int:
        return len(self.from_log)

    def J(self, outputs: dict) -> float:
        return float(np.sum(self.residual(outputs) ** 2))

    def residual(self, outputs: dict) -> np.ndarray:
        if outputs.get("error"):
            return np.full(self.p.size, FAILED)
        r = np.asarray(self.p.residuals(outputs), float)
        return np.where(np.isfinite(r), r, FAILED)

    def evaluate(self, points, kinds) -> list[Evaluation]:
        """Evaluations at the scaled points (k, n), from the log or run all at once (a point
        given twice runs once)."""
        out: list = [None] * len(points)
        where: dict = {}                   # key -> the indices of the points it answers
        for i, u in enumerate(points):
            key = (self.round, self.warmup, tuple(float(x) for x in u))
            self.seen.add(key)
            ev = self.log.known.get(key)
            if ev is not None:
                out[i] = ev
                if ev.resumed:
                    self.from_log.add(key)
            else:
                where.setdefault(key, []).append(i)
        todo = {self.ex.submit(_timed, self.p.evaluate, self.p.job(self.p.w(key[2]))): key
                for key in where}
        for fut in self.ex.as_completed(list(todo)):
            key = todo[fut]
            try:
                outputs, wall = fut.result()
            except Exception as exc:  # noqa: BLE001 - one evaluation's failure
                if _lost_worker(exc):
                    raise                   # the machinery's, not the evaluation's: no log
                outputs, wall = {"error": f"{type(exc).__name__}: {str(exc)[:300]}"}, 0.0
            ev = Evaluation(len(self.log.known), self.round, kinds[where[key][0]], key[2],
                            outputs, wall, warmup=self.warmup)
            self.log.add(ev, self.p.w(np.array(key[2])), self.J(outputs))
            for i in where[key]:
                out[i] = ev
        for ev in out:
            J = self.J(ev.outputs)
            if J < self.best_J:
                self.best, self.best_J = ev, J
        return out

    def fun(self, u):
        ev = self.evaluate([np.asarray(u, float)], ["point"])[0]
        if self.p.converged is not None and not ev.outputs.get("error") \
                and self.p.converged(ev.outputs):
            raise _Stop
        return self.residual(ev.outputs)

    def jac(self, u):
        u = np.asarray(u, float)
        h = self.p.fd_step
        steps = np.where(u + h <= 1.0, h, -h)      # stay inside the bounds
        pts = [u.copy() for _ in u]
        for j, pt in enumerate(pts):
            pt[j] += steps[j]
        r0 = self.fun(u)
        evs = self.evaluate(pts, ["fd"] * len(pts))
        cols = [(self.residual(ev.outputs) - r0) / steps[j] for j, ev in enumerate(evs)]
        self.iterations += 1
        J0 = float(r0 @ r0)
        self.history.append(J0)
        if self.progress:
            self.progress(self.line(J0))
        if self.p.stall > 0.0 and len(self.history) > 1 \
                and self.history[-2] - J0 < self.p.stall * self.history[-2]:
            raise _Stalled
        return np.column_stack(cols)

    def line(self, J0: float) -> str:
        return (f"round {self.round} iteration {self.iterations}: J = {J0:.4e} "
                f"({self.count} evaluations, {self.resumed} from the log, "
                f"{time.perf_counter() - self.t0:.0f} s)")

    def run(self, u0, max_evaluations: int) -> Outcome:
        from scipy.optimize import least_squares

        u0 = np.clip(np.asarray(u0, float), 0.0, 1.0)
        status = "stopped"
        try:
            res = least_squares(self.fun, u0, jac=self.jac, bounds=(0.0, 1.0), method="trf",
                                x_scale=1.0, ftol=1e-10, xtol=1e-10,
                                # SciPy counts the trial points; each accepted one costs n more
                                max_nfev=max(2, max_evaluations // (u0.size + 1)),
                                gtol=1e-10)
            status = res.message
        except _Stop:
            status = "converged: every residual within its tolerance"
        except _Stalled:
            status = f"stalled: an iteration lowered J by less than {self.p.stall:.0%}"
        best = self.best
        return Outcome(best, self.p.w(np.array(best.u)), self.residual(best.outputs),
                       self.best_J, self.iterations, self.count, self.resumed, status,
                       list(self.history))


def _lost_worker(exc: BaseException) -> bool:
    """A worker process that died or a cluster that lost it: the evaluation did not fail,
    it did not run."""
    import concurrent.futures as cf
    from concurrent.futures.process import BrokenProcessPool

    return isinstance(exc, (BrokenProcessPool, cf.CancelledError)) or \
        type(exc).__name__ in ("KilledWorker", "CommClosedError")


def digest(obj) -> str:
    """A short sha256 of a JSON-able object (keys sorted; files/run_folder.scene_digest's)."""
    from ..files.run_folder import scene_digest

    return scene_digest(obj)[:16]


def _timed(fn, job):
    t0 = time.perf_counter()
    out = fn(job)
    return out, time.perf_counter() - t0
