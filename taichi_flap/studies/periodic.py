"""The butterfly's periodic free flight (section 3): the trajectory search of eq. (6) and the
scene it writes. The period map it searches is studies/period_map.py; the Floquet
multipliers of the orbit it finds, studies/stability.py.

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
W_joints - (E_f - E_s) = -W_air (the energy balance of taichi_flap.butterfly.flight): tau_j is the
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

import dataclasses
import math
import time
from pathlib import Path

import numpy as np

from ..scene.search_block import STATES, SearchSpec, parse_search, start_values
from . import stability, trim
from .period_map import (HELD_OUTPUTS, OUTPUTS, TOLERANCE, TRANSLATE, UNITS, Cost,
                         evaluate, evaluate_held, fly, path_mapping, scene_with, within)

STOP_FRACTION = 0.5       # a round stops once every residual is within this of its tolerance


PATH_HARMONICS = 12


PERIODS_SHIPPED = 10


# round 0 only brings the search near an orbit: the periodic rounds close the rest
HELD_TOLERANCE = 0.02


HELD_LOG = "held_trim.csv"


# ----------------------------------------------------------------------- the search
def _job(sc_raw, file, threads):
    """(scene, threads) for a worker; (None, the message) when the parameters make an
    invalid scene (an evaluation that fails, not a search that stops)."""
    from .. import scene as scene_mod
    from ..core.errors import SceneError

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


STATE_LOG = "state_trim.csv"
# the first stage hands over once an iteration lowers J by less than this: the state alone
# cannot close what the joints must
STATE_STALL = 0.05
# the second ends the round once an iteration lowers J by less than this (a local minimum, or
# the floor of the flights' own precision)
EVERY_STALL = 0.01


def _periodic_round(raw, spec, w, job, cost, log, k, path, executor, outdir, progress):
    """One periodic round in two stages, each a least squares of eq. (6) from the best so
    far: first the initial thorax state alone (the joints fixed: a few Newton steps of
    pitch, xd, zd and the pitch rate, which bring the flight near an orbit of those joints),
    then, unless that already closed every residual within STOP_FRACTION of its tolerance,
    every parameter. A single least squares over all parameters from the held trim stalls
    (docs/periodic.md): its linear model fails before the pitch closes. Returns (the best
    Outcome, with w the whole parameter vector; the stages' records)."""
    lower, upper = spec.bounds
    state = [i for i, n in enumerate(spec.names) if n.startswith("thorax.")]
    stages, res = [], None
    converged = lambda out: within(out, STOP_FRACTION)
    if state and len(state) < len(spec.names):
        fixed = np.array(w, float)

        def full(sub):
            v = fixed.copy()
            v[state] = sub
            return v

        # the joints fixed and the warm-up on a path that the initial state does not move
        # (not TRANSLATE, which follows xd and the pitch, nor a path that starts at the
        # thorax's state), every evaluation warms up alike: the warm-up is flown once and
        # each flight resumes at its release (period_map.flight_of), a third of the cost
        sc0, threads = job(fixed)
        other = fixed.copy()
        other[state] = np.where(fixed[state] == lower[state], upper[state], lower[state])
        sc1, _ = job(other)
        shared = sc0 is not None and sc1 is not None and sc0.warmup_path is not None \
            and sc0.warmup_path == sc1.warmup_path
        release = None
        if shared:
            try:
                release = executor.submit(stability.warmup_checkpoint, (sc0, threads)).result()
            except RuntimeError:
                pass        # a warm-up that fails: each evaluation then fails on its own

        def state_job(sub):
            sc, extra = job(full(sub))
            return (sc, extra) if sc is None or release is None else (sc, extra, release)

        names = tuple(spec.names[i] for i in state)
        prob = trim.Problem(names, lower[state], upper[state], fixed[state],
                            state_job, evaluate, cost.residuals,
                            len(STATES) + 1, OUTPUTS, spec.fd_step, converged, STATE_STALL)
        slog = trim.Log(outdir / STATE_LOG, names, OUTPUTS, _signature(raw, spec))
        shown = None if progress is None else (
            lambda line: progress(line.replace(f"round {k}", f"round {k} (initial state)", 1)))
        # the joints it holds are part of what its evaluations depend on: in their key
        srch = trim.Search(prob, executor, slog, k, shown,
                           warmup=trim.digest([path, fixed.tolist()]))
        res = srch.run(prob.u(fixed[state]), spec.evaluations)
        res = dataclasses.replace(res, w=full(res.w))
        stages.append(_stage("initial state", res))
        if converged(res.best.outputs):
            return res, stages
        w = res.w
    prob = trim.Problem(spec.names, lower, upper, np.asarray(w, float), job, evaluate,
                        cost.residuals, len(STATES) + 1, OUTPUTS, spec.fd_step, converged,
                        EVERY_STALL)
    srch = trim.Search(prob, executor, log, k, progress, warmup=trim.digest(path))
    every = srch.run(prob.u(w), spec.evaluations)
    stages.append(_stage("every parameter", every))
    return (every if res is None or every.J <= res.J else res), stages


def _stage(free: str, res) -> dict:
    return {"free": free, "J": res.J, "iterations": res.iterations,
            "evaluations": res.evaluations, "from_log": res.resumed, "status": res.status,
            "history": res.history}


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
    from ..core import output
    from .. import scene as scene_mod
    from ..engine import trajectory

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

        res, stages = _periodic_round(raw, spec, w, job, cost, log, k, path, executor,
                                      outdir, progress)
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
        rounds.append({"round": k, "J": res.J,
                       "iterations": sum(st["iterations"] for st in stages),
                       "evaluations": sum(st["evaluations"] for st in stages),
                       "from_log": sum(st["from_log"] for st in stages),
                       "status": res.status, "warmup": _warmup_name(path, k),
                       "stages": stages, "path_mismatch": mismatch,
                       "history": [J for st in stages for J in st["history"]]})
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
    from ..core import output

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
