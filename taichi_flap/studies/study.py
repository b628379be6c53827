"""A convergence study of a scene, from the command line's words to its three files.

``study_plan.plan`` turns ``--vary`` and ``--metric`` into validated levels (every level's scene is
loaded before anything runs, so a bad key or value is a SceneError up front); ``execute``
runs them (``runner``), reads each level's metrics from its summary, analyses every metric
(``converge``) and writes OUTDIR/convergence.csv, convergence.json and convergence.png, each
atomically.
"""
from __future__ import annotations

import io
import math
import sys

import numpy as np

from ..core.output import atomic_write, json_text
from . import converge, runner
from .study_plan import Plan, StudyError, metric_value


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


def summary_paths(summary: dict) -> list:
    """Every dotted path to a number in a summary (list items by their index)."""
    out = []

    def walk(node, prefix):
        if isinstance(node, dict):
            for k, v in node.items():
                walk(v, f"{prefix}{k}.")
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, f"{prefix}{i}.")
        elif isinstance(node, (int, float)) and not isinstance(node, bool):
            out.append(prefix[:-1])
    walk(summary, "")
    return out


def check_asked_metrics(metrics, summary: dict, level: int) -> None:
    """StudyError for an asked-for metric that the first finished level's summary.json does
    not hold as a number (a typo): the study stops there, its finished levels kept, rather
    than running every level for nothing."""
    import difflib

    for m in metrics:
        try:
            metric_value(summary, m)
        except (KeyError, TypeError) as exc:
            why = "not a number in" if isinstance(exc, TypeError) else "not in"
            near = difflib.get_close_matches(m, summary_paths(summary), n=3, cutoff=0.5)
            hint = f"; did you mean {', '.join(near)}?" if near else ""
            raise StudyError(f"metric {m[:60]!r}: {why} the summary.json of level "
                             f"{level:02d} (the first to finish){hint}") from None


def execute(p: Plan, workers: int | None = None, quiet: bool = False, executor=None,
            err=None) -> int:
    """Run a planned study and write its files. Returns the exit status: 0, or 1 when a level
    failed (its values are left out; the files are still written). The progress and notes go
    to ``err`` (stderr), the results to stdout."""
    err = err or sys.stderr
    say = (lambda s: None) if quiet else (lambda s: print(s, file=err, flush=True))
    tell = (lambda s: None) if quiet else (lambda s: print(s, flush=True))
    for n in p.notes:
        say(f"note: {n}")

    checked = []

    def on_done(oc, done, total):
        say(_progress_line(p, p.metrics, oc, done, total))
        if not checked and not p.default_metrics and oc.summary is not None and not oc.error:
            checked.append(oc.level.index)
            check_asked_metrics(p.metrics, oc.summary, oc.level.index)

    schedule = {}
    outcomes = runner.run_levels(p.levels, workers=workers, executor=executor, on_done=on_done,
                                 schedule=schedule)
    names, table, notes = _metric_table(p, outcomes)
    doc = document(p, outcomes, names, table, notes)
    doc["schedule"] = schedule or None
    text = json_text(doc)
    atomic_write(p.outdir / "convergence.csv", _csv(p, outcomes, names, table))
    atomic_write(p.outdir / "convergence.json", text)
    from . import plots

    plots.write_convergence_figure(p.outdir / "convergence.png", doc)
    for n in notes:
        say(f"note: {n}")
    busy = runner.busy_line(schedule)
    if busy:
        say(f"{busy} (the levels' own run times; the rest is the workers' start-up and "
            "waiting for the last level)")
    for m, a in doc["metrics"].items():
        tell(_result_line(m, a))
    for w in doc["warnings"]:
        print(f"warning: {w}", file=err)
    tell(f"wrote {p.outdir}/convergence.csv, convergence.json, convergence.png")
    return 1 if any(oc.error is not None for oc in outcomes) else 0
