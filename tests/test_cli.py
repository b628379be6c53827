"""The command line (taichi_flap/cli/__init__.py): outputs, bad input (exit 2, one line naming file and
key), numerical failure (exit 1 naming the step, partial results written)."""
import json
import subprocess
import sys

import numpy as np
import pytest
import yaml

from conftest import ROOT, SCENES
from taichi_flap import cli

GOOD = {
    "name": "cli-test", "model": "wing", "fluid": {"density": 1.0, "speed": 1.0},
    "wing": {"planform": {"kind": "rectangle", "aspect_ratio": 4.0, "chord": 1.0},
             "panels": {"chordwise": 2, "spanwise": 4}, "symmetric": True},
    "motion": {"kind": "heave", "amplitude": 0.05, "reduced_frequency": 0.5},
    "time": {"dt": 0.2, "duration": 7.0},
    "wake": {"free": True, "shed_every": 1},
}


def write(tmp_path, data, name="scene.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(data) if isinstance(data, dict) else data)
    return p


def with_key(path, value):
    d = json.loads(json.dumps(GOOD))
    node = d
    for k in path[:-1]:
        node = node[k]
    if value is _DELETE:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return d


_DELETE = object()


def test_run_writes_summary_timeseries_and_scene_copy(tmp_path, capsys):
    p = write(tmp_path, GOOD)
    out = tmp_path / "out"
    assert cli.main(["run", str(p), "-o", str(out), "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())
    tb = np.loadtxt(out / "timeseries.csv", delimiter=",", skiprows=1)
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert header[:6] == ["step", "t", "CL", "CD", "CY", "Cm"]
    assert tb.shape[0] == s["steps"] == 36
    assert s["mesh"]["panels_solved"] == 8 and s["settings"]["dt"] == 0.2
    assert s["final"]["CL"] == pytest.approx(tb[-1, 2])
    # periodic motion: last-period means and the first harmonic of CL
    assert {"last_period_mean", "CL_amplitude", "CL_phase_deg"} <= set(s)
    assert yaml.safe_load((out / "scene.yaml").read_text()) == GOOD
    assert not list(out.glob(".*"))               # no temporary files left behind


def test_default_output_folder_is_runs_slash_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    p = write(tmp_path, with_key(["time", "duration"], 0.4))
    assert cli.main(["run", str(p), "--quiet"]) == 0
    assert (tmp_path / "runs" / "cli-test" / "summary.json").exists()


@pytest.mark.parametrize("path,value,key,expected", [
    (["wing", "planform", "chord"], 0.0, "wing.planform.chord", "> 0"),
    (["wing", "planform", "chord"], -1.0, "wing.planform.chord", "> 0"),
    (["wing", "panels", "chordwise"], 0, "wing.panels.chordwise", ">= 1"),
    (["wing", "panels", "spanwise"], 2.5, "wing.panels.spanwise", "integer"),
    (["time", "dt"], 0.0, "time.dt", "> 0"),
    (["time", "dt"], "fast", "time.dt", "number"),
    (["time", "dt"], float("nan"), "time.dt", "sensible size"),
    (["time", "dt"], "0.2", "time.dt", "got a string"),      # quoted numbers are text
    (["wake", "shed_every"], 0, "wake.shed_every", ">= 1"),
    (["wake", "colour"], "red", "wake.colour", "unknown key"),
    (["motion", "kind"], "wobble", "motion.kind", "one of"),
    (["motion", "amplitude"], _DELETE, "motion.amplitude", "missing"),
    (["fluid", "speed"], -2.0, "fluid.speed", "> 0"),
    (["wing", "symmetric"], "yes", "wing.symmetric", "true or false"),
    (["motion", "frequency"], 2.0, "motion.frequency", "unknown key"),
    (["name"], "../../escape", "name", "letters, digits"),
    (["time", "duration"], 10 ** 400, "time.duration", "sensible size"),
    (["time", "duration"], 1.0e12, "time.duration", "at most"),
    (["wing", "panels", "spanwise"], 100000, "wing.panels", "at most"),
    (["wing", "planform", "chord"], 1.0e-300, "fluid", "finite and > 0"),
    (["fluid", "speed"], 1.0e-300, "fluid", "finite and > 0"),
    (["motion", "amplitude"], 1.0e6, "motion.amplitude", "<= 100"),
])
def test_bad_values_exit_2_with_one_line_naming_file_and_key(tmp_path, capsys, path, value,
                                                             key, expected):
    p = write(tmp_path, with_key(path, value))
    assert cli.main(["run", str(p), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert str(p) in err and key in err and expected in err
    assert not (tmp_path / "o").exists()


def test_exponent_without_a_dot_is_still_a_number(tmp_path):
    """YAML 1.1 reads `dt: 2e-1` as the string '2e-1'; the scene takes it as 0.2."""
    text = yaml.safe_dump(GOOD).replace("dt: 0.2", "dt: 2e-1")
    from taichi_flap import scene
    assert scene.load(write(tmp_path, text)).dt == 0.2


def test_missing_file_and_yaml_syntax_error(tmp_path, capsys):
    assert cli.main(["run", str(tmp_path / "nope.yaml")]) == 2
    assert "nope.yaml" in capsys.readouterr().err
    p = write(tmp_path, "name: x\nwing: [1, 2\n", "broken.yaml")
    assert cli.main(["run", str(p)]) == 2
    err = capsys.readouterr().err
    assert "broken.yaml" in err and "YAML syntax error at line" in err


def test_unwritable_output_folder_exits_2(tmp_path, capsys):
    (tmp_path / "taken").write_text("a file, not a folder")
    p = write(tmp_path, GOOD)
    assert cli.main(["run", str(p), "-o", str(tmp_path / "taken"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "taken" in err


def test_bad_outline_names_the_planform(tmp_path, capsys):
    d = with_key(["wing", "planform"], {"kind": "outline", "leading_edge": [[0, 0], [1, 0]],
                                        "trailing_edge": [[0, 1], [1, -0.1]]})
    assert cli.main(["run", str(write(tmp_path, d))]) == 2
    err = capsys.readouterr().err
    assert "wing.planform" in err and "chord" in err


def test_no_traceback_from_the_module_entry_point(tmp_path):
    """`python -m taichi_flap run` on a bad file: exit 2, one line on stderr, no traceback."""
    p = write(tmp_path, with_key(["time", "dt"], -1.0))
    r = subprocess.run([sys.executable, "-m", "taichi_flap", "run", str(p)], cwd=ROOT,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    assert "Traceback" not in r.stderr and "time.dt" in r.stderr


def test_numerical_failure_names_the_step_and_keeps_what_was_computed(tmp_path, capsys,
                                                                      monkeypatch):
    """A non-finite circulation at step 5 stops the run with exit 1 and a message naming step
    5; the 5 steps before it are in timeseries.csv and summary.json records the error."""
    from taichi_flap.engine import evaluation

    real_totals = evaluation.totals
    calls = {"n": 0}

    def failing_totals(self, gamma, *rest):      # the solved circulation of the 6th step
        calls["n"] += 1
        return real_totals(self, gamma * np.nan if calls["n"] == 6 else gamma, *rest)

    monkeypatch.setattr(evaluation, "totals", failing_totals)
    out = tmp_path / "out"
    assert cli.main(["run", str(write(tmp_path, GOOD)), "-o", str(out), "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "step 5" in err and len(err.strip().splitlines()) == 1
    tb = np.loadtxt(out / "timeseries.csv", delimiter=",", skiprows=1)
    assert tb.shape[0] == 5 and np.all(np.isfinite(tb))
    assert "step 5" in json.loads((out / "summary.json").read_text())["error"]


def test_the_katz_plotkin_scene_runs_exactly_as_written(tmp_path):
    """The issue's AR 8 scene, unchanged, through the command line."""
    out = tmp_path / "kp"
    assert cli.main(["run", str(SCENES / "validation" / "impulsive_ar8.yaml"), "-o", str(out),
                     "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["steps"] == 161 and s["name"] == "impulsive-ar8"
    assert s["final"]["CL"] == pytest.approx(0.4034, rel=0.03)   # K&P Program 16, Ut/c = 9.94


@pytest.mark.parametrize("name", sorted(str(p.relative_to(SCENES)) for p in SCENES.rglob("*.yaml")
                                         if p.parent.name != "convergence"))
def test_every_shipped_scene_parses(name):
    """Every shipped scene loads (the study files of scenes/convergence/ are studies, not
    scenes: tests/test_converge.py plans them)."""
    from taichi_flap import scene
    sc = scene.load(SCENES / name)
    assert sc.steps >= 1


def test_the_outline_scene_runs_and_flapping_lifts(tmp_path):
    """The example outline wing (cosine mesh, shedding every 2 steps, 2-period wake) runs
    through the command line; flapping at 10 deg incidence gives a positive mean lift and a
    mean thrust over the last period."""
    out = tmp_path / "o"
    assert cli.main(["run", str(SCENES / "outline_flap.yaml"), "-o", str(out), "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["error"] is None and s["settings"]["wake_rows"] == 48
    assert s["last_period_mean"]["CL"] > 0.0 > s["last_period_mean"]["CD"]


def test_compare_overlays_runs_and_rejects_what_is_not_a_butterfly_run(tmp_path, capsys):
    """`compare A B -o fig.png` writes the Fig. 15-like figure of two butterfly runs; a folder
    that is not a run, or a single run, exits 2 with one line."""
    from taichi_flap import api, scene as scene_mod

    base = scene_mod.merge(yaml.safe_load((SCENES / "tumble.yaml").read_text()),
                           {"fluid": {"density": 0.0},
                            "time": {"steps_per_period": 20, "periods": 1, "warmup_periods": 0},
                            "wake": {"shed_per_period": 20}})
    api.run(base, outdir=tmp_path / "rigid")
    api.run(scene_mod.merge(base, {"torsion": {"feedforward": "inertial"}}),
            outdir=tmp_path / "torsion")
    fig = tmp_path / "fig15.png"
    assert cli.main(["compare", str(tmp_path / "rigid"), str(tmp_path / "torsion"),
                     "-o", str(fig)]) == 0
    assert fig.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    capsys.readouterr()
    for argv in (["compare", str(tmp_path / "rigid"), str(tmp_path / "nowhere"), "-o", str(fig)],
                 ["compare", str(tmp_path / "rigid"), "-o", str(fig)]):
        assert cli.main(argv) == 2
        err = capsys.readouterr().err
        assert err.startswith("error:") and len(err.strip().splitlines()) == 1


def test_version_and_help_are_plain_text(capsys):
    """--version names the package's version; --help (top level and every command) carries no
    reStructuredText markup (``...``) and exits 0."""
    import taichi_flap

    with pytest.raises(SystemExit) as e:
        cli.main(["--version"])
    assert e.value.code == 0
    assert capsys.readouterr().out.strip() == f"taichi_flap {taichi_flap.__version__}"
    for argv in (["--help"], *([c, "--help"] for c in ("run", "converge", "trim", "floquet",
                                                       "compare", "field", "render"))):
        with pytest.raises(SystemExit) as e:
            cli.main(argv)
        assert e.value.code == 0
        text = capsys.readouterr().out
        assert "usage:" in text and "``" not in text, argv


def test_the_progress_bar_estimates_from_the_steps_it_has_seen(monkeypatch, capsys):
    """The bar's time left is the rate since its first call times what remains: 100 s of
    start-up before the first step do not enter it, and until a few steps have run it says
    "estimating". It names what it counts, and ends its line when the count is complete."""
    from taichi_flap.cli import args

    clock = [0.0]
    monkeypatch.setattr(args.time, "perf_counter", lambda: clock[0])
    bar = args.Progress(quiet=False, delay=0.0, unit="frames")
    clock[0] = 100.0                              # start-up: compilation, the warm-up's set-up
    for t, done in ((100.0, 1), (100.3, 3), (110.0, 101), (120.0, 201)):
        clock[0] = t
        bar(done, 201)
    shown = capsys.readouterr().err.split("\r")[1:]
    assert "1/201 frames, estimating" in shown[0] and "estimating" in shown[1]
    assert "101/201 frames,    10 s left" in shown[2]           # 10 s for 100, 100 to go
    assert shown[3].startswith("[" + "#" * 30 + "] 201/201 frames, done")
    assert shown[3].endswith("\n")
    bar.close()
    assert capsys.readouterr().err == ""                     # the line was already ended
