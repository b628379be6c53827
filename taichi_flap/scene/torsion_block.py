"""The butterfly's ``torsion:`` block (section 5.2) -> butterfly.torsion.Torsion: a passive
feathering joint, its spring and damper, and the feedforward torque (a model, or a rigid run's
recorded torque read from its output folder, checked to be a rigid run of the same flight).
"""
from __future__ import annotations

import math

from ..core.errors import SceneError
from .reader import Reader, short


def same_flight(sc, preset: str) -> dict:
    """What a rigid run given as a torsion feedforward must share with the scene: all that
    sets the rigid wing's feathering torque over its first recorded period."""
    m = sc.model
    return {"preset": preset, "mode": sc.mode, "kinematics": (sc.period, sc.joints),
            "steps per period": sc.steps_per_period, "warm-up": sc.warmup_periods,
            "fluid": (sc.density, sc.speed, sc.viscosity),
            "body": tuple((k.mass, k.inertia.tobytes()) for k in (m.thorax, m.abdomen, m.wing))
            + (m.g,), "panels": (sc.nc, sc.ns, sc.spacing),
            "thorax": (sc.thorax, sc.thorax_rates), "warm-up path": sc.warmup_path,
            "wake": (sc.shed_per_period, sc.wake_periods, sc.core_radius, sc.shed_offset),
            "vortex model": sc.vortex}


def torsion_block(r: Reader, data: dict, sc, preset: str, rigid_scene):
    """The torsion block (section 5.2) of the butterfly scene sc: a passive feathering joint
    of one wing. rigid_scene(path) -> (raw, scene): how a rigid run's scene file is read
    (the package's own parse, handed down from scene/__init__.py: a module of the package
    importing its __init__ would be a cycle)."""
    from ..butterfly import torsion as tmod

    t = r.section(data, "torsion", {"stiffness", "damping_ratio", "feedforward",
                                    "initial_offset_deg", "initial_rate_deg"})
    K = r.num(t, "torsion.stiffness", default=6.0e-4, lo=0.0, lo_open=True, hi=1e3)
    zeta = r.num(t, "torsion.damping_ratio", default=0.7, lo=0.0, hi=100.0)
    offset = math.radians(r.num(t, "torsion.initial_offset_deg", default=0.0, lo=-90.0,
                                hi=90.0))
    rate = math.radians(r.num(t, "torsion.initial_rate_deg", default=0.0, lo=-1e6, hi=1e6))
    ff = t.get("feedforward", "rigid")
    table, source = (), ""
    if isinstance(ff, dict):
        r.only(ff, "torsion.feedforward", {"from"})
        source = ff.get("from")
        if not isinstance(source, str) or not source.strip():
            r.fail("torsion.feedforward.from", f"expected a rigid run's output folder, got "
                                               f"{short(source)}")
        table = rigid_feedforward(r, source, same_flight(sc, preset), sc.steps_per_period,
                                  rigid_scene)
        ff = "rigid"
    elif ff not in tmod.FEEDFORWARDS:
        r.fail("torsion.feedforward", f"expected one of: {', '.join(tmod.FEEDFORWARDS)}, or "
                                      f"{{from: DIR}} (a rigid run's output folder), got "
                                      f"{short(ff)}")
    inertia = tmod.feathering_inertia(sc.model.wing)
    return tmod.Torsion(stiffness=K, damping=tmod.damping_coefficient(K, zeta, inertia),
                        inertia=inertia, damping_ratio=zeta, feedforward=ff,
                        initial_offset=offset, initial_rate=rate,
                        added_inertia=tmod.added_inertia_strip(sc.planform, sc.density),
                        ff_table=table, ff_source=source)


def rigid_feedforward(r: Reader, folder: str, same: dict, m: int, rigid_scene) -> tuple:
    """The feathering torque tau_th over the first recorded period (m steps) of the rigid run
    in `folder` (a path from the current directory), after checking that it is a rigid run
    of this scene (`same`: same_flight)."""
    from ..core import output

    key = "torsion.feedforward.from"
    try:
        summary, cols, table = output.read_run(folder)
    except (OSError, ValueError) as exc:
        r.fail(key, f"expected a run's output folder with summary.json, scene.resolved.yaml "
                    f"and timeseries.csv; {short(folder)}: {str(exc)[:120]}")
    from ..files.run_folder import scene_file

    path = scene_file(folder)
    try:
        raw, other = rigid_scene(path)
    except (SceneError, OSError) as exc:
        r.fail(key, f"its {path.name} is not a valid scene: {str(exc)[:160]}")
    if (summary.get("model") != "butterfly" or "torsion" in summary or "torsion" in raw
            or not hasattr(other, "mode")):
        r.fail(key, f"expected a rigid (no torsion) butterfly run, {short(folder)} is not")
    mine = same_flight(other, raw.get("preset", "parantica_sita"))
    for k, v in same.items():
        if mine[k] != v:
            r.fail(key, f"expected a rigid run of this scene; {short(folder)} has another {k}")
    if ("tau_th" not in cols or "step" not in cols or table.shape[0] < m
            or table[0, cols.index("step")] != 0):
        r.fail(key, f"expected a recorded period with a tau_th column in {short(folder)}")
    return tuple(float(v) for v in table[:m, cols.index("tau_th")])
