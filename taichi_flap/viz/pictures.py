"""The pictures of a run made from its snapshots: Fig. 6 flow fields and the video, after a
run (what its scene's ``output:`` block asks for) or on request (the ``field`` and
``render`` commands). Glue between snapshots, field, field_figure and render; knows
nothing of Taichi itself."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from ..files import snapshots
from ..files.output_options import FieldSpec, OutputOptions

FIELDS = "fields"          # a run's folder of Fig. 6 pictures and numbers
VIDEO = "wake.mp4"


def field_picture(run_dir, t: float | None, spec: FieldSpec, png=None, folder=None) -> dict:
    """The field of ``spec`` at the snapshot at t (None: the last) of a run: field_T.npz and
    field_T.csv in ``folder`` (default run_dir/fields), the Fig. 6 PNG at ``png`` (default
    beside them). Returns {"t", "png", "npz", "csv", "arrows"}; ValueError (field.FieldError
    among them) for a request that cannot be met."""
    from . import field, field_figure

    t_snap, path = snapshots.nearest(run_dir, t)
    snap = snapshots.read(path)
    values = field.evaluate(snap, spec)
    folder = Path(folder) if folder is not None else Path(run_dir) / FIELDS
    npz, csv = field.write(folder, values)
    png = Path(png) if png is not None else folder / f"{field.stem(t_snap)}.png"
    n = field_figure.draw(values, snap, png)
    return {"t": t_snap, "png": png, "npz": npz, "csv": csv, "arrows": n}


def video_frames(run_dir, every: float | None) -> list[Path]:
    """The snapshots of a run that make its video: all of them, or those nearest to 0,
    every, 2 every, ... when ``every`` (s) is given."""
    snaps = snapshots.listing(run_dir)
    if every is None or not snaps:
        return [p for _, p in snaps]
    ts = np.array([t for t, _ in snaps])
    want = np.array(snapshots.times_every(every, ts[-1] + 1e-12))
    # the nearest snapshot to each wanted time: the closer of its two neighbours in ts
    k = np.clip(np.searchsorted(ts, want), 1, len(ts) - 1) if len(ts) > 1 else \
        np.zeros(want.size, int)
    if len(ts) > 1:
        k -= (want - ts[k - 1]) <= (ts[k] - want)
    return [snaps[i][1] for i in dict.fromkeys(k.tolist())]


def after_run(outdir, opts: OutputOptions) -> list[str]:
    """The fields at opts.field.times and the video of opts.video in a run's folder. What
    cannot be made is one line on stderr each (even for a quiet run: they are warnings) and
    in the list returned, not an error: a machine without a Vulkan device gets its video from
    the Matplotlib renderer (one line says so), a field that would have too many points is
    skipped, and so are the times after a run that stopped early."""
    outdir = Path(outdir)
    notes = []
    if opts.field is not None:
        taken = [t for t, _ in snapshots.listing(outdir)]
        for t in opts.field.times:
            if t > taken[-1] + 1e-12:
                continue                 # the run stopped before it (its error says why)
            try:
                field_picture(outdir, t, opts.field)
            except ValueError as exc:    # e.g. a default extent with too many points
                notes.append(f"no field at t = {t:.6g} s: {exc}")
    if opts.video is not None:
        from . import render

        frames = video_frames(outdir, opts.video.every)
        try:
            try:
                render.video(frames, outdir / VIDEO, opts.video.fps, opts.video.size)
            except render.Unavailable as exc:
                # the same picture, slower: the main job writes its video on any machine
                notes.append(f"{exc}: the video is drawn with Matplotlib instead (slower)")
                render.video(frames, outdir / VIDEO, opts.video.fps, opts.video.size,
                             backend="matplotlib")
        except (RuntimeError, ValueError) as exc:     # ffmpeg missing or failing, and such
            notes.append(f"no video written: {str(exc)[:200]}")
    for note in notes:                  # warnings: printed even when quiet
        print(f"taichi_flap: {note}", file=sys.stderr)
    return notes

