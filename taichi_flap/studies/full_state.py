"""The period map of the whole flight, body and wake, and its dominant multipliers by matrix-free
subspace iteration (issue 27, item 2; the method of Tuckerman & Barkley 2000, "Bifurcation
analysis for timesteppers": the time stepper's period map, differenced along a few
directions at a time, in place of a Jacobian nobody forms).

The state. The flight's state at a fixed phase of its period, the section: just after the
first recorded step of a scene whose warm-up leaves the wake at its capacity, every period a
whole number of shedding, roll-up and far-sum intervals (the scene's own schedule), so that
the same phase a period later is the same point of every schedule. From the loop's
checkpoint (core/monitor.loop_state) at the section, what the next step reads and changes:

- the body: pitch th_t, the velocities xd, zd and the pitch rate (and a torsion wing's twist
  e and its rate; the other joints are prescribed);
- the wake's material lines, relative to the thorax in x and z (the orbit drifts, so
  absolute positions are never a fixed point: the common translation is factored out, and
  the body's position relative to the wake is in the lines' positions);
- the lines' circulations, the wing's previous circulation (the unsteady term), the roll-up's
  last two velocity evaluations (its extrapolation) and the far wake's sums at the wing (their
  extrapolation).

Everything else in the checkpoint (ages, counters, the health, the recorded rows) is the
same at the same phase and is taken from the orbit's own. The vector is in the butterfly's
scales (lengths c, times T: velocities c / T, circulations c^2 / T, angles 1 rad), so that
its components compare and its norm means something.

The map P(s): unpack s into the orbit's checkpoint, resume the flight from it for one period
(api-free: butterfly/flight.run with ``resume``), pack the checkpoint there. Its Jacobian
acts on a direction v as (P(s + h v) - P(s - h v)) / (2 h), two flights; a block of k
directions is 2 k flights, run at once on the study runner's executor. Subspace iteration
with Rayleigh-Ritz gives the dominant multipliers and their vectors; each vector's body
part (the fraction of its norm in the body's states) says whether it is a flight mode or a
mode of the wake's sheet that hardly moves the body. The class is judged on the primary
states (body, lines, circulations): the stored velocities are functions of earlier positions
through the wake's steep gradients (some 150 per second in the orbit's wake), and they would
dominate any vector's norm.

The orbit is not a fixed point of this map (its old wake is not periodic, and a Newton step
on the whole state lands far outside the map's linear range: docs/periodic.md), so powers
of its Jacobian at s_0 are not the flight's response over several periods. tangent_along
carries the body's unit departures along the flight itself instead, J(s_n-1) ... J(s_0) E,
which ``floquet --whole`` reports beside the modes.
"""
from __future__ import annotations

import dataclasses
import time

import numpy as np

from ..butterfly import multibody as mb

# the lattice's arrays of the state (vl.* in a checkpoint), with their scale's kind
WAKE = (("vl.wake_lines", "length"), ("vl.wake_gamma", "circulation"),
        ("vl.u_wake", "speed"), ("vl.u_wake_prev", "speed"),
        ("vl.gamma_prev", "circulation"), ("vl.far_cur", "speed"),
        ("vl.far_prev", "speed"), ("vl.far_next", "speed"))
BODY = (("q", mb.TH_T, "angle"), ("qd", mb.X, "speed"), ("qd", mb.Z, "speed"),
        ("qd", mb.TH_T, "rate"))
TORSION = (("q", mb.TH, "angle"), ("qd", mb.TH, "rate"))
# a mode whose body part holds more of its primary states' norm is a flight mode
BODY_DOMINANT = 0.5
PRIMARY = ("wake_lines", "wake_gamma", "gamma_prev")


@dataclasses.dataclass(frozen=True)
class Layout:
    """Where each part of the state sits in the vector: body entries (array, index, scale)
    first, then the wake's arrays (key, shape, scale, slice of the vector)."""

    body: tuple
    wake: tuple
    size: int

    @property
    def n_body(self) -> int:
        return len(self.body)


def scales(sc) -> dict:
    c, T = sc.planform.mean_chord, sc.period
    return {"length": c, "speed": c / T, "circulation": c * c / T, "angle": 1.0,
            "rate": 1.0 / T}


def layout(sc, state: dict) -> Layout:
    """The layout of the state vector for the checkpoint ``state`` of scene sc (whose wake
    must be at its capacity: ValueError otherwise)."""
    k = scales(sc)
    cap = state["vl.wake_lines"].shape[1]
    if int(state["vl.n_rows"]) != cap:
        raise ValueError(f"the wake holds {int(state['vl.n_rows'])} of its {cap} rows at the "
                         "section: warm up longer")
    body = tuple((arr, i, k[kind]) for arr, i, kind in
                 BODY + (TORSION if sc.torsion is not None else ()))
    wake, at = [], len(body)
    for key, kind in WAKE:
        shape = np.shape(state[key])
        n = int(np.prod(shape))
        wake.append((key, shape, k[kind], slice(at, at + n)))
        at += n
    return Layout(body, tuple(wake), at)


def pack(state: dict, lay: Layout) -> np.ndarray:
    """The state vector (lay.size,) of a checkpoint: scaled, the wake's lines relative to the
    thorax's x and z."""
    q, qd = state["loop.q"], state["loop.qd"]
    v = np.empty(lay.size)
    for j, (arr, i, scale) in enumerate(lay.body):
        v[j] = (q if arr == "q" else qd)[i] / scale
    for key, shape, scale, sl in lay.wake:
        a = np.array(state[key], float)
        if key == "vl.wake_lines":
            a[0] -= q[mb.X]
            a[2] -= q[mb.Z]
        v[sl] = a.ravel() / scale
    return v


def unpack(v, template: dict, lay: Layout) -> dict:
    """The checkpoint of state vector v: ``template`` (a checkpoint at the same phase) with
    the state's entries replaced, the wake placed about the template's thorax position."""
    out = dict(template)
    q, qd = np.array(template["loop.q"], float), np.array(template["loop.qd"], float)
    for j, (arr, i, scale) in enumerate(lay.body):
        (q if arr == "q" else qd)[i] = v[j] * scale
    out["loop.q"], out["loop.qd"] = q, qd
    for key, shape, scale, sl in lay.wake:
        a = (np.asarray(v[sl]) * scale).reshape(shape)
        if key == "vl.wake_lines":
            a = a.copy()
            a[0] += q[mb.X]
            a[2] += q[mb.Z]
        out[key] = a
    return out


def sections(sc, done: tuple, resume: dict | None = None) -> list:
    """The flight's checkpoints after each of its recorded steps ``done`` (increasing; 1: the
    first), flown once from the start or from ``resume``; RuntimeError when the flight stops
    before the last."""
    from ..butterfly import flight

    got = []

    def monitor(rows, table, partial, state):
        if rows == done[len(got)]:
            got.append(state())
        return len(got) == len(done)

    # enough periods for the last; the monitor stops the flight there
    periods = max(sc.periods, done[-1] // sc.steps_per_period + 1)
    res = flight.run(dataclasses.replace(sc, periods=periods), monitor=monitor, resume=resume)
    if len(got) < len(done):
        raise RuntimeError(f"the flight ended before recorded step {done[len(got)]}: "
                           f"{res.error}")
    return got


def section(sc, done: int, resume: dict | None = None) -> dict:
    """The flight's checkpoint after its recorded step ``done`` (1: the first)."""
    return sections(sc, (done,), resume)[0]


def flight_scene(path: str, overrides: dict | None):
    """The orbit's scene for the map: two recorded periods (the map flies the second from the
    section in the first), double precision and the direct sum in every roll-up, no outputs."""
    from .. import scene

    over = scene.merge(overrides or {}, {"wake": {"rollup_precision": "double",
                                                  "method": "direct"}})
    sc = scene.load(path, over)
    return dataclasses.replace(sc, periods=max(sc.periods, 2), output=None)


def orbit_section(path: str, overrides: dict | None = None) -> tuple:
    """(the map's scene, its checkpoint at the section, the state's layout, the state vector
    there (layout.size,)): where the maps, the tangent and their checks start."""
    from ..core import runtime

    sc = flight_scene(path, overrides)
    runtime.ensure(sc.arch, quiet=True)
    template = section(sc, 1)
    lay = layout(sc, template)
    return sc, template, lay, pack(template, lay)


def states_along(job) -> list:
    """A worker's flight from a state vector: job = (scene path, overrides, state vector,
    template checkpoint, layout, threads, periods) -> the state vectors at the section after
    each of the periods, one flight."""
    path, overrides, v, template, lay, threads, periods = job
    from . import runner

    runner.set_threads(threads)
    from ..core import runtime

    sc = flight_scene(path, overrides)
    runtime.ensure(sc.arch, quiet=True)
    first = len(template["loop.table"])
    ends = tuple(first + n * sc.steps_per_period for n in range(1, periods + 1))
    return [pack(x, lay) for x in sections(sc, ends, resume=unpack(v, template, lay))]


def period_map(job) -> np.ndarray:
    """A worker's evaluation of P: job = (scene path, overrides, state vector, template
    checkpoint, layout, threads) -> the state vector one period later."""
    return states_along(tuple(job) + (1,))[0]


def primary(lay: Layout) -> np.ndarray:
    """(lay.size,) bool: the body's entries and the wake's primary arrays (PRIMARY), the
    states that the stored velocities and sums are functions of."""
    mask = np.zeros(lay.size, bool)
    mask[:lay.n_body] = True
    for key, _, _, sl in lay.wake:
        mask[sl] = key[len("vl."):] in PRIMARY
    return mask


def tangent_along(path: str, executor, overrides: dict | None = None, periods: int = 3,
                  h: float = 1e-4, h_first: float = 1e-6) -> dict:
    """The whole flight's linear response to a perturbation of the body, carried along the
    flight itself for ``periods`` periods: W_n = J(s_n-1) ... J(s_0) E, E the body's unit
    directions at the section, s_k = P^k(s_0) the flight's state k periods on and J(s) the
    Jacobian of the period map there (central differences, 2 x body states + 1 flights a
    period, in parallel). The orbit is not a fixed point of the whole map (its old wake is not
    periodic, docs/periodic.md), so J(s_0)^n is not the flight's response over n periods;
    this product is. Each column is differenced with a step in its primary states' norm (the
    stored velocities, a steep function of the lines' positions, would otherwise hold nearly
    all of the norm and leave the lines' part of the step near rounding): h_first in the
    first period, where the departure is the body's alone and the period grows it into a
    wake departure some 1e3 times its size, and h after, where the body's part of a column is
    some 1e-4 of its wake's, so that the rounding a smaller step leaves in the wake would be
    a large part of the body's response (measured: docs/periodic.md).

    Returns, per period n, the body-to-body block Phi_n = E^T W_n (in the body's scales: the
    body's departure after n periods from a unit departure at the section), its eigenvalues,
    their moduli to the power 1/n (the growth a period), and the primary norm of each column;
    ``error`` says which period's flight failed (the periods before it are kept), else None."""
    t0 = time.perf_counter()
    sc, template, lay, s = orbit_section(path, overrides)
    mask = primary(lay)
    threads = getattr(executor, "threads", None)
    W = np.zeros((lay.size, lay.n_body))
    W[:lay.n_body] = np.eye(lay.n_body)
    out, error = [], None
    for n in range(1, periods + 1):
        steps = (h_first if n == 1 else h) / np.linalg.norm(W[mask], axis=0)
        points = [s] + [s + sign * steps[j] * W[:, j] for j in range(lay.n_body)
                        for sign in (1.0, -1.0)]
        futures = {executor.submit(period_map, (path, overrides, v, template, lay, threads)): i
                   for i, v in enumerate(points)}
        got = [None] * len(points)
        try:
            for fut in executor.as_completed(list(futures)):
                got[futures[fut]] = fut.result()
        except RuntimeError as exc:               # a flight failed: keep the periods done
            error = f"period {n}: {exc}"
            break
        W = np.stack([(got[1 + 2 * j] - got[2 + 2 * j]) / (2.0 * steps[j])
                      for j in range(lay.n_body)], axis=1)
        s = got[0]
        phi = W[:lay.n_body]
        lam = np.linalg.eigvals(phi)
        lam = lam[np.argsort(-np.abs(lam), kind="stable")]
        out.append({"period": n, "body_response": phi.tolist(),
                    "eigenvalues": [[float(z.real), float(z.imag)] for z in lam],
                    "growth_per_period": [float(abs(z) ** (1.0 / n)) for z in lam],
                    "primary_norms": np.linalg.norm(W[mask], axis=0).tolist()})
    return {"method": "the body's unit departures carried along the flight by the whole "
                      "state's tangent map (central differences a period at a time)",
            "states": [f"{arr}[{i}]" for arr, i, _ in lay.body], "fd_step": h,
            "fd_step_first": h_first,
            "periods": out, "error": error,
            "flights": (len(out) + (error is not None)) * (2 * lay.n_body + 1),
            "wall_s": round(time.perf_counter() - t0, 1)}


def subspace_iteration(apply, n: int, k: int, iterations: int, tol: float = 1e-3,
                       seed: int = 0, start=None, progress=None):
    """The k dominant eigenvalues of the linear operator ``apply`` (a function of an (n, k)
    block V returning J V) by subspace iteration with Rayleigh-Ritz: (mu (k,), Ritz vectors
    (n, k), residuals ||J x - mu x|| / |mu| (k,), iterations taken). Stops when the leading
    half of the Ritz values moved by less than tol (relative) in one iteration.
    progress(iteration, mu, residuals) is called after every iteration."""
    rng = np.random.default_rng(seed)
    V = np.linalg.qr(rng.standard_normal((n, k)) if start is None else start)[0]
    prev = None
    for it in range(1, iterations + 1):
        W = apply(V)
        mu, Y = np.linalg.eig(V.T @ W)
        order = np.argsort(-np.abs(mu), kind="stable")
        mu, Y = mu[order], Y[:, order]
        X, JX = V @ Y, W @ Y
        res = np.linalg.norm(JX - X * mu, axis=0) / np.maximum(np.abs(mu), 1e-300)
        if progress is not None:
            progress(it, mu, res)
        lead = mu[:max(1, k // 2)]
        if prev is not None and np.all(np.abs(lead - prev) <= tol * np.abs(lead)):
            return mu, X, res, it
        prev = lead
        V = np.linalg.qr(W)[0]
    return mu, X, res, iterations


def multipliers(path: str, executor, overrides: dict | None = None, k: int = 8,
                h: float = 1e-6, iterations: int = 30, tol: float = 1e-3,
                progress=None) -> dict:
    """The whole flight's dominant multipliers at the orbit of the scene file ``path`` (its
    state at the section after the warm-up), as the floquet command's JSON block. h: the
    difference step, in the state's scales (docs/periodic.md: the map is linear from 1e-10
    to 1e-4, rounding's amplified floor below). progress: subspace_iteration's."""
    t0 = time.perf_counter()
    sc, template, lay, s0 = orbit_section(path, overrides)
    threads = getattr(executor, "threads", None)
    job = lambda v: (path, overrides, v, template, lay, threads)
    flights = [0]

    def apply(V):
        vs = [s0 + sign * h * V[:, j] for j in range(V.shape[1]) for sign in (1.0, -1.0)]
        futures = {executor.submit(period_map, job(v)): i for i, v in enumerate(vs)}
        out = [None] * len(vs)
        for fut in executor.as_completed(list(futures)):
            out[futures[fut]] = fut.result()
        flights[0] += len(vs)
        return np.stack([(out[2 * j] - out[2 * j + 1]) / (2.0 * h)
                         for j in range(V.shape[1])], axis=1)

    fixed = period_map(job(s0))
    flights[0] += 1
    mu, X, res, its = subspace_iteration(apply, lay.size, k, iterations, tol,
                                         progress=progress)
    modes = []
    for i in range(len(mu)):
        x = X[:, i]
        total = np.sum(np.abs(x) ** 2)
        body = float(np.sum(np.abs(x[:lay.n_body]) ** 2) / total)
        parts = {key[len("vl."):]: float(np.sum(np.abs(x[sl]) ** 2) / total)
                 for key, _, _, sl in lay.wake}
        # the stored velocities and sums are functions of earlier positions and circulations
        # through the wake's steep gradients, so they dominate any vector's norm: the class is
        # judged on the primary states, the body's, the lines' and their circulations
        primary = body + sum(parts[k] for k in PRIMARY)
        modes.append({"mu": [float(mu[i].real), float(mu[i].imag)], "abs": float(abs(mu[i])),
                      "unstable": bool(abs(mu[i]) > 1.0), "body_part": body,
                      "body_part_primary": body / primary if primary > 0 else 0.0,
                      "kind": "flight" if body / primary > BODY_DOMINANT else "wake",
                      "residual": float(res[i]), "parts": parts})
    flight_modes = [m["abs"] for m in modes if m["kind"] == "flight"]
    miss = fixed - s0
    return {"method": "subspace iteration on the whole state's period map (matrix-free)",
            "state_size": lay.size, "body_states": lay.n_body, "block": k, "fd_step": h,
            "iterations": its, "flights": flights[0], "modes": modes,
            "body_dominant_abs": max(flight_modes) if flight_modes else None,
            "fixed_point_residual": {"body": float(np.linalg.norm(miss[:lay.n_body])),
                                     "wake": float(np.linalg.norm(miss[lay.n_body:]))},
            "wall_s": round(time.perf_counter() - t0, 1)}
