"""The programmatic entry point: ``taichi_flap.run(scene_or_path, overrides, outdir)``.

What ``python -m taichi_flap run`` does, as a function that returns the run instead of an
exit status: load and validate a scene, run it (``simulate.run_wing`` for a wing scene,
``flight.run`` for a butterfly), and, when ``outdir`` is given, write the run's outputs
there exactly as the command line does. The command line and the study runner call it.

Errors: a bad scene raises SceneError (before anything runs); an output folder that cannot
be created or written raises OutputError; a numerical failure does not raise: the run stops,
``Result.error`` names the step, and what was computed is in the result (and written).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from . import scene as scene_mod


class OutputError(OSError):
    """The output folder cannot be created, or the results cannot be written to it."""


@dataclass(frozen=True, eq=False)
class Result:
    """One run: ``summary`` (what summary.json holds), ``columns`` and ``table`` (one row per
    step, what timeseries.csv holds), ``outdir`` (where it was written, or None), ``error``
    (None, or the message of a numerical failure) and the validated ``scene``."""

    summary: dict
    columns: tuple
    table: np.ndarray
    outdir: Path | None
    error: str | None
    scene: Any = None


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


def _recorder(sc, out):
    """The snapshots.Recorder of a scene's output block (None without snapshots or a folder:
    snapshots are files), the folder cleared of an earlier run's snapshots and pictures."""
    opts = sc.output
    if out is None or opts is None or not opts.snapshot_times:
        return None
    from . import pictures, snapshots

    pictures.clear(out)
    if isinstance(sc, scene_mod.WingScene):
        n_rec, model = sc.steps, "wing"
    else:
        n_rec, model = sc.periods * sc.steps_per_period + 1, "butterfly"
    return snapshots.Recorder(out, snapshots.schedule(opts.snapshot_times, sc.dt, n_rec), sc.dt,
                              {"name": sc.name, "model": model}, opts.vtk)


def run(scene_or_path, overrides: dict | None = None, outdir=None, quiet: bool = True, *,
        progress: Callable[[int, int], None] | None = None, arch: str | None = None) -> Result:
    """Run one scene and return its Result.

    scene_or_path: a scene file, a scene mapping, or a scene from ``scene.load``.
    overrides: a nested mapping merged into the scene first (e.g. ``{"wing": {"panels":
    {"spanwise": 32}}}``).
    outdir: when given, summary.json, timeseries.csv, scene.yaml (and for a butterfly its
    figure) are written there, each atomically, as ``python -m taichi_flap run -o`` does,
    with what the scene's ``output:`` block asks for (snapshots, fields, video, ParaView
    files; without outdir it is not made).
    quiet: no notes on stderr (e.g. that no GPU was found).
    progress: called as progress(step, steps) after every step.
    arch: "cpu" or "gpu", instead of the scene's own ``arch``.

    The first run initialises Taichi for the process (taichi_flap/runtime.py) and holds the
    BLAS behind NumPy to one thread from then on, for the caller's own NumPy too.
    """
    sc = load(scene_or_path, overrides)
    out = Path(outdir) if outdir is not None else None
    if out is not None:
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OutputError(f"cannot create the output folder {out}: "
                              f"{exc.strerror or exc}") from None
    from . import runtime

    used = runtime.ensure(arch or sc.arch, quiet=quiet)
    try:
        recorder = _recorder(sc, out)
    except OSError as exc:                      # an old run's pictures that cannot go
        raise OutputError(f"cannot clear the old snapshots and pictures in {out}: "
                          f"{exc.strerror or exc}") from None
    if isinstance(sc, scene_mod.WingScene):
        from . import simulate

        r = simulate.run_wing(sc, progress=progress, recorder=recorder)
        columns = tuple(simulate.COLUMNS)
    else:
        from . import flight

        r = flight.run(sc, progress=progress, recorder=recorder)
        columns = tuple(r.columns)
    # what ran, not only what was asked: a GPU request falls back to the CPU where there is
    # none, and a process keeps the backend of its first run
    r.summary["backend"] = {"requested": arch or sc.arch, "used": used,
                            "cpu_threads": runtime.threads()}
    if recorder is not None:
        recorder.finish()
    if out is not None:
        try:
            from . import output

            output.write_run(out, r.summary, columns, r.table, dict(sc.raw))
            if not isinstance(sc, scene_mod.WingScene) and r.table.shape[0] > 1:
                from . import plots

                plots.write_flight_figures(out, r)
            if recorder is not None and recorder.error is not None:
                raise recorder.error
            if recorder is not None and recorder.taken:
                from . import pictures

                pictures.after_run(out, sc.output)
        except OSError as exc:
            raise OutputError(f"cannot write the results to {out}: "
                              f"{exc.strerror or exc}") from None
    return Result(summary=r.summary, columns=columns, table=r.table, outdir=out,
                  error=r.error, scene=sc)
