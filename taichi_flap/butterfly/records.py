"""What a butterfly run records: the time series' columns and their units, one row from a
kept evaluation, and the run's summary (the paper's dimensionless numbers, the tethered
loads' cycle statistics, the energy balance, a free flight's state at each period and its
departure from its first period repeated).
Plain functions over the recorded table (rows: steps, columns: columns(sc)); SI units.
"""
from __future__ import annotations

import math

import numpy as np

from ..engine import camber
from ..engine.simulate import first_harmonic
from . import departure
from . import multibody as mb
from .config import ButterflyScene
from .coupled import sensor

# th_des: theta_d, rad; tau_th: one wing's feathering joint torque, N m; P_joints: the
# power of the prescribed joints' torques, both wings (the feathering's too unless it is a
# torsion joint), W; P_air: the air's power on the butterfly, W; E: kinetic plus potential
# energy, J. Torsion: eq. (8)'s parts of tau_th (one wing, N m) and their powers (both, W).
COLUMNS_COMMON = ("step", "t", "x", "z", "th_t", "xd", "zd", "th_t_d",
                  "th_a", "beta", "eta", "th", "th_des", "tau_th", "P_joints", "P_air", "E")
COLUMNS_TETHERED = ("L", "D", "M", "L_aero", "D_aero", "M_aero")
# free flight: the generalised force (N, N, N m on x, z, th_t, gravity included) that holds
# the thorax on its path: zero once it is released (run(..., hold=True) keeps it held)
COLUMNS_FREE = ("F_hold_x", "F_hold_z", "M_hold")
COLUMNS_TORSION = ("tau_ff", "tau_spring", "tau_damper", "P_ff", "P_spring", "P_damper")
UNITS = {"step": "-", "t": "s", "x": "m", "z": "m", "th_t": "rad", "xd": "m/s", "zd": "m/s",
         "th_t_d": "rad/s", "th_a": "rad", "beta": "rad", "eta": "rad", "th": "rad",
         "th_des": "rad", "tau_th": "N m", "P_joints": "W", "P_air": "W", "E": "J",
         "L": "N", "D": "N", "M": "N m", "L_aero": "N", "D_aero": "N", "M_aero": "N m",
         "F_hold_x": "N", "F_hold_z": "N", "M_hold": "N m", "tau_ff": "N m",
         "tau_spring": "N m", "tau_damper": "N m", "P_ff": "W", "P_spring": "W",
         "P_damper": "W"}


def columns(sc: ButterflyScene) -> tuple:
    return (COLUMNS_COMMON + (COLUMNS_TETHERED if sc.mode == "tethered" else COLUMNS_FREE)
            + (COLUMNS_TORSION if sc.torsion is not None else ()))


def record_row(sc: ButterflyScene, step: int, t: float, last: dict) -> list:
    """One timeseries row (columns(sc)) from a kept evaluation at t."""
    q, qd, tau = last["q"], last["qd"], last["tau"]
    joints = slice(mb.TH_A, mb.TH if sc.torsion is not None else mb.NQ)
    P_joints = float(tau[joints] @ qd[joints])
    P_air = float(last["tau_air"] @ qd)
    E = 0.5 * float(qd @ last["M"] @ qd) + mb.potential(sc.model, last["P"])
    ql, qd_th = q.tolist(), float(qd[mb.TH])          # Python floats: no NumPy scalars
    row = [step, t, *ql[:3], *qd[:3].tolist(), *ql[3:], float(last["desired"][0]),
           0.5 * float(tau[mb.TH]), P_joints, P_air, E]
    if sc.mode == "tethered":
        ldm, ldm_air = sensor(last)
        row += ldm.tolist() + ldm_air.tolist()
    else:
        row += tau[:3].tolist()
    if sc.torsion is not None:
        parts = last["parts"] or (0.0, 0.0, 0.0)
        row += [*parts, *(2.0 * p * qd_th for p in parts)]
    return row


def dimensionless(sc: ButterflyScene) -> dict:
    """The paper's numbers (sec. 2.6) from the actual kinematics: C_beta is half the peak to
    peak of beta, f = 1/T; mean tip speed 4 C_beta f y_tip, maximum 2 pi C_beta f y_tip,
    Re = 4 C_beta f y_tip^2 / nu, St = 4 C_beta f y_tip / U, Fr = 4 C_beta f sqrt(y_tip / g)."""
    lo, hi = sc.joints["beta"].extremes()
    c_beta = 0.5 * (hi - lo)
    f = 1.0 / sc.period
    y = departure.height_limit(sc)                         # y_tip: from the body axis
    mean_tip = 4.0 * c_beta * f * y
    return {"C_beta_deg": math.degrees(c_beta), "mean_tip_speed": mean_tip,
            "max_tip_speed": 2.0 * math.pi * c_beta * f * y, "Re": mean_tip * y / sc.viscosity,
            "St": mean_tip / sc.speed if sc.speed > 0 else None,
            "Fr": 4.0 * c_beta * f * math.sqrt(y / sc.model.g) if sc.model.g > 0 else None}


def cycle_statistics(y: np.ndarray, phase: np.ndarray) -> dict:
    """Mean, extremes and first harmonic of one period's samples y (N or N m) at phases
    t/T in [0, 1) (0: the recording's start, beta at the top of the stroke): max and min with
    their phases, and the first harmonic y ~ mean + amp1 cos(2 pi (phase - phase1))."""
    i, j = int(np.argmax(y)), int(np.argmin(y))
    _, amp, ph = first_harmonic(phase, y, 2.0 * math.pi)
    return {"mean": float(y.mean()), "max": float(y[i]), "max_phase": float(phase[i]),
            "min": float(y[j]), "min_phase": float(phase[j]), "amp1": amp,
            "phase1": float((-ph / (2.0 * math.pi)) % 1.0)}


def energy_balance(sc, table, cols) -> dict:
    """Work of each torque over the recording, J (trapezoidal rule over the steps), against
    the change of the mechanical energy: delta_E = W_joints + W_air (+ W_ff + W_spring +
    W_damper of a torsion joint); residual = delta_E - the sum; relative_residual: residual
    over the sum of the works' magnitudes. A held thorax does no work (it does not move; in
    the tunnel it is still), a free one has no actuator."""
    idx = {c: i for i, c in enumerate(cols)}
    t = table[:, idx["t"]]
    work = lambda c: float(np.sum(0.5 * (table[1:, idx[c]] + table[:-1, idx[c]]) * np.diff(t)))
    names = ("joints", "air") + (("ff", "spring", "damper") if sc.torsion is not None else ())
    W = {k: work("P_" + k) for k in names}
    dE = float(table[-1, idx["E"]] - table[0, idx["E"]])
    res = dE - sum(W.values())
    gross = sum(abs(v) for v in W.values())
    return {"work": W, "delta_E": dE, "residual": res,
            "relative_residual": res / gross if gross > 0 else None}


def summarise(sc, table, cols, wall, error, health=None) -> dict:
    """summary.json of a butterfly run; health: the run's health.Health (None: no lattice)."""
    idx = {c: i for i, c in enumerate(cols)}
    out = {"name": sc.name, "model": "butterfly", "mode": sc.mode, "steps": int(table.shape[0]),
           "wall_time_s": round(wall, 3), "error": error,
           "health": None if health is None else health.summary(),
           "seconds_per_period": round(wall / (sc.periods + sc.warmup_periods), 3),
           "settings": {"period": sc.period, "dt": sc.dt, "steps_per_period": sc.steps_per_period,
                        "shed_per_period": sc.shed_per_period, "wake_periods": sc.wake_periods,
                        "warmup_periods": sc.warmup_periods, "periods": sc.periods,
                        "speed": sc.speed, "density": sc.density,
                        "panels": {"chordwise": sc.nc, "spanwise": sc.ns},
                        "core_radius": sc.core_radius, "shed_offset": sc.shed_offset,
                        "camber": camber.summary(sc.camber), **sc.vortex.summary()},
           "dimensionless": dimensionless(sc)}
    m = sc.steps_per_period
    if sc.mode == "tethered" and table.shape[0] >= m + 1:
        last = table[-m - 1:-1]
        phase = (last[:, idx["t"]] % sc.period) / sc.period
        out["loads"] = {}
        for k in ("L", "D", "M"):
            out[f"mean_{k}"] = float(last[:, idx[k]].mean())
            out[f"aero_mean_{k}"] = float(last[:, idx[k + "_aero"]].mean())
            out["loads"][k] = cycle_statistics(last[:, idx[k]], phase)
        out["peak_L"] = out["loads"]["L"]["max"]
        out["peak_L_phase"] = out["loads"]["L"]["max_phase"]
        L, La = last[:, idx["L"]], last[:, idx["L_aero"]]
        peak = np.max(np.abs(L))
        out["inertial_peak_fraction_L"] = float(np.max(np.abs(L - La)) / peak) if peak else None
    if table.shape[0] >= 2:
        out["energy"] = energy_balance(sc, table, cols)
    if sc.torsion is not None:
        out["torsion"] = sc.torsion.summary()
        twist = table[:, idx["th"]] - table[:, idx["th_des"]]
        out["torsion"]["max_abs_twist_deg"] = (float(np.degrees(np.max(np.abs(twist))))
                                               if twist.size else None)
    if sc.mode == "free":
        states = []
        for k in range(0, table.shape[0], m):
            r = table[k]
            states.append({"t": float(r[1]), **{c: float(r[idx[c]]) for c in
                                                ("x", "z", "th_t", "xd", "zd", "th_t_d")}})
        out["period_states"] = states
        if table.shape[0] >= 1:
            out["departure"] = departure.departure(
                table[:, idx["t"]], table[:, idx["z"]], table[:, idx["th_t"]], sc.period,
                departure.height_limit(sc))
    return out
