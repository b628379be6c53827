"""The plan of a convergence study: the command line's ``--vary`` and ``--metric`` (or a study
file of scenes/convergence/) turned into validated levels, every level's scene loaded before
anything runs, so that a bad key or value is a StudyError or SceneError up front; and the
metrics read back from a level's summary (metric_value). study.py runs the plan.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import scene as scene_mod
from ..core.errors import SceneError
from ..engine.config import WingScene
from ..scene.reader import Reader
from . import converge, runner

class StudyError(ValueError):
    """A study that cannot be run as asked (a malformed --vary or --metric)."""

_KEY = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*")

_METRIC = re.compile(r"[A-Za-z0-9_-]+(\.[A-Za-z0-9_-]+)*")

@dataclass
class Plan:
    scene_path: str
    name: str
    varied: list                      # [(dotted key, [values as given])]
    rule: str                         # converge.REFINEMENT_RULES key of the first key
    levels: list                      # runner.Level, coarsest first
    h: np.ndarray                     # per level, coarsest first
    metrics: list                     # summary.json paths
    default_metrics: bool             # metrics chosen by the model (skip missing ones)
    outdir: Path
    notes: list = field(default_factory=list)

    @property
    def sensitivity(self) -> bool:
        return self.rule == "parameter"

def _scalar(text: str, what: str):
    """One --vary value read as a scene file reads it (taichi_flap/scene/scene_file.py: YAML 1.2
    numbers, a quoted number stays text for the scene to reject)."""
    from ..scene.scene_file import loads

    t = text.strip()
    if not t:
        raise StudyError(f"{what}: empty value")
    try:
        v = loads(t, what)
    except SceneError:
        raise StudyError(f"{what}: {t[:40]!r} is not a YAML scalar") from None
    if v is None or isinstance(v, (list, dict)):
        raise StudyError(f"{what}: {t[:40]!r} is not a scalar value")
    return v

def parse_vary(texts) -> list:
    """``["KEY=V1,V2,..."]`` -> ``[(KEY, [V1, V2, ...])]``, checked by check_varied."""
    out = []
    for text in texts or []:
        key, eq, rest = text.partition("=")
        key = key.strip()
        if not eq or not _KEY.fullmatch(key):
            raise StudyError(f"--vary {text!r}: expected KEY=V1,V2,... with KEY a dotted scene "
                             "key such as wing.panels.spanwise")
        out.append((key, [_scalar(v, f"--vary {key}") for v in rest.split(",")]))
    return check_varied(out, "--vary ")

def check_varied(varied: list, prefix: str = "") -> list:
    """The varied keys [(KEY, [V1, V2, ...])]: at least one, keys distinct and dotted, at
    least two values each and the same number for every key (StudyError, each message
    starting with prefix + the key)."""
    if not varied:
        raise StudyError(f"expected at least one {prefix or 'vary '}KEY=V1,V2,...")
    seen = set()
    for key, values in varied:
        if not _KEY.fullmatch(key):
            raise StudyError(f"{prefix}{key}: expected a dotted scene key such as "
                             "wing.panels.spanwise")
        if key in seen:
            raise StudyError(f"{prefix}{key}: given twice")
        seen.add(key)
        if len(values) < 2:
            raise StudyError(f"{prefix}{key}: expected at least two values, got {len(values)}")
    key0, n = varied[0][0], len(varied[0][1])
    for key, values in varied[1:]:
        if len(values) != n:
            raise StudyError(f"{prefix}{key}: {len(values)} values, but {key0} has {n} (the "
                             "keys refine together, level by level)")
    try:
        converge.refinement(key0, varied[0][1])
    except ValueError as exc:
        raise StudyError(f"{prefix}{key0}: {exc}") from None
    return varied

def nested(key: str, value) -> dict:
    """``("wake.core_radius", 0.01)`` -> ``{"wake": {"core_radius": 0.01}}``."""
    d = value
    for part in reversed(key.split(".")):
        d = {part: d}
    return d

def _folder_name(index: int, values: dict) -> str:
    parts = ",".join(f"{k}={v}" for k, v in values.items())
    return f"level_{index:02d}_" + re.sub(r"[^A-Za-z0-9._=,+-]", "_", parts)

def default_metrics(sc) -> list:
    """The metrics of a study when none are asked for, by model."""
    if isinstance(sc, WingScene):
        out = ["final.CL", "final.CD"]
        if sc.motion.kind == "steady":
            out.append("steady.CL_alpha_per_rad")
        if sc.motion.periodic:
            out.append("CL_amplitude")
        return out
    if sc.mode == "tethered":
        return ["mean_L", "mean_D", "mean_M", "peak_L"]
    # free flight: the thorax state after the first recorded period
    return ["period_states.1.th_t", "period_states.1.z", "period_states.1.xd"]

def metric_value(summary: dict, path: str) -> float:
    """The number at a dotted path of a summary (an integer part indexes a list, e.g.
    ``period_states.1.z``). KeyError when it is not there, TypeError when not a number."""
    node = summary
    for part in path.split("."):
        if isinstance(node, dict):
            if part not in node:
                raise KeyError(path)
            node = node[part]
        elif isinstance(node, list):
            try:
                node = node[int(part)]
            except (ValueError, IndexError):
                raise KeyError(path) from None
        else:
            raise KeyError(path)
    if node is None:
        raise KeyError(path)
    if isinstance(node, bool) or not isinstance(node, (int, float)):
        raise TypeError(f"{path} is not a number")
    return float(node)

def is_study_file(path) -> bool:
    """Whether a YAML file is a study file (a mapping with a top-level ``study``) rather than
    a scene. SceneError when it cannot be read."""
    from ..scene import scene_file

    data = scene_file.read(path)
    return isinstance(data, dict) and "study" in data

def plan_file(path, metric_names=None, outdir=None) -> Plan:
    """A study from a study file (scenes/convergence/*.yaml, docs/converge.md):

        study:
          scene: ../tethered.yaml          # the base scene, relative to this file
          set: {time: {warmup_periods: 2}} # overrides of every level (optional)
          vary:                            # keys refined together, one value per level
            wake.shed_per_period: [10, 20, 50, 100, 200]
          metrics: [mean_L, mean_D]        # optional; --metric adds to them

    SceneError naming this file and the study's key for anything malformed in it (its base
    scene's own errors name the base scene). The default output folder is
    runs/convergence/<file name>/."""
    from ..scene import scene_file

    path = Path(path)
    data = scene_file.read(path)
    r = Reader(str(path))
    if not isinstance(data, dict):
        r.fail("", "expected a mapping with study")
    r.only(data, "", {"study"})
    st = data.get("study")
    if not isinstance(st, dict):
        r.fail("study", "expected a mapping with scene and vary")
    r.only(st, "study", {"scene", "set", "vary", "metrics"})
    name = st.get("scene")
    if not isinstance(name, str) or not name.strip():
        r.fail("study.scene", "expected the base scene's file name, relative to this file")
    scene_path = path.parent / name
    if not scene_path.is_file():
        r.fail("study.scene", f"no such file: {scene_file.short_repr(str(scene_path), 80)}")
    fixed = st.get("set", {})
    if not isinstance(fixed, dict):
        r.fail("study.set", "expected a mapping of scene keys")
    if fixed:
        try:
            scene_mod.load(scene_path, fixed)
        except SceneError as exc:
            r.fail(f"study.set.{exc.key}" if exc.key else "study.set", exc.expected)
    vary = st.get("vary")
    if not isinstance(vary, dict) or not vary:
        r.fail("study.vary", "expected a mapping of dotted scene keys to lists of values")
    varied = []
    for key, values in vary.items():
        where = f"study.vary.{scene_file.key_text(key)}"
        if not isinstance(values, list) or not all(
                isinstance(v, (int, float, str, bool)) for v in values):
            r.fail(where, "expected a list of values")
        varied.append((str(key), list(values)))
    try:
        check_varied(varied)
    except StudyError as exc:
        r.fail("study.vary", str(exc))
    metrics = st.get("metrics", [])
    if not isinstance(metrics, list) or not all(isinstance(m, str) for m in metrics):
        r.fail("study.metrics", "expected a list of dotted summary.json paths")
    try:
        check_metrics(metrics, prefix="")
    except StudyError as exc:
        r.fail("study.metrics", str(exc))
    names = list(metrics) + [m for m in (metric_names or []) if m not in metrics]
    out = Path(outdir) if outdir else Path("runs") / "convergence" / path.stem
    return _plan(scene_path, varied, names, out, base=fixed)

def check_metrics(names, prefix: str = "--metric ") -> list:
    """The metric names, stripped, without repeats; StudyError (its message starting with
    prefix) for one that is not a dotted summary.json path."""
    out = []
    for m in names or []:
        m = m.strip()
        if not _METRIC.fullmatch(m):
            raise StudyError(f"{prefix}{m[:40]!r}: expected a dotted summary.json path such as "
                             "final.CL or period_states.1.z")
        if m not in out:
            out.append(m)
    return out

def plan(scene_path, vary_texts, metric_names=None, outdir=None) -> Plan:
    """Validate a study from the command line's words: parse the --vary and --metric words,
    then _plan."""
    return _plan(scene_path, parse_vary(vary_texts), metric_names, outdir)

def _plan(scene_path, varied, metric_names=None, outdir=None, base=None) -> Plan:
    """Validate a study of the checked varied keys [(KEY, [values])]: load every level's
    scene (with the fixed overrides ``base`` first; SceneError for a bad key or value, naming
    the level), order the levels from coarsest to finest by h."""
    n = len(varied[0][1])
    key0, values0 = varied[0]
    h, rule = converge.refinement(key0, values0)
    metrics = check_metrics(metric_names)
    raw_levels = []
    for i in range(n):
        values = {k: vals[i] for k, vals in varied}
        overrides: dict = dict(base or {})
        for k, v in values.items():
            overrides = scene_mod.merge(overrides, nested(k, v))
        try:
            sc = scene_mod.load(scene_path, overrides)
        except SceneError as exc:
            what = ", ".join(f"{k}={v}" for k, v in values.items())
            raise SceneError(exc.file, exc.key, f"{exc.expected} (level {what})") \
                from None
        raw_levels.append((float(h[i]), values, overrides, sc))
    raw_levels.sort(key=lambda t: -t[0])
    name = raw_levels[0][3].name
    out = Path(outdir) if outdir else Path("runs") / f"{name}-converge"
    levels = [runner.Level(i, values, overrides, sc, out / _folder_name(i, values))
              for i, (_, values, overrides, sc) in enumerate(raw_levels)]
    defaults = not metrics
    plan_ = Plan(scene_path=str(scene_path), name=name, varied=varied, rule=rule,
                 levels=levels, h=np.array([t[0] for t in raw_levels]),
                 metrics=metrics or default_metrics(raw_levels[0][3]),
                 default_metrics=defaults, outdir=out)
    if rule == "truncation":
        plan_.notes.append(f"{key0} sets the wake length kept: h = L_finest / L measures a "
                           "truncation, whose error need not follow a power law of h")
    if rule == "parameter":
        plan_.notes.append(f"{key0} is a physical parameter: this is a sensitivity study; its "
                           "limit is not the answer, so no converged value is claimed")
    return plan_
