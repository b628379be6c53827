"""Command line: ``python -m taichi_flap run SCENE.yaml [-o OUTDIR] [--overwrite | --resume
OUTDIR] [--checkpoint-every S] [--quiet] [--arch gpu]``, ``converge SCENE.yaml --vary
KEY=V1,V2,V3 [...]``, ``trim``, ``floquet``, ``compare RUN... -o FIG.png``, ``field RUN_DIR
[--time T] [...]`` (Fig. 6) and ``render RUN_DIR [-o VIDEO.mp4] [--png]``.

Exit status: 0 done; 2 bad input (one line naming the file, the key and what was expected)
or an output folder that cannot be used; 1 a numerical failure (one line naming the step;
what was computed is still written); 130 or 143 a run stopped by SIGINT or SIGTERM (one
line; what was computed is written, with a checkpoint to resume from).

One module per group of verbs, each with an ``add`` of its arguments and one function a verb:
run.py (run), studies.py (converge, trim, floquet), pictures.py (field, render, compare);
args.py holds the argument types, the progress bar and the signals. The top of the house:
imports anything below it, and nothing imports it but ``__main__``.
"""
from __future__ import annotations

import argparse
import sys

from . import pictures, run, studies
from .args import joined_ranges

# verb -> (adds its arguments, runs it)
VERBS = {"run": (run.add, run.main), "converge": (studies.add_converge, studies.converge),
         "trim": (studies.add_trim, studies.trim),
         "floquet": (studies.add_floquet, studies.floquet),
         "compare": (pictures.add_compare, pictures.compare),
         "field": (pictures.add_field, pictures.field),
         "render": (pictures.add_render, pictures.render)}


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # usage errors exit 2 with one line, as scene errors do
        self.exit(2, f"{self.prog}: {message}\n")


def main(argv=None) -> int:
    from ..core.version import __version__

    p = _Parser(prog="python -m taichi_flap",
                description="Flapping flight by an unsteady vortex-ring panel method: run a "
                            "scene, study its convergence, search a periodic flight, draw its "
                            "flow. Exit status: 0 done, 1 a numerical failure (what was "
                            "computed is written), 2 bad input.")
    p.add_argument("--version", action="version", version=f"taichi_flap {__version__}")
    sub = p.add_subparsers(dest="cmd", required=True)
    for add, _ in VERBS.values():
        add(sub)
    args = p.parse_args(joined_ranges(argv if argv is not None else sys.argv[1:]))
    return VERBS[args.cmd][1](args)
