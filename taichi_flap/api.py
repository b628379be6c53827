"""The programmatic entry point: ``taichi_flap.run(scene_or_path, overrides, outdir)``.

What ``python -m taichi_flap run`` does, as a function that returns the run instead of an
exit status: load and validate a scene, run it (``simulate.run_wing`` for a wing scene,
``flight.run`` for a butterfly), and, when ``outdir`` is given, write the run's outputs
there exactly as the command line does. The command line and the study runner call it.

Errors: a bad scene raises SceneError (before anything runs); an output folder that cannot
be created or written, or that holds another run (without ``overwrite``), raises OutputError
before anything is computed; a numerical failure does not raise: the run stops,
``Result.error`` names the step, and what was computed is in the result (and written).

With an ``outdir`` the results are streamed there as they are computed and checkpointed
(taichi_flap/files/run_folder.py); ``stop`` ends a run at the end of a step with what it has, and
``resume=True`` continues a stopped or killed run from its checkpoint, bitwise as if it had
not stopped (same scene, same backend).
"""
from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

from . import scene as scene_mod
from .engine.config import WingScene
from .files.run_folder import OutputError
from .scene import scene_file


@dataclass(frozen=True, eq=False)
class Result:
    """One run: ``summary`` (what summary.json holds), ``columns`` and ``table`` (one row per
    step, what timeseries.csv holds), ``units`` (column -> unit, SI: angles in rad, "-" for a
    count or a coefficient), ``outdir`` (where it was written, or None), ``error`` (None, or
    the message of a numerical failure), ``interrupted`` (stopped by ``stop`` before its
    end), ``figures`` (the paths of the pictures written) and the validated ``scene``."""

    summary: dict
    columns: tuple
    table: np.ndarray
    outdir: Path | None
    error: str | None
    scene: Any = None
    units: dict = field(default_factory=dict)
    interrupted: bool = False
    figures: tuple = ()


def load(scene_or_path, overrides: dict | None = None):
    """A validated scene from a file path, a scene mapping or an already parsed scene, with
    ``overrides`` (a nested mapping) merged in; SceneError when it is not valid."""
    if isinstance(scene_or_path, (str, Path)):
        return scene_mod.load(scene_or_path, overrides)
    if isinstance(scene_or_path, dict):
        data = scene_mod.merge(scene_or_path, overrides) if overrides else scene_or_path
        return scene_mod.parse(data)
    raw = getattr(scene_or_path, "raw", None)
    if not isinstance(raw, dict):
        raise TypeError("expected a scene file path, a scene mapping or a parsed scene, got "
                        f"{type(scene_or_path).__name__}")
    if overrides:
        return scene_mod.parse(scene_mod.merge(raw, overrides), scene_or_path.file)
    return scene_or_path


def _as_written(sc) -> str | None:
    """The text of the scene's file as the user wrote it (None for a scene from a mapping,
    or a file that is gone or no longer readable)."""
    from .core.errors import SceneError

    if sc.file.startswith("<"):
        return None
    try:
        return scene_file.decode(scene_file.read_bytes(sc.file), sc.file)
    except SceneError:             # gone or changed since it was read: not copied
        return None


def _recorder(sc, out, taken=()):
    """The snapshots.Recorder of a scene's output block (None without snapshots or a folder:
    snapshots are files)."""
    opts = sc.output
    if out is None or opts is None or not opts.snapshot_times:
        return None
    from .files import snapshots

    if isinstance(sc, WingScene):
        n_rec, model = sc.steps, "wing"
    else:
        n_rec, model = sc.periods * sc.steps_per_period + 1, "butterfly"
    return snapshots.Recorder(out, snapshots.schedule(opts.snapshot_times, sc.dt, n_rec), sc.dt,
                              {"name": sc.name, "model": model}, opts.vtk, taken)


def _digest(sc) -> str:
    from .files.run_folder import scene_digest

    return scene_digest(sc.raw)


def _write_failure(out: Path, exc: OSError) -> str:
    """The error of a result that could not be written (a full disk): what is on disk is
    whole (run_folder.Stream.flush) and the last checkpoint is kept, to resume from."""
    from .files import run_folder

    how = (f"; its last checkpoint is kept: free space and resume with --resume {out}"
           if (out / run_folder.CHECKPOINT).is_file() else "")
    return f"cannot write the results to {out}: {exc.strerror or exc}{how}"


def _pictures(out: Path, sc, r, recorder, folder, wing_model: bool,
              interrupted: bool) -> list:
    """The pictures and snapshot files after a run's results are on disk; the paths of the
    pictures. One that cannot be written (a full disk) is a warning on stderr, and the run's
    results stand (docs/outputs.md)."""
    notes = []
    if not wing_model and r.table.shape[0] > 1 and not interrupted:
        from .viz import plots

        try:
            plots.write_flight_figures(out, r)
        except OSError as exc:
            notes.append(f"the flight's figures were not written: {exc.strerror or exc}")
    if recorder is not None and recorder.error is not None:
        notes.append(f"the snapshots stopped after {len(recorder.taken)}: "
                     f"{recorder.error.strerror or recorder.error}")
    if recorder is not None and recorder.taken and not interrupted:
        from .viz import pictures

        try:
            pictures.after_run(out, sc.output)
        except OSError as exc:
            notes.append(f"the fields or the video were not written: {exc.strerror or exc}")
    for note in notes:                  # warnings: printed even when quiet
        print(f"taichi_flap: warning: {note}", file=sys.stderr)
    try:
        return [out / f for f in folder.write_manifest(not interrupted, sc.name)
                if f.endswith((".png", ".mp4"))]
    except OSError as exc:
        print(f"taichi_flap: warning: {out}/manifest.json not updated: {exc.strerror or exc}",
              file=sys.stderr)
        return []


def run(scene_or_path, overrides: dict | None = None, outdir=None, quiet: bool = True, *,
        progress: Callable[[int, int], None] | None = None, arch: str | None = None,
        stop: Callable[[], bool] | None = None, overwrite: bool = False, resume: bool = False,
        checkpoint_every: float | None = None, memory_check: bool = True) -> Result:
    """Run one scene and return its Result.

    scene_or_path: a scene file, a scene mapping, or a scene from ``scene.load``.
    overrides: a nested mapping merged into the scene first (e.g. ``{"wing": {"panels":
    {"spanwise": 32}}}``).
    outdir: when given, the run owns this folder (run_folder.py): summary.json,
    timeseries.csv (streamed), scene.yaml (the file as written) and scene.resolved.yaml,
    manifest.json, for a butterfly its figure, and what the scene's ``output:`` block asks
    for (snapshots, fields, video, ParaView files; without outdir it is not made).
    A folder that holds a previous run is refused unless ``overwrite`` (its files are then
    removed first) or ``resume``.
    quiet: no notes on stderr (e.g. that no GPU was found).
    progress: called as progress(step, steps) after every step.
    arch: "cpu" or "gpu", instead of the scene's own ``arch``.
    stop: called after every step; when it returns True the run ends there, writes what it
    has with a checkpoint and returns with ``interrupted`` set.
    resume: continue the run in ``outdir`` from its checkpoint (the same scene; OutputError
    for another one or a folder without a checkpoint).
    checkpoint_every: seconds between checkpoints (default monitor.CHECKPOINT_SECONDS; 0: only
    when stopped; the first comes earlier, monitor.FIRST_CHECKPOINT_SECONDS). A bad one, or an
    empty outdir, is a ValueError, as the command line refuses them (exit 2).
    memory_check: refuse (SceneError) a scene whose estimated memory (scene/budget.py)
    would not fit this machine, before anything is written; the estimate is in the
    summary (``estimate``) either way, and on stderr unless quiet.

    The first run initialises Taichi for the process (taichi_flap/core/runtime.py) and holds the
    BLAS behind NumPy to one thread from then on, for the caller's own NumPy too.
    """
    from .core.version import __version__
    from .core import monitor as monitor_mod
    from .files import run_folder
    from .scene import budget as budget_mod

    sc = load(scene_or_path, overrides)
    checkpoint_every = monitor_mod.checkpoint_interval(checkpoint_every)
    if outdir is not None and not str(outdir).strip():
        raise ValueError("outdir: expected a folder, got an empty path")
    cost = budget_mod.estimate(sc)
    too_big = budget_mod.check_memory(cost) if memory_check else None
    if too_big:
        from .core.errors import SceneError

        raise SceneError(str(sc.file), "", too_big)
    if not quiet:
        print(f"taichi_flap: {sc.name}: {cost.line()}", file=sys.stderr, flush=True)
    out = Path(outdir) if outdir is not None else None
    if resume and out is None:
        raise ValueError("resume needs the outdir of the run to continue")
    folder = ckpt = as_written = digest = None
    if out is not None:
        as_written = _as_written(sc)   # before the claim: --overwrite may remove that file
        digest = _digest(sc)
        folder = run_folder.claim(out, sc.name, overwrite=overwrite, resume=resume)
        ckpt = folder.checkpoint
        if ckpt is not None and str(ckpt.get("version")) != __version__:
            raise OutputError(f"{out}: its checkpoint was written by taichi_flap "
                              f"{str(ckpt.get('version'))[:20]}, this is {__version__}: "
                              "resume it with that version")
        if ckpt is not None and str(ckpt["scene_sha256"]) != digest:
            raise OutputError(f"{out}: its checkpoint is of another scene than "
                              f"{str(sc.file)[:80]} (resume with the scene and overrides it "
                              "ran with: its scene.resolved.yaml)")
    stream = None
    try:
        from .core import runtime

        requested = arch or sc.arch
        used = runtime.ensure(requested, quiet=quiet)
        if ckpt is not None and str(ckpt["backend"]) != used:
            raise OutputError(f"{out}: its checkpoint was computed on {ckpt['backend']}, this "
                              f"process runs on {used}: resume it on the same backend")
        wing_model = isinstance(sc, WingScene)
        if wing_model:
            from .engine import simulate as loop

            columns = tuple(loop.COLUMNS)
            units = loop.units(sc)
            period_steps = (int(round(sc.motion.period / sc.dt)) if sc.motion.periodic else None)
        else:
            from .butterfly import flight as loop, records

            columns = records.columns(sc)
            units = {c: records.UNITS[c] for c in columns}
            period_steps = sc.steps_per_period
        # what ran, not only what was asked: a GPU request falls back to the CPU where there is
        # none, and a process keeps the backend of its first run
        extra = {"backend": {"requested": requested, "used": used,
                             "cpu_threads": runtime.threads()}, "units": units,
                 "estimate": cost.summary()}
        recorder = _recorder(sc, out, () if ckpt is None else ckpt.get("recorder.taken", ()))
        if folder is not None:
            stream = run_folder.Stream(folder, sc.name, columns, as_written, dict(sc.raw), extra)
            try:
                stream.start(None if ckpt is None else ckpt["loop.table"])
            except OSError as exc:
                raise OutputError(f"cannot write the results to {out}: "
                                  f"{exc.strerror or exc}") from None
        meta = {"scene_sha256": digest, "backend": used, "version": __version__}
        extra_state = lambda: {**meta, **(recorder.state() if recorder is not None else {})}
        watch = None
        if stream is not None or stop is not None:
            watch = monitor_mod.Monitor(
                stream, period_steps, monitor_mod.CHECKPOINT_SECONDS if checkpoint_every is None
                else checkpoint_every, stop, extra_state)
        kw = dict(progress=progress, recorder=recorder, monitor=watch, resume=ckpt)
        try:
            r = loop.run_wing(sc, **kw) if wing_model else loop.run(sc, **kw)
        except OSError as exc:             # a flush or a checkpoint that could not be written
            raise OutputError(_write_failure(out, exc)) from None
        except monitor_mod.CheckpointMismatch as exc:
            raise OutputError(f"{out}: its checkpoint does not fit this scene's run "
                              f"({exc})") from None
        interrupted = bool(r.summary.pop("interrupted", False))
        if recorder is not None:
            recorder.finish()
        figures = []
        if stream is not None:
            try:
                stream.flush(r.table, r.table.shape[0], r.summary, complete=not interrupted,
                             interrupted=interrupted)
            except OSError as exc:
                raise OutputError(_write_failure(out, exc)) from None
            if not interrupted:
                stream.drop_checkpoint()
            figures = _pictures(out, sc, r, recorder, folder, wing_model, interrupted)
        return Result(summary=dict(r.summary, **extra, complete=not interrupted,
                                   interrupted=interrupted),
                      columns=columns, table=r.table, outdir=out, error=r.error, scene=sc,
                      units=units, interrupted=interrupted, figures=tuple(figures))
    except KeyboardInterrupt:
        # stopped at once (a second signal, or one in Taichi's start-up before the loop
        # watches for it): the folder's summary says so, with the rows it holds
        if folder is not None:
            try:
                if stream is not None:
                    stream.mark_interrupted()
                else:
                    run_folder.interrupted_before_start(folder, sc.name)
            except OSError:
                pass
        raise
