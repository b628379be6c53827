"""One period of the butterfly's free flight as a function of the search's parameters (the
period map of section 3): the scene a parameter vector w makes (scene_with), one evaluation in
a worker (a warm-up and one free period: the states at the release and a period later, the
joints' work and the energy), the held flight's mean forces of round 0, and the cost of eq. (6)
as a residual vector (Cost). studies/periodic.py's docstring says what eq. (6) weighs and why.
Knows nothing of Taichi: the flights run in the workers (studies/runner.py).
"""
from __future__ import annotations

import copy
import json
import math
from dataclasses import dataclass

import numpy as np

from ..scene.search_block import STATES, SearchSpec
from . import runner

UNITS = {"z": "m", "th_t": "rad", "xd": "m/s", "zd": "m/s", "th_t_d": "rad/s", "e": "rad",
         "e_d": "rad/s"}


# the found scene repeats its state after a period within these (the acceptance)
TOLERANCE = {"z": 1e-3, "th_t": math.radians(1.0), "xd": 0.02, "zd": 0.02,
             "th_t_d": math.radians(30.0)}


TRANSLATE = "translate"   # a warm-up in level flight at the initial xd, the pitch held


def scene_with(raw: dict, spec: SearchSpec, w, path, periods: int = 1,
               keep: bool = False) -> dict:
    """The scene mapping with the parameters w (the search's units) set, the warm-up path
    (a thorax.warmup_path mapping, TRANSLATE, or None: the scene's own) and the recorded
    periods; keep: with the scene's output and search blocks (the found scene), else
    without (an evaluation)."""
    out = copy.deepcopy(raw)
    if not keep:
        out.pop("output", None)
        out.pop("search", None)
    joints = out.setdefault("kinematics", {}).setdefault("joints", {})
    for (k, _, _), v in zip(spec.joints, w[:len(spec.joints)]):
        joint, coeff = k.split(".")
        d = joints.setdefault(joint, {})
        if coeff == "mean":
            d["mean"] = float(v)
        else:
            lst = list(d.get(coeff[:3]) or [])
            i = int(coeff[3:]) - 1
            lst += [0.0] * (i + 1 - len(lst))
            lst[i] = float(v)
            d[coeff[:3]] = lst
    th = out.setdefault("thorax", {})
    for (k, _, _), v in zip(spec.thorax, w[len(spec.joints):]):
        th[k] = float(v)
    if path == TRANSLATE:
        # level flight at the initial forward speed, the pitch held at its initial value:
        # a periodic flight's mean motion (z returns after a period)
        path = {"x": {"rate": float(th.get("xd", 0.0))}, "z": {"rate": 0.0},
                "pitch_deg": {"rate": 0.0}}
    if path is not None:
        th["warmup_path"] = path
    out.setdefault("time", {})["periods"] = periods
    return out


def path_mapping(p) -> dict:
    """A trajectory.ThoraxPath as the scene's thorax.warmup_path mapping."""
    deg = 180.0 / math.pi
    block = {"start": {"x": p.start[0], "z": p.start[1], "pitch_deg": p.start[2] * deg}}
    for i, (name, scale) in enumerate((("x", 1.0), ("z", 1.0), ("pitch_deg", deg))):
        f = p.series[i]
        block[name] = {"rate": p.rate[i] * scale, "cos": [c * scale for c in f.cos],
                       "sin": [s * scale for s in f.sin]}
    return json.loads(json.dumps(block))          # plain floats


# ----------------------------------------------------------------------- in the workers
def flight_of(job, hold: bool = False):
    """Fly a job's scene in this worker: (the run, None), or (None, the error's outputs).
    job: (scene, Taichi threads or None), or (None, the message of an invalid scene), or
    (scene, threads, the loop's checkpoint at the release of a scene with the same warm-up:
    the flight resumes there, bitwise the flight that warms up itself)."""
    sc, threads, *release = job
    if sc is None:                    # the parameters made an invalid scene (_job)
        return None, {"error": threads}
    runner.set_threads(threads)
    from ..butterfly import flight
    from ..core import runtime

    runtime.ensure(sc.arch, quiet=True)
    run = flight.run(sc, hold=hold, resume=release[0] if release else None)
    if run.error is not None or run.table.shape[0] < sc.steps_per_period + 1:
        return None, {"error": run.error or "the flight stopped early"}
    return run, None


def evaluate(job) -> dict:
    """One evaluation (a worker runs it): fly the scene's warm-up and its recorded periods;
    the thorax state at the release ("start.<state>") and one period later ("end.<state>"),
    SI, with the twist e, e_d of a torsion wing, and the energy terms of the period (J):
    W_joints, delta_E, loss = W_joints - delta_E. job: flight_of's."""
    run, failed = flight_of(job)
    if failed:
        return failed
    from ..butterfly import records, multibody as mb

    sc, m = run.scene, run.scene.steps_per_period
    idx = {c: i for i, c in enumerate(run.columns)}
    t0, t1 = run.table[0], run.table[m]
    out = {"error": None}
    for s in STATES:
        out[f"start.{s}"], out[f"end.{s}"] = float(t0[idx[s]]), float(t1[idx[s]])
    out["dx"] = float(t1[idx["x"]] - t0[idx["x"]])
    if sc.torsion is not None:
        e = run.table[:, idx["th"]] - run.table[:, idx["th_des"]]
        out["start.e"], out["end.e"] = float(e[0]), float(e[m])
        out["start.e_d"] = sc.torsion.initial_rate
        if sc.periods == 1:
            last = run.last
            out["end.e_d"] = float(last["qd"][mb.TH] - last["desired"][1])
        else:
            out["end.e_d"] = math.nan
    bal = records.energy_balance(sc, run.table[:m + 1], run.columns)
    W, dE = bal["work"]["joints"], bal["delta_E"]
    out.update(W_joints=W, delta_E=dE, loss=W - dE)
    return out


def evaluate_held(job) -> dict:
    """The trim of the mean forces (a worker runs it): the thorax held on its warm-up path
    through a recorded period too; the period's mean of the force that holds it, F_x, F_z
    (N) and M (N m, about the thorax's centre of mass), gravity included: zero for a
    flight that needs no holding on average. job: (scene, Taichi threads or None)."""
    run, failed = flight_of(job, hold=True)
    if failed:
        return failed
    idx = {c: i for i, c in enumerate(run.columns)}
    one = run.table[:run.scene.steps_per_period]
    return {"error": None, "F_x": float(one[:, idx["F_hold_x"]].mean()),
            "F_z": float(one[:, idx["F_hold_z"]].mean()),
            "M": float(one[:, idx["M_hold"]].mean())}


HELD_OUTPUTS = ("F_x", "F_z", "M")


OUTPUTS = tuple(f"{a}.{s}" for s in STATES for a in ("start", "end")) + (
    "dx", "W_joints", "delta_E", "loss")


def fly(job, folder: str):
    """Fly a scene and write its run into folder (a worker runs it); (columns, table)."""
    sc, threads = job
    runner.set_threads(threads)
    from .. import api

    res = api.run(sc, outdir=folder, quiet=True, overwrite=True)     # a search's own folder
    return res.columns, res.table, res.error


def feedforward_table(job) -> tuple:
    """The rigid wing's feathering torque over the first recorded period (what a torsion
    scene's rigid feedforward computes), for a torsion scene (a worker runs it)."""
    sc, threads = job
    runner.set_threads(threads)
    from ..butterfly import flight
    from ..core import runtime

    runtime.ensure(sc.arch, quiet=True)
    table, rigid = flight.rigid_feedforward(sc, strong=True)
    if table is None:
        raise RuntimeError(f"the rigid run for the feedforward failed: {rigid.error}")
    return table


# ----------------------------------------------------------------------- the cost
@dataclass(frozen=True)
class Cost:
    """Eq. (6) as residuals: Q_i by state (SI^-2), R (1/J) and the scales they came from."""

    Q: dict
    R: float
    scales: dict

    @classmethod
    def of(cls, sc, weights: dict) -> "Cost":
        c, T = sc.planform.mean_chord, sc.period
        m = sc.model.total_mass
        ref = {"z": c, "th_t": 1.0, "xd": c / T, "zd": c / T, "th_t_d": 1.0 / T}
        E = m * c * c / (T * T)
        return cls({s: weights[s] / ref[s] ** 2 for s in STATES}, weights["energy"] / E,
                   {"length_m": c, "time_s": T, "mass_kg": m, "energy_J": E, **ref})

    def residuals(self, out: dict) -> np.ndarray:
        r = [math.sqrt(self.Q[s]) * (out[f"end.{s}"] - out[f"start.{s}"]) for s in STATES]
        r.append(math.sqrt(self.R * out["loss"]) if out["loss"] > 0 else 0.0)
        return np.array(r)

    def terms(self, out: dict) -> dict:
        """Each term of J: the residuals squared, by name."""
        r = self.residuals(out)
        return dict(zip(STATES + ("energy",), (r * r).tolist()))


def within(out: dict, fraction: float = 1.0) -> bool:
    return all(abs(out[f"end.{s}"] - out[f"start.{s}"]) <= fraction * TOLERANCE[s]
               for s in STATES)
