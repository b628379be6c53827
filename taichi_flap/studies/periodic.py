"""The butterfly's periodic free flight (section 3): the trajectory search of eq. (6), the
Floquet multipliers of the orbit it finds, and the scene it writes.

Owns the butterfly's side of the search: the scene's ``search`` block (which Fourier
coefficients and initial thorax states are free, their bounds, the weights), the parameters
w <-> scene mapping, one evaluation (a warm-up and one free period, in a worker), the cost of
eq. (6) as a residual vector, the warm-up rounds, and the outputs (periodic.yaml,
summary.json, search.csv, search.png). The least squares and the log are
taichi_flap.studies.trim's; the multipliers taichi_flap.studies.floquet's; the workers
taichi_flap.studies.runner's. Knows nothing of Taichi: the flights run in the workers.

Eq. (6): J = sum_i Q_i (s_f,i - s_s,i)^2 + R (E_f - E_s + sum_j int tau_j dtheta_j), i over
(z, th_t, xd, zd, th_t_d). Units: each state is measured in the butterfly's own scales,
the mean chord c for lengths, the period T for times and the total mass m, so
Q_i = q_i / ref_i^2 with ref = (c, 1 rad, c/T, c/T, 1/T) and R = r / (m c^2 / T^2); q_i = 1
and r = 1e-6 by default. The energy term is the mechanical energy lost over the period,
W_joints - (E_f - E_s) = -W_air (the energy balance of taichi_flap.flight): tau_j is the
torque the joint's actuator applies to the distal link, positive along theta_j, so
tau_j dtheta_j > 0 is work done on the butterfly. (Read literally with that sign, eq. (6)
adds the energy gained to the work done; the paper calls the term the energy loss, and on a
periodic orbit, where E_f = E_s, the two readings agree.) The loss is positive (the air takes
energy), so R * loss is the square of the residual sqrt(R * loss): SciPy's least squares then
minimises J itself, the energy included, its sign intact. A loss <= 0 would give a zero
residual (reported). The default r makes the energy a tie-breaker among nearly periodic
flights: its pull on the periodicity residuals is ~1e-5 of their scales.

x and z are cyclic: with no ground the dynamics does not depend on them, and shifting the
initial thorax (with the wake it has shed) shifts the whole flight. So x and z are not
parameters (z_s is a null direction of J); z's residual z_f - z_s stays in J (no climbing or
sinking), x's does not (the butterfly flies forward).

The wake's memory: an evaluation's warm-up moves the thorax on the scene's warm-up path
(thorax.warmup_path) and releases it at the initial state. The first round warms up as the
scene says (held at the starting velocity, or its own path); each later round warms up on
the path that the previous round's best flight flew (fitted by trajectory.fit_path), so that
the wake at the release is the periodic flight's own. Rounds stop when the path flown
matches the path warmed up on (within the periodicity tolerances) or at search.rounds.
"""
from __future__ import annotations

import copy
import dataclasses
import json
import math
import re
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import floquet, runner, trim

STATES = ("z", "th_t", "xd", "zd", "th_t_d")      # eq. (6)'s i; SI: m, rad, m/s, m/s, rad/s
UNITS = {"z": "m", "th_t": "rad", "xd": "m/s", "zd": "m/s", "th_t_d": "rad/s", "e": "rad",
         "e_d": "rad/s"}
# the found scene repeats its state after a period within these (the acceptance)
TOLERANCE = {"z": 1e-3, "th_t": math.radians(1.0), "xd": 0.02, "zd": 0.02,
             "th_t_d": math.radians(30.0)}
STOP_FRACTION = 0.5       # a round stops once every residual is within this of its tolerance
THORAX_KEYS = {"pitch_deg": "th_t", "xd": "xd", "zd": "zd", "pitch_rate_deg": "th_t_d"}
JOINTS = ("th_a", "beta", "eta", "th")
_COEFF = re.compile(r"^(th_a|beta|eta|th)\.(mean|cos([1-9][0-9]?)|sin([1-9][0-9]?))$")
PATH_HARMONICS = 12
PERIODS_SHIPPED = 10
TRANSLATE = "translate"   # a warm-up in level flight at the initial xd, the pitch held
# round 0 only brings the search near an orbit: the periodic rounds close the rest
HELD_TOLERANCE = 0.02
HELD_LOG = "held_trim.csv"


@dataclass(frozen=True)
class SearchSpec:
    """A scene's search block, checked. joints: ((coefficient, lo, hi), ...) in degrees,
    coefficient "beta.mean", "th_a.cos1", "th.sin2", ...; thorax: ((key, lo, hi), ...) in
    the thorax block's units (pitch_deg, xd, zd, pitch_rate_deg); weights: q_i by state and
    "energy" (r), dimensionless (module docstring); fd_step: a fraction of each parameter's
    range; evaluations: at most, per round; rounds: warm-up rounds at most; held_trim: round
    0, the trim of the mean forces, first (off for a start already near an orbit)."""

    joints: tuple
    thorax: tuple
    weights: dict
    fd_step: float
    evaluations: int
    rounds: int
    held_trim: bool = True

    @property
    def names(self) -> tuple:
        return tuple(k for k, _, _ in self.joints) + tuple(f"thorax.{k}" for k, _, _ in
                                                           self.thorax)

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        b = list(self.joints) + list(self.thorax)
        return np.array([lo for _, lo, _ in b]), np.array([hi for _, _, hi in b])


DEFAULT_WEIGHTS = {"z": 1.0, "th_t": 1.0, "xd": 1.0, "zd": 1.0, "th_t_d": 1.0, "energy": 1e-6}


def parse_search(raw: dict, file: str) -> SearchSpec:
    """The search block of a butterfly scene mapping (SceneError naming the key)."""
    from ..scene import _Reader

    r = _Reader(file)
    if raw.get("model") != "butterfly" or raw.get("mode") != "free":
        r.fail("mode", "a search needs a free-flight butterfly scene (model: butterfly, "
                       "mode: free)")
    s = r.section(raw, "search", {"joints", "thorax", "weights", "fd_step", "evaluations",
                                  "rounds", "held_trim"})
    joints, thorax = [], []
    for block, out in (("joints", joints), ("thorax", thorax)):
        d = s.get(block, {})
        if not isinstance(d, dict):
            r.fail(f"search.{block}", "expected a mapping of parameter: [low, high]")
        for k, v in d.items():
            key = f"search.{block}.{k}"
            if block == "joints" and not (isinstance(k, str) and _COEFF.match(k)):
                r.fail(key, "unknown joint coefficient (expected JOINT.mean, JOINT.cosK or "
                            f"JOINT.sinK, JOINT one of: {', '.join(JOINTS)}, K = 1, 2, ...)")
            if block == "thorax" and k not in THORAX_KEYS:
                why = (" (x and z are cyclic: shifting them shifts the whole flight, a null "
                       "direction of the cost)" if k in ("x", "z") else "")
                r.fail(key, f"unknown initial state (expected one of: "
                            f"{', '.join(THORAX_KEYS)}){why}")
            if not isinstance(v, list) or len(v) != 2:
                r.fail(key, "expected bounds [low, high]")
            lo = r.num({"low": v[0]}, f"{key}.low", lo=-1e5, hi=1e5)
            hi = r.num({"high": v[1]}, f"{key}.high", lo=-1e5, hi=1e5)
            if not lo < hi:
                r.fail(key, f"expected low < high, got [{lo:g}, {hi:g}]")
            if k == "pitch_deg" and not -180.0 <= lo < hi <= 180.0:
                r.fail(key, f"expected bounds within [-180, 180] deg, got [{lo:g}, {hi:g}]")
            out.append((k, lo, hi))
    if not joints and not thorax:
        r.fail("search", "no free parameters (expected search.joints or search.thorax)")
    w = r.section(s, "search.weights", set(DEFAULT_WEIGHTS), required=False)
    weights = {k: r.num(w, f"search.weights.{k}", default=v, lo=0.0, hi=1e12)
               for k, v in DEFAULT_WEIGHTS.items()}
    if not any(weights[k] > 0 for k in STATES):
        r.fail("search.weights", "expected a periodicity weight > 0")
    return SearchSpec(tuple(joints), tuple(thorax), weights,
                      fd_step=r.num(s, "search.fd_step", default=1e-3, lo=1e-8, hi=0.1),
                      evaluations=r.num(s, "search.evaluations", default=120, lo=2, hi=100000,
                                        integer=True),
                      rounds=r.num(s, "search.rounds", default=3, lo=1, hi=20, integer=True),
                      held_trim=r.boolean(s, "search.held_trim", True))


def start_values(raw: dict, spec: SearchSpec, file: str) -> np.ndarray:
    """The starting guess w0 from the scene (degrees, m/s), checked against the bounds."""
    from ..errors import SceneError

    joints = raw.get("kinematics", {}).get("joints", {})
    th = raw.get("thorax", {}) or {}
    w = []
    for k, lo, hi in spec.joints:
        joint, coeff = k.split(".")
        d = joints.get(joint) or {}
        if coeff == "mean":
            v = d.get("mean", 0.0)
        else:
            lst = d.get(coeff[:3]) or []
            i = int(coeff[3:]) - 1
            v = lst[i] if i < len(lst) else 0.0
        w.append((f"search.joints.{k}", float(v), lo, hi))
    for k, lo, hi in spec.thorax:
        w.append((f"search.thorax.{k}", float(th.get(k, 0.0)), lo, hi))
    for key, v, lo, hi in w:
        if not lo <= v <= hi:
            raise SceneError(file, key, f"bounds that hold the scene's starting value {v:g}, "
                                        f"got [{lo:g}, {hi:g}]")
    return np.array([v for _, v, _, _ in w])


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
def _flight(job, hold: bool = False):
    """Fly a job's scene in this worker: (the run, None), or (None, the error's outputs).
    job: (scene, Taichi threads or None), or (None, the message of an invalid scene)."""
    sc, threads = job
    if sc is None:                    # the parameters made an invalid scene (_job)
        return None, {"error": threads}
    runner.set_threads(threads)
    from .. import flight, runtime

    runtime.ensure(sc.arch, quiet=True)
    run = flight.run(sc, hold=hold)
    if run.error is not None or run.table.shape[0] < sc.steps_per_period + 1:
        return None, {"error": run.error or "the flight stopped early"}
    return run, None


def evaluate(job) -> dict:
    """One evaluation (a worker runs it): fly the scene's warm-up and its recorded periods;
    the thorax state at the release ("start.<state>") and one period later ("end.<state>"),
    SI, with the twist e, e_d of a torsion wing, and the energy terms of the period (J):
    W_joints, delta_E, loss = W_joints - delta_E. job: (scene, Taichi threads or None)."""
    run, failed = _flight(job)
    if failed:
        return failed
    from .. import flight, multibody as mb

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
    bal = flight.energy_balance(sc, run.table[:m + 1], run.columns)
    W, dE = bal["work"]["joints"], bal["delta_E"]
    out.update(W_joints=W, delta_E=dE, loss=W - dE)
    return out


def evaluate_held(job) -> dict:
    """The trim of the mean forces (a worker runs it): the thorax held on its warm-up path
    through a recorded period too; the period's mean of the force that holds it, F_x, F_z
    (N) and M (N m, about the thorax's centre of mass), gravity included: zero for a
    flight that needs no holding on average. job: (scene, Taichi threads or None)."""
    run, failed = _flight(job, hold=True)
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
    from .. import flight, runtime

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


# ----------------------------------------------------------------------- the search
def _job(sc_raw, file, threads):
    """(scene, threads) for a worker; (None, the message) when the parameters make an
    invalid scene (an evaluation that fails, not a search that stops)."""
    from .. import scene as scene_mod
    from ..errors import SceneError

    try:
        return scene_mod.parse(sc_raw, file), threads
    except SceneError as exc:
        return None, f"the parameters make an invalid scene: {str(exc)[:200]}"


def _warmup_name(path, k: int) -> str:
    if path is None:
        return "the scene's warm-up path"
    if path == TRANSLATE:
        return "translation, pitch held"
    return f"round {k - 1}'s flight"


def _signature(raw: dict, spec: SearchSpec) -> str:
    """What a search's evaluations depend on besides their parameters: the scene (but the
    search's stopping counts) and the search's bounds, step and weights."""
    s = dict(raw.get("search") or {})
    for k in ("rounds", "evaluations", "held_trim"):
        s.pop(k, None)
    return trim.digest({"scene": {**raw, "search": s}, "bounds": [list(b) for b in spec.bounds],
                        "fd_step": spec.fd_step, "weights": spec.weights})


def _held_trim(raw, spec, w0, file, base, executor, outdir, threads, progress,
               rounds) -> np.ndarray:
    """Round 0: the trim of the mean forces. The thorax is held on the warm-up path (level
    flight at xd, the pitch held) through a recorded period; the parameters (all but zd and
    the pitch rate, which the held thorax does not have) are searched so that the period's mean holding force vanishes: residuals mean F_x
    / (m g), mean F_z / (m g), mean M / (m g c). A flight released from there needs no net
    force over a period, so the periodic search (the later rounds) starts near an orbit,
    where its Gauss-Newton steps hold."""
    # the held thorax flies level at xd with its pitch held: zd and the pitch rate are not
    # its parameters (z returns after a period, so its mean vertical velocity is zero)
    keep = [i for i, n in enumerate(spec.names)
            if n not in ("thorax.zd", "thorax.pitch_rate_deg")]
    lower, upper = spec.bounds
    m = base.model.total_mass
    W = m * max(base.model.g, 1e-12)
    c = base.planform.mean_chord

    def full(sub):
        w = np.array(w0, float)
        w[keep] = sub
        return w

    def job(sub):
        return _job(scene_with(raw, spec, full(sub), TRANSLATE), file, threads)

    def residuals(out):
        return np.array([out["F_x"] / W, out["F_z"] / W, out["M"] / (W * c)])

    names = tuple(spec.names[i] for i in keep)
    prob = trim.Problem(names, lower[keep], upper[keep], w0[keep], job, evaluate_held,
                        residuals, 3, HELD_OUTPUTS, spec.fd_step,
                        lambda out: bool(np.all(np.abs(residuals(out)) < HELD_TOLERANCE)))
    # its own log (its parameters are a subset of the search's)
    srch = trim.Search(prob, executor, trim.Log(outdir / HELD_LOG, names, HELD_OUTPUTS,
                                                _signature(raw, spec)), 0, progress)
    res = srch.run(prob.u(w0[keep]), spec.evaluations)
    out = res.best.outputs
    rounds.append({"round": 0, "J": res.J, "iterations": res.iterations,
                   "evaluations": res.evaluations, "from_log": res.resumed,
                   "status": res.status, "warmup": "held trim of the mean forces",
                   "mean_holding_force": {k: out.get(k) for k in HELD_OUTPUTS},
                   "history": res.history})
    if progress:
        progress(f"round 0 (held trim): mean holding force / weight = "
                 f"{out.get('F_x', math.nan) / W:+.2e}, {out.get('F_z', math.nan) / W:+.2e}, "
                 f"moment / (weight x chord) = {out.get('M', math.nan) / (W * c):+.2e}")
    return full(res.w)


def _path_mismatch(path, t, q) -> dict:
    """max over the flown period of |flown - path| for x, z (m) and pitch (rad)."""
    err = np.zeros(3)
    for k, tk in enumerate(t):
        p, _ = path(tk)
        err = np.maximum(err, np.abs(q[:, k] - p))
    return {"x": float(err[0]), "z": float(err[1]), "th_t": float(err[2])}


def search(scene_path: str, outdir: Path, executor, progress=None) -> dict:
    """The trim command's work: the held trim and the periodic rounds, then periodic.yaml,
    summary.json and search.png in outdir (the command adds the multipliers). Returns the
    summary."""
    from .. import output, scene as scene_mod, trajectory

    t_start = time.perf_counter()
    raw = scene_mod.read_yaml(scene_path)
    base = scene_mod.parse(raw, str(scene_path))        # checks the scene itself
    spec = parse_search(raw, str(scene_path))
    w0 = start_values(raw, spec, str(scene_path))
    lower, upper = spec.bounds
    threads = getattr(executor, "threads", None)
    cost = Cost.of(base, spec.weights)
    log = trim.Log(outdir / trim.LOG, spec.names, OUTPUTS, _signature(raw, spec))
    # round 1: the scene's own warm-up path, else level flight at the initial xd
    path = TRANSLATE if base.warmup_path is None else None
    rounds = []
    w = w0
    if spec.held_trim:
        w = _held_trim(raw, spec, w0, str(scene_path), base, executor, outdir, threads,
                       progress, rounds)
    for k in range(1, spec.rounds + 1):
        def job(wv, path=path):
            return _job(scene_with(raw, spec, wv, path), str(scene_path), threads)

        prob = trim.Problem(spec.names, lower, upper, w0, job, evaluate, cost.residuals,
                            len(STATES) + 1, OUTPUTS, spec.fd_step,
                            lambda out: within(out, STOP_FRACTION))
        srch = trim.Search(prob, executor, log, k, progress, warmup=trim.digest(path))
        res = srch.run(prob.u(w), spec.evaluations)
        w, best = res.w, res
        # fly the best again, whole, for the record and the next round's warm-up path
        folder = outdir / f"round_{k}"
        best_job = job(w)
        cols, table, err = executor.submit(fly, best_job, str(folder)).result()
        if err is not None or table.shape[0] < base.steps_per_period + 1:
            raise RuntimeError(f"round {k}: the best flight failed when flown again: {err}")
        idx = {c: i for i, c in enumerate(cols)}
        m = base.steps_per_period
        tq = table[:m + 1, idx["t"]]
        q = np.stack([table[:m + 1, idx[c]] for c in ("x", "z", "th_t")])
        flown = trajectory.fit_path(tq, q, base.period, PATH_HARMONICS)
        mismatch = _path_mismatch(best_job[0].warmup_path, tq, q)
        rounds.append({"round": k, "J": res.J, "iterations": res.iterations,
                       "evaluations": res.evaluations, "from_log": res.resumed,
                       "status": res.status, "warmup": _warmup_name(path, k),
                       "path_mismatch": mismatch, "history": res.history})
        if progress:
            progress(f"round {k}: J = {res.J:.4e} after {res.iterations} iterations; the "
                     f"path flown is {mismatch['z'] * 1e3:.2f} mm, "
                     f"{math.degrees(mismatch['th_t']):.2f} deg from the warm-up's")
        if path != TRANSLATE and mismatch["z"] <= TOLERANCE["z"] \
                and mismatch["th_t"] <= TOLERANCE["th_t"]:
            break
        if k < spec.rounds:
            path = path_mapping(flown)
    found = scene_with(raw, spec, w, path, periods=PERIODS_SHIPPED, keep=True)
    out = best.best.outputs
    summary = {
        "scene": str(scene_path), "J": best.J, "terms": cost.terms(out),
        "residuals": {s: out[f"end.{s}"] - out[f"start.{s}"] for s in STATES},
        "residual_units": {s: UNITS[s] for s in STATES},
        "tolerances": TOLERANCE, "periodic": within(out),
        "energy": {k: out[k] for k in ("W_joints", "delta_E", "loss")},
        "mean_forward_speed": out["dx"] / base.period,
        "weights": {"Q": cost.Q, "R": cost.R, "dimensionless": spec.weights,
                    "scales": cost.scales}, "energy_clipped": out["loss"] <= 0,
        "parameters": {n: {"start": float(a), "found": float(b), "bounds": [float(lo),
                                                                            float(hi)]}
                       for n, a, b, lo, hi in zip(spec.names, w0, w, lower, upper)},
        "rounds": rounds, "evaluations": sum(r["evaluations"] for r in rounds),
        "evaluations_run": sum(r["evaluations"] - r["from_log"] for r in rounds),
        "workers": getattr(executor, "workers", None),
    }
    text = periodic_yaml(found, summary, scene_path)
    output.atomic_write(outdir / "periodic.yaml", text)
    summary["wall_s"] = round(time.perf_counter() - t_start, 1)
    write_summary(outdir, summary)
    from . import plots

    plots.write_search_figure(outdir / "search.png", rounds, base,
                              scene_mod.parse(found, str(outdir / "periodic.yaml")))
    return summary


def write_summary(outdir: Path, summary: dict) -> None:
    from .. import output

    output.atomic_write(Path(outdir) / "summary.json",
                        output.json_text(summary))


def periodic_yaml(found: dict, summary: dict, scene_path) -> str:
    import yaml

    res = summary["residuals"]
    head = [
        f"# The periodic free flight found by `python -m taichi_flap trim {scene_path}`",
        f"# (eq. (6)): J = {summary['J']:.3e} after {summary['evaluations']} evaluations;",
        "# residuals after one period (end - start): "
        f"dz = {res['z'] * 1e3:.3f} mm, d pitch = {math.degrees(res['th_t']):.3f} deg, "
        f"d xd = {res['xd']:.4f} m/s,",
        f"# d zd = {res['zd']:.4f} m/s, d pitch rate = {math.degrees(res['th_t_d']):.2f} "
        f"deg/s; mean forward speed {summary['mean_forward_speed']:.3f} m/s.",
        "# The warm-up flies thorax.warmup_path, the path of the search's last round, so the",
        "# wake at the release is the periodic flight's own (docs/periodic.md).",
    ]
    return "\n".join(head) + "\n" + yaml.safe_dump(found, sort_keys=False,
                                                   default_flow_style=None, width=96)


# ----------------------------------------------------------------------- Floquet
def map_states(sc) -> tuple:
    """The period map's state: (th_t, xd, zd, th_t_d), and the twist (e, e_d) of a torsion
    wing. z and x are left out: shifting them with the wake is a symmetry (multiplier 1)."""
    return STATES[1:] + (("e", "e_d") if sc.torsion is not None else ())


def perturbed(sc, s) -> object:
    """The scene sc released at the map state s (map_states(sc)), everything else kept: the
    warm-up path (and so the wake at the release), the joints, the feedforward."""
    th = (sc.thorax[0], sc.thorax[1], float(s[0]))
    out = dataclasses.replace(sc, thorax=th, thorax_rates=(float(s[1]), float(s[2]),
                                                           float(s[3])), periods=1)
    if sc.torsion is not None:
        # the warm-up keeps the orbit's twist: only the release jumps to s's
        out = dataclasses.replace(out, torsion=dataclasses.replace(
            sc.torsion, warmup_offset=sc.torsion.held_offset, initial_offset=float(s[4]),
            initial_rate=float(s[5])))
    return out


def state_of(sc) -> np.ndarray:
    s = [sc.thorax[2], *sc.thorax_rates]
    if sc.torsion is not None:
        s += [sc.torsion.initial_offset, sc.torsion.initial_rate]
    return np.array(s, float)


def map_steps(sc, fd: float) -> np.ndarray:
    """Central-difference steps: fd of each state's scale (1 rad, c/T, c/T, 1/T; the twist
    1 rad, 1/T)."""
    c, T = sc.planform.mean_chord, sc.period
    h = [1.0, c / T, c / T, 1.0 / T] + ([1.0, 1.0 / T] if sc.torsion is not None else [])
    return fd * np.array(h)


def multipliers_of(sc, executor, fd: float = 1e-3) -> dict:
    """The Floquet multipliers of the orbit that scene sc flies (it must warm up on its own
    path: thorax.warmup_path), as the summary.json block."""
    if sc.warmup_path is None:
        raise ValueError("the period map needs the orbit's own wake: a scene with "
                         "thorax.warmup_path (what trim writes)")
    threads = getattr(executor, "threads", None)
    sc = dataclasses.replace(sc, periods=1, output=None)
    if sc.torsion is not None and sc.torsion.feedforward == "rigid" and not sc.torsion.ff_table:
        table = executor.submit(feedforward_table, (sc, threads)).result()
        sc = dataclasses.replace(sc, torsion=dataclasses.replace(
            sc.torsion, ff_table=table, ff_source="computed"))
    names = map_states(sc)
    s0 = state_of(sc)
    steps = map_steps(sc, fd)

    def end(out):
        if out.get("error"):
            raise RuntimeError(f"a perturbed flight failed: {out['error']}")
        return np.array([out[f"end.{s}"] for s in names])

    t0 = time.perf_counter()
    M, _ = floquet.central_jacobian(executor, evaluate, lambda s: (perturbed(sc, s), threads),
                                    end, s0, steps)
    modes = floquet.multipliers(M, names, steps / fd)
    return {"states": list(names), "units": [UNITS[s] for s in names],
            "state": s0.tolist(), "steps": steps.tolist(), "fd_step": fd,
            "jacobian": M.tolist(), "modes": modes,
            "dominant": [m for m in modes if m["abs"] > 0.1],
            "z": "multiplier 1: z with the wake is a symmetry (x too)",
            "evaluations": 2 * len(names), "wall_s": round(time.perf_counter() - t0, 1)}


def describe(block: dict) -> list[str]:
    """Printable lines of a multipliers block; the eigenvectors' components in the states'
    scales (map_steps), so that they compare."""
    lines = []
    scale = dict(zip(block["states"], np.array(block["steps"]) / block["fd_step"]))
    for m in block["modes"]:
        re_, im = m["mu"]
        vec = ", ".join(f"{k} {math.hypot(*v) / scale[k]:.2f}" for k, v in m["vector"].items())
        kind = "unstable" if m["unstable"] else "stable"
        lines.append(f"mu = {re_:+.4f}{im:+.4f}j  |mu| = {m['abs']:.4f} ({kind}); "
                     f"|eigenvector|: {vec}")
    return lines
