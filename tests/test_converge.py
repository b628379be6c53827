"""Convergence studies (taichi_flap/studies): the numbers on sequences with a known answer,
the classification of bad sequences, the command line end to end (files, bad input,
resuming) and the steady AR 4 lift slope extrapolated under mesh refinement."""
import json
import math
import os

import numpy as np
import pytest

from conftest import SCENES
from taichi_flap import cli
from taichi_flap.studies import converge as cv
from taichi_flap.studies import study_plan

AR4 = str(SCENES / "validation" / "steady_ar4.yaml")
PHI0, C = 3.0, 0.01


def seq(h, p, phi0=PHI0, c=C, sign=None):
    h = np.asarray(h, float)
    s = 1.0 if sign is None else np.array([sign ** k for k in range(h.size)])
    return phi0 + c * s * h ** p


# ---- the numbers ---------------------------------------------------------------------------

@pytest.mark.parametrize("p", [0.5, 1.0, 2.0, 3.3])
@pytest.mark.parametrize("h", [(4.0, 2.0, 1.0), (1.0, 0.6, 0.25), (1.0, 0.05, 0.04),
                               (8.0, 4.0, 2.0, 1.0)],
                         ids=["ratio2", "ratio2.4-1.67", "ratio1.25-20", "ratio2-4levels"])
def test_power_law_recovers_order_limit_and_gci(h, p):
    """phi = phi0 + C h^p: p and phi0 to 1e-6, GCI_fine = Fs |phi1 - phi0| / |phi1| (exact
    for this error model), the asymptotic check within 10 % of 1, monotone. The third h
    (r21 = 1.25, r32 = 20) is where Celik's fixed point does not contract (bisection)."""
    phi = seq(h, p)
    a = cv.analyse(h, phi)
    f1 = phi[-1]
    assert a["classification"] == "monotone" and a["non_monotone"] is False
    assert a["observed_order"] == pytest.approx(p, abs=1e-6)
    assert a["extrapolated"] == pytest.approx(PHI0, abs=1e-6)
    assert a["gci_fine"] == pytest.approx(1.25 * abs(f1 - PHI0) / abs(f1), rel=1e-6)
    assert a["asymptotic_ratio"] == pytest.approx(1.0, abs=0.1)
    assert a["in_asymptotic_range"] is True
    assert a["warnings"] == []
    if len(h) == 4:
        assert a["order_next_triple"] == pytest.approx(p, abs=1e-6) and a["order_stable"]


def test_fixed_point_and_bisection_agree_with_the_closed_form():
    """Constant ratio: p = ln(e32 / e21) / ln r exactly; the order is independent of the order
    the levels come in."""
    h = np.array([1.0, 0.5, 0.25])
    phi = seq(h, 1.7)
    e32, e21 = phi[0] - phi[1], phi[1] - phi[2]
    assert cv.observed_order(h, phi) == pytest.approx(math.log(e32 / e21) / math.log(2), 1e-12)
    assert cv.observed_order(h[::-1], phi[::-1]) == pytest.approx(1.7, abs=1e-9)


def test_oscillatory_sequence_is_flagged_and_not_extrapolated():
    h = (1.0, 0.5, 0.25)
    a = cv.analyse(h, seq(h, 2.0, sign=-1))
    assert a["classification"] == "oscillatory" and a["R"] < 0
    assert a["extrapolated"] is None and a["gci_fine"] is None
    assert a["uncertainty_band"] > 0
    assert any(w.startswith("oscillatory") for w in a["warnings"])


def test_divergent_sequence_is_flagged():
    h = (1.0, 0.5, 0.25)
    a = cv.analyse(h, seq(h, -1.0))          # the error grows as h shrinks
    assert a["classification"] == "divergent" and a["R"] > 1
    assert a["observed_order"] is None and a["extrapolated"] is None
    assert any(w.startswith("divergent") for w in a["warnings"])


def test_non_constant_ratio_is_judged_per_unit_log_h():
    """h = 1, 0.6, 0.25 with p = 0.5 has R = 1.22 > 1 and still converges: the finest step in
    h is the larger one. The class and the order follow R ln(r32) / ln(r21)."""
    h = (1.0, 0.6, 0.25)
    phi = seq(h, 0.5)
    assert (phi[2] - phi[1]) / (phi[1] - phi[0]) > 1
    a = cv.analyse(h, phi)
    assert a["classification"] == "monotone"
    assert a["observed_order"] == pytest.approx(0.5, abs=1e-6)


def test_sign_change_anywhere_in_a_longer_sequence_is_non_monotone():
    """Monotone over the three finest levels, but the first difference has the other sign."""
    h = (8.0, 4.0, 2.0, 1.0)
    phi = np.array([2.0, *seq(h[1:], 2.0)])           # 2.0 then 4.6, 3.4, 3.1
    a = cv.analyse(h, phi)
    assert a["classification"] == "monotone"
    assert a["non_monotone"] is True
    assert a["in_asymptotic_range"] is False and a["order_stable"] is False
    assert any("non-monotone" in w for w in a["warnings"])
    assert cv.non_monotone(seq(h, 2.0)) is False


def test_round_off_two_levels_and_missing_values():
    h = (4.0, 2.0, 1.0)
    a = cv.analyse(h, [1.0, 1.0 + 1e-15, 1.0])
    assert a["classification"] == "converged to round-off" and a["extrapolated"] == 1.0
    b = cv.analyse((2.0, 1.0), [1.0, 1.1])
    assert b["difference"]["fine_minus_coarse"] == pytest.approx(0.1)
    assert b["observed_order"] is None and b["extrapolated"] is None
    c = cv.analyse((8.0, 4.0, 2.0, 1.0), [np.nan, *seq((4.0, 2.0, 1.0), 2.0)])
    assert c["levels_used"] == 3 and c["extrapolated"] == pytest.approx(PHI0, abs=1e-9)


def test_sensitivity_reports_the_spread_not_a_limit():
    h, rule = cv.refinement("wake.core_radius", [0.004, 0.001, 0.002])
    assert rule == "parameter" and list(h) == [4.0, 1.0, 2.0]
    a = cv.analyse(h, [1.03, 1.0, 1.01], sensitivity=True)
    assert a["study"] == "sensitivity" and a["extrapolated"] is None
    assert a["spread"]["max_minus_min"] == pytest.approx(0.03)
    assert a["spread"]["relative"] == pytest.approx(0.03)


def test_refinement_h_per_kind_of_key():
    h, rule = cv.refinement("wing.panels.spanwise", [8, 32, 16])
    assert rule == "count" and list(h) == [4.0, 1.0, 2.0]
    h, rule = cv.refinement("wake.periods", [1, 2, 4])
    assert rule == "truncation" and list(h) == [4.0, 2.0, 1.0]
    h, rule = cv.refinement("time.dt", [0.1, 0.05, 0.025])
    assert rule == "interval" and list(h) == pytest.approx([4.0, 2.0, 1.0])
    for bad in ([4, 4, 8], [0, 4, 8], ["a", "b"]):
        with pytest.raises(ValueError):
            cv.refinement("wing.panels.spanwise", bad)


def test_metric_paths_index_lists_and_report_missing_keys():
    s = {"final": {"CL": 0.3}, "period_states": [{"z": 0.0}, {"z": -0.01}], "flag": True}
    assert study_plan.metric_value(s, "final.CL") == 0.3
    assert study_plan.metric_value(s, "period_states.1.z") == -0.01
    assert study_plan.metric_value(s, "period_states.-1.z") == -0.01
    for missing in ("final.CD", "period_states.5.z", "final.CL.x"):
        with pytest.raises(KeyError):
            study_plan.metric_value(s, missing)
    with pytest.raises(TypeError):
        study_plan.metric_value(s, "flag")


# ---- the command line ----------------------------------------------------------------------

def one_line_error(capsys):
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    return err


@pytest.mark.parametrize("vary,expected", [
    (["wing.panels.spanwse=4,8,16"], "wing.panels.spanwse"),          # unknown key
    (["wing.panels.spanwise=4,8,2.5"], "wing.panels.spanwise"),       # the last level is bad
    (["wing.panels.spanwise=4,8", "wing.panels.chordwise=2,4,8"], "values, but"),
    (["wing.panels.spanwise=4"], "at least two"),
    (["wing.panels.spanwise"], "KEY=V1,V2"),
    (["wing.panels.spanwise=8,8,16"], "distinct"),
])
def test_bad_vary_exits_2_with_one_line_before_anything_runs(tmp_path, capsys, vary,
                                                             expected):
    out = tmp_path / "study"
    argv = ["converge", AR4, "-o", str(out), "--quiet"]
    for v in vary:
        argv += ["--vary", v]
    assert cli.main(argv) == 2
    err = one_line_error(capsys)
    assert expected in err
    assert not out.exists()


@pytest.fixture(scope="module")
def spanwise_study(tmp_path_factory):
    """The steady AR 4 wing at 4, 8, 16 spanwise strips, two worker processes."""
    out = tmp_path_factory.mktemp("conv") / "ar4"
    rc = cli.main(["converge", AR4, "--vary", "wing.panels.spanwise=16,4,8", "--workers", "2",
                   "-o", str(out), "--quiet"])
    return rc, out


def test_cli_end_to_end_writes_the_three_files(spanwise_study):
    rc, out = spanwise_study
    assert rc == 0
    rows = (out / "convergence.csv").read_text().splitlines()
    assert rows[0].split(",") == ["level", "h", "wing.panels.spanwise", "final.CL",
                                  "final.CD", "steady.CL_alpha_per_rad", "wall_s"]
    assert [r.split(",")[:3] for r in rows[1:]] == [["0", "4", "4"], ["1", "2", "8"],
                                                   ["2", "1", "16"]]
    doc = json.loads((out / "convergence.json").read_text())
    assert doc["study"] == "refinement" and doc["refinement"]["kind"] == "count"
    assert [lv["values"]["wing.panels.spanwise"] for lv in doc["levels"]] == [4, 8, 16]
    a = doc["metrics"]["steady.CL_alpha_per_rad"]
    assert a["values"][-1] == pytest.approx(3.6011, abs=5e-4)
    assert a["classification"] in ("monotone", "oscillatory", "divergent")
    assert (out / "convergence.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # how busy the workers were: the levels' own run times, which two workers' time bounds
    sched = doc["schedule"]
    assert sched["workers"] == 2 and 0.0 < sched["busy"] <= 1.0
    assert sum(lv["wall_s"] for lv in doc["levels"]) <= 2 * sched["wall_s"]
    assert not list(out.glob(".*"))                         # no temporary files left
    threads = max(1, (os.cpu_count() or 1) // 2)
    for lv in doc["levels"]:
        folder = out / lv["folder"]
        assert folder.name.startswith(f"level_{lv['level']:02d}_wing.panels.spanwise=")
        meta = json.loads((folder / "level.json").read_text())
        assert meta["overrides"] == {"wing": {"panels": {"spanwise": lv["values"][
            "wing.panels.spanwise"]}}}
        assert meta["pid"] != os.getpid() and meta["taichi_threads"] == threads
        s = json.loads((folder / "summary.json").read_text())
        assert s["mesh"]["spanwise"] == lv["values"]["wing.panels.spanwise"]
        assert (folder / "timeseries.csv").exists() and (folder / "scene.yaml").exists()


def test_a_second_invocation_runs_nothing_again(spanwise_study, capsys, monkeypatch):
    rc, out = spanwise_study
    before = {p: p.stat().st_mtime_ns for p in out.glob("level_*/*")}

    def no_runs(*a, **k):
        raise AssertionError("a finished level was run again")

    monkeypatch.setattr("taichi_flap.studies.runner.run_level", no_runs)
    capsys.readouterr()
    assert cli.main(["converge", AR4, "--vary", "wing.panels.spanwise=4,8,16",
                     "--workers", "1", "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert err.count("resumed") == 3
    assert {p: p.stat().st_mtime_ns for p in out.glob("level_*/*")} == before
    doc = json.loads((out / "convergence.json").read_text())
    assert all(lv["resumed"] for lv in doc["levels"])


def test_a_changed_level_runs_again(spanwise_study):
    """A folder whose level.json holds other overrides, or another scene, or whose summary
    records an error, is not taken as done."""
    import dataclasses

    from taichi_flap import scene
    from taichi_flap.studies import runner

    _, out = spanwise_study
    lv = study_plan.plan(AR4, ["wing.panels.spanwise=4,8,16"], None, out).levels[0]
    assert runner.finished(lv) is not None
    other = dataclasses.replace(lv, overrides={"wing": {"panels": {"spanwise": 5}}})
    assert runner.finished(other) is None
    changed = scene.load(AR4, {"wing": {"panels": {"spanwise": 4}}, "wake": {"core_radius": 2e-4}})
    assert runner.finished(dataclasses.replace(lv, scene=changed)) is None
    s = json.loads((lv.folder / "summary.json").read_text())
    try:
        (lv.folder / "summary.json").write_text(json.dumps({**s, "error": "step 3: nan"}))
        assert runner.finished(lv) is None
    finally:
        (lv.folder / "summary.json").write_text(json.dumps(s))


def test_a_failed_level_exits_1_and_is_left_out_of_the_study(tmp_path, capsys, monkeypatch):
    """A numerical failure in the finest level (its circulation made NaN): exit 1, the other
    levels are reported, the failure is named in the JSON and on stderr, and the level runs
    again next time (its summary records the error)."""
    from taichi_flap.engine import evaluation

    real_totals = evaluation.totals

    def failing_totals(self, gamma, *rest):      # the solved circulation, finest level only
        return real_totals(self, gamma * np.nan if gamma.size == 4 * 16 else gamma, *rest)

    monkeypatch.setattr(evaluation, "totals", failing_totals)
    out = tmp_path / "fail"
    argv = ["converge", AR4, "--vary", "wing.panels.spanwise=4,8,16", "--workers", "1",
            "--metric", "steady.CL_alpha_per_rad", "-o", str(out), "--quiet"]
    assert cli.main(argv) == 1
    err = capsys.readouterr().err
    assert "level 02 failed" in err
    doc = json.loads((out / "convergence.json").read_text())
    assert doc["levels"][2]["error"] and doc["levels"][2]["metrics"] == {
        "steady.CL_alpha_per_rad": None}
    a = doc["metrics"]["steady.CL_alpha_per_rad"]
    assert a["levels_used"] == 2 and a["values"][2] is None
    from taichi_flap.studies import runner
    lv = study_plan.plan(AR4, ["wing.panels.spanwise=4,8,16"], None, out).levels
    assert runner.finished(lv[0]) and runner.finished(lv[1]) and not runner.finished(lv[2])


def test_a_metric_typo_stops_the_study_at_its_first_level_with_exit_2(tmp_path, capsys):
    """--metric steady.CL_alpha (not a key of the summary): the study stops when its first
    level finishes, with one line that names the metric and the nearest keys, and runs no
    other level (one worker: the levels run one at a time, finest first)."""
    out = tmp_path / "typo"
    argv = ["converge", AR4, "--vary", "wing.panels.spanwise=4,8,16", "--workers", "1",
            "--metric", "steady.CL_alpha", "-o", str(out), "--quiet"]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "metric 'steady.CL_alpha': not in the summary.json" in err[0]
    assert "steady.CL_alpha_per_rad" in err[0]                  # the nearest key
    assert len(list(out.glob("level_*/summary.json"))) == 1
    assert not (out / "convergence.json").exists()


def test_the_steady_ar4_lift_slope_extrapolates_to_the_converged_lattice(tmp_path):
    """Chordwise and spanwise panels refined together, 2 x 8, 4 x 16, 8 x 32 (cosine spacing),
    extrapolate the steady CL_alpha of the AR 4 flat plate to within 0.5 % of the converged
    value, from below; the sequence is monotone with an observed order near 2.

    Source: "taichi_flap reference notes, shared/reference/uvlm.md table 1: converged linear
    vortex-lattice CL_alpha of flat rectangular wings, horseshoe lattice, planar wake,
    cosine spacing, converged to 4 digits at 32-256 strips; AR 4: 3.612".

    Measured: 3.59266, 3.60113, 3.60321, p = 2.03, extrapolated 3.60388 (-0.22 %). The rest
    is not the mesh: the steady criterion stops with about 20 chords of wake (an infinite
    wake adds about 0.003) and alpha = 5 deg is not a small angle (CL / alpha is 0.14 % below
    its small-angle value); see docs/converge.md. Spanwise refinement alone (8, 16, 32 at 4
    chordwise) is already converged in the span to 1e-4 and classifies as divergent: its
    differences are below the chordwise and wake errors."""
    out = tmp_path / "ar4"
    assert cli.main(["converge", AR4, "--vary", "wing.panels.chordwise=2,4,8",
                     "--vary", "wing.panels.spanwise=8,16,32",
                     "--metric", "steady.CL_alpha_per_rad", "--workers", "1",
                     "-o", str(out), "--quiet"]) == 0
    a = json.loads((out / "convergence.json").read_text())["metrics"]["steady.CL_alpha_per_rad"]
    assert a["classification"] == "monotone" and a["in_asymptotic_range"]
    assert 1.7 < a["observed_order"] < 2.3
    assert a["extrapolated"] == pytest.approx(3.612, rel=0.005)
    assert a["extrapolated"] < 3.612
    assert a["values"][-1] < a["extrapolated"]


def test_a_study_file_plans_its_levels_and_a_malformed_one_names_its_key(tmp_path, capsys):
    """A study file (scenes/convergence/) gives the base scene relative to itself, fixed
    overrides for every level and the keys refined together; its levels are the base scene
    with both applied, coarsest first, in runs/convergence/<file name>/ by default. A study
    file with a wrong key exits 2 with one line naming the file and the key; every shipped
    study plans (its levels all load)."""
    f = tmp_path / "spanwise.yaml"
    f.write_text(f"study:\n  scene: {AR4}\n  set: {{time: {{dt: 0.5}}}}\n"
                 "  vary: {wing.panels.spanwise: [16, 4, 8]}\n  metrics: [final.CL]\n")
    p = study_plan.plan_file(f)
    assert [lv.scene.ns for lv in p.levels] == [4, 8, 16]
    assert all(lv.scene.dt == 0.5 for lv in p.levels)
    assert p.metrics == ["final.CL"] and p.outdir.parts[-2:] == ("convergence", "spanwise")
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"study:\n  scene: {AR4}\n  vary: {{wing.panels.spanwise: [4, 8]}}\n"
                   "  metric: [final.CL]\n")
    assert cli.main(["converge", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "study.metric" in err[0] and str(bad) in err[0]
    for shipped in sorted((SCENES / "convergence").glob("*.yaml")):
        assert len(study_plan.plan_file(shipped).levels) >= 3, shipped


def test_a_level_past_a_hard_health_limit_is_a_failed_point(tmp_path, capsys):
    """A study whose one level is the degenerate heave of tests/test_health.py (2 chords at
    k = 50, 6 steps a period, a 1e-9 core: its load passes 20 times its quasi-steady scale at
    step 11) and whose other is a resolved heave (0.05 chords at k = 0.5): the study runs
    both, reports the failed one with the health's message and leaves it out (exit 1), the
    other keeps its value."""
    import yaml
    from test_health import DEGENERATE_HEAVE

    p = tmp_path / "heave.yaml"
    p.write_text(yaml.safe_dump(DEGENERATE_HEAVE))
    out = tmp_path / "study"
    argv = ["converge", str(p), "--vary", "motion.reduced_frequency=0.5,50",
            "--vary", "motion.amplitude=0.05,2.0", "--metric", "final.CL", "--workers", "1",
            "-o", str(out), "--quiet"]
    assert cli.main(argv) == 1
    err = capsys.readouterr().err
    assert "failed" in err and "health" in err and "hard limit" in err
    levels = json.loads((out / "convergence.json").read_text())["levels"]
    errors = [lv["error"] for lv in levels]
    assert sum(e is not None for e in errors) == 1
    assert "quasi-steady scale" in next(e for e in errors if e)
    assert all(lv["metrics"]["final.CL"] is not None for lv in levels if lv["error"] is None)
