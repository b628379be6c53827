"""A convergence study of a scene, from the command line's words to its three files.

``plan`` turns ``--vary`` and ``--metric`` into validated levels (every level's scene is
loaded before anything runs, so a bad key or value is a SceneError up front); ``execute``
runs them (``runner``), reads each level's metrics from its summary, analyses every metric
(``converge``) and writes OUTDIR/convergence.csv, convergence.json and convergence.png, each
atomically.
"""
from __future__ import annotations

import io
import math
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import scene as scene_mod
from ..errors import SceneError
from ..output import atomic_write, json_text
from . import converge, runner


class StudyError(ValueError):
    """A study that cannot be run as asked (a malformed --vary or --metric)."""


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
    """One --vary value read as a scene file reads it (taichi_flap/scene_file.py: YAML 1.2
    numbers, a quoted number stays text for the scene to reject)."""
    from ..scene_file import loads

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


_KEY = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*")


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
    if isinstance(sc, scene_mod.WingScene):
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
    from .. import scene_file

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
    from .. import scene_file

    path = Path(path)
    data = scene_file.read(path)
    r = scene_mod._Reader(str(path))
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


_METRIC = re.compile(r"[A-Za-z0-9_-]+(\.[A-Za-z0-9_-]+)*")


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


def _metric_table(p: Plan, outcomes) -> tuple[list, np.ndarray, list]:
    """Metric names kept, values (levels x metrics, NaN where missing), notes."""
    notes = []
    cols = []
    names = []
    for m in p.metrics:
        vals, missing, wrong = [], [], []
        for oc in outcomes:
            if oc.summary is None or oc.error is not None:   # a failed run's values: left out
                vals.append(math.nan)
                continue
            try:
                vals.append(metric_value(oc.summary, m))
            except KeyError:
                vals.append(math.nan)
                missing.append(oc.level.index)
            except TypeError:
                vals.append(math.nan)
                wrong.append(oc.level.index)
        have = [oc for oc in outcomes if oc.summary is not None and oc.error is None]
        if p.default_metrics and have and len(missing) + len(wrong) == len(have):
            notes.append(f"{m} is not in the summaries (skipped)")
            continue
        if missing:
            notes.append(f"{m} is missing from the summary of level(s) "
                         f"{', '.join(f'{i:02d}' for i in missing)}")
        if wrong:
            notes.append(f"{m} is not a number in level(s) "
                         f"{', '.join(f'{i:02d}' for i in wrong)}")
        names.append(m)
        cols.append(vals)
    table = np.array(cols, float).T if cols else np.zeros((len(outcomes), 0))
    return names, table, notes


def document(p: Plan, outcomes, names, table, notes) -> dict:
    """The study as convergence.json holds it."""
    key0 = p.varied[0][0]
    levels = []
    for i, oc in enumerate(outcomes):
        levels.append({"level": oc.level.index, "folder": oc.level.folder.name,
                       "values": oc.level.values, "h": float(p.h[i]),
                       "wall_s": oc.wall_s, "error": oc.error, "resumed": oc.resumed,
                       "metrics": {m: (None if not math.isfinite(table[i, j])
                                       else float(table[i, j]))
                                   for j, m in enumerate(names)}})
    metrics = {}
    for j, m in enumerate(names):
        metrics[m] = converge.analyse(p.h, table[:, j], sensitivity=p.sensitivity)
    warnings = [f"{m}: {w}" for m, a in metrics.items() for w in a["warnings"]]
    seen = set()
    for a in metrics.values():            # the same remark for every metric: once
        for n in a["notes"]:
            if n not in seen and not (p.sensitivity and n.startswith("sensitivity study")):
                seen.add(n)
                notes.append(n)
    failed = [oc for oc in outcomes if oc.error is not None]
    for oc in failed:
        warnings.append(f"level {oc.level.index:02d} failed: {oc.error}")
    return {
        "scene": p.scene_path, "name": p.name,
        "study": "sensitivity" if p.sensitivity else "refinement",
        "varied": [{"key": k, "values": v} for k, v in p.varied],
        "refinement": {"key": key0, "kind": p.rule, "h": converge.REFINEMENT_RULES[p.rule]},
        "settings": {"safety_factor": converge.SAFETY_FACTOR,
                     "asymptotic_tolerance": converge.ASYMPTOTIC_TOL,
                     "roundoff_relative": converge.ROUNDOFF_REL,
                     "reference": "Celik et al. 2008, J. Fluids Eng. 130, 078001; Roache 1994"},
        "levels": levels, "metrics": metrics, "notes": p.notes + notes,
        "warnings": warnings,
    }


def _csv(p: Plan, outcomes, names, table) -> str:
    keys = [k for k, _ in p.varied]
    buf = io.StringIO()
    buf.write(",".join(["level", "h", *keys, *names, "wall_s"]) + "\n")
    for i, oc in enumerate(outcomes):
        row = [f"{oc.level.index}", f"{p.h[i]:.12g}", *(str(oc.level.values[k]) for k in keys)]
        row += ["" if not math.isfinite(v) else repr(float(v)) for v in table[i]]
        row.append("" if oc.wall_s is None else f"{oc.wall_s:.3f}")
        buf.write(",".join(row) + "\n")
    return buf.getvalue()


def _progress_line(p: Plan, names_hint, oc, done, total) -> str:
    what = ", ".join(f"{k}={v}" for k, v in oc.level.values.items())
    head = f"level {oc.level.index:02d} [{what}] ({done}/{total})"
    if oc.summary is None:
        return f"{head}: failed: {oc.error}"
    vals = []
    for m in names_hint:
        try:
            vals.append(f"{m} = {metric_value(oc.summary, m):.6g}")
        except (KeyError, TypeError):
            pass
    how = "resumed" if oc.resumed else f"{oc.wall_s:.1f} s" if oc.wall_s is not None else "done"
    tail = f"; numerical failure: {oc.error}" if oc.error else ""
    return f"{head}: {how}; " + ", ".join(vals) + tail


def _pct(x) -> str:
    return f"{100.0 * x:.3g} %"


def _result_line(m: str, a: dict) -> str:
    if (a["levels_used"] or 0) < 2:
        return f"{m}: fewer than two values"
    if a["study"] == "sensitivity":
        sp = a.get("spread") or {}
        rel = sp.get("relative")
        return (f"{m}: sensitivity, spread {sp.get('max_minus_min', float('nan')):.4g}"
                + (f" ({_pct(rel)} of the value at the smallest parameter)" if rel is not None
                   else ""))
    if "difference" in a:
        return f"{m}: two levels, finest minus coarser = {a['difference']['fine_minus_coarse']:.4g}"
    c = a["classification"]
    if a["extrapolated"] is None:
        return f"{m}: {c}" + (f" (R = {a['R']:.3g})" if a["R"] is not None else "")
    text = f"{m}: {c}"
    if a["R"] is not None:
        text += f" (R = {a['R']:.3g})"
    if a["observed_order"] is not None:
        text += f", p = {a['observed_order']:.3g}"
    text += f", extrapolated {a['extrapolated']:.6g}"
    if a["gci_fine"] is not None:
        text += f", GCI_fine {_pct(a['gci_fine'])}"
    return text


def execute(p: Plan, workers: int | None = None, quiet: bool = False, executor=None,
            err=None) -> int:
    """Run a planned study and write its files. Returns the exit status: 0, or 1 when a level
    failed (its values are left out; the files are still written)."""
    err = err or sys.stderr
    say = (lambda s: None) if quiet else (lambda s: print(s, file=err, flush=True))
    for n in p.notes:
        say(f"note: {n}")

    def on_done(oc, done, total):
        say(_progress_line(p, p.metrics, oc, done, total))

    outcomes = runner.run_levels(p.levels, workers=workers, executor=executor, on_done=on_done)
    names, table, notes = _metric_table(p, outcomes)
    doc = document(p, outcomes, names, table, notes)
    text = json_text(doc)
    atomic_write(p.outdir / "convergence.csv", _csv(p, outcomes, names, table))
    atomic_write(p.outdir / "convergence.json", text)
    from . import plots

    plots.write_convergence_figure(p.outdir / "convergence.png", doc)
    for n in notes:
        say(f"note: {n}")
    for m, a in doc["metrics"].items():
        say(_result_line(m, a))
    for w in doc["warnings"]:
        print(f"warning: {w}", file=err)
    say(f"wrote {p.outdir}/convergence.csv, convergence.json, convergence.png")
    return 1 if any(oc.error is not None for oc in outcomes) else 0
