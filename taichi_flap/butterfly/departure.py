"""When a free flight leaves its orbit: the project's departure rule (docs/butterfly.md,
"Periodic flight"), for a run's summary, its figure and the Fig. 15 tool.

The orbit is the flight's first recorded period repeated: a periodic flight's state repeats
every period except for its forward position x (sec. 3.2), so its height and pitch do.
(Before issue 28, tools/fig15.py carried the first period's drift on as well: 0.08 mm and
9e-5 deg a period on scenes/periodic_flight.yaml's orbit, 0.02 mm and 0.9 deg on the main
scene's; carried on, a steady pitch-over would count as an orbit.) A flight departs at the first recorded time its thorax pitch
differs from the orbit's by more than PITCH_LIMIT, or its height by more than one wing
length y_tip (the wing tip's distance from the body axis, the panel method's own length
scale). Within the first period the flight is its own orbit, so a departure is found at
its end (t = T, where the orbit starts again) or later; a flight that does not repeat its
first period by the limits (an untrimmed one) departs there.

Plain functions over recorded arrays: t (n,) s, z (n,) m (aero frame, up), pitch (n,) rad
(the thorax angle th_t). Knows nothing of runs, files or plotting.
"""
from __future__ import annotations

import math

import numpy as np

PITCH_LIMIT = math.radians(30.0)


def height_limit(sc) -> float:
    """y_tip of a butterfly scene, m: the wing's semispan plus the shoulder's offset from
    the body axis."""
    return float(sc.planform.semispan + abs(sc.model.joint_W[1]))


def orbit(t: np.ndarray, z: np.ndarray, pitch: np.ndarray, T: float):
    """The orbit of a flight recorded from t = 0: a function of times tt (any shape, s >= 0)
    returning the orbit's (z, pitch) there, the first period (0 <= t <= T) repeated. A
    record shorter than a period is its own orbit (held at its last value after it)."""
    m = int(np.searchsorted(t, T - 1e-12))
    t1, z1, p1 = t[:m + 1], z[:m + 1], pitch[:m + 1]
    whole = m < t.size and abs(t1[-1] - T) <= 1e-9 * T

    def at(tt):
        tt = np.asarray(tt, dtype=float)
        s = np.mod(tt, T) if whole else tt
        # the period's end is its start again: t = nT maps to s = 0 (or to T, the same)
        return np.interp(s, t1, z1), np.interp(s, t1, p1)
    return at


def departure(t: np.ndarray, z: np.ndarray, pitch: np.ndarray, T: float, limit_z: float,
              ref=None) -> dict:
    """The departure of a flight (t, z, pitch) from ``ref`` (an ``orbit``; None: the
    flight's own), a record of at least one row. Returns departed, the periods flown on the
    orbit (t_departure / T, or the whole record's when it never departs), by ("pitch" or
    "height") and t_departure_s when it departs, the largest deviations up to the departure
    (max_dz_m, max_dpitch_deg) and the largest pitch deviation in each period, deg, its end
    included (so the first is the flight's own residual after one period)."""
    t, z, pitch = (np.asarray(a, dtype=float) for a in (t, z, pitch))
    ref = orbit(t, z, pitch, T) if ref is None else ref
    z_o, p_o = ref(t)
    dz, dp = np.abs(z - z_o), np.abs(pitch - p_o)
    off = np.nonzero((dz > limit_z) | (dp > PITCH_LIMIT))[0]
    n = int(np.ceil(t[-1] / T - 1e-9))
    per = [math.degrees(float(dp[(t >= k * T) & (t < (k + 1) * T + 1e-12)].max()))
           for k in range(n)]
    rule = {"pitch_deg": math.degrees(PITCH_LIMIT), "height_m": limit_z}
    if off.size == 0:
        return {"departed": False, "periods_on_orbit": float(t[-1] / T),
                "max_dz_m": float(dz.max()), "max_dpitch_deg": math.degrees(dp.max()),
                "max_dpitch_deg_per_period": per, "rule": rule}
    k = int(off[0])
    return {"departed": True, "t_departure_s": float(t[k]), "periods_on_orbit": float(t[k] / T),
            "by": "pitch" if dp[k] > PITCH_LIMIT else "height",
            "max_dz_m": float(dz[:k + 1].max()), "max_dpitch_deg": math.degrees(dp[:k + 1].max()),
            "max_dpitch_deg_per_period": per, "rule": rule}
