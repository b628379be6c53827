"""A wing's ``camber:`` block -> engine.camber.Camber: a constant or time-varying camber line
(parabolic, NACA four-digit, two-plane fold), every value checked over the whole period.
"""
from __future__ import annotations

import math

import numpy as np

from .reader import Reader, harmonics, short


# the camber blocks: kind -> {key: (parameter, unit, scale to SI, default or None: required)}
# (taichi_flap.engine.camber)
_CAMBER_KEYS = {
    "parabolic": {"height": ("height", "a chord fraction h/c", 1.0, None)},
    "naca4": {"max": ("max", "a chord fraction m", 1.0, None),
              "position": ("position", "a chord fraction p", 1.0, None)},
    "two_plane": {"front_deg": ("front", "degrees", math.pi / 180.0, 0.0),
                  "rear_deg": ("rear", "degrees", math.pi / 180.0, 0.0),
                  "sharpness": ("sharpness", "a weight >= 1", 1.0, 2.0)},
}


CAMBER_HEIGHT_MAX = 0.5       # |h|, |m| at most, chord fractions


CAMBER_PLANE_MAX_DEG = 45.0   # |front|, |rear| below: steeper planes fold the wing


def series(r: Reader, v, key: str, unit: str, scale: float, period):
    """A camber parameter: a number, or {mean, cos, sin} in the given unit (harmonics of the
    period; a series needs one)."""
    from ..engine.camber import constant
    from ..engine.trajectory import Fourier

    if not isinstance(v, dict):
        return constant(r.num({key.rsplit(".", 1)[-1]: v}, key) * scale)
    mean, cos, sin = harmonics(r, v, key, unit, scale)
    if (cos or sin) and period is None:
        r.fail(f"{key}", "a series in time needs a period: give wing.camber.period (the motion "
                         "has none)")
    return Fourier(mean, cos, sin, period or 1.0)


def camber_block(r: Reader, w: dict, period, planform):
    """wing.camber -> camber.Camber, or None (a flat wing). Heights are chord fractions of the
    local chord; the two-plane fold is a straight line given by its chord fractions at the root
    and the tip; every value is checked over the whole period."""
    from ..engine import camber

    if "camber" not in w:
        return None
    key = "wing.camber"
    cd = w["camber"]
    if not isinstance(cd, dict):
        r.fail(key, f"expected a mapping with a kind ({', '.join(camber.KINDS)})")
    kind = r.choice(cd, f"{key}.kind", tuple(camber.KINDS))
    keys = _CAMBER_KEYS[kind]
    r.only(cd, key, {"kind", "period"} | set(keys) | ({"fold"} if kind == "two_plane" else set()))
    if "period" in cd:
        period = r.num(cd, f"{key}.period", lo=0.0, lo_open=True, hi=1e6)
    params = {}
    for k, (name, unit, scale, default) in keys.items():
        if k not in cd:
            if default is None:
                r.fail(f"{key}.{k}", f"missing (expected {unit}, or a series of it)")
            params[name] = camber.constant(default)
            continue
        params[name] = series(r, cd[k], f"{key}.{k}", unit, scale, period)
    if kind == "two_plane":
        fold = cd.get("fold", 0.5)
        ends = fold if isinstance(fold, list) else [fold, fold]
        if len(ends) != 2:
            r.fail(f"{key}.fold", "expected a chord fraction, or [root, tip] chord fractions")
        for name, v, where in (("fold_root", ends[0], "[0]"), ("fold_tip", ends[1], "[1]")):
            k = f"{key}.fold" + (where if isinstance(fold, list) else "")
            params[name] = series(r, v, k, "a chord fraction", 1.0, period)
    cam = camber.Camber(kind, params)
    extremes = cam.extremes

    def bad(k, expected, value):
        r.fail(f"{key}.{k}", f"expected {expected}, got {short(round(value, 6))} at its "
                             "extreme over the period")

    if kind == "parabolic":
        lo, hi = extremes("height")
        if max(-lo, hi) > CAMBER_HEIGHT_MAX:
            bad("height", f"a height within +-{CAMBER_HEIGHT_MAX} of the chord", max(-lo, hi))
    elif kind == "naca4":
        lo, hi = extremes("max")
        if max(-lo, hi) > CAMBER_HEIGHT_MAX:
            bad("max", f"a height within +-{CAMBER_HEIGHT_MAX} of the chord", max(-lo, hi))
        lo, hi = extremes("position")
        if lo <= 0.0 or hi >= 1.0:
            bad("position", "a chord fraction in (0, 1)", lo if lo <= 0.0 else hi)
    else:
        for k, name in (("front_deg", "front"), ("rear_deg", "rear")):
            lo, hi = extremes(name)
            ext = math.degrees(max(-lo, hi))
            if ext >= CAMBER_PLANE_MAX_DEG:
                bad(k, f"a plane within +-{CAMBER_PLANE_MAX_DEG:g} deg of the flat wing "
                       "(steeper planes fold the wing)", ext)
        lo, _ = extremes("sharpness")
        if lo < 1.0:
            bad("sharpness", "a weight >= 1 (1: a parabola, above: the paper's hyperbola)", lo)
        # the fold's chord fraction at every outline station (a ratio of linear functions is
        # monotone between stations, so the stations bound it)
        ys = np.union1d(planform.le[:, 0], planform.te[:, 0])
        s = planform.semispan
        le, c = planform.x_le(ys), planform.chord(ys)
        for name in ("fold_root", "fold_tip"):
            lo, hi = extremes(name)
            if lo <= 0.0 or hi >= 1.0:
                bad("fold", "chord fractions in (0, 1)", lo if lo <= 0.0 else hi)
        (r0, r1), (t0, t1) = extremes("fold_root"), extremes("fold_tip")
        for fr, ft in ((r0, t0), (r0, t1), (r1, t0), (r1, t1)):
            xf = (planform.x_le(0.0) + fr * planform.chord(0.0)) * (1.0 - ys / s) \
                + (planform.x_le(s) + ft * planform.chord(s)) * ys / s
            xi = (xf - le) / c
            if xi.min() <= 0.0 or xi.max() >= 1.0:
                worst = float(xi.min() if xi.min() <= 0.0 else xi.max())
                r.fail(f"{key}.fold", "expected a fold line inside the wing at every span "
                                      "station, but it leaves the chord (at chord fraction "
                                      f"{worst:.4g})")
    return cam
