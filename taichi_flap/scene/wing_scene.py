"""A ``model: wing`` scene -> engine.config.WingScene: one rigid wing (planform, panels),
its prescribed motion (steady, heave, pitch, flap), time and wake, in SI units.
"""
from __future__ import annotations

import dataclasses
import math

from ..engine import kinematics, wing
from ..engine.config import WingScene
from .camber_block import camber_block
from .output_block import output_block
from .reader import MAX_PANELS, MAX_STEPS, MAX_WAKE_VERTICES, Reader, scene_name
from .vortex_block import vortex_model

# an outline's polyline points at most (wing.outline interpolates it at the stations)
MAX_OUTLINE_POINTS = 1000


_MOTION_KEYS = {
    "steady": {"alpha_deg"},
    "impulsive": {"alpha_deg"},
    "heave": {"alpha_deg", "amplitude", "reduced_frequency"},
    "pitch": {"alpha_deg", "amplitude_deg", "reduced_frequency", "pivot"},
    "flap": {"alpha_deg", "amplitude_deg", "frequency"},
}


def parse_wing(data: dict, r: Reader) -> WingScene:
    file = r.file
    r.only(data, "", {"name", "model", "fluid", "wing", "motion", "time", "wake", "arch",
                      "loads", "output"})
    name = scene_name(data, r)
    arch = r.choice(data, "arch", ("cpu", "gpu"), default="cpu")
    fluid = r.section(data, "fluid", {"density", "speed", "kinematic_viscosity"})
    rho = r.num(fluid, "fluid.density", default=1.225, lo=0.0, lo_open=True)
    speed = r.num(fluid, "fluid.speed", lo=0.0, lo_open=True)
    nu = r.num(fluid, "fluid.kinematic_viscosity", default=1.5e-5, lo=0.0, lo_open=True)

    w = r.section(data, "wing", {"planform", "panels", "symmetric", "core_radius", "camber"})
    pl = r.section(w, "wing.planform", {"kind", "aspect_ratio", "chord", "leading_edge",
                                        "trailing_edge"})
    kind = r.choice(pl, "wing.planform.kind", ("rectangle", "outline"))
    if kind == "rectangle":
        r.only(pl, "wing.planform", {"kind", "aspect_ratio", "chord"})
        ar = r.num(pl, "wing.planform.aspect_ratio", lo=0.0, lo_open=True)
        chord = r.num(pl, "wing.planform.chord", lo=0.0, lo_open=True)
        planform = wing.rectangle(ar, chord)
    else:
        r.only(pl, "wing.planform", {"kind", "leading_edge", "trailing_edge"})
        for key in ("leading_edge", "trailing_edge"):
            if key not in pl:
                r.fail(f"wing.planform.{key}", "missing (expected a list of [y, x] points in m)")
            if isinstance(pl[key], list) and len(pl[key]) > MAX_OUTLINE_POINTS:
                r.fail(f"wing.planform.{key}", f"expected at most {MAX_OUTLINE_POINTS} points "
                                               f"(the mesh samples the outline at its "
                                               f"stations), got {len(pl[key])}")
        try:
            planform = wing.outline(pl["leading_edge"], pl["trailing_edge"])
        except (ValueError, TypeError) as exc:
            r.fail("wing.planform", f"invalid outline: {exc}")
    pan = r.section(w, "wing.panels", {"chordwise", "spanwise", "spacing"})
    nc = r.num(pan, "wing.panels.chordwise", lo=1, integer=True)
    ns = r.num(pan, "wing.panels.spanwise", lo=1, integer=True)
    spacing = r.choice(pan, "wing.panels.spacing", ("uniform", "cosine"), default="uniform")
    symmetric = r.boolean(w, "wing.symmetric", True)
    c = planform.mean_chord
    q = 0.5 * rho * speed * speed
    S = 2.0 * planform.half_area
    if not (math.isfinite(q) and q > 0 and math.isfinite(S) and S > 0 and c > 0
            and math.isfinite(S * c * q)):
        r.fail("fluid", "the dynamic pressure, wing area and mean chord must be finite and > 0 "
                        f"(got q = {q:.3g} Pa, S = {S:.3g} m^2, c = {c:.3g} m)")

    mo = data.get("motion")
    if not isinstance(mo, dict):
        r.fail("motion", "missing section (expected a mapping with a kind)")
    mkind = r.choice(mo, "motion.kind", kinematics.KINDS)
    r.only(mo, "motion", {"kind"} | _MOTION_KEYS[mkind])
    alpha = math.radians(r.num(mo, "motion.alpha_deg", default=0.0, lo=-90.0, hi=90.0))
    kw = dict(kind=mkind, alpha=alpha)
    if mkind in ("heave", "pitch"):
        k = r.num(mo, "motion.reduced_frequency", lo=0.0, lo_open=True)
        kw["omega"] = 2.0 * k * speed / c
        if mkind == "heave":
            kw["h_amp"] = r.num(mo, "motion.amplitude", lo=0.0, hi=100.0) * c
        else:
            kw["a_amp"] = math.radians(r.num(mo, "motion.amplitude_deg", lo=0.0, hi=90.0))
            kw["pivot"] = r.num(mo, "motion.pivot", default=0.25, lo=-10.0, hi=10.0) \
                * planform.chord(0.0)
    elif mkind == "flap":
        kw["omega"] = 2.0 * math.pi * r.num(mo, "motion.frequency", lo=0.0, lo_open=True)
        kw["b_amp"] = math.radians(r.num(mo, "motion.amplitude_deg", lo=0.0, hi=90.0))
    motion = kinematics.WingMotion(**kw)

    tm = r.section(data, "time", {"dt", "duration"})
    dt = r.num(tm, "time.dt", lo=0.0, lo_open=True)
    duration = r.num(tm, "time.duration", lo=0.0, lo_open=True)
    if duration < dt:
        r.fail("time.duration", f"expected at least one step (duration >= dt = {dt})")
    if duration / dt > MAX_STEPS:
        r.fail("time.duration", f"expected at most {MAX_STEPS} steps, got duration / dt = "
                                f"{duration / dt:.3g}")
    if nc * ns > MAX_PANELS:
        r.fail("wing.panels", f"expected at most {MAX_PANELS} panels, got {nc} x {ns}")

    wk = r.section(data, "wake", {"free", "shed_every", "rows", "periods", "core_radius",
                                  "shed_offset", "core_growth", "squire_delta", "rollup_every",
                                  "method", "tree_theta", "rollup_precision"},
                   required=False)
    free = r.boolean(wk, "wake.free", True)
    shed_every = r.num(wk, "wake.shed_every", default=1, lo=1, integer=True)
    rollup_every = None
    if "rollup_every" in wk:
        rollup_every = r.num(wk, "wake.rollup_every", lo=1, integer=True)
        if shed_every % rollup_every:
            r.fail("wake.rollup_every", f"expected a divisor of wake.shed_every ({shed_every}), "
                                        f"got {rollup_every}")
    if "rows" in wk and "periods" in wk:
        r.fail("wake", "give either rows or periods, not both")
    rows = None
    if "rows" in wk:
        rows = r.num(wk, "wake.rows", lo=1, integer=True)
    elif "periods" in wk:
        periods = r.num(wk, "wake.periods", lo=0.0, lo_open=True)
        if not motion.periodic:
            r.fail("wake.periods", f"needs a periodic motion (heave, pitch or flap), not {mkind}")
        rows = max(1, int(round(periods * motion.period / (shed_every * dt))))
    n_shed = int(duration / dt) // shed_every + 1
    if min(rows or n_shed, n_shed) * (ns + 1) > MAX_WAKE_VERTICES:
        r.fail("wake", f"the wake would hold {min(rows or n_shed, n_shed)} rows of {ns + 1} "
                       f"vertices, more than {MAX_WAKE_VERTICES}; limit it with wake.rows or "
                       "wake.periods")
    core = r.num(wk, "wake.core_radius", default=0.01 * c, lo=0.0, lo_open=True)
    offset = r.num(wk, "wake.shed_offset", default=0.25, lo=0.0, lo_open=True, hi=1.0)
    vortex = vortex_model(r, data, w, wk, nu, c, shed_every, rollup_every, "kutta_joukowski")

    cam = camber_block(r, w, motion.period if motion.periodic else None, planform)
    sc = WingScene(name=name, file=file, density=rho, speed=speed, planform=planform, nc=nc,
                   ns=ns, spacing=spacing, symmetric=symmetric, motion=motion, dt=dt,
                   duration=duration, free_wake=free, shed_every=shed_every, wake_rows=rows,
                   core_radius=core, shed_offset=offset, arch=arch, raw=data, vortex=vortex,
                   camber=cam)
    return dataclasses.replace(sc, output=output_block(r, data, (sc.steps - 1) * dt, dt))
