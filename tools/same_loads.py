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

To record an older version, run this script from the newer checkout with PYTHONPATH naming
the older one (``git worktree add /tmp/old REV``); the scenes are read from --scenes, by
default this checkout's.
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


def record(out: Path, scenes: Path) -> int:
    import taichi_flap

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
    c = sub.add_parser("compare", help="compare two recordings bit for bit")
    c.add_argument("a", type=Path)
    c.add_argument("b", type=Path)
    args = ap.parse_args(argv)
    if args.cmd == "record":
        return record(args.out, args.scenes)
    return compare(args.a, args.b)


if __name__ == "__main__":
    sys.exit(main())
