"""Command line: ``python -m taichi_flap run SCENE.yaml [-o OUTDIR] [--overwrite | --resume
OUTDIR] [--checkpoint-every S] [--quiet] [--arch gpu]``, ``converge SCENE.yaml --vary
KEY=V1,V2,V3 [...]``, ``trim``, ``floquet``, ``compare RUN... -o FIG.png``, ``field RUN_DIR
[--time T] [...]`` (Fig. 6) and ``render RUN_DIR [-o VIDEO.mp4] [--png]``.

Exit status: 0 done; 2 bad input (one line naming the file, the key and what was expected)
or an output folder that cannot be used; 1 a numerical failure (one line naming the step;
what was computed is still written); 130 or 143 a run stopped by SIGINT or SIGTERM (one
line; what was computed is written, with a checkpoint to resume from).
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path


class _Progress:
    """A progress bar on stderr, shown only once a run has taken more than a few seconds."""

    def __init__(self, quiet: bool, delay: float = 2.0):
        self.quiet, self.delay = quiet, delay
        self.t0 = time.perf_counter()
        self.last = 0.0
        self.shown = False

    def __call__(self, done: int, total: int):
        if self.quiet:
            return
        now = time.perf_counter()
        if now - self.t0 < self.delay or (now - self.last < 0.25 and done < total):
            return
        self.last = now
        frac = done / total
        bar = "#" * int(30 * frac)
        eta = (now - self.t0) * (1 - frac) / max(frac, 1e-9)
        sys.stderr.write(f"\r[{bar:<30}] {done}/{total} steps, {eta:5.0f} s left")
        sys.stderr.flush()
        self.shown = True

    def close(self):
        if self.shown:
            sys.stderr.write("\n")


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # usage errors exit 2 with one line, as scene errors do
        self.exit(2, f"{self.prog}: {message}\n")


CONVERGE_HELP = """\
A convergence study: run SCENE at several levels of one refinement, in parallel, and
report how each metric converges.

Each --vary KEY=V1,V2,... names a dotted scene key (wing.panels.spanwise,
time.steps_per_period, wake.shed_per_period, wake.core_radius, ...) and its values, read
as YAML scalars (4 stays an integer). Several --vary flags refine together, level by
level, and must give the same number of values. Every level is loaded before anything
runs: a bad key or value stops the study with one line (exit 2).

The refinement h of a level comes from the first --vary key:
  counts (integers: panels, steps per period, rows shed per period): h = N_finest / N;
  the wake length kept (wake.periods, wake.rows): h = L_finest / L, a truncation whose
    error need not follow a power law of h;
  a step or an interval (time.dt, wake.shed_every): h = value / finest value;
  any other number (e.g. wake.core_radius): h = value / smallest value, a sensitivity
    study: the value is a physical parameter and its limit is not the answer, so the
    spread (max - min) is reported instead of an extrapolated value.
h = 1 at the finest level; levels run from coarsest to finest whatever the order given.

For each metric, from the three finest levels: R = (phi1 - phi2) / (phi2 - phi3) and the
class (monotone 0 < R < 1, oscillatory R < 0, divergent R > 1, or converged to
round-off), the observed order p (Celik et al. 2008, fixed-point iteration for a
non-constant ratio), the Richardson-extrapolated value, Roache's GCI (Fs = 1.25) and the
asymptotic check GCI_23 / (r^p GCI_12), accepted within 10 % of 1. Two levels: the
difference only. A sign change of the differences anywhere in the sequence is flagged
non-monotone.

Metrics (--metric, repeatable) are dotted summary.json paths, a number indexing a list:
final.CL, steady.CL_alpha_per_rad, last_period_mean.CL, mean_L, period_states.1.z.
Defaults: wing final.CL, final.CD (+ steady.CL_alpha_per_rad for steady motion,
CL_amplitude for periodic motion); tethered butterfly mean_L, mean_D, mean_M, peak_L;
free flight period_states.1.th_t, period_states.1.z, period_states.1.xd (the thorax
after the first recorded period). A default metric missing from the summaries is skipped
with a note.

Writes OUTDIR/level_NN_KEY=VALUE/ (each level's run, with level.json),
OUTDIR/convergence.csv, convergence.json and convergence.png. A level already run with
the same overrides and scene, without error, is not run again. Exit status: 0 done;
1 a level failed (the others are still reported); 2 bad input. See docs/converge.md.
"""


TRIM_HELP = """\
The trajectory search of section 3.1: from a free-flight scene as the starting guess, find
the joints' Fourier coefficients and the initial thorax state that the scene's search
block frees so that the flight repeats its state after one period, by minimising eq. (6),

  J = sum_i Q_i (s_f,i - s_s,i)^2 + R (E_f - E_s + sum_j int tau_j dtheta_j),

i over z, pitch, xd, zd, pitch rate (x and z are cyclic; z's residual stays in J). SciPy's
bounded least squares (trust region), its Jacobian by forward differences evaluated in
parallel. A search runs in rounds: each later round warms up on the path the previous
round's best flight flew, so that the wake at the release is the flight's own.

Writes OUTDIR/search.csv (one row per evaluation; the same command resumes from it),
OUTDIR/round_K/ (each round's best flight), periodic.yaml (a runnable scene of the orbit,
10 periods), summary.json (J, its terms, the residuals in SI, the energy, the evaluations,
the Floquet multipliers) and search.png. Exit status: 0 found (periodic within the
tolerances: 1 mm, 1 deg, 0.02 m/s, 0.02 m/s, 30 deg/s); 1 not found (the best is still
written); 2 bad input; 130 interrupted. See docs/periodic.md.

  search:
    joints: {th_a.mean: [-30, 30], th.mean: [-10, 20], beta.cos1: [60, 85]}   # deg
    thorax: {pitch_deg: [-30, 60], xd: [0.3, 3.0], zd: [-1, 1], pitch_rate_deg: [-2000, 2000]}
    weights: {z: 1, th_t: 1, xd: 1, zd: 1, th_t_d: 1, energy: 1.0e-6}         # optional
    fd_step: 1.0e-3        # a fraction of each range;  evaluations: 120;  rounds: 3
"""

FLOQUET_HELP = """\
The Floquet multipliers of a periodic free flight: the period map P from the state at the
release (pitch, xd, zd, pitch rate; with a torsion wing also the twist and its rate) to the
state one period later, its Jacobian by central differences (2 x states flights, in
parallel), and the eigenvalues with their eigenvectors. The scene must warm up on its own
orbit (thorax.warmup_path, as trim writes it): each perturbed flight starts from the same
wake, so the map perturbs the body alone. Exit status: 0 done; 1 a flight failed; 2 bad
input.
"""

FIELD_HELP = """\
The flow field of a run's snapshot, like the paper's Fig. 6: arrows of the induced
velocity (relative to the mainstream) at the lattice points of several parallel planes,
overlaid through the depth, with the wing and body outlines at that instant and a scale
arrow in m/s. The run must have snapshots (a scene's output.snapshots key); the defaults
are its scene's output.field, else: plane xz, 7 slices from the image side of the
lattice to y = 0 (Fig. 6: --y -0.12:0), extents the lattice's box, spacing a 60th of it.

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


def _positive_int(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}")
    return n


def main(argv=None) -> int:
    from . import __version__

    p = _Parser(prog="python -m taichi_flap",
                description="Flapping flight by an unsteady vortex-ring panel method: run a "
                            "scene, study its convergence, search a periodic flight, draw its "
                            "flow. Exit status: 0 done, 1 a numerical failure (what was "
                            "computed is written), 2 bad input.")
    p.add_argument("--version", action="version", version=f"taichi_flap {__version__}")
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run a scene file", description=RUN_HELP,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    r.add_argument("scene", help="scene YAML file")
    r.add_argument("-o", "--out", help="output folder (default runs/<scene name>/)")
    r.add_argument("--overwrite", action="store_true",
                   help="replace the previous run in the output folder (its files alone)")
    r.add_argument("--resume", metavar="OUTDIR",
                   help="continue the stopped or killed run in OUTDIR from its checkpoint")
    r.add_argument("--checkpoint-every", type=_nonnegative_float, metavar="SECONDS",
                   default=None, help="seconds between checkpoints (default 60; 0: only "
                   "when stopped)")
    r.add_argument("--quiet", action="store_true", help="no progress bar, no summary line")
    r.add_argument("--arch", choices=("cpu", "gpu"), help="override the scene's backend")
    c = sub.add_parser("converge", help="a convergence study of a scene",
                       description=CONVERGE_HELP,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    c.add_argument("scene", help="scene YAML file, or a study file (scenes/convergence/)")
    c.add_argument("--vary", action="append", metavar="KEY=V1,V2,...",
                   help="a dotted scene key and its values, one per level (repeatable: "
                        "the keys refine together); a study file gives its own")
    c.add_argument("--metric", action="append", metavar="NAME",
                   help="a dotted summary.json path to study (repeatable; default by model)")
    c.add_argument("--workers", type=_positive_int, metavar="N",
                   help="levels run at once, each in its own process (default: the CPU "
                        "count; 1 runs them in this process)")
    c.add_argument("--scheduler", metavar="ADDRESS",
                   help="run the levels on an existing Dask distributed cluster (e.g. "
                        "tcp://host:8786) instead of local processes")
    c.add_argument("-o", "--out", metavar="OUTDIR",
                   help="output folder (default runs/<scene name>-converge/)")
    c.add_argument("--quiet", action="store_true",
                   help="no progress lines (warnings are still written)")
    t = sub.add_parser("trim", help="search a periodic free flight (section 3, eq. 6)",
                       description=TRIM_HELP,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    t.add_argument("scene", help="a free-flight scene with a search block")
    t.add_argument("-o", "--out", metavar="OUTDIR",
                   help="output folder (default runs/<scene name>-trim/); a folder with a "
                        "search.csv resumes that search")
    t.add_argument("--workers", type=_positive_int, metavar="N",
                   help="evaluations at once, each in its own process (default: the CPU "
                        "count; 1 runs them in this process)")
    t.add_argument("--scheduler", metavar="ADDRESS",
                   help="evaluate on an existing Dask distributed cluster instead")
    t.add_argument("--no-floquet", action="store_true",
                   help="skip the Floquet multipliers of the found orbit")
    t.add_argument("--quiet", action="store_true", help="no progress lines")
    fq = sub.add_parser("floquet", help="Floquet multipliers of a periodic flight",
                        description=FLOQUET_HELP,
                        formatter_class=argparse.RawDescriptionHelpFormatter)
    fq.add_argument("scene", help="a free-flight scene with thorax.warmup_path (trim's "
                                  "periodic.yaml)")
    fq.add_argument("--fd-step", type=_positive_float, default=1e-3, metavar="F",
                    help="central-difference step, a fraction of each state's scale "
                         "(default 1e-3)")
    fq.add_argument("--set", action="append", metavar="KEY=VALUE", default=[],
                    help="override a dotted scene key (repeatable), e.g. "
                         "time.steps_per_period=2000")
    fq.add_argument("--workers", type=_positive_int, metavar="N",
                    help="evaluations at once (default: the CPU count)")
    fq.add_argument("--scheduler", metavar="ADDRESS",
                    help="evaluate on an existing Dask distributed cluster instead")
    fq.add_argument("-o", "--out", metavar="FILE.json",
                    help="write the multipliers there (default: print only)")
    from .output_options import PLANES

    k = sub.add_parser("compare", help="overlay butterfly runs like Fig. 15",
                       description="Overlay two or more butterfly runs' output folders the "
                       "way Fig. 15 compares the rigid and the torsion wing: thorax x-z path, "
                       "pitch, pitch acceleration and the feathering angle beside theta_d.")
    k.add_argument("runs", nargs="+", metavar="RUN_DIR", help="output folders of runs")
    k.add_argument("-o", "--out", required=True, metavar="FIG.png", help="the figure to write")
    f = sub.add_parser("field", help="the flow field of a run's snapshot, like Fig. 6",
                       description=FIELD_HELP,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    f.add_argument("run_dir", metavar="RUN_DIR", help="a run's output folder with snapshots")
    f.add_argument("--time", type=_finite_float, metavar="T",
                   help="the snapshot's time, s from the recording's start (default: the last)")
    f.add_argument("--plane", choices=PLANES, help="the arrows' plane (default xz)")
    for axis in "xyz":
        f.add_argument(f"--{axis}", metavar="LO:HI", type=_span,
                       help=f"the range of {axis}, m: the depth of the slices when {axis} is "
                            "the plane's normal, else the plane's extent")
    f.add_argument("--slices", type=_positive_int, help="planes through the depth (default 7)")
    f.add_argument("--spacing", type=_positive_float, metavar="M",
                   help="between the arrows' lattice points, m")
    f.add_argument("-o", "--out", metavar="FIG.png", help="the figure (default RUN_DIR/fields/"
                   "field_T.png; the numbers are written beside it)")
    v = sub.add_parser("render", help="3D picture and MP4 video of a run's snapshots",
                       description=RENDER_HELP,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    v.add_argument("run_dir", metavar="RUN_DIR", help="a run's output folder with snapshots")
    v.add_argument("-o", "--out", metavar="VIDEO.mp4", help="the video (default RUN_DIR/wake.mp4)")
    v.add_argument("--png", action="store_true", help="also each frame as frames/NNNN.png "
                   "beside the video")
    v.add_argument("--matplotlib", action="store_true",
                   help="draw with Matplotlib instead of GGUI (no Vulkan needed; slower)")
    v.add_argument("--fps", type=_positive_int, help="frames per second (default: the scene's "
                   "output.video.fps, else 30)")
    v.add_argument("--size", type=_size, metavar="WxH",
                   help="frame size in pixels, even numbers (default: the scene's, else 1280x720)")
    v.add_argument("--quiet", action="store_true", help="no progress bar")
    args = p.parse_args(_joined_ranges(argv if argv is not None else sys.argv[1:]))
    if args.cmd == "converge":
        return _converge(args)
    if args.cmd == "trim":
        return _trim(args)
    if args.cmd == "floquet":
        return _floquet(args)
    if args.cmd == "compare":
        return _compare(args)
    if args.cmd == "field":
        return _field(args)
    if args.cmd == "render":
        return _render(args)

    return _run(args)


RUN_HELP = """\
Run a scene: a wing in a tunnel or the butterfly, tethered or free.

The results reach OUTDIR as they are computed: timeseries.csv grows, summary.json says
"complete": false until the end, and the whole state is checkpointed every
--checkpoint-every seconds. Ctrl-C (or SIGTERM) stops at the end of the step: what was
computed is written, with a checkpoint, and the same command with --resume OUTDIR
continues it to the result an uninterrupted run gives. A run owns its folder
(manifest.json lists its files): a folder that holds a previous run is refused unless
--overwrite (which removes that run's files alone), and a folder of other files is
refused. Exit status: 0 done; 1 a numerical failure (what was computed is written); 2 bad
input or an output folder that cannot be used; 130 or 143 interrupted by SIGINT or SIGTERM.
"""


class _Stop:
    """SIGINT and SIGTERM, the first of them, as a request to stop at the end of the step (a
    second one interrupts at once)."""

    def __init__(self):
        self.signum = None

    def __enter__(self):
        import signal

        self._old = {s: signal.signal(s, self._handle) for s in (signal.SIGINT, signal.SIGTERM)}
        return self

    def _handle(self, signum, frame):
        if self.signum is not None:          # the second
            self.signum = signum
            raise KeyboardInterrupt
        self.signum = signum

    @property
    def status(self) -> int:
        """The exit status of a run stopped by the signal: 128 + its number."""
        return 128 + int(self.signum or 2)

    def __call__(self) -> bool:
        return self.signum is not None

    def __exit__(self, *exc):
        import signal

        for s, h in self._old.items():
            signal.signal(s, h)
        return False


def _run(args) -> int:
    from . import scene as scene_mod
    from .errors import SceneError

    try:
        sc = scene_mod.load(args.scene)
    except SceneError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    from . import api

    if args.resume and args.out and Path(args.out) != Path(args.resume):
        print("error: -o and --resume name two folders: give the run's folder once",
              file=sys.stderr)
        return 2
    if args.resume and args.overwrite:
        print("error: --resume continues a run and --overwrite replaces it: give one",
              file=sys.stderr)
        return 2
    outdir = Path(args.resume or args.out or Path("runs") / sc.name)
    bar = _Progress(args.quiet)
    with _Stop() as stop:
        try:
            run = api.run(sc, outdir=outdir, quiet=args.quiet, progress=bar, arch=args.arch,
                          stop=stop, overwrite=args.overwrite, resume=bool(args.resume),
                          checkpoint_every=args.checkpoint_every)
        except api.OutputError as exc:
            bar.close()
            print(f"error: {exc}", file=sys.stderr)
            return 2
        except KeyboardInterrupt:          # a second signal: at once, in whatever it was doing
            bar.close()
            print(f"interrupted: {outdir} keeps what was flushed (see its summary.json)",
                  file=sys.stderr)
            return stop.status
    bar.close()
    if run.interrupted:
        from .run_folder import CHECKPOINT

        rows = run.table.shape[0]
        where = f"after {rows} recorded steps (t = {run.table[-1, 1]:.6g} s)" if rows else \
            "before the first recorded step"
        how = (f"continue with: python -m taichi_flap run {args.scene} --resume {outdir}"
               if (outdir / CHECKPOINT).is_file() else
               "in the rigid feedforward's run, which has no checkpoint: run again with "
               "--overwrite")
        print(f"interrupted {where}: wrote {outdir}/; {how}", file=sys.stderr)
        return stop.status
    if run.error:
        print(f"error: {sc.file}: numerical failure at {run.error}; "
              f"{run.table.shape[0]} steps written to {outdir}", file=sys.stderr)
        return 1
    health = run.summary.get("health") or {}
    if health.get("ok") is False:
        from .health import LIMITS

        past = [f"{LIMITS[k].what} reached {v['largest']:.3g} (soft limit {v['soft_limit']:g}, "
                f"first at step {v['first_past_soft']})" for k, v in health.items()
                if k in LIMITS and v["first_past_soft"] is not None]
        print(f"warning: {sc.file}: the run's health: {'; '.join(past)}; see {outdir}/summary.json "
              "(health) and docs/method.md", file=sys.stderr)
    if not args.quiet:
        s = run.summary
        if "final" in s:
            what = f"final CL = {s['final']['CL']:.4f}, CD = {s['final']['CD']:.4f}"
        elif "mean_L" in s:
            what = (f"mean L = {s['mean_L']:.3e} N, D = {s['mean_D']:.3e} N, "
                    f"M = {s['mean_M']:.3e} N m")
        else:
            what = f"{s.get('seconds_per_period', 0):.2f} s per period"
        print(f"{sc.name}: {s['steps']} steps in {s['wall_time_s']:.1f} s; {what}; wrote {outdir}/")
    return 0


def _joined_ranges(argv) -> list:
    """``--y -0.12:0`` as ``--y=-0.12:0``: argparse takes a value that starts with '-' for an
    option."""
    argv, out, i = list(argv), [], 0
    while i < len(argv):
        if argv[i] in ("--x", "--y", "--z") and i + 1 < len(argv) and argv[i + 1][:1] == "-" \
                and ":" in argv[i + 1]:
            out.append(f"{argv[i]}={argv[i + 1]}")
            i += 2
            continue
        out.append(argv[i])
        i += 1
    return out


def _span(text: str) -> tuple[float, float]:
    try:
        lo, hi = (float(x) for x in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected LO:HI in m, got {text[:40]!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise argparse.ArgumentTypeError(f"expected LO:HI with LO < HI, got {text[:40]!r} (an "
                                         "empty range has no points)")
    return lo, hi


def _finite_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        v = math.nan
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"expected a number, got {text[:40]!r}")
    return v


def _nonnegative_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        v = -1.0
    if not (math.isfinite(v) and v >= 0):
        raise argparse.ArgumentTypeError(f"expected a number >= 0, got {text[:40]!r}")
    return v


def _positive_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        v = 0.0
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"expected a number > 0, got {text[:40]!r}")
    return v


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(x) for x in text.lower().split("x"))
    except ValueError:
        w = h = 0
    if not (16 <= w <= 7680 and 16 <= h <= 7680 and w % 2 == 0 and h % 2 == 0):
        raise argparse.ArgumentTypeError(f"expected WxH in pixels, even numbers from 16 to "
                                         f"7680, got {text[:40]!r}")
    return w, h


def _run_options(run_dir):
    """The output options of the scene a run ran (defaults when it cannot be read)."""
    from . import scene as scene_mod
    from .errors import SceneError
    from .output_options import OutputOptions
    from .run_folder import scene_file

    path = scene_file(run_dir)
    try:
        return scene_mod.parse(scene_mod.read_yaml(path), str(path)).output or OutputOptions()
    except (SceneError, OSError):
        return OutputOptions()


def _check_run(run_dir) -> str | None:
    from . import snapshots

    if not Path(run_dir).is_dir():
        return f"{run_dir}: no such run folder"
    try:
        if not snapshots.listing(run_dir):
            return (f"{run_dir}: the run has no snapshots (add output: {{snapshots: "
                    "{every: S}} to its scene and run it again)")
    except ValueError as exc:
        return str(exc)
    return None


def _field(args) -> int:
    import dataclasses

    from . import pictures, run_folder
    from .output_options import FieldSpec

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


def _render(args) -> int:
    from . import pictures, render, run_folder

    problem = _check_run(args.run_dir)
    if problem:
        print(f"error: {problem}", file=sys.stderr)
        return 2
    opts = _run_options(args.run_dir).video
    fps = args.fps or (opts.fps if opts else 30)
    size = args.size or (opts.size if opts else (1280, 720))
    out = Path(args.out) if args.out else Path(args.run_dir) / pictures.VIDEO
    frames = pictures.video_frames(args.run_dir, opts.every if opts else None)
    bar = _Progress(args.quiet)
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


def _compare(args) -> int:
    from . import output, plots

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


def _trim(args) -> int:
    from . import scene as scene_mod
    from .errors import SceneError
    from .studies import periodic, runner

    try:
        raw = scene_mod.read_yaml(args.scene)
        sc = scene_mod.parse(raw, args.scene)
        spec = periodic.parse_search(raw, args.scene)
        periodic.start_values(raw, spec, args.scene)
    except SceneError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    outdir = Path(args.out) if args.out else Path("runs") / f"{sc.name}-trim"
    try:
        outdir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        print(f"error: cannot create the output folder {outdir}: {exc.strerror or exc}",
              file=sys.stderr)
        return 2
    say = (lambda s: None) if args.quiet else (lambda s: print(s, file=sys.stderr, flush=True))
    try:
        executor = runner.executor_for(args.workers, args.scheduler, len(spec.names))
    except (RuntimeError, OSError, ValueError) as exc:
        print(f"error: {str(exc)[:300]}", file=sys.stderr)
        return 2
    try:
        summary = periodic.search(args.scene, outdir, executor, progress=say)
        if not args.no_floquet:
            found = scene_mod.load(outdir / "periodic.yaml")
            say("the Floquet multipliers of the found orbit ...")
            summary["floquet"] = periodic.multipliers_of(found, executor)
            periodic.write_summary(outdir, summary)
    except KeyboardInterrupt:
        executor.close(cancel=True)
        print(f"interrupted: {outdir / 'search.csv'} keeps the evaluations done; the same "
              "command resumes", file=sys.stderr)
        return 130
    except (ValueError, SceneError) as exc:      # another search's log; a bad found scene
        executor.close(cancel=True)
        print(f"error: {str(exc)[:300]}", file=sys.stderr)
        return 2
    except RuntimeError as exc:        # a flight of the search that failed when flown again
        executor.close(cancel=True)
        print(f"error: {str(exc)[:300]}", file=sys.stderr)
        return 1
    except OSError as exc:
        executor.close(cancel=True)
        print(f"error: cannot write the search to {outdir}: {exc.strerror or exc}",
              file=sys.stderr)
        return 2
    executor.close()
    res = summary["residuals"]
    print(f"{sc.name}: J = {summary['J']:.4e} after {summary['evaluations']} evaluations "
          f"({summary['evaluations_run']} run, {summary['wall_s']:.0f} s); residuals dz = "
          f"{res['z'] * 1e3:.3f} mm, d pitch = {math.degrees(res['th_t']):.3f} deg, d xd = "
          f"{res['xd']:.4f} m/s, d zd = {res['zd']:.4f} m/s, d pitch rate = "
          f"{math.degrees(res['th_t_d']):.2f} deg/s; mean forward speed "
          f"{summary['mean_forward_speed']:.3f} m/s")
    for line in periodic.describe(summary["floquet"]) if "floquet" in summary else []:
        print("  " + line)
    print(f"wrote {outdir}/periodic.yaml, summary.json, search.csv, search.png")
    return 0 if summary["periodic"] else 1


def _floquet(args) -> int:
    from . import scene as scene_mod
    from .errors import SceneError
    from .output import atomic_write, json_text
    from .studies import periodic, runner, study

    try:
        over = {}
        for text in args.set:
            key, sep, value = text.partition("=")
            if not sep or not key:
                raise study.StudyError(f"--set: expected KEY=VALUE, got {text[:60]!r}")
            over = scene_mod.merge(over, study.nested(key, study._scalar(value, key)))
        sc = scene_mod.load(args.scene, over or None)
        if getattr(sc, "mode", None) != "free" or sc.warmup_path is None:
            raise study.StudyError(f"{args.scene}: expected a free flight that warms up on "
                                   "its own orbit (thorax.warmup_path: trim's periodic.yaml)")
    except (SceneError, study.StudyError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    try:
        executor = runner.executor_for(args.workers, args.scheduler, 2 * len(
            periodic.map_states(sc)))
    except (RuntimeError, OSError, ValueError) as exc:
        print(f"error: {str(exc)[:300]}", file=sys.stderr)
        return 2
    try:
        block = periodic.multipliers_of(sc, executor, args.fd_step)
    except KeyboardInterrupt:
        executor.close(cancel=True)
        return 130
    except RuntimeError as exc:
        executor.close(cancel=True)
        print(f"error: {str(exc)[:300]}", file=sys.stderr)
        return 1
    executor.close()
    block["scene"], block["overrides"] = str(args.scene), over
    if args.out:
        try:
            atomic_write(args.out, json_text(block))
        except OSError as exc:
            print(f"error: cannot write {args.out}: {exc.strerror or exc}", file=sys.stderr)
            return 2
    print(f"{sc.name}: the period map's multipliers ({block['evaluations']} flights, "
          f"{block['wall_s']:.0f} s):")
    for line in periodic.describe(block):
        print("  " + line)
    return 0


def _converge(args) -> int:
    from .errors import SceneError
    from .studies import study

    try:
        if study.is_study_file(args.scene):
            if args.vary:
                raise study.StudyError(f"{args.scene} is a study file: it gives its own --vary")
            plan = study.plan_file(args.scene, args.metric, args.out)
        else:
            plan = study.plan(args.scene, args.vary, args.metric, args.out)
    except (SceneError, study.StudyError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    try:
        plan.outdir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        print(f"error: cannot create the output folder {plan.outdir}: {exc.strerror or exc}",
              file=sys.stderr)
        return 2
    try:
        executor = None
        if args.scheduler:
            from .studies import runner

            executor = runner.DaskCluster(args.scheduler)
    except (RuntimeError, OSError, ValueError) as exc:
        print(f"error: cannot reach the scheduler {args.scheduler}: {str(exc)[:200]}",
              file=sys.stderr)
        return 2
    try:
        return study.execute(plan, workers=args.workers, quiet=args.quiet, executor=executor)
    except OSError as exc:
        print(f"error: cannot write the study to {plan.outdir}: {exc.strerror or exc}",
              file=sys.stderr)
        return 2
    finally:
        if executor is not None:
            executor.close()


if __name__ == "__main__":
    sys.exit(main())
