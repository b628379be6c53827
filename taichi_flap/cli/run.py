"""``python -m taichi_flap run SCENE.yaml``: run one scene into its output folder (api.run),
with a progress bar, stopped cleanly by SIGINT or SIGTERM and resumable; exit 0 done, 1 a
numerical failure, 2 bad input, 128 + the signal when stopped.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .args import Progress, Stop, checkpoint_seconds, path_arg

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


def add(sub) -> None:
    """The ``run`` command's arguments."""
    r = sub.add_parser("run", help="run a scene file", description=RUN_HELP,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    r.add_argument("scene", help="scene YAML file")
    r.add_argument("-o", "--out", type=path_arg, help="output folder (default runs/<scene name>/)")
    r.add_argument("--overwrite", action="store_true",
                   help="replace the previous run in the output folder (its files alone)")
    r.add_argument("--resume", type=path_arg, metavar="OUTDIR",
                   help="continue the stopped or killed run in OUTDIR from its checkpoint")
    r.add_argument("--checkpoint-every", type=checkpoint_seconds, metavar="SECONDS",
                   default=None, help="seconds between checkpoints (default 60; 0: only "
                   "when stopped)")
    r.add_argument("--no-memory-check", action="store_true",
                   help="run even when the estimated memory exceeds 80 %% of this machine's")
    r.add_argument("--quiet", action="store_true", help="no progress bar, no summary line")
    r.add_argument("--arch", choices=("cpu", "gpu"), help="override the scene's backend")


def main(args) -> int:
    from .. import scene as scene_mod
    from ..core.errors import SceneError

    try:
        sc = scene_mod.load(args.scene)
    except SceneError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    from .. import api

    if args.resume and args.out and Path(args.out) != Path(args.resume):
        print("error: -o and --resume name two folders: give the run's folder once",
              file=sys.stderr)
        return 2
    if args.resume and args.overwrite:
        print("error: --resume continues a run and --overwrite replaces it: give one",
              file=sys.stderr)
        return 2
    outdir = Path(args.resume or args.out or Path("runs") / sc.name)
    bar = Progress(args.quiet)
    with Stop() as stop:
        try:
            run = api.run(sc, outdir=outdir, quiet=args.quiet, progress=bar, arch=args.arch,
                          stop=stop, overwrite=args.overwrite, resume=bool(args.resume),
                          checkpoint_every=args.checkpoint_every,
                          memory_check=not args.no_memory_check)
        except (api.OutputError, SceneError) as exc:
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
        from ..files.run_folder import CHECKPOINT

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
        from ..core.health import LIMITS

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
        # the bar counts every step taken, a butterfly's warm-up with them; the summary the
        # recorded ones
        warm = (f" ({bar.total} with the warm-up)" if bar.total and bar.total != s["steps"]
                else "")
        print(f"{sc.name}: {s['steps']} recorded steps{warm} in {s['wall_time_s']:.1f} s; "
              f"{what}; wrote {outdir}/")
    return 0
