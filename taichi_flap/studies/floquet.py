"""Floquet multipliers of a periodic orbit: the period map's Jacobian by central
differences, evaluated in parallel, and its eigenvalues and eigenvectors.

The period map P takes a state s (k,) at the start of a period to the state one period
later. On a periodic orbit P(s*) = s* (to the search's residual); a perturbation ds grows as
dP/ds ds per period, so the eigenvalues mu of dP/ds are the orbit's multipliers: |mu| > 1 an
unstable mode, growing by |mu| a period. Knows nothing of butterflies: the caller maps a
state to a picklable job and an evaluation's outputs back to the end state.
"""
from __future__ import annotations

from typing import Any, Callable

import numpy as np


def central_jacobian(executor, evaluate: Callable[[Any], Any], job: Callable[[np.ndarray], Any],
                     end: Callable[[Any], np.ndarray], s0, steps) -> tuple[np.ndarray, list]:
    """dP/ds (k, k) at s0 (k,) by central differences with steps (k,) in the state's units:
    the 2k evaluations submitted together to the executor (taichi_flap.studies.runner).
    job(s) builds the picklable argument of evaluate (a module-level function, run by a
    worker); end(result) is the state (k,) one period later. Returns the matrix and the
    results in the order (s0 + h_0 e_0, s0 - h_0 e_0, s0 + h_1 e_1, ...)."""
    s0 = np.asarray(s0, float)
    steps = np.asarray(steps, float)
    points = []
    for j in range(s0.size):
        for sign in (1.0, -1.0):
            s = s0.copy()
            s[j] += sign * steps[j]
            points.append(s)
    futures = {executor.submit(evaluate, job(s)): i for i, s in enumerate(points)}
    results: list = [None] * len(points)
    for fut in executor.as_completed(list(futures)):
        results[futures[fut]] = fut.result()
    M = np.empty((s0.size, s0.size))
    for j in range(s0.size):
        M[:, j] = (np.asarray(end(results[2 * j]), float)
                   - np.asarray(end(results[2 * j + 1]), float)) / (2.0 * steps[j])
    return M, results


def multipliers(M: np.ndarray, names=None, scales=None) -> list[dict]:
    """The eigenvalues of M, largest modulus first, each with its eigenvector, as JSON. The
    vector is given in the states' units but normalised in their scales (k,) (default 1:
    a unit vector of v / scales, its largest component real and positive), so that its
    components compare: {"mu": [re, im], "abs" (|mu|, the
    growth per period), "unstable" (|mu| > 1), "vector": {name: [re, im]}}."""
    vals, vecs = np.linalg.eig(np.asarray(M, float))
    order = np.argsort(-np.abs(vals), kind="stable")
    names = list(names) if names is not None else [str(i) for i in range(len(vals))]
    out = []
    scales = np.ones(len(vals)) if scales is None else np.asarray(scales, float)
    for i in order:
        v = vecs[:, i] / scales
        k = int(np.argmax(np.abs(v)))
        v = v * (abs(v[k]) / v[k]) / np.linalg.norm(v) * scales
        out.append({"mu": [float(vals[i].real), float(vals[i].imag)],
                    "abs": float(abs(vals[i])), "unstable": bool(abs(vals[i]) > 1.0),
                    "vector": {n: [float(x.real), float(x.imag)] for n, x in zip(names, v)}})
    return out
