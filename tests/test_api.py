"""The programmatic entry point (taichi_flap/api.py, exported lazily as taichi_flap.run) and
the thread limit that the study runner sets in its workers (runtime.cpu_threads)."""
import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT
from taichi_flap import api, cli
from taichi_flap.core import runtime
from taichi_flap.core.errors import SceneError

SCENE = {
    "name": "api-test", "model": "wing", "fluid": {"density": 1.0, "speed": 1.0},
    "wing": {"planform": {"kind": "rectangle", "aspect_ratio": 4.0, "chord": 1.0},
             "panels": {"chordwise": 2, "spanwise": 4}, "symmetric": True},
    "motion": {"kind": "heave", "amplitude": 0.05, "reduced_frequency": 0.5},
    "time": {"dt": 0.2, "duration": 2.0},
}


def test_import_does_not_start_taichi_and_run_is_exported_lazily():
    code = ("import sys, taichi_flap; assert 'taichi' not in sys.modules; "
            "from taichi_flap import run, Result; import taichi_flap.api as a; "
            "assert run is a.run and Result is a.Result; print('ok')")
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "ok"


def test_run_returns_the_result_and_writes_what_the_command_line_writes(tmp_path):
    import yaml

    import taichi_flap

    path = tmp_path / "s.yaml"
    text = "# the user's comment stays\n" + yaml.safe_dump(SCENE)
    path.write_text(text)
    res = taichi_flap.run(path, {"time": {"duration": 1.0}}, outdir=tmp_path / "a")
    assert isinstance(res, api.Result) and res.error is None
    assert res.summary["steps"] == res.table.shape[0] == 6
    assert res.columns[:3] == ("step", "t", "CL") and res.outdir == tmp_path / "a"
    assert res.units["t"] == "s" and res.units["Fz"] == "N" and res.units["motion"] == "m"
    assert res.summary["complete"] and not res.interrupted and res.figures == ()
    # scene.yaml is the file as written, scene.resolved.yaml what ran: running that again
    # gives the same run
    assert (tmp_path / "a" / "scene.yaml").read_text() == text
    assert cli.main(["run", str(tmp_path / "a" / "scene.resolved.yaml"), "-o",
                     str(tmp_path / "b"), "--quiet"]) == 0
    for name in ("timeseries.csv", "scene.resolved.yaml"):
        assert (tmp_path / "a" / name).read_text() == (tmp_path / "b" / name).read_text()
    a, b = (json.loads((tmp_path / d / "summary.json").read_text()) for d in "ab")
    a.pop("wall_time_s"), b.pop("wall_time_s")
    assert a == b
    # a mapping or a parsed scene works too, and nothing is written without outdir
    res2 = api.run(SCENE, {"time": {"duration": 1.0}})
    assert res2.outdir is None and np.array_equal(res2.table[:, 2:], res.table[:, 2:])
    with pytest.raises(SceneError, match="time.dt"):
        api.run(SCENE, {"time": {"dt": -1.0}})


def test_an_output_folder_that_cannot_be_made_is_an_output_error(tmp_path):
    (tmp_path / "taken").write_text("a file")
    with pytest.raises(api.OutputError, match="cannot create the output folder"):
        api.run(SCENE, outdir=tmp_path / "taken")


@pytest.mark.parametrize("value,expected", [("", None), ("1", 1), (" 3 ", 3), ("0", None),
                                            ("-2", None), ("many", None)])
def test_thread_count_comes_from_the_environment(monkeypatch, capsys, value, expected):
    import os

    monkeypatch.setenv(runtime.THREADS_ENV, value)
    n = runtime.cpu_threads()
    assert n == (expected or os.cpu_count() or 1)
    err = capsys.readouterr().err
    assert ("ignoring" in err) == (value.strip() not in ("",) and expected is None)


def test_the_summary_records_the_backend_used_not_only_the_one_asked_for():
    """A process keeps the backend of its first run (Taichi initialises once): asking for a
    GPU afterwards runs on that backend, and the summary says which ran."""
    from taichi_flap import api
    from taichi_flap.core import runtime

    first = api.run("scenes/validation/steady_ar4.yaml", {"time": {"duration": 0.25}})
    used = runtime.backend()
    r = api.run("scenes/validation/steady_ar4.yaml", {"time": {"duration": 0.25}}, arch="gpu")
    assert r.summary["backend"] == {"requested": "gpu", "used": used,
                                    "cpu_threads": runtime.threads()}
    assert first.summary["backend"]["requested"] == "cpu"
    if used == "cpu":
        assert r.summary["backend"]["cpu_threads"] >= 1


def test_the_readme_example_runs_as_written(tmp_path):
    """The README's "From Python" block, run as it stands from a fresh folder (with the
    repository's scenes beside it): it prints the final CL of an AR 4 wing at 5 deg, its unit
    and the first columns, and writes the run."""
    import re

    text = (ROOT / "README.md").read_text()
    block = re.search(r"## From Python\n\n```python\n(.*?)```", text, re.S).group(1)
    (tmp_path / "scenes").symlink_to(ROOT / "scenes")
    r = subprocess.run([sys.executable, "-c", block], cwd=tmp_path, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    cl, unit, *rest = r.stdout.split(" ", 2)
    assert 0.2 < float(cl) < 0.4 and unit == "-" and "('step', 't', 'CL', 'CD')" in rest[0]
    assert json.loads((tmp_path / "runs" / "steady_ar4" / "summary.json").read_text())[
        "complete"] is True


@pytest.mark.parametrize("every", [-1, -1e-9, float("nan"), float("inf"), True, "60"])
def test_the_api_refuses_the_checkpoint_interval_the_command_refuses(tmp_path, capsys, every):
    """One check for both: what `--checkpoint-every` refuses (exit 2) the API refuses with a
    ValueError before anything runs or a folder is made."""
    with pytest.raises(ValueError, match="checkpoint_every: expected seconds >= 0"):
        api.run(SCENE, outdir=tmp_path / "o", checkpoint_every=every)
    assert not (tmp_path / "o").exists()
    if not isinstance(every, (bool, str)):
        p = tmp_path / "s.yaml"
        p.write_text(json.dumps(SCENE))
        with pytest.raises(SystemExit) as e:
            cli.main(["run", str(p), "-o", str(tmp_path / "c"),
                      f"--checkpoint-every={every!r}"])
        assert e.value.code == 2 and "expected seconds >= 0" in capsys.readouterr().err


def test_overrides_that_are_not_a_mapping_are_a_scene_error():
    with pytest.raises(SceneError, match="expected a mapping of scene keys.*got list"):
        api.run(SCENE, [("time.dt", 0.1)])
    with pytest.raises(SceneError, match="got str"):
        api.load(str(ROOT / "scenes" / "tethered.yaml"), "time.dt=0.1")


def test_numpy_numbers_count_as_the_python_numbers_they_hold():
    """A study or a notebook passes NumPy scalars: an np.int64 count is an integer, as an
    np.float64 is a number; an np.bool_ is not a number."""
    sc = api.load(SCENE, {"wing": {"panels": {"spanwise": np.int64(6)}},
                          "time": {"dt": np.float64(0.1)}})
    assert sc.ns == 6 and type(sc.ns) is int and sc.dt == 0.1
    with pytest.raises(SceneError, match="wing.panels.chordwise: expected an integer"):
        api.load(SCENE, {"wing": {"panels": {"chordwise": np.float64(2.5)}}})
    with pytest.raises(SceneError, match="wing.panels.chordwise: expected an integer"):
        api.load(SCENE, {"wing": {"panels": {"chordwise": np.bool_(True)}}})


def test_an_empty_output_path_is_refused_by_the_command_and_the_api(tmp_path, capsys):
    p = tmp_path / "s.yaml"
    p.write_text(json.dumps(SCENE))
    for argv in (["run", str(p), "-o", ""], ["run", str(p), "--resume", " "],
                 ["converge", str(p), "--vary", "time.dt=0.2,0.1", "-o", ""],
                 ["field", str(tmp_path), "-o", "f.txt"], ["render", str(tmp_path), "-o",
                                                           "v.gif"]):
        with pytest.raises(SystemExit) as e:
            cli.main(argv)
        assert e.value.code == 2, argv
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and ("empty" in err or "ending in" in err), err
    with pytest.raises(ValueError, match="outdir: expected a folder"):
        api.run(SCENE, outdir="")
