"""Cambered wings against thin-airfoil theory: a long rectangular wing's zero-lift angle, lift
slope and quasi-steady limit (the ``wing`` model; no Taichi, files or plotting here).

The wing is a rectangle of chord 1 m in a 1 m/s stream with a prescribed wake, started
impulsively and run until CL is steady. With a prescribed wake the steady circulation does
not depend on the step (every shed row carries the trailing edge's circulation; only the
starting vortex, at least 60 chords behind at the end, remembers the start), so long steps
reach it cheaply. Used by tests/test_camber.py and tools/camber_validation.py.
"""
from __future__ import annotations

import math

import numpy as np

from .. import scene
from ..engine import simulate


def steady_scene(nc: int, alpha_deg: float, camber: dict | None = None, ar: float = 60.0,
                 ns: int = 16, dt: float = 4.0, duration: float = 240.0,
                 rows: int | None = None):
    """The wing scene: nc chordwise panels, ns cosine-spaced spanwise per semispan, the scene
    block ``camber`` (docs/scenes.md; None: flat), a wake of ``rows`` rows (None: all)."""
    d = {"name": "thin-airfoil", "model": "wing", "fluid": {"density": 1.0, "speed": 1.0},
         "wing": {"planform": {"kind": "rectangle", "aspect_ratio": ar, "chord": 1.0},
                  "panels": {"chordwise": nc, "spanwise": ns, "spacing": "cosine"},
                  "symmetric": True},
         "motion": {"kind": "steady", "alpha_deg": alpha_deg},
         "time": {"dt": dt, "duration": duration}, "wake": {"free": False, "core_radius": 1e-4}}
    if camber is not None:
        d["wing"]["camber"] = camber
    if rows is not None:
        d["wake"]["rows"] = rows
    return scene.parse(d)


def steady_cl(*args, **kw) -> float:
    """The steady CL of steady_scene(*args, **kw); RuntimeError if it did not settle."""
    run = simulate.run_wing(steady_scene(*args, **kw))
    if not run.summary["steady"]["converged"]:
        raise RuntimeError("the steady run did not converge")
    return float(run.table[-1, 2])


def zero_lift_angle(nc: int, camber: dict, **kw) -> float:
    """alpha_L0 (rad) = -CL(0) / CL_alpha, the slope the flat wing's between 0 and 2 deg
    (camber leaves it unchanged, to 0.04 % at 10 panels: tests/test_camber.py)."""
    slope = steady_cl(nc, 2.0, **kw) / math.radians(2.0)
    return -steady_cl(nc, 0.0, camber, **kw) / slope


def theodorsen_deficiency(k: float) -> float:
    """|1 - C(k)|, Theodorsen's lift deficiency at reduced frequency k (2D)."""
    from scipy.special import hankel2

    c = hankel2(1, k) / (hankel2(1, k) + 1j * hankel2(0, k))
    return float(abs(1.0 - c))


QUASI_STEADY = dict(ar=6.0, ns=8, dt=1.0, rows=60)   # one chordwise panel, U dt = c


def quasi_steady_errors(ks=(0.04, 0.01, 0.0025), height: float = 0.02) -> list[float]:
    """For each reduced frequency k = w c / 2U: the largest difference between the lift of a
    parabolic camber h(t) = height sin(w t) (AR 6, zero incidence, QUASI_STEADY) and the
    steady cambered lift of each instant, (dCL/dh) h(t), over a period after the start's
    transient, as a fraction of that lift's amplitude."""
    slope = steady_cl(1, 0.0, {"kind": "parabolic", "height": height}, duration=100.0,
                      **QUASI_STEADY) / height
    errs = []
    for k in ks:
        period = math.pi / k                     # w = 2 k U / c, c = U = 1
        skip = max(0.25 * period, 40.0)
        sc = steady_scene(1, 0.0, {"kind": "parabolic", "height": {"sin": [height]},
                                   "period": period}, duration=period + skip, **QUASI_STEADY)
        tb = simulate.run_wing(sc).table
        t, cl = tb[:, 1], tb[:, 2]
        qs = slope * height * np.sin(2.0 * math.pi * t / period)
        errs.append(float(np.abs(cl - qs)[t >= skip].max() / (slope * height)))
    return errs
