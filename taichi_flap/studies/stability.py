"""The stability of a periodic flight: the Floquet multipliers of its period map, with the
thorax's pitch and velocities (and a torsion wing's twist) as the map's state, released from
the orbit's own wake (the scene's thorax.warmup_path); the Jacobian by central differences
evaluated in parallel (studies/floquet.py), its eigenvalues and eigenvectors in the states'
own scales. The warm-up does not depend on the state released, so it is flown once, to a
checkpoint at the release, from which every perturbed flight resumes (release_of,
resumed_states; the trim's initial-state stage uses warmup_checkpoint the same way).
"""
from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from ..scene.search_block import STATES
from . import floquet, runner
from .period_map import UNITS, feedforward_table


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


def body_entries(sc) -> tuple:
    """Where the map state sits in the loop's checkpoint (studies/full_state.py's layout):
    (array, index) of th_t, xd, zd, th_t_d, and a torsion wing's twist e and its rate (the
    loop's feathering coordinate is the twist)."""
    from . import full_state

    rows = full_state.BODY + (full_state.TORSION if sc.torsion is not None else ())
    return tuple((arr, i) for arr, i, _ in rows)


def _threads(threads, sc):
    runner.set_threads(threads)
    from ..core import runtime

    runtime.ensure(sc.arch, quiet=True)


def warmup_checkpoint(job) -> dict:
    """A worker: the loop's checkpoint at the release, after the last warm-up step, of the
    scene sc = job[0] (threads = job[1]). The warm-up does not depend on the state released
    (perturbed keeps it), so every perturbed flight can resume from this one."""
    sc, threads = job
    _threads(threads, sc)
    from ..butterfly import flight

    got, calls = {}, [0]

    def monitor(rows, table, partial, state):
        calls[0] += 1                        # the k-th call follows step k - 1
        if calls[0] == sc.warmup_periods * sc.steps_per_period:
            got["state"] = state()
            return True
        return False

    res = flight.run(dataclasses.replace(sc, output=None), monitor=monitor)
    if "state" not in got:
        raise RuntimeError(f"the warm-up stopped before the release: {res.error}")
    return got["state"]


def resumed_flight(sc, template, s, periods: int, monitor=None, threads=None):
    """In a worker: the flight of scene sc released at the map state s (perturbed), resumed
    from the release checkpoint ``template`` (release_of) for ``periods`` recorded periods,
    with flight.run's monitor; the FlightRun."""
    _threads(threads, sc)
    from ..butterfly import flight

    sc = dataclasses.replace(perturbed(sc, s), periods=periods, output=None)
    return flight.run(sc, monitor=monitor, resume=template)


def resumed_states(job) -> list:
    """A worker: the flight released at the map state s (perturbed), resumed from the release
    checkpoint ``template`` and flown ``periods`` periods; the map state at the end of each,
    (periods, k). job = (scene, template, s, periods, threads)."""
    sc, template, s, periods, threads = job
    entries, m, got = body_entries(sc), sc.steps_per_period, []

    def monitor(rows, table, partial, state):
        if rows > 0 and rows % m == 0:       # the loop's state is then at t = rows dt
            st = state()
            got.append([float(st["loop." + arr][i]) for arr, i in entries])
        return len(got) >= periods

    # one more period recorded, so that the monitor is called at the last period's end
    res = resumed_flight(sc, template, s, periods + 1, monitor, threads)
    if len(got) < periods:
        raise RuntimeError(f"a perturbed flight stopped after {len(got)} of {periods} "
                           f"periods: {res.error}")
    return got


def release_of(sc, executor) -> tuple:
    """(the scene, with a torsion wing's rigid feedforward computed once; the checkpoint at
    its release; the map state released, (k,)): what every perturbed flight resumes from."""
    threads = getattr(executor, "threads", None)
    sc = dataclasses.replace(sc, output=None)
    if sc.torsion is not None and sc.torsion.feedforward == "rigid" and not sc.torsion.ff_table:
        table = executor.submit(feedforward_table, (sc, threads)).result()
        sc = dataclasses.replace(sc, torsion=dataclasses.replace(
            sc.torsion, ff_table=table, ff_source="computed"))
    s0 = state_of(sc)
    template = executor.submit(warmup_checkpoint, (perturbed(sc, s0), threads)).result()
    return sc, template, s0


def multipliers_of(sc, executor, fd: float = 1e-3) -> dict:
    """The Floquet multipliers of the orbit that scene sc flies (it must warm up on its own
    path: thorax.warmup_path), as the summary.json block: the body block of the period map
    at the release. The warm-up is flown once (warmup_checkpoint); each of the 2k perturbed
    flights resumes from its end, released at its own state, for one period, so every one
    starts from the orbit's own wake."""
    if sc.warmup_path is None:
        raise ValueError("the period map needs the orbit's own wake: a scene with "
                         "thorax.warmup_path (what trim writes)")
    threads = getattr(executor, "threads", None)
    t0 = time.perf_counter()
    sc, template, s0 = release_of(sc, executor)
    names = map_states(sc)
    steps = map_steps(sc, fd)
    M, _ = floquet.central_jacobian(executor, resumed_states,
                                    lambda s: (sc, template, s, 1, threads),
                                    lambda out: np.array(out[0]), s0, steps)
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
