"""Whether a change moved any shipped scene's numbers: record every shipped scene's time
series, then compare two recordings bit for bit.

    python tools/same_loads.py record BEFORE.npz      # on the version before
    python tools/same_loads.py record AFTER.npz       # on the version after
    python tools/same_loads.py compare BEFORE.npz AFTER.npz

``record`` runs every scene of scenes/ and scenes/validation/ through ``taichi_flap.run``
(no output folder), the butterfly scenes shortened to one warm-up and one recorded period
(the warm-up builds the wake; the recorded period is where the loads, the dynamics and the
torsion coupling all act), and stores each table and its columns. ``compare`` says, scene
by scene, whether the tables are equal to the bit (same shape, same bytes) and exits 1 when
one is not. Bitwise equality holds only at the same thread count and backend: set
TAICHI_FLAP_THREADS (e.g. 1) for both recordings. A refactoring that claims to change
nothing runs this (issue 26: all 19 scenes equal, at 1 and at 2 threads).

To record an older version, check it out beside this one (``git worktree add /tmp/old REV``)
and name it with ``record --code /tmp/old``; the scenes are read from --scenes, by default
this checkout's. (PYTHONPATH does not do it: the editable install's import finder runs
before the path and imports this checkout's code, as issue 29 found.)
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
SHORT = {"time": {"periods": 1, "warmup_periods": 1}}


def _use_checkout(root: Path) -> None:
    """Import taichi_flap from the checkout at root, its kernels from root/kernels: the
    editable install's finder, which would import this checkout's, is taken off
    sys.meta_path first."""
    import importlib.util

    sys.meta_path[:] = [f for f in sys.meta_path
                        if "__editable__" not in getattr(f, "__module__", "")]
    sys.path.insert(0, str(root))
    import taichi_flap

    init = root / "kernels" / "__init__.py"
    spec = importlib.util.spec_from_file_location(
        "taichi_flap.kernels", init, submodule_search_locations=[str(init.parent)])
    kernels = importlib.util.module_from_spec(spec)
    sys.modules["taichi_flap.kernels"] = kernels
    spec.loader.exec_module(kernels)
    taichi_flap.kernels = kernels


def record(out: Path, scenes: Path, code: Path | None = None) -> int:
    if code is not None:
        _use_checkout(code.resolve())
    import taichi_flap
    from taichi_flap.engine import lattice

    print(f"taichi_flap from {Path(taichi_flap.__file__).parent}, its engine from "
          f"{Path(lattice.__file__).parent}", flush=True)

    tables = {}
    for path in sorted(scenes.glob("*.yaml")) + sorted((scenes / "validation").glob("*.yaml")):
        name = str(path.relative_to(scenes))
        raw = yaml.safe_load(path.read_text())
        t0 = time.perf_counter()
        res = taichi_flap.run(str(path), SHORT if raw.get("model") == "butterfly" else None)
        tables[name] = res.table
        tables[name + ":columns"] = np.array(res.columns)
        print(f"{name}: {res.table.shape[0]} rows in {time.perf_counter() - t0:.1f} s"
              + (f" (stopped: {res.error})" if res.error else ""), flush=True)
    np.savez(out, **tables)
    return 0


def compare(a_path: Path, b_path: Path) -> int:
    a, b = np.load(a_path), np.load(b_path)
    names = sorted(k for k in set(a.files) | set(b.files) if not k.endswith(":columns"))
    differ = 0
    for k in names:
        if k not in a.files or k not in b.files:
            verdict = f"only in {a_path if k in a.files else b_path}"
        elif list(a[k + ":columns"]) != list(b[k + ":columns"]):
            verdict = "other columns"
        elif a[k].shape != b[k].shape:
            verdict = f"other shape {a[k].shape} / {b[k].shape}"
        elif a[k].tobytes() != b[k].tobytes():
            with np.errstate(invalid="ignore"):
                d = np.nanmax(np.abs(a[k] - b[k]) / np.maximum(np.abs(a[k]).max(axis=0), 1e-300))
            verdict = f"differ: largest change {d:.3g} of a column's largest value"
        else:
            verdict = "bitwise equal"
        differ += verdict != "bitwise equal"
        print(f"{k}: {verdict}")
    print(f"{len(names) - differ} of {len(names)} scenes bitwise equal")
    return 1 if differ else 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("record", help="run the shipped scenes and store their tables")
    r.add_argument("out", type=Path)
    r.add_argument("--scenes", type=Path, default=ROOT / "scenes",
                   help="the scenes folder (default: this checkout's)")
    r.add_argument("--code", type=Path, metavar="CHECKOUT",
                   help="record with another checkout's code (default: the installed one)")
    c = sub.add_parser("compare", help="compare two recordings bit for bit")
    c.add_argument("a", type=Path)
    c.add_argument("b", type=Path)
    args = ap.parse_args(argv)
    if args.cmd == "record":
        return record(args.out, args.scenes, args.code)
    return compare(args.a, args.b)


if __name__ == "__main__":
    sys.exit(main())
