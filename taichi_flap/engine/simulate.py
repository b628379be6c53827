"""The time loop of the ``wing`` model: prescribed motion, one aero evaluation per step.

Owns coefficients, convergence of steady runs and period statistics; knows nothing of files
(``output``) or of Taichi (``aero`` drives the kernels).

Coefficients: q = rho U^2 / 2, S the area of the whole wing, c the mean chord (S / span).
CL = F_z / (q S) (normal to the freestream +x in the x-z plane, up), CD = F_x / (q S),
CY = F_y / (q S), Cm = M_y / (q S c) about the root leading edge (nose up positive).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..core.errors import NumericalError
from ..core.monitor import loop_state, restore_loop
from ..files import snapshots
from . import camber, wing
from .config import AeroConfig, WingScene
from .lattice import VortexLattice

COLUMNS = ("step", "t", "CL", "CD", "CY", "Cm", "Fx", "Fy", "Fz", "Mx", "My", "Mz", "motion")
# the columns' units ("-": a count or a coefficient); the motion's coordinate: units()
UNITS = {"step": "-", "t": "s", "CL": "-", "CD": "-", "CY": "-", "Cm": "-", "Fx": "N",
         "Fy": "N", "Fz": "N", "Mx": "N m", "My": "N m", "Mz": "N m", "motion": "m or rad"}
STEADY_TOL = 1e-4      # relative change of CL per chord travelled (of max(|CL|, 1e-3))


@dataclass
class WingRun:
    """Recorded history (arrays of the steps done) and the summary of a run."""

    scene: WingScene
    table: np.ndarray                      # (n_done, len(COLUMNS))
    summary: dict = field(default_factory=dict)
    error: str | None = None


def build(scene: WingScene) -> tuple[VortexLattice, np.ndarray]:
    """The lattice for a scene and the wing-frame vertex grid X_W (3, nc+1, ns+1)."""
    X_W, frac = wing.mesh(scene.planform, scene.nc, scene.ns, scene.spacing,
                          full_span=not scene.symmetric)
    n_shed = scene.steps // scene.shed_every + 1
    cfg = AeroConfig(
        nc=scene.nc, ns=scene.ns, rho=scene.density, v_inf=(scene.speed, 0.0, 0.0),
        dt=scene.dt, core_radius=scene.core_radius, symmetric=scene.symmetric,
        shed_every=scene.shed_every, free_wake=scene.free_wake,
        wake_rows=min(scene.wake_rows or n_shed, n_shed), span_fraction=tuple(frac),
        shed_offset=scene.shed_offset, **scene.vortex.aero_options())
    return VortexLattice(cfg), X_W


def units(scene: WingScene) -> dict:
    """Column -> unit of a wing run's time series: the motion's coordinate is h (m) for a
    heaving wing, alpha or beta (rad) otherwise."""
    return dict(UNITS, motion="m" if scene.motion.kind == "heave" else "rad")


def reference(scene: WingScene) -> tuple[float, float, float]:
    """(q, S, c): dynamic pressure Pa, whole-wing area m^2, mean chord m."""
    pf = scene.planform
    return 0.5 * scene.density * scene.speed ** 2, 2.0 * pf.half_area, pf.mean_chord


def run_wing(scene: WingScene, progress=None, recorder=None, monitor=None,
             resume: dict | None = None) -> WingRun:
    """Run a wing scene. progress(step, steps) is called after every step. A NumericalError
    ends the run early; what was computed is kept and the error is recorded. recorder: a
    snapshots.Recorder that takes the snapshots it wants. monitor: a monitor.Monitor called
    after every step but the last (it streams the rows and checkpoints; when it says stop,
    the run ends there with ``interrupted`` in its summary). resume: the loop's state of a
    checkpoint (a monitor's state()), from which the run continues bitwise as the run that
    wrote it would have."""
    t_wall = time.perf_counter()
    vl, X_W = build(scene)
    # the wing frame is the planform frame here (kinematics.py), so the kernel's flat normal is
    # +z_W: the camber's sign +1
    shape = None if scene.camber is None else camber.Sampler(
        scene.camber, X_W, vl.cfg.span_fraction, planform=scene.planform)
    q, S, c = reference(scene)
    m = scene.motion
    n_steps = scene.steps
    table = np.zeros((n_steps, len(COLUMNS)))
    per_chord = max(1, int(round(c / (scene.speed * scene.dt))))
    converged = interrupted = False
    error = None
    done = first = 0
    wall_before = 0.0
    if resume is not None:
        done, wall_before = restore_loop(resume, table, vl)
        first = done
    wall = lambda: wall_before + time.perf_counter() - t_wall
    partial = lambda: summarise(scene, vl, table[:done], wall(), None, False)
    state = lambda: loop_state(table, done, wall(), vl)
    for n in range(first, n_steps):
        t = n * scene.dt
        X, Xd = m.place(X_W, t)
        try:
            res = vl.evaluate(X, Xd, None if shape is None else shape.sample(t))
            if recorder is not None:
                recorder.commit(n, vl, res, X, snapshots.no_body)
            else:
                vl.advance(res)
        except NumericalError as exc:
            error = str(exc)
            break
        F = res.force
        M = res.moment_about(m.root_leading_edge(t))
        table[n] = (n, t, F[2] / (q * S), F[0] / (q * S), F[1] / (q * S), M[1] / (q * S * c),
                    *F, *M, m.signal(t))
        done = n + 1
        if progress is not None:
            progress(done, n_steps)
        if m.kind == "steady" and n >= per_chord and not (shape is not None and scene.camber.varies):
            cl_now, cl_then = table[n, 2], table[n - per_chord, 2]
            # relative change, with a floor so that a wing at zero lift converges too
            if abs(cl_now - cl_then) < STEADY_TOL * max(abs(cl_now), 1e-3):
                converged = True
                break
        if monitor is not None and done < n_steps and monitor(done, table, partial, state):
            interrupted = True
            break
    table = table[:done]
    run = WingRun(scene, table, error=error)
    run.summary = summarise(scene, vl, table, wall(), error, converged)
    run.summary["interrupted"] = interrupted
    return run


def first_harmonic(t: np.ndarray, y: np.ndarray, omega: float) -> tuple[float, float, float]:
    """Least-squares fit y ~ a0 + a cos(omega t) + b sin(omega t): (mean, amplitude, phase in
    rad) with y ~ mean + amplitude cos(omega t + phase)."""
    A = np.stack([np.ones_like(t), np.cos(omega * t), np.sin(omega * t)], axis=1)
    (a0, a, b), *_ = np.linalg.lstsq(A, y, rcond=None)
    return float(a0), float(math.hypot(a, b)), float(math.atan2(-b, a))


def summarise(scene: WingScene, vl, table, wall, error, converged) -> dict:
    q, S, c = reference(scene)
    pf = scene.planform
    m = scene.motion
    names = ("CL", "CD", "CY", "Cm")
    out = {
        "name": scene.name,
        "model": "wing",
        "motion": m.kind,
        "steps": int(table.shape[0]),
        "t_end": float(table[-1, 1]) if len(table) else 0.0,
        "wall_time_s": round(wall, 3),
        "error": error,
        "health": vl.health.summary(),
        "settings": {
            "density": scene.density, "speed": scene.speed, "dt": scene.dt,
            "duration": scene.duration, "shed_every": scene.shed_every,
            "free_wake": scene.free_wake, "wake_rows": vl.cap, "core_radius": scene.core_radius,
            "arch": scene.arch, "alpha_deg": math.degrees(m.alpha),
            "camber": camber.summary(scene.camber), **scene.vortex.summary(),
        },
        "mesh": {
            "chordwise": scene.nc, "spanwise": scene.ns, "spacing": scene.spacing,
            "symmetric": scene.symmetric, "panels_solved": scene.nc * scene.ns,
            "span": 2 * pf.semispan, "area": S, "mean_chord": c,
            "aspect_ratio": (2 * pf.semispan) ** 2 / S,
        },
    }
    if len(table):
        out["final"] = {k: float(table[-1, 2 + i]) for i, k in enumerate(names)}
    if m.kind == "steady":
        cl = out.get("final", {}).get("CL", float("nan"))
        out["steady"] = {"converged": bool(converged), "CL": cl,
                         "CL_alpha_per_rad": cl / m.alpha if m.alpha else None,
                         "tolerance_per_chord": STEADY_TOL}
    if m.periodic and len(table) and table[-1, 1] >= m.period - 1e-12:
        t = table[:, 1]
        sel = t > t[-1] - m.period + 0.5 * scene.dt
        out["last_period_mean"] = {k: float(np.mean(table[sel, 2 + i]))
                                   for i, k in enumerate(names)}
        _, amp, ph = first_harmonic(t[sel], table[sel, 2], m.omega)
        _, _, ph_m = first_harmonic(t[sel], table[sel, -1], m.omega)
        dph = math.degrees(ph - ph_m)
        out["CL_amplitude"] = amp
        out["CL_phase_deg"] = (dph + 180.0) % 360.0 - 180.0
    return out
