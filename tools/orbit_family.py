"""A family of periodic orbits (issue 27, item 5): the shipped orbit and orbits trimmed from
other starting kinematics, each with its Floquet multipliers with rigid wings and with the
paper's passive torsion, in one table: does torsion stabilise, and how often.

    python tools/orbit_family.py [--only NAME,...] [--workers 2] [-o runs/family]

Each member but the first starts from scenes/periodic_flight.yaml with one kinematic
coefficient moved (MEMBERS below: the stroke's amplitude, the abdomen's motion, the
feathering's phase, the lead-lag that tilts the stroke plane and so the forward speed) and is
trimmed by `trim`'s search (studies/periodic.py: rounds of the initial state alone, then the
initial state with the feathering's and the stroke's means, each round warming up on the
previous round's flight), resumable from OUTDIR/<name>/. A member whose search ends periodic
(every residual within its tolerance) is written to scenes/family/<name>.yaml. The
multipliers are the body block's (studies/stability.py) of the orbit as found, rigid, and
with torsion.stiffness 6.0e-4 N m/rad, damping_ratio 0.7 and the rigid feedforward (the
measured values of section 5; undisturbed, the torsion wing flies the rigid orbit).

Writes OUTDIR/family.json and OUTDIR/family.csv (every member run so far: a run replaces the
members it runs again); prints the table.
"""
from __future__ import annotations

import argparse
import copy
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
BASE = ROOT / "scenes" / "periodic_flight.yaml"
FAMILY = ROOT / "scenes" / "family"
TORSION = {"torsion": {"stiffness": 6.0e-4, "damping_ratio": 0.7, "feedforward": "rigid"}}
# name: (what moves, joint, coefficient, index (None: the mean), new value in deg)
MEMBERS = {
    "stroke_70": ("stroke amplitude beta.cos1 75.1 -> 70 deg", "beta", "cos", 0, 70.0),
    "abdomen_up": ("abdomen mean th_a.mean -26.9 -> -20 deg", "th_a", "mean", None, -20.0),
    "abdomen_down": ("abdomen mean th_a.mean -26.9 -> -32 deg", "th_a", "mean", None, -32.0),
    "abdomen_45": ("abdomen amplitude th_a.cos1 -60 -> -45 deg", "th_a", "cos", 0, -45.0),
    "feather_phase_9": ("feathering phase th.sin1 -11.5 -> -9 deg", "th", "sin", 0, -9.0),
    "feather_phase_10": ("feathering phase th.sin1 -11.5 -> -10.5 deg", "th", "sin", 0,
                         -10.5),
    "leadlag_8": ("stroke-plane tilt eta.cos1 5.0 -> 8 deg (forward speed)", "eta", "cos", 0,
                  8.0),
    "leadlag_3": ("stroke-plane tilt eta.cos1 5.0 -> 3 deg (forward speed)", "eta", "cos", 0,
                  3.0),
}
SEARCH_JOINTS = {"th.mean": [-20.0, 30.0], "beta.mean": [-10.0, 40.0]}


def start_scene(name: str) -> dict:
    """The shipped orbit's scene with member ``name``'s coefficient moved and the search
    freeing the initial state, the feathering's mean and the stroke's mean."""
    from taichi_flap import scene

    raw = copy.deepcopy(scene.read_yaml(BASE))
    _, joint, coeff, i, value = MEMBERS[name]
    raw["name"] = name
    if i is None:
        raw["kinematics"]["joints"][joint][coeff] = value
    else:
        lst = list(raw["kinematics"]["joints"][joint][coeff])
        lst[i] = value
        raw["kinematics"]["joints"][joint][coeff] = lst
    raw["search"]["joints"] = dict(SEARCH_JOINTS)
    # each stage's budget: SciPy counts trial points, evaluations / (n + 1) of them, and a
    # stage whose trust region shrinks spends them fast
    raw["search"]["evaluations"] = 150
    raw["search"]["rounds"] = 4
    raw.pop("output", None)
    return raw


def shipped_text(name: str, found: Path) -> str:
    """The member's scene as shipped: trim's periodic.yaml with a header saying where it
    came from, the paths in it relative to the repository."""
    return ("# A member of the family of orbits of docs/periodic.md (\"A family of orbits\"), "
            "trimmed by\n"
            f"# `python tools/orbit_family.py --only {name}` from scenes/periodic_flight.yaml "
            "with one coefficient moved.\n" + found.read_text().replace(f"{ROOT}/", ""))


def _num(v) -> str:
    return "failed" if v is None else f"{v:.4f}"


def multipliers(path, ex) -> dict:
    from taichi_flap import scene
    from taichi_flap.studies import stability

    out = {}
    for wing, over in (("rigid", None), ("torsion", TORSION)):
        try:
            block = stability.multipliers_of(scene.load(path, over), ex)
        except RuntimeError as exc:           # a perturbed flight failed: say which
            out[wing] = {"abs": [None], "mu": [], "error": str(exc)[:300]}
            continue
        out[wing] = {"abs": [m["abs"] for m in block["modes"]],
                     "mu": [m["mu"] for m in block["modes"]], "wall_s": block["wall_s"]}
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", default="", help="members to run (comma-separated names)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("-o", "--out", default=str(ROOT / "runs" / "family"))
    args = ap.parse_args(argv)
    import yaml

    from taichi_flap.core.output import atomic_write, write_csv
    from taichi_flap.studies import periodic, runner

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    names = [n for n in args.only.split(",") if n] or ["periodic_flight", *MEMBERS]
    ex = runner.executor_for(args.workers)
    # the members run before are kept (a later run replaces those it runs again)
    doc = out / "family.json"
    kept = {r["name"]: r for r in json.loads(doc.read_text())} if doc.exists() else {}
    rows: list = []
    for name in names:
        t0 = time.perf_counter()
        if name == "periodic_flight":
            found, summary = BASE, None
            row = {"name": name, "change": "the shipped orbit", "J": None, "periodic": True}
        else:
            folder = out / name
            folder.mkdir(parents=True, exist_ok=True)
            start = folder / "start.yaml"
            atomic_write(start, yaml.safe_dump(start_scene(name), sort_keys=False,
                                               default_flow_style=None, width=96))
            summary = periodic.search(str(start), folder, ex,
                                      progress=lambda line, n=name: print(f"{n}: {line}",
                                                                           flush=True))
            found = folder / "periodic.yaml"
            row = {"name": name, "change": MEMBERS[name][0], "J": summary["J"],
                   "periodic": summary["periodic"]}
            if summary["periodic"]:
                FAMILY.mkdir(exist_ok=True)
                atomic_write(FAMILY / f"{name}.yaml", shipped_text(name, found))
        mult = multipliers(found, ex)
        from taichi_flap import scene

        sc = scene.load(found)
        row.update({"release_pitch_deg": sc.thorax[2] * 180.0 / 3.141592653589793,
                    "release_xd": sc.thorax_rates[0],
                    "mean_forward_speed": None if summary is None
                    else summary["mean_forward_speed"],
                    "rigid_abs": mult["rigid"]["abs"][0],
                    "torsion_abs": mult["torsion"]["abs"][0],
                    "rigid_modes": mult["rigid"]["abs"], "torsion_modes": mult["torsion"]["abs"],
                    "stabilised": None if None in (mult["torsion"]["abs"][0],
                                                   mult["rigid"]["abs"][0])
                    else mult["torsion"]["abs"][0] < min(1.0, mult["rigid"]["abs"][0]),
                    "errors": {w: m["error"] for w, m in mult.items() if "error" in m},
                    "wall_s": round(time.perf_counter() - t0, 1)})
        kept[name] = row
        order = ["periodic_flight", *MEMBERS]
        rows = sorted(kept.values(), key=lambda r: order.index(r["name"])
                      if r["name"] in order else len(order))
        print(f"{name}: periodic {row['periodic']}, J {row['J']}, rigid |mu| "
              f"{_num(row['rigid_abs'])}, torsion |mu| {_num(row['torsion_abs'])} "
              f"({row['wall_s']:.0f} s) {row['errors'] or ''}", flush=True)
        atomic_write(doc, json.dumps(rows, indent=2) + "\n")
    ex.close()
    write_csv(out / "family.csv", rows,
              [k for k in rows[0] if not k.endswith("_modes") and k != "errors"])
    print("| orbit | change | periodic | rigid abs(mu) | torsion abs(mu) | stabilised |")
    for r in rows:
        print(f"| {r['name']} | {r['change']} | {r['periodic']} | {_num(r['rigid_abs'])} | "
              f"{_num(r['torsion_abs'])} | {r['stabilised']} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
