"""Scene files: YAML -> validated, frozen dataclasses.

Every error is a SceneError that names the file, the key (dotted path) and what was expected.
Degrees exist only here: angles are converted to radians on the way in. Knows nothing of
Taichi.
"""
from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import kinematics, scene_file, wing
from .output_options import PLANES, FieldSpec, OutputOptions, VideoSpec
from .errors import SceneError


@dataclass(frozen=True)
class WingScene:
    """A ``model: wing`` scene: one rigid wing with a prescribed motion (SI units)."""

    name: str
    file: str
    density: float            # kg/m^3
    speed: float              # m/s, freestream along +x
    planform: wing.Planform
    nc: int
    ns: int                   # per half span when symmetric, else across the whole span
    spacing: str              # "uniform" | "cosine"
    symmetric: bool
    motion: kinematics.WingMotion
    dt: float                 # s
    duration: float           # s
    free_wake: bool
    shed_every: int
    wake_rows: int | None     # None: keep every row
    core_radius: float        # m, a wake line's core when shed
    shed_offset: float        # fraction of an interval's travel (aero.AeroConfig)
    arch: str                 # "cpu" | "gpu"
    raw: dict                 # the scene as read, for the copy in the output folder
    vortex: "VortexModel"     # cores, roll-up schedule and load model
    output: OutputOptions = OutputOptions()   # snapshots, fields, video, ParaView files
    camber: object = None     # camber.Camber, or None: a flat plate

    @property
    def steps(self) -> int:
        return int(math.floor(self.duration / self.dt + 1e-9)) + 1


# the roll-up's sums and the treecode's default opening angle: aero.WAKE_METHODS and
# kernels/treecode.THETA, repeated here because scenes know nothing of Taichi (a test ties them)
WAKE_METHODS = ("auto", "direct", "tree")
TREE_THETA = 0.3
# the roll-up's direct sum in mixed or double precision: aero.ROLLUP_PRECISIONS (a test ties them)
ROLLUP_PRECISIONS = ("mixed", "double")
# the butterfly's wake summed at the wing every step: the rows shed over the last 0.4 T
# (8 of the default 20 a period; docs/scenes.md, wake.near_periods)
NEAR_PERIODS = 0.4


@dataclass(frozen=True)
class VortexModel:
    """How the vortex lattice is regularised, rolled up and loaded (both models; SI).

    core_growth: d(r^2)/d(age) of a wake core, m^2/s: 4 alpha delta nu for Squire's growth
    (aero.SQUIRE_ALPHA), 0 for a fixed core; growth names it ("none" | "squire").
    bound_core: the core of the wing's own lattice, m. rollup_every: steps between the
    wake's roll-up evaluations; rollup_precision: its direct sum in "mixed" (float32 terms,
    float64 sums) or "double" precision. loads: "kutta_joukowski" | "normal" |
    "suction_analogy" (kernels/loads.py).
    far_every: steps between sums of the far wake's velocity at the wing, extrapolated in
    between (1: the whole wake summed every step); near_rows: the newest shed rows summed
    every step (taichi_flap/aero.py's multi-rate wake sum).
    """

    growth: str
    core_growth: float
    squire_delta: float
    bound_core: float
    rollup_every: int
    loads: str
    method: str = "auto"          # the roll-up's sum: WAKE_METHODS
    tree_theta: float = TREE_THETA    # the treecode's opening angle
    far_every: int = 1            # 1: the whole wake every step (near_rows then unused)
    near_rows: int = 1
    rollup_precision: str = "mixed"   # ROLLUP_PRECISIONS

    def summary(self) -> dict:
        return {"core_growth": self.growth, "squire_delta": self.squire_delta,
                "core_growth_m2_per_s": self.core_growth, "bound_core": self.bound_core,
                "rollup_every": self.rollup_every, "loads": self.loads,
                "wake_method": self.method, "tree_theta": self.tree_theta,
                "far_every": self.far_every, "near_rows": self.near_rows,
                "rollup_precision": self.rollup_precision}

    def aero_options(self) -> dict:
        """The aero.AeroConfig keywords of this model."""
        return dict(bound_core=self.bound_core, core_growth=self.core_growth,
                    rollup_every=self.rollup_every, loads=self.loads,
                    wake_method=self.method, tree_theta=self.tree_theta,
                    far_every=self.far_every, near_rows=self.near_rows,
                    rollup_precision=self.rollup_precision)


LOAD_MODELS = ("kutta_joukowski", "normal", "suction_analogy")   # aero.LOAD_MODELS


def _vortex_model(r: "_Reader", data: dict, wing_d: dict, wk: dict, nu: float, chord: float,
                  shed_every: int, rollup_every, loads_default: str, far_every: int = 1,
                  near_rows: int = 1) -> VortexModel:
    """The keys shared by both models: wing.core_radius, wake.core_growth, wake.squire_delta,
    wake.method, wake.tree_theta, wake.rollup_precision, the top-level loads; rollup_every,
    far_every and near_rows as the caller read them
    (rollup_every None: at each shedding)."""
    from .aero import SQUIRE_ALPHA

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


class _Reader:
    """Typed access to a nested mapping that reports errors with file and dotted key."""

    def __init__(self, file: str):
        self.file = file

    def fail(self, key: str, expected: str):
        raise SceneError(self.file, key, expected)

    def section(self, d: dict, key: str, allowed: set[str], required: bool = True) -> dict:
        v = d.get(key.rsplit(".", 1)[-1]) if d is not None else None
        if v is None:
            if required:
                self.fail(key, "missing section (expected a mapping)")
            return {}
        if not isinstance(v, dict):
            self.fail(key, f"expected a mapping, got {type(v).__name__}")
        self.only(v, key, allowed)
        return v

    def only(self, d: dict, key: str, allowed: set[str]):
        for k in d:
            if k not in allowed:
                where = f"{key}.{scene_file.key_text(k)}" if key else scene_file.key_text(k)
                self.fail(where, f"unknown key (expected one of: {', '.join(sorted(allowed))})")

    def num(self, d: dict, key: str, default=None, lo=None, lo_open=False, hi=None,
            integer=False) -> Any:
        name = key.rsplit(".", 1)[-1]
        if name not in d or d[name] is None:
            if default is None:
                self.fail(key, f"missing (expected {'an integer' if integer else 'a number'})")
            return default
        v = d[name]
        kind = "an integer" if integer else "a number"
        if isinstance(v, str):
            # scene_file reads unquoted 1e-3 as a float (YAML 1.2), so text here was quoted
            self.fail(key, f"expected {kind}, got a string {_short(v)} (write numbers without "
                           "quotes)")
        if (isinstance(v, bool) or not isinstance(v, (int, float))
                or (integer and not isinstance(v, int))):
            self.fail(key, f"expected {kind}, got {_short(v)}")
        try:
            finite = math.isfinite(v) and abs(v) < 1e100
        except OverflowError:
            finite = False
        if not finite:
            self.fail(key, f"expected {kind} of sensible size, got {_short(v)}")
        if lo is not None and (v <= lo if lo_open else v < lo):
            self.fail(key, f"expected a value {'>' if lo_open else '>='} {lo}, got {_short(v)}")
        if hi is not None and v > hi:
            self.fail(key, f"expected a value <= {hi}, got {_short(v)}")
        return int(v) if integer else float(v)

    def boolean(self, d: dict, key: str, default: bool) -> bool:
        name = key.rsplit(".", 1)[-1]
        v = d.get(name, default)
        if not isinstance(v, bool):
            self.fail(key, f"expected true or false, got {_short(v)}")
        return v

    def choice(self, d: dict, key: str, options, default=None) -> str:
        name = key.rsplit(".", 1)[-1]
        v = d.get(name, default)
        if v is None:
            self.fail(key, f"missing (expected one of: {', '.join(options)})")
        if v not in options:
            self.fail(key, f"expected one of: {', '.join(options)}, got {_short(v)}")
        return v

    def text(self, d: dict, key: str) -> str:
        v = d.get(key)
        if v is None:
            self.fail(key, "missing (expected a non-empty string)")
        if not isinstance(v, str) or not v.strip():
            self.fail(key, f"expected a non-empty string, got {_short(v)}")
        return v


def _short(v) -> str:
    """repr(v) in at most 40 characters, cheap whatever the size or depth of v."""
    return scene_file.short_repr(v, 40)


# Sizes beyond these would not fit this machine's memory or time; they are scene errors.
MAX_STEPS = 10_000_000
MAX_PANELS = 4_000                 # matrix and its segment scratch: ~3 panels^2 doubles
MAX_WAKE_VERTICES = 2_000_000      # wake rows x (spanwise panels + 1)
MAX_SNAPSHOTS = 10_000             # snapshots/NNNN.npz
# The butterfly's numerical defaults (docs/scenes.md says why; scenes/convergence/ measures
# them): rows shed per period, the wake core at shedding as a fraction of the mean chord,
# its growth, and the load model
BUTTERFLY_SHED_PER_PERIOD = 20
BUTTERFLY_CORE = 0.05
BUTTERFLY_CORE_GROWTH = "squire"
BUTTERFLY_LOADS = "normal"
BUTTERFLY_ROLLUPS = 200      # at most; see _default_rollups
_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9._-]*")

_MOTION_KEYS = {
    "steady": {"alpha_deg"},
    "impulsive": {"alpha_deg"},
    "heave": {"alpha_deg", "amplitude", "reduced_frequency"},
    "pitch": {"alpha_deg", "amplitude_deg", "reduced_frequency", "pivot"},
    "flap": {"alpha_deg", "amplitude_deg", "frequency"},
}


def read_yaml(path) -> dict:
    """The mapping in a scene file, read by scene_file.read (size, encoding, depth and
    duplicate-key limits; no anchors); SceneError for anything else."""
    data = scene_file.read(path)
    if data is None:
        raise SceneError(str(path), "", "the file is empty (expected a mapping at the top level)")
    if not isinstance(data, dict):
        raise SceneError(str(path), "", "expected a mapping at the top level, got "
                                        f"{type(data).__name__}")
    return data


def load(path, overrides: dict | None = None) -> WingScene:
    """Read and validate a scene file. ``overrides`` is merged into the mapping first
    (nested dicts merge), so tests and studies can shorten a shipped scene."""
    data = read_yaml(path)
    if overrides:
        data = merge(data, overrides)
    return parse(data, str(path))


def merge(base: dict, overrides: dict) -> dict:
    """``base`` with ``overrides`` merged in: nested mappings merge key by key, anything else
    replaces. Neither argument is modified."""
    out = dict(base)
    for k, v in overrides.items():
        out[k] = (merge(base[k], v) if isinstance(v, dict) and isinstance(base.get(k), dict)
                  else v)
    return out


def parse(data: dict, file: str = "<scene>"):
    """Validate a scene mapping (a WingScene or a flight.ButterflyScene); see docs/scenes.md
    for every key and default."""
    r = _Reader(file)
    model = r.choice(data, "model", ("wing", "butterfly"))
    try:
        if model == "butterfly":
            return _parse_butterfly(data, r)
        return _parse_wing(data, r)
    except (OverflowError, ZeroDivisionError) as exc:
        # a last resort for values each within its own limits whose combination overflows
        # (e.g. wake.periods with a motion frequency of 1e-307): a scene error, not a crash
        raise SceneError(file, "", "the values are too extreme to compute with "
                                   f"({str(exc)[:80]})") from None


def _name(data: dict, r: _Reader) -> str:
    name = r.text(data, "name")
    if not _NAME.fullmatch(name):
        r.fail("name", "expected letters, digits, '.', '_' or '-' (it names the output folder), "
                       f"got {_short(name)}")
    return name


def _parse_wing(data: dict, r: _Reader) -> WingScene:
    file = r.file
    r.only(data, "", {"name", "model", "fluid", "wing", "motion", "time", "wake", "arch",
                      "loads", "output"})
    name = _name(data, r)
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
    vortex = _vortex_model(r, data, w, wk, nu, c, shed_every, rollup_every, "kutta_joukowski")

    cam = _camber(r, w, motion.period if motion.periodic else None, planform)
    sc = WingScene(name=name, file=file, density=rho, speed=speed, planform=planform, nc=nc,
                   ns=ns, spacing=spacing, symmetric=symmetric, motion=motion, dt=dt,
                   duration=duration, free_wake=free, shed_every=shed_every, wake_rows=rows,
                   core_radius=core, shed_offset=offset, arch=arch, raw=data, vortex=vortex,
                   camber=cam)
    return dataclasses.replace(sc, output=_output(r, data, (sc.steps - 1) * dt, dt))


def _per_period(r: _Reader, wk: dict, key: str, default: int, shed: int, steps: int) -> int:
    """wake.<key>, events a period: a multiple of the rows shed a period (so that a shedding
    closes each interval) that divides the steps a period."""
    n = r.num(wk, f"wake.{key}", default=default, lo=1, integer=True)
    if n % shed or steps % n:
        r.fail(f"wake.{key}", f"expected a multiple of wake.shed_per_period ({shed}) that "
                              f"divides time.steps_per_period ({steps}), got {n}")
    return n


def _default_rollups(steps: int, shed: int) -> int:
    """Roll-ups per period by default: the most, up to BUTTERFLY_ROLLUPS, that are a multiple
    of the rows shed per period and divide the steps per period (the shedding rate itself
    when it is above that)."""
    # shed itself divides steps (checked before): the list is never empty
    return max(n for n in range(shed, min(steps, max(BUTTERFLY_ROLLUPS, shed)) + 1, shed)
               if steps % n == 0)


def _harmonics(r: _Reader, d: dict, key: str, unit: str, scale: float):
    """(mean, cos, sin) of a {mean, cos, sin} mapping given in ``unit``, times ``scale``."""
    r.only(d, key, {"mean", "cos", "sin"})
    mean = r.num(d, f"{key}.mean", default=0.0) * scale
    parts = []
    for part in ("cos", "sin"):
        v = d.get(part, [])
        if not isinstance(v, list):
            r.fail(f"{key}.{part}", f"expected a list of amplitudes in {unit} (harmonics 1, 2, "
                                    "...)")
        parts.append(tuple(scale * r.num({f"{part}[{i}]": x}, f"{key}.{part}[{i}]")
                           for i, x in enumerate(v)))
    return mean, parts[0], parts[1]


def _fourier(r: _Reader, d, key: str, period: float):
    from .trajectory import Fourier

    if not isinstance(d, dict):
        r.fail(key, "expected a mapping with mean, cos and sin (degrees)")
    return Fourier(*_harmonics(r, d, key, "degrees", math.pi / 180.0), period)


# the camber blocks: kind -> {key: (parameter, unit, scale to SI, default or None: required)}
# (taichi_flap.camber)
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


def _series(r: _Reader, v, key: str, unit: str, scale: float, period):
    """A camber parameter: a number, or {mean, cos, sin} in the given unit (harmonics of the
    period; a series needs one)."""
    from .camber import constant
    from .trajectory import Fourier

    if not isinstance(v, dict):
        return constant(r.num({key.rsplit(".", 1)[-1]: v}, key) * scale)
    mean, cos, sin = _harmonics(r, v, key, unit, scale)
    if (cos or sin) and period is None:
        r.fail(f"{key}", "a series in time needs a period: give wing.camber.period (the motion "
                         "has none)")
    return Fourier(mean, cos, sin, period or 1.0)


def _camber(r: _Reader, w: dict, period, planform):
    """wing.camber -> camber.Camber, or None (a flat wing). Heights are chord fractions of the
    local chord; the two-plane fold is a straight line given by its chord fractions at the root
    and the tip; every value is checked over the whole period."""
    from . import camber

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
        params[name] = _series(r, cd[k], f"{key}.{k}", unit, scale, period)
    if kind == "two_plane":
        fold = cd.get("fold", 0.5)
        ends = fold if isinstance(fold, list) else [fold, fold]
        if len(ends) != 2:
            r.fail(f"{key}.fold", "expected a chord fraction, or [root, tip] chord fractions")
        for name, v, where in (("fold_root", ends[0], "[0]"), ("fold_tip", ends[1], "[1]")):
            k = f"{key}.fold" + (where if isinstance(fold, list) else "")
            params[name] = _series(r, v, k, "a chord fraction", 1.0, period)
    cam = camber.Camber(kind, params)
    extremes = cam.extremes

    def bad(k, expected, value):
        r.fail(f"{key}.{k}", f"expected {expected}, got {_short(round(value, 6))} at its "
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


PATH_HARMONICS = 40     # at most, in a warm-up path's series


def _warmup_path(r: _Reader, th: dict, thorax: tuple, period: float):
    """thorax.warmup_path: the thorax's path over the warm-up (trajectory.ThoraxPath): for x
    and z {rate: m/s, cos: [m], sin: [m]}, for pitch_deg the same in deg/s and deg; start:
    {x, z, pitch_deg}, where it passes at the release (default: the thorax's own)."""
    from .trajectory import Fourier, ThoraxPath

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


def _parse_butterfly(data: dict, r: _Reader):
    from . import butterfly, multibody
    from .flight import JOINTS, ButterflyScene

    r.only(data, "", {"name", "model", "preset", "mode", "fluid", "body", "wing", "kinematics",
                      "thorax", "time", "wake", "arch", "loads", "torsion", "output",
                      "search"})
    name = _name(data, r)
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
    joints = {j: _fourier(r, jd.get(j, {}), f"kinematics.joints.{j}", period) for j in JOINTS}
    th = r.section(data, "thorax", {"x", "z", "pitch_deg", "xd", "zd", "pitch_rate_deg",
                                    "warmup_path"}, required=False)
    thorax = (r.num(th, "thorax.x", default=0.0, lo=-1e3, hi=1e3),
              r.num(th, "thorax.z", default=0.0, lo=-1e3, hi=1e3),
              math.radians(r.num(th, "thorax.pitch_deg", default=0.0, lo=-180.0, hi=180.0)))
    rates = (r.num(th, "thorax.xd", default=0.0, lo=-1e3, hi=1e3),
             r.num(th, "thorax.zd", default=0.0, lo=-1e3, hi=1e3),
             math.radians(r.num(th, "thorax.pitch_rate_deg", default=0.0, lo=-1e6, hi=1e6)))
    path = _warmup_path(r, th, thorax, period) if "warmup_path" in th else None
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
    rollups = _per_period(r, wk, "rollups_per_period", _default_rollups(spp, shed), shed, spp)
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
    far_sums = _per_period(r, wk, "far_sums_per_period", _default_rollups(spp, shed), shed, spp)
    near = r.num(wk, "wake.near_periods", default=NEAR_PERIODS, lo=0.0, lo_open=True, hi=100.0)
    vortex = _vortex_model(r, data, w, wk, nu, pf.mean_chord, spp // shed, spp // rollups,
                           BUTTERFLY_LOADS, spp // far_sums, max(1, math.ceil(near * shed - 1e-9)))
    sc = ButterflyScene(
        name=name, file=r.file, mode=mode, model=model, planform=pf, nc=nc, ns=ns,
        spacing=spacing, density=rho, speed=speed, viscosity=nu, joints=joints, period=period,
        steps_per_period=spp, periods=periods, warmup_periods=warm, shed_per_period=shed,
        wake_periods=wake_periods, core_radius=core, shed_offset=offset, thorax=thorax,
        thorax_rates=rates, arch=arch, raw=data, vortex=vortex, warmup_path=path,
        camber=_camber(r, w, period, pf))
    if "search" in data:              # read by trim; checked here so that run finds a typo
        from .studies.periodic import parse_search

        parse_search(data, r.file)
    if "torsion" in data:
        sc = dataclasses.replace(sc, torsion=_torsion(r, data, sc, preset))
    opts = _output(r, data, periods * period, sc.dt)
    # in vacuum there is no vortex system: the block is checked, and asks for nothing
    return dataclasses.replace(sc, output=opts if rho > 0.0 else OutputOptions())


def _times(r: _Reader, d: dict, key: str, t_end: float, dt: float) -> tuple[float, ...]:
    """A list of times (s) within the recording [0, t_end]."""
    v = d.get(key.rsplit(".", 1)[-1])
    if not isinstance(v, list) or not v or len(v) > MAX_SNAPSHOTS:
        r.fail(key, f"expected a list of 1 to {MAX_SNAPSHOTS} times in s, got {_short(v)}")
    out = []
    for i, x in enumerate(v):
        t = r.num({f"{key.rsplit('.', 1)[-1]}[{i}]": x}, f"{key}[{i}]")
        if not -0.5 * dt <= t <= t_end + 0.5 * dt:
            r.fail(f"{key}[{i}]", f"expected a time within the recording, 0 to {t_end:.6g} s, "
                                  f"got {t:.6g}")
        out.append(min(max(t, 0.0), t_end))
    return tuple(out)


def _every(r: _Reader, d: dict, key: str, t_end: float, dt: float) -> float:
    """An interval in s; one below the step dt is the step (a coarser run of the same scene,
    e.g. a convergence study's, keeps working)."""
    every = max(r.num(d, key, lo=0.0, lo_open=True), dt)
    if t_end / every + 1 > MAX_SNAPSHOTS:
        r.fail(key, f"expected at most {MAX_SNAPSHOTS} snapshots over the {t_end:.6g} s "
                    f"recorded, got one every {every:.6g} s")
    return every


def _range(r: _Reader, d: dict, key: str):
    """[lo, hi] in m, lo < hi, or None when absent."""
    name = key.rsplit(".", 1)[-1]
    if name not in d:
        return None
    v = d[name]
    if not isinstance(v, list) or len(v) != 2:
        r.fail(key, f"expected [lo, hi] in m, got {_short(v)}")
    lo = r.num({f"{name}[0]": v[0]}, f"{key}[0]", lo=-1e3, hi=1e3)
    hi = r.num({f"{name}[1]": v[1]}, f"{key}[1]", lo=-1e3, hi=1e3)
    if not lo < hi:
        r.fail(key, f"expected lo < hi, got [{lo:.6g}, {hi:.6g}]")
    return (lo, hi)


def _output(r: _Reader, data: dict, t_end: float, dt: float) -> OutputOptions:
    """The optional ``output:`` block (both models): snapshots, field, video, vtk."""
    from .snapshots import times_every

    out = r.section(data, "output", {"snapshots", "field", "video", "vtk"}, required=False)
    if not out:
        return OutputOptions()
    times = []
    if "snapshots" in out:
        sn = r.section(out, "output.snapshots", {"every", "times"})
        if ("every" in sn) == ("times" in sn):
            r.fail("output.snapshots", "expected one of every (s) or times (a list of s)")
        times += (times_every(_every(r, sn, "output.snapshots.every", t_end, dt), t_end)
                  if "every" in sn else list(_times(r, sn, "output.snapshots.times", t_end, dt)))
    field = None
    if "field" in out:
        f = r.section(out, "output.field", {"plane", "x", "y", "z", "slices", "spacing",
                                            "times"})
        plane = r.choice(f, "output.field.plane", PLANES, default="xz")
        a, b = ("xyz".index(c) for c in plane)
        normal = "xyz"[3 - a - b]
        ranges = {c: _range(r, f, f"output.field.{c}") for c in "xyz"}
        slices = r.num(f, "output.field.slices", default=7, lo=1, hi=1000, integer=True)
        spacing = (r.num(f, "output.field.spacing", lo=0.0, lo_open=True, hi=1e3)
                   if "spacing" in f else None)
        ftimes = _times(r, f, "output.field.times", t_end, dt) if "times" in f else ()
        if not ftimes and not times:
            r.fail("output.field", "expected times (a list of s), or output.snapshots to draw "
                                   "the field at")
        field = FieldSpec(plane=plane, depth=ranges[normal], slices=slices, spacing=spacing,
                          extent=(ranges[plane[0]], ranges[plane[1]]),
                          times=ftimes or tuple(times))
        times += list(field.times)
    video = None
    if "video" in out:
        v = r.section(out, "output.video", {"fps", "every", "size"})
        size = v.get("size", [1280, 720])
        if (not isinstance(size, list) or len(size) != 2
                or any(isinstance(x, bool) or not isinstance(x, int) for x in size)
                or not all(16 <= x <= 7680 and x % 2 == 0 for x in size)):
            r.fail("output.video.size", f"expected [width, height] in pixels, each an even "
                                        f"integer from 16 to 7680, got {_short(size)}")
        every = _every(r, v, "output.video.every", t_end, dt) if "every" in v else None
        if every is None and not times:
            r.fail("output.video", "expected every (s), or output.snapshots to make the frames of")
        video = VideoSpec(fps=r.num(v, "output.video.fps", default=30, lo=1, hi=240,
                                    integer=True), every=every, size=(size[0], size[1]))
        if every is not None:
            times += times_every(every, t_end)
    vtk = r.boolean(out, "output.vtk", False)
    if vtk and not times:
        r.fail("output.vtk", "expected snapshot times (output.snapshots, or a field's or a "
                             "video's): the ParaView files are the snapshots")
    # times that fall on the same step are one snapshot
    steps = sorted({int(round(t / dt)) for t in times})
    if len(steps) > MAX_SNAPSHOTS:
        r.fail("output", f"expected at most {MAX_SNAPSHOTS} snapshots in all")
    return OutputOptions(snapshot_times=tuple(n * dt for n in steps), field=field,
                         video=video, vtk=vtk)


def _same_flight(sc, preset: str) -> dict:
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


def _torsion(r: _Reader, data: dict, sc, preset: str):
    """The torsion block (section 5.2) of the butterfly scene sc: a passive feathering joint
    of one wing."""
    from . import torsion as tmod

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
                                               f"{_short(source)}")
        table = _rigid_feedforward(r, source, _same_flight(sc, preset), sc.steps_per_period)
        ff = "rigid"
    elif ff not in tmod.FEEDFORWARDS:
        r.fail("torsion.feedforward", f"expected one of: {', '.join(tmod.FEEDFORWARDS)}, or "
                                      f"{{from: DIR}} (a rigid run's output folder), got "
                                      f"{_short(ff)}")
    inertia = tmod.feathering_inertia(sc.model.wing)
    return tmod.Torsion(stiffness=K, damping=tmod.damping_coefficient(K, zeta, inertia),
                        inertia=inertia, damping_ratio=zeta, feedforward=ff,
                        initial_offset=offset, initial_rate=rate,
                        added_inertia=tmod.added_inertia_strip(sc.planform, sc.density),
                        ff_table=table, ff_source=source)


def _rigid_feedforward(r: _Reader, folder: str, same: dict, m: int) -> tuple:
    """The feathering torque tau_th over the first recorded period (m steps) of the rigid run
    in `folder` (a path from the current directory), after checking that it is a rigid run
    of this scene (`same`: _same_flight)."""
    from . import output

    key = "torsion.feedforward.from"
    try:
        summary, cols, table = output.read_run(folder)
    except (OSError, ValueError) as exc:
        r.fail(key, f"expected a run's output folder with summary.json, scene.resolved.yaml "
                    f"and timeseries.csv; {_short(folder)}: {str(exc)[:120]}")
    from .run_folder import scene_file

    path = scene_file(folder)
    try:
        raw = read_yaml(path)
        other = parse(raw, str(path))
    except (SceneError, OSError) as exc:
        r.fail(key, f"its {path.name} is not a valid scene: {str(exc)[:160]}")
    if (summary.get("model") != "butterfly" or "torsion" in summary or "torsion" in raw
            or not hasattr(other, "mode")):
        r.fail(key, f"expected a rigid (no torsion) butterfly run, {_short(folder)} is not")
    mine = _same_flight(other, raw.get("preset", "parantica_sita"))
    for k, v in same.items():
        if mine[k] != v:
            r.fail(key, f"expected a rigid run of this scene; {_short(folder)} has another {k}")
    if ("tau_th" not in cols or "step" not in cols or table.shape[0] < m
            or table[0, cols.index("step")] != 0):
        r.fail(key, f"expected a recorded period with a tau_th column in {_short(folder)}")
    return tuple(float(v) for v in table[:m, cols.index("tau_th")])
