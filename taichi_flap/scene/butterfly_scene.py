"""A ``model: butterfly`` scene -> butterfly.config.ButterflyScene: the preset and its body,
the wing's panels, the joints' Fourier series, the thorax's start (and warm-up path), time,
wake and the numerical defaults of the butterfly (docs/scenes.md says why each is what it is).
"""
from __future__ import annotations

import dataclasses
import math

from ..files.output_options import OutputOptions
from .camber_block import camber_block
from .output_block import output_block
from .reader import MAX_PANELS, MAX_STEPS, MAX_WAKE_VERTICES, Reader, fourier, scene_name
from .search_block import parse_search
from .torsion_block import torsion_block
from .vortex_block import vortex_model

# the butterfly's wake summed at the wing every step: the rows shed over the last 0.4 T
# (8 of the default 20 a period; docs/scenes.md, wake.near_periods)
NEAR_PERIODS = 0.4

# The butterfly's numerical defaults (docs/scenes.md says why; scenes/convergence/ measures
# them): rows shed per period, the wake core at shedding as a fraction of the mean chord,
# its growth, and the load model
BUTTERFLY_SHED_PER_PERIOD = 20


BUTTERFLY_CORE = 0.05


BUTTERFLY_CORE_GROWTH = "squire"


BUTTERFLY_LOADS = "normal"


BUTTERFLY_ROLLUPS = 200      # at most; see default_rollups


PATH_HARMONICS = 40     # at most, in a warm-up path's series


def parse_butterfly(data: dict, r: Reader, rigid_scene):
    from ..butterfly import preset as butterfly, multibody
    from ..butterfly.config import JOINTS, ButterflyScene

    r.only(data, "", {"name", "model", "preset", "mode", "fluid", "body", "wing", "kinematics",
                      "thorax", "time", "wake", "arch", "loads", "torsion", "output",
                      "search"})
    name = scene_name(data, r)
    arch = r.choice(data, "arch", ("cpu", "gpu"), default="cpu")
    preset = r.choice(data, "preset", ("parantica_sita",), default="parantica_sita")
    mode = r.choice(data, "mode", ("tethered", "free"))
    fluid = r.section(data, "fluid", {"density", "speed", "kinematic_viscosity"})
    rho = r.num(fluid, "fluid.density", default=1.225, lo=0.0)      # 0: a run in vacuum
    speed = r.num(fluid, "fluid.speed", default=0.0, lo=0.0)
    if mode == "tethered" and speed <= 0.0:
        r.fail("fluid.speed", "expected a mainstream speed > 0 for a tethered run")
    nu = r.num(fluid, "fluid.kinematic_viscosity", default=1.5e-5, lo=0.0, lo_open=True)
    body = r.section(data, "body", {"thorax_mass", "abdomen_mass", "wing_mass", "gravity"},
                     required=False)
    model = butterfly.parantica_sita(g=r.num(body, "body.gravity", default=9.80665, lo=0.0))
    masses = {}
    for key, link in (("thorax_mass", model.thorax), ("abdomen_mass", model.abdomen),
                      ("wing_mass", model.wing)):
        masses[key] = r.num(body, f"body.{key}", default=link.mass, lo=0.0, lo_open=True)
    # a changed mass scales that link's inertia with it (same shape)
    scale = lambda link, m: multibody.Link(m, link.com, link.inertia * (m / link.mass))
    model = multibody.Model(scale(model.thorax, masses["thorax_mass"]),
                            scale(model.abdomen, masses["abdomen_mass"]),
                            scale(model.wing, masses["wing_mass"]),
                            model.hinge_A, model.joint_W, model.g)
    w = r.section(data, "wing", {"panels", "core_radius", "camber"}, required=False)
    pan = r.section(w, "wing.panels", {"chordwise", "spanwise", "spacing"}, required=False)
    nc = r.num(pan, "wing.panels.chordwise", default=4, lo=1, integer=True)
    ns = r.num(pan, "wing.panels.spanwise", default=10, lo=1, integer=True)
    spacing = r.choice(pan, "wing.panels.spacing", ("uniform", "cosine"), default="uniform")
    if nc * ns > MAX_PANELS:
        r.fail("wing.panels", f"expected at most {MAX_PANELS} panels, got {nc} x {ns}")
    kin = r.section(data, "kinematics", {"period", "joints"})
    period = r.num(kin, "kinematics.period", lo=1e-4, hi=1e3)
    jd = kin.get("joints")
    if not isinstance(jd, dict):
        r.fail("kinematics.joints", f"expected a mapping of {', '.join(JOINTS)}")
    for k in jd:
        if k not in JOINTS:
            r.fail(f"kinematics.joints.{k}", f"unknown joint (expected one of: {', '.join(JOINTS)})")
    joints = {j: fourier(r, jd.get(j, {}), f"kinematics.joints.{j}", period) for j in JOINTS}
    th = r.section(data, "thorax", {"x", "z", "pitch_deg", "xd", "zd", "pitch_rate_deg",
                                    "warmup_path"}, required=False)
    thorax = (r.num(th, "thorax.x", default=0.0, lo=-1e3, hi=1e3),
              r.num(th, "thorax.z", default=0.0, lo=-1e3, hi=1e3),
              math.radians(r.num(th, "thorax.pitch_deg", default=0.0, lo=-180.0, hi=180.0)))
    rates = (r.num(th, "thorax.xd", default=0.0, lo=-1e3, hi=1e3),
             r.num(th, "thorax.zd", default=0.0, lo=-1e3, hi=1e3),
             math.radians(r.num(th, "thorax.pitch_rate_deg", default=0.0, lo=-1e6, hi=1e6)))
    path = warmup_path(r, th, thorax, period) if "warmup_path" in th else None
    if path is not None and mode != "free":
        r.fail("thorax.warmup_path", "only in free flight (mode: free): a tethered thorax is "
                                     "held still")
    tm = r.section(data, "time", {"steps_per_period", "periods", "warmup_periods"},
                   required=False)
    spp = r.num(tm, "time.steps_per_period", default=1000, lo=1, integer=True)
    periods = r.num(tm, "time.periods", default=1, lo=1, integer=True)
    warm = r.num(tm, "time.warmup_periods", default=2, lo=0, integer=True)
    if (periods + warm) * spp > MAX_STEPS:
        r.fail("time", f"expected at most {MAX_STEPS} steps in all")
    wk = r.section(data, "wake", {"shed_per_period", "periods", "core_radius", "shed_offset",
                                  "core_growth", "squire_delta", "rollups_per_period",
                                  "method", "tree_theta", "far_sums_per_period", "near_periods",
                                  "rollup_precision"},
                   required=False)
    shed = r.num(wk, "wake.shed_per_period", default=BUTTERFLY_SHED_PER_PERIOD, lo=1,
                 integer=True)
    if spp % shed:
        r.fail("wake.shed_per_period", f"the step T/{spp} must divide the shedding interval "
                                       f"T/{shed} (steps_per_period a multiple of it)")
    rollups = per_period(r, wk, "rollups_per_period", default_rollups(spp, shed), shed, spp)
    wake_periods = r.num(wk, "wake.periods", default=2.0, lo=0.0, lo_open=True)
    if wake_periods * shed * (ns + 1) > MAX_WAKE_VERTICES:
        r.fail("wake.periods", f"the wake would hold more than {MAX_WAKE_VERTICES} vertices")
    pf = butterfly.planform()
    core = r.num(wk, "wake.core_radius", default=BUTTERFLY_CORE * pf.mean_chord, lo=0.0,
                 lo_open=True)
    offset = r.num(wk, "wake.shed_offset", default=0.25, lo=0.0, lo_open=True, hi=1.0)
    if "core_growth" not in wk:
        wk = {**wk, "core_growth": BUTTERFLY_CORE_GROWTH}
    # the roll-up's default rate, not its value: a study of the roll-up keeps the far sums
    far_sums = per_period(r, wk, "far_sums_per_period", default_rollups(spp, shed), shed, spp)
    near = r.num(wk, "wake.near_periods", default=NEAR_PERIODS, lo=0.0, lo_open=True, hi=100.0)
    vortex = vortex_model(r, data, w, wk, nu, pf.mean_chord, spp // shed, spp // rollups,
                           BUTTERFLY_LOADS, spp // far_sums, max(1, math.ceil(near * shed - 1e-9)))
    sc = ButterflyScene(
        name=name, file=r.file, mode=mode, model=model, planform=pf, nc=nc, ns=ns,
        spacing=spacing, density=rho, speed=speed, viscosity=nu, joints=joints, period=period,
        steps_per_period=spp, periods=periods, warmup_periods=warm, shed_per_period=shed,
        wake_periods=wake_periods, core_radius=core, shed_offset=offset, thorax=thorax,
        thorax_rates=rates, arch=arch, raw=data, vortex=vortex, warmup_path=path,
        camber=camber_block(r, w, period, pf))
    if "search" in data:              # read by trim; checked here so that run finds a typo
        parse_search(data, r.file)
    if "torsion" in data:
        sc = dataclasses.replace(sc, torsion=torsion_block(r, data, sc, preset, rigid_scene))
    opts = output_block(r, data, periods * period, sc.dt)
    # in vacuum there is no vortex system: the block is checked, and asks for nothing
    return dataclasses.replace(sc, output=opts if rho > 0.0 else OutputOptions())


def per_period(r: Reader, wk: dict, key: str, default: int, shed: int, steps: int) -> int:
    """wake.<key>, events a period: a multiple of the rows shed a period (so that a shedding
    closes each interval) that divides the steps a period."""
    n = r.num(wk, f"wake.{key}", default=default, lo=1, integer=True)
    if n % shed or steps % n:
        r.fail(f"wake.{key}", f"expected a multiple of wake.shed_per_period ({shed}) that "
                              f"divides time.steps_per_period ({steps}), got {n}")
    return n


def default_rollups(steps: int, shed: int) -> int:
    """Roll-ups per period by default: the most, up to BUTTERFLY_ROLLUPS, that are a multiple
    of the rows shed per period and divide the steps per period (the shedding rate itself
    when it is above that)."""
    # shed itself divides steps (checked before): the list is never empty
    return max(n for n in range(shed, min(steps, max(BUTTERFLY_ROLLUPS, shed)) + 1, shed)
               if steps % n == 0)


def warmup_path(r: Reader, th: dict, thorax: tuple, period: float):
    """thorax.warmup_path: the thorax's path over the warm-up (trajectory.ThoraxPath): for x
    and z {rate: m/s, cos: [m], sin: [m]}, for pitch_deg the same in deg/s and deg; start:
    {x, z, pitch_deg}, where it passes at the release (default: the thorax's own)."""
    from ..engine.trajectory import Fourier, ThoraxPath

    key = "thorax.warmup_path"
    d = r.section(th, key, {"x", "z", "pitch_deg", "start"})
    st = r.section(d, f"{key}.start", {"x", "z", "pitch_deg"}, required=False)
    start = (r.num(st, f"{key}.start.x", default=thorax[0], lo=-1e3, hi=1e3),
             r.num(st, f"{key}.start.z", default=thorax[1], lo=-1e3, hi=1e3),
             math.radians(r.num(st, f"{key}.start.pitch_deg",
                                default=math.degrees(thorax[2]), lo=-180.0, hi=180.0)))
    rates, series = [], []
    for name, scale in (("x", 1.0), ("z", 1.0), ("pitch_deg", math.pi / 180.0)):
        c = r.section(d, f"{key}.{name}", {"rate", "cos", "sin"}, required=False)
        rates.append(scale * r.num(c, f"{key}.{name}.rate", default=0.0, lo=-1e4, hi=1e4))
        parts = []
        for part in ("cos", "sin"):
            v = c.get(part, [])
            if not isinstance(v, list) or len(v) > PATH_HARMONICS:
                r.fail(f"{key}.{name}.{part}", f"expected a list of at most {PATH_HARMONICS} "
                                               "amplitudes (harmonics 1, 2, ...)")
            parts.append(tuple(scale * r.num({f"{part}[{i}]": x}, f"{key}.{name}.{part}[{i}]",
                                             lo=-1e3, hi=1e3) for i, x in enumerate(v)))
        series.append(Fourier(0.0, parts[0], parts[1], period))
    return ThoraxPath(start, tuple(rates), tuple(series))
