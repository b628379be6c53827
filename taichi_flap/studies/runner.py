"""Runs the levels of a study, several at once, each into its own folder; resumable.

A level is a validated scene (its overrides already merged in) and a folder. Each level is
run by :func:`run_level`, a plain function of its arguments (the scene travels pickled), in
a worker process; the folder gets the run's outputs (``api.run``) and, last, ``level.json``
(the overrides and a digest of the scene as run). A level whose folder already holds a
``level.json`` with the same overrides and digest and a ``summary.json`` with
``"error": null`` is not run again.

Executors: anything with ``submit(fn, *args)`` returning a ``concurrent.futures.Future``-like
object (``result()``, ``exception()``) and an ``as_completed(futures)`` iterator.
:class:`ProcessPool` (the default: ``concurrent.futures.ProcessPoolExecutor`` with the
'spawn' start method, since Taichi does not survive fork) and :class:`InProcess` (one
worker: runs in this process) and :class:`DaskCluster` (``--scheduler ADDRESS``: an
existing Dask distributed cluster, ``client.submit(fn, *args, pure=False)`` and
``distributed.as_completed``). The scene travels with the call; on a cluster the output
folders must be on a file system that the workers share, and each worker process should run
one task at a time (``dask worker ADDRESS --nthreads 1``: Taichi runs one kernel at a time
per process) with TAICHI_FLAP_THREADS set to its share of the machine's cores.
"""
from __future__ import annotations

import concurrent.futures as cf
import json
import multiprocessing
import os
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable

from ..files.run_folder import scene_digest

LEVEL_FILE = "level.json"


@dataclass(frozen=True)
class Level:
    """One level of a study: index (0 = coarsest), the varied keys' values (dotted key ->
    value), the nested overrides, the validated scene and the folder it runs in."""

    index: int
    values: dict
    overrides: dict
    scene: Any
    folder: Path

    @property
    def digest(self) -> str:
        return scene_digest(self.scene.raw)


@dataclass
class Outcome:
    """What came back for a level: its summary (None if it did not finish), wall time of the
    run in seconds, error (a numerical failure's message, or an exception in the worker) and
    whether it was taken from an earlier invocation."""

    level: Level
    summary: dict | None
    wall_s: float | None
    error: str | None
    resumed: bool = False


def _canonical(obj) -> str:
    return json.dumps(obj, sort_keys=True, default=str)


def finished(level: Level) -> dict | None:
    """The summary of an earlier, successful run of exactly this level, or None."""
    try:
        meta = json.loads((level.folder / LEVEL_FILE).read_text())
        summary = json.loads((level.folder / "summary.json").read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(meta, dict) or not isinstance(summary, dict):
        return None
    if (_canonical(meta.get("overrides")) != _canonical(level.overrides)
            or meta.get("scene_sha256") != level.digest):
        return None
    if summary.get("error") is not None:
        return None
    return summary


def set_threads(threads: int | None) -> None:
    """Taichi's CPU threads in this worker process (TAICHI_FLAP_THREADS), before Taichi
    starts; None leaves the default (every core)."""
    if threads:
        from ..core.runtime import THREADS_ENV

        os.environ[THREADS_ENV] = str(int(threads))


def run_level(scene, folder: str, overrides: dict, values: dict, threads: int | None) -> dict:
    """Run one level into ``folder`` (what a worker executes) and write level.json there.
    threads: Taichi's CPU threads in this process (set before Taichi starts)."""
    set_threads(threads)
    from .. import api
    from ..core.output import atomic_write

    from ..core.runtime import cpu_threads

    t0 = time.perf_counter()
    res = api.run(scene, outdir=folder, quiet=True, overwrite=True)   # the study's own folder
    wall = time.perf_counter() - t0
    meta = {"overrides": overrides, "values": values, "scene_sha256": scene_digest(scene.raw),
            "error": res.error, "wall_s": round(wall, 3), "pid": os.getpid(),
            "taichi_threads": int(threads) if threads else cpu_threads(quiet=True)}
    atomic_write(Path(folder) / LEVEL_FILE, json.dumps(meta, indent=2, default=str) + "\n")
    return {"summary": res.summary, "wall_s": res.summary.get("wall_time_s", wall),
            "error": res.error}


class ProcessPool:
    """A process pool of ``workers`` spawned processes, each limited to ``threads`` Taichi
    CPU threads (total cores // workers by default)."""

    def __init__(self, workers: int, threads: int | None = None):
        self.workers = max(1, int(workers))
        self.threads = threads or max(1, (os.cpu_count() or 1) // self.workers)
        self._pool = cf.ProcessPoolExecutor(max_workers=self.workers,
                                            mp_context=multiprocessing.get_context("spawn"))

    def submit(self, fn, *args):
        return self._pool.submit(fn, *args)

    as_completed = staticmethod(cf.as_completed)

    def close(self, cancel: bool = False):
        self._pool.shutdown(wait=not cancel, cancel_futures=cancel)


class _Deferred:
    """A Future-like call that runs when first asked for (InProcess)."""

    def __init__(self, fn, args):
        self._call = (fn, args)
        self._value = self._exc = None

    def _run(self):
        if self._call is not None:
            fn, args = self._call
            self._call = None
            try:
                self._value = fn(*args)
            except Exception as exc:  # noqa: BLE001 - reported per level, as a pool would
                self._exc = exc

    def result(self):
        self._run()
        if self._exc is not None:
            raise self._exc
        return self._value

    def exception(self):
        self._run()
        return self._exc


class InProcess:
    """One worker: the calls run one after another in this process (no thread limit), each
    when ``as_completed`` reaches it, so that progress is reported as they finish."""

    workers = 1
    threads = None

    def submit(self, fn, *args):
        return _Deferred(fn, args)

    @staticmethod
    def as_completed(futures):
        for fut in futures:
            fut._run()
            yield fut

    def close(self, cancel: bool = False):
        pass


class DaskCluster:
    """The workers of an existing Dask distributed scheduler at ``address`` (e.g.
    tcp://host:8786), or of a ``distributed.LocalCluster`` object."""

    threads = None               # each worker's TAICHI_FLAP_THREADS is the cluster's business

    def __init__(self, address):
        try:
            from distributed import Client
        except ImportError:
            raise RuntimeError("--scheduler needs Dask distributed: pip install "
                               "'taichi_flap[cluster]'") from None
        self.client = Client(address, timeout="20s")
        self.workers = max(1, len(self.client.scheduler_info().get("workers", {})))

    def submit(self, fn, *args):
        return self.client.submit(fn, *args, pure=False)

    @staticmethod
    def as_completed(futures):
        from distributed import as_completed

        return as_completed(futures)

    def close(self, cancel: bool = False):
        self.client.close()


def _timed(fn, *args):
    """(seconds, fn(*args)): a job and its own run time, measured where it runs (Metered)."""
    t0 = time.perf_counter()
    value = fn(*args)
    return time.perf_counter() - t0, value


class _MeteredFuture:
    """A future of Metered: the job's value, its run time added to the meter once."""

    def __init__(self, meter: "Metered", inner):
        self._meter, self._inner = meter, inner
        self._counted = False

    def result(self):
        seconds, value = self._inner.result()
        with self._meter._lock:          # a study may wait on its futures from threads
            if not self._counted:
                self._counted = True
                self._meter.busy_s += seconds
        return value

    def exception(self):
        return self._inner.exception()


class Metered:
    """An executor's calls, metered: how busy its workers were.

    Wraps any executor of this module (or one like them). Every job runs inside _timed in
    its worker, so that what comes back is its own run time, without the queueing, the
    worker's start-up or the pickling; ``report()`` then gives the jobs' run time over
    workers x the wall time since the meter was made: 1 when every worker ran a job all the
    time, less for the start-up, the idle workers at the end of a batch and the parent's
    own work between batches (a search's step, a solve)."""

    def __init__(self, executor):
        self.inner = executor
        self.workers = getattr(executor, "workers", None)
        self.threads = getattr(executor, "threads", None)
        self.busy_s = 0.0
        self.jobs = 0
        self._lock = threading.Lock()
        self._t0 = time.perf_counter()

    def submit(self, fn, *args):
        with self._lock:
            self.jobs += 1
        return _MeteredFuture(self, self.inner.submit(_timed, fn, *args))

    def as_completed(self, futures):
        futures = list(futures)
        by_inner = {id(f._inner): f for f in futures}
        for inner in self.inner.as_completed([f._inner for f in futures]):
            yield by_inner[id(inner)]

    def close(self, cancel: bool = False):
        self.inner.close(cancel)

    def report(self) -> dict:
        """{"workers", "jobs", "wall_s", "busy"}: busy is None without a known worker count
        (a cluster's is its own) or before any wall time."""
        wall = time.perf_counter() - self._t0
        busy = self.busy_s / (self.workers * wall) if self.workers and wall > 0 else None
        return {"workers": self.workers, "jobs": self.jobs, "wall_s": wall, "busy": busy}


def busy_line(schedule: dict | None) -> str | None:
    """The one line a study ends with: "workers busy 94 % of 2 x 45.8 s" (None: nothing
    ran, or a cluster of unknown size)."""
    if not schedule or schedule.get("busy") is None:
        return None
    return (f"workers busy {100 * schedule['busy']:.0f} % of {schedule['workers']} x "
            f"{schedule['wall_s']:.1f} s")


def executor_for(workers: int | None, scheduler: str | None = None, jobs: int | None = None):
    """The executor a command asked for: a Dask cluster for --scheduler, one process for
    --workers 1, else a process pool of --workers (default: the CPU count, at most jobs)."""
    if scheduler:
        return DaskCluster(scheduler)
    n = workers or default_workers()
    if jobs is not None:
        n = min(n, jobs)
    return InProcess() if n <= 1 else ProcessPool(n)


def default_workers() -> int:
    return os.cpu_count() or 1


def run_levels(levels: Iterable[Level], workers: int | None = None, executor=None,
               on_done: Callable[[Outcome, int, int], None] | None = None,
               schedule: dict | None = None) -> list[Outcome]:
    """Run every level not finished before; return one Outcome per level, in level order.

    workers: processes (default os.cpu_count(), at most one per level to run; 1 runs in this
    process). executor: one to use instead (its ``threads`` attribute, if any, is passed to
    the workers). on_done(outcome, done, total) is called in this process as each level
    finishes, resumed ones first. schedule: a dict that receives how the levels were run,
    Metered.report()'s (nothing when every level was finished before)."""
    levels = list(levels)
    total = len(levels)
    outcomes: dict[int, Outcome] = {}
    todo = []
    for lv in levels:
        s = finished(lv)
        if s is not None:
            outcomes[lv.index] = Outcome(lv, s, s.get("wall_time_s"), None, resumed=True)
            if on_done:
                on_done(outcomes[lv.index], len(outcomes), total)
        else:
            todo.append(lv)
    if todo:
        own = executor is None
        if own:
            executor = executor_for(workers, None, len(todo))
        threads = getattr(executor, "threads", None)
        meter = Metered(executor)
        futures = {}
        try:
            # the finest (slowest) first: the pool's last jobs are then the short ones
            for lv in sorted(todo, key=lambda lv: -lv.index):
                lv.folder.mkdir(parents=True, exist_ok=True)
                try:
                    (lv.folder / LEVEL_FILE).unlink()     # an interrupted run is not done
                except FileNotFoundError:
                    pass
                fut = meter.submit(run_level, lv.scene, str(lv.folder), lv.overrides,
                                   lv.values, threads)
                futures[fut] = lv
            for fut in meter.as_completed(list(futures)):
                lv = futures[fut]
                try:
                    r = fut.result()
                    oc = Outcome(lv, r["summary"], r["wall_s"], r["error"])
                except Exception as exc:  # noqa: BLE001 - one level's failure, not the study's
                    oc = Outcome(lv, None, None, f"{type(exc).__name__}: {exc}")
                outcomes[lv.index] = oc
                if on_done:
                    on_done(oc, len(outcomes), total)
        except BaseException:
            if own:                       # e.g. Ctrl-C: drop what has not started
                executor.close(cancel=True)
            raise
        if own:
            executor.close()
        if schedule is not None:
            schedule.update(meter.report())
    return [outcomes[lv.index] for lv in levels]
