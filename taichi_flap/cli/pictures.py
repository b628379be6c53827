"""The pictures' commands: ``field RUN_DIR`` (the flow field of a snapshot, like Fig. 6),
``render RUN_DIR`` (3D frames and the MP4 video of the snapshots) and ``compare RUN...`` (runs
overlaid like Fig. 15), each from a finished run's folder.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from .args import (Progress, finite_float, positive_float, positive_int, size, span,
                   suffixed)

FIELD_HELP = """\
The flow field of a run's snapshot, like the paper's Fig. 6: arrows of the induced
velocity (relative to the mainstream, which the title names) at the lattice points of
parallel planes through the depth, one panel a plane (--slice D: the plane at depth D
alone), on one arrow scale with the fastest arrows capped and marked, with the wing and
body outlines at that instant and a key. The run must have snapshots (a scene's
output.snapshots key); the defaults are its scene's output.field, else: plane xz, 7 slices
from the image side of the butterfly to y = 0 (Fig. 6: --y -0.12:0), the in-plane extents
the butterfly's surroundings (its box and 0.75 of its size around it, not the whole wake),
spacing a 60th of them.

Writes the figure and, beside it, field_T.npz (points, velocity (3, slices, n1, n2),
m and m/s) and field_T.csv (slice, x, y, z, vx, vy, vz). Exit status: 0 done; 2 a bad
request (no snapshots, a time without one, a plane with no points) in one line.
"""


RENDER_HELP = """\
A 3D picture of each snapshot of a run (the wings shaded, the wake's panels coloured by
their circulation with a colour bar, thorax and abdomen as ellipsoids, a camera that
follows the body), as an MP4 video and, with --png, PNG frames. Offscreen Taichi GGUI,
which needs a Vulkan device: on a machine without a GPU or display, the software
driver (Debian: mesa-vulkan-drivers and libvulkan1). Without one the command says so
and exits 2; --matplotlib draws the same view with Matplotlib, slower, anywhere.
"""


def _run_options(run_dir):
    """The output options of the scene a run ran (defaults when it cannot be read)."""
    from .. import scene as scene_mod
    from ..core.errors import SceneError
    from ..files.output_options import OutputOptions
    from ..files.run_folder import scene_file

    path = scene_file(run_dir)
    try:
        return scene_mod.parse(scene_mod.read_yaml(path), str(path)).output or OutputOptions()
    except (SceneError, OSError):
        return OutputOptions()


def _check_run(run_dir) -> str | None:
    from ..files import snapshots

    if not Path(run_dir).is_dir():
        return f"{run_dir}: no such run folder"
    try:
        if not snapshots.listing(run_dir):
            return (f"{run_dir}: the run has no snapshots (add output: {{snapshots: "
                    "{every: S}} to its scene and run it again)")
    except ValueError as exc:
        return str(exc)
    return None


def add_field(sub) -> None:
    """The ``field`` command's arguments."""
    from ..files.output_options import PLANES

    f = sub.add_parser("field", help="the flow field of a run's snapshot, like Fig. 6",
                       description=FIELD_HELP,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    f.add_argument("run_dir", metavar="RUN_DIR", help="a run's output folder with snapshots")
    f.add_argument("--time", type=finite_float, metavar="T",
                   help="the snapshot's time, s from the recording's start (default: the last)")
    f.add_argument("--plane", choices=PLANES, help="the arrows' plane (default xz)")
    for axis in "xyz":
        f.add_argument(f"--{axis}", metavar="LO:HI", type=span,
                       help=f"the range of {axis}, m: the depth of the slices when {axis} is "
                            "the plane's normal, else the plane's extent")
    depth = f.add_mutually_exclusive_group()
    depth.add_argument("--slices", type=positive_int, help="planes through the depth (default 7)")
    depth.add_argument("--slice", type=finite_float, metavar="D",
                   help="one plane only, at depth D m along the normal (instead of --slices "
                        "and the depth's range): one panel")
    f.add_argument("--spacing", type=positive_float, metavar="M",
                   help="between the arrows' lattice points, m")
    f.add_argument("-o", "--out", type=suffixed(".png"), metavar="FIG.png",
                   help="the figure (default RUN_DIR/fields/"
                   "field_T.png; the numbers are written beside it)")


def field(args) -> int:
    import dataclasses

    from ..viz import pictures
    from ..files import run_folder
    from ..files.output_options import FieldSpec

    problem = _check_run(args.run_dir)
    if problem:
        print(f"error: {problem}", file=sys.stderr)
        return 2
    spec = _run_options(args.run_dir).field or FieldSpec()
    if args.plane:
        spec = dataclasses.replace(spec, plane=args.plane, depth=None, extent=(None, None))
    a, b, c = ("xyz"[k] for k in spec.axes)
    ranges = {k: getattr(args, k) for k in "xyz"}
    spec = dataclasses.replace(
        spec, depth=ranges[c] or spec.depth,
        extent=(ranges[a] or spec.extent[0], ranges[b] or spec.extent[1]),
        slices=args.slices or spec.slices, spacing=args.spacing or spec.spacing)
    if args.slice is not None:
        spec = dataclasses.replace(spec, depth=(args.slice, args.slice), slices=1)
    folder = Path(args.out).parent if args.out else None
    try:
        done = pictures.field_picture(args.run_dir, args.time, spec, args.out, folder)
        run_folder.adopt(args.run_dir, [done["png"], done["npz"], done["csv"]])
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"error: cannot write the field: {exc.strerror or exc}", file=sys.stderr)
        return 2
    print(f"t = {done['t']:.6g} s: wrote {done['png']} ({done['arrows']} arrows), "
          f"{done['npz']}, {done['csv']}")
    return 0


def add_render(sub) -> None:
    """The ``render`` command's arguments."""
    v = sub.add_parser("render", help="3D picture and MP4 video of a run's snapshots",
                       description=RENDER_HELP,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    v.add_argument("run_dir", metavar="RUN_DIR", help="a run's output folder with snapshots")
    v.add_argument("-o", "--out", type=suffixed(".mp4"), metavar="VIDEO.mp4",
                   help="the video (default RUN_DIR/wake.mp4)")
    v.add_argument("--png", action="store_true", help="also each frame as frames/NNNN.png "
                   "beside the video")
    v.add_argument("--matplotlib", action="store_true",
                   help="draw with Matplotlib instead of GGUI (no Vulkan needed; slower)")
    v.add_argument("--fps", type=positive_int, help="frames per second (default: the scene's "
                   "output.video.fps, else 30)")
    v.add_argument("--size", type=size, metavar="WxH",
                   help="frame size in pixels, even numbers (default: the scene's, else 1280x720)")
    v.add_argument("--quiet", action="store_true", help="no progress bar")


def render(args) -> int:
    from ..viz import pictures, render
    from ..files import run_folder

    problem = _check_run(args.run_dir)
    if problem:
        print(f"error: {problem}", file=sys.stderr)
        return 2
    opts = _run_options(args.run_dir).video
    fps = args.fps or (opts.fps if opts else 30)
    size = args.size or (opts.size if opts else (1280, 720))
    out = Path(args.out) if args.out else Path(args.run_dir) / pictures.VIDEO
    frames = pictures.video_frames(args.run_dir, opts.every if opts else None)
    bar = Progress(args.quiet, unit="frames")
    t0 = time.perf_counter()
    frames_dir = out.parent / "frames" if args.png else None
    try:
        n = render.video(frames, out, fps, size, frames_dir,
                         "matplotlib" if args.matplotlib else "ggui", progress=bar)
        run_folder.adopt(args.run_dir, [out] + ([frames_dir / f"{k:04d}.png" for k in range(n)]
                                                if frames_dir is not None else []))
    except render.Unavailable as exc:
        bar.close()
        print(f"error: {exc}; install Debian's mesa-vulkan-drivers and libvulkan1 (README), or "
              "draw with Matplotlib: add --matplotlib", file=sys.stderr)
        return 2
    except (OSError, ValueError, RuntimeError) as exc:    # RuntimeError: ffmpeg's, Taichi's
        bar.close()
        print(f"error: cannot render {args.run_dir}: "
              f"{str(getattr(exc, 'strerror', None) or exc)[:200]}", file=sys.stderr)
        return 2
    bar.close()
    wall = time.perf_counter() - t0
    if not args.quiet:
        print(f"wrote {out}: {n} frames of {size[0]}x{size[1]} at {fps} frames/s "
              f"({n / wall:.1f} frames/s rendered)")
    return 0


def add_compare(sub) -> None:
    """The ``compare`` command's arguments."""
    k = sub.add_parser("compare", help="overlay butterfly runs like Fig. 15",
                       description="Overlay two or more butterfly runs' output folders the "
                       "way Fig. 15 compares the rigid and the torsion wing: thorax x-z path, "
                       "pitch, pitch acceleration and the feathering angle beside theta_d.")
    k.add_argument("runs", nargs="+", metavar="RUN_DIR", help="output folders of runs")
    k.add_argument("-o", "--out", required=True, type=suffixed(".png"), metavar="FIG.png",
                   help="the figure to write")


def compare(args) -> int:
    from ..core import output
    from ..viz import plots

    if len(args.runs) < 2:
        print("error: compare: expected at least two run folders", file=sys.stderr)
        return 2
    runs = []
    for folder in args.runs:
        try:
            summary, cols, table = output.read_run(folder)
        except (OSError, ValueError) as exc:
            print(f"error: {folder}: not a run's output folder ({str(exc)[:160]})",
                  file=sys.stderr)
            return 2
        need = {"t", "x", "z", "th_t", "th_t_d", "th"}
        if summary.get("model") != "butterfly" or not need <= set(cols) or len(table) < 2:
            print(f"error: {folder}: expected a butterfly run of two steps or more (its "
                  f"timeseries has {', '.join(sorted(need))})", file=sys.stderr)
            return 2
        label = summary.get("name", folder)
        if "torsion" in summary:
            label += " (torsion)"
        runs.append((label, cols, table))
    try:
        plots.write_comparison(Path(args.out), runs)
    except OSError as exc:
        print(f"error: cannot write {args.out}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    print(f"wrote {args.out}")
    return 0
