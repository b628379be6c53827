"""The keys of a scene's vortex model shared by both models (wing.core_radius, wake.core_growth,
wake.squire_delta, wake.method, wake.tree_theta, wake.rollup_precision and the top-level
loads) -> engine.config.VortexModel.
"""
from __future__ import annotations

from ..engine.config import (LOAD_MODELS, ROLLUP_PRECISIONS, SQUIRE_ALPHA, TREE_THETA,
                             WAKE_METHODS, VortexModel)
from .reader import Reader


def vortex_model(r: "Reader", data: dict, wing_d: dict, wk: dict, nu: float, chord: float,
                  shed_every: int, rollup_every, loads_default: str, far_every: int = 1,
                  near_rows: int = 1) -> VortexModel:
    """The keys shared by both models: wing.core_radius, wake.core_growth, wake.squire_delta,
    wake.method, wake.tree_theta, wake.rollup_precision, the top-level loads; rollup_every,
    far_every and near_rows as the caller read them
    (rollup_every None: at each shedding)."""
    growth = r.choice(wk, "wake.core_growth", ("none", "squire"), default="none")
    delta = r.num(wk, "wake.squire_delta", default=1.0, lo=1.0, hi=1e6)
    if growth == "none" and "squire_delta" in wk:
        r.fail("wake.squire_delta", "only with wake.core_growth: squire")
    bound = r.num(wing_d, "wing.core_radius", default=1e-4 * chord, lo=0.0, lo_open=True)
    loads = r.choice(data, "loads", LOAD_MODELS, default=loads_default)
    rollup = shed_every if rollup_every is None else rollup_every
    method = r.choice(wk, "wake.method", WAKE_METHODS, default="auto")
    theta = r.num(wk, "wake.tree_theta", default=TREE_THETA, lo=0.0, hi=0.9)
    precision = r.choice(wk, "wake.rollup_precision", ROLLUP_PRECISIONS, default="mixed")
    return VortexModel(growth, 4.0 * SQUIRE_ALPHA * delta * nu if growth == "squire" else 0.0,
                       delta, bound, rollup, loads, method, theta, far_every, near_rows,
                       precision)
