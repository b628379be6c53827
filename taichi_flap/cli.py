"""Command line: ``python -m taichi_flap run SCENE.yaml [-o OUTDIR] [--quiet] [--arch gpu]``.

Exit status: 0 done; 2 bad input (one line naming the file, the key and what was expected);
1 a numerical failure (one line naming the step; what was computed is still written).
"""
from __future__ import annotations

import argparse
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


def main(argv=None) -> int:
    p = _Parser(prog="python -m taichi_flap", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run a scene file")
    r.add_argument("scene", help="scene YAML file")
    r.add_argument("-o", "--out", help="output folder (default runs/<scene name>/)")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.add_argument("--arch", choices=("cpu", "gpu"), help="override the scene's backend")
    args = p.parse_args(argv)

    from . import scene as scene_mod
    from .errors import SceneError

    try:
        sc = scene_mod.load(args.scene)
    except SceneError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    from . import output, runtime, simulate

    outdir = Path(args.out) if args.out else Path("runs") / sc.name
    try:
        outdir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        print(f"error: cannot create the output folder {outdir}: {exc.strerror or exc}",
              file=sys.stderr)
        return 2
    runtime.ensure(args.arch or sc.arch, quiet=args.quiet)
    bar = _Progress(args.quiet)
    if isinstance(sc, scene_mod.WingScene):
        run = simulate.run_wing(sc, progress=bar)
        columns = simulate.COLUMNS
    else:
        from . import flight
        run = flight.run(sc, progress=bar)
        columns = run.columns
    bar.close()
    try:
        output.write_run(outdir, run.summary, columns, run.table, dict(sc.raw))
        if not isinstance(sc, scene_mod.WingScene) and run.table.shape[0] > 1:
            from . import plots
            plots.write_flight_figures(outdir, run)
    except OSError as exc:
        print(f"error: cannot write the results to {outdir}: {exc.strerror or exc}",
              file=sys.stderr)
        return 2
    if run.error:
        print(f"error: {sc.file}: numerical failure at {run.error}; "
              f"{run.table.shape[0]} steps written to {outdir}", file=sys.stderr)
        return 1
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


if __name__ == "__main__":
    sys.exit(main())
