"""A run's output folder (taichi_flap/files/run_folder.py, monitor.py): results streamed while the
run computes, a stop at the end of a step that keeps them, checkpoints from which a resumed
run is bitwise the uninterrupted one, and a folder that a run owns."""
import errno
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml

from conftest import ROOT
from taichi_flap import api, cli
from taichi_flap.core import output
from taichi_flap.files import run_folder, snapshots

# a heaving wing with a free wake and snapshots: every part of the lattice's state matters
WING = {
    "name": "folder-test", "model": "wing", "fluid": {"density": 1.0, "speed": 1.0},
    "wing": {"planform": {"kind": "rectangle", "aspect_ratio": 4.0, "chord": 1.0},
             "panels": {"chordwise": 2, "spanwise": 4}, "symmetric": True},
    "motion": {"kind": "heave", "amplitude": 0.1, "reduced_frequency": 0.5},
    "time": {"dt": 0.1, "duration": 4.0}, "wake": {"free": True, "shed_every": 2},
    "output": {"snapshots": {"every": 0.5}},
}
# the butterfly at 40 steps a period (a row shed every 2 steps), one warm-up period
COARSE = {"time": {"steps_per_period": 40, "warmup_periods": 1, "periods": 1},
          "wake": {"shed_per_period": 20}}


def _stop_after(n):
    """A stop() that asks for a stop after the n-th step."""
    calls = [0]

    def stop():
        calls[0] += 1
        return calls[0] >= n
    return stop


def _files(folder):
    return sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file())


def test_a_stopped_run_keeps_valid_files_up_to_its_last_step(tmp_path):
    """Stopped after 13 steps: summary.json says so (complete false, interrupted true), the
    time series holds exactly those 13 rows (read back as computed, to the CSV's 10
    digits), the checkpoint is there to resume from and no temporary file is left."""
    out = tmp_path / "run"
    part = api.run(WING, outdir=out, stop=_stop_after(13))
    assert part.interrupted and part.table.shape[0] == 13
    summary, cols, table = output.read_run(out)
    assert summary["complete"] is False and summary["interrupted"] is True
    assert summary["steps"] == 13 and cols == part.columns
    assert set(summary["units"]) == set(cols)              # a unit for every column
    np.testing.assert_allclose(table, part.table, rtol=1e-9, atol=1e-12)
    assert (out / run_folder.CHECKPOINT).is_file()
    assert not [f for f in _files(out) if f.rsplit("/", 1)[-1].startswith(".")]
    manifest = run_folder.read_manifest(out)
    assert manifest["complete"] is False and set(manifest["files"]) == set(_files(out)) - {
        run_folder.MANIFEST}


def test_rows_flushed_after_the_summary_and_a_torn_line_are_not_read(tmp_path):
    """A kill can come between the time series' append and the summary's rewrite, or in
    the middle of a line: the reader keeps the rows the summary counts."""
    out = tmp_path / "run"
    api.run(WING, outdir=out, stop=_stop_after(5))
    with open(out / "timeseries.csv", "a") as fh:
        fh.write("5,0.5,1,2,3,4,5,6,7,8,9,10,11\n6,0.6,1,2")
    summary, _, table = output.read_run(out)
    assert table.shape[0] == summary["steps"] == 5


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    """The uninterrupted runs, one per scene and overrides, kept for the module."""
    runs = {}

    def get(scene, overrides):
        key = json.dumps([scene, overrides], sort_keys=True)
        if key not in runs:
            folder = tmp_path_factory.mktemp("full")
            runs[key] = (api.run(scene, overrides, outdir=folder), folder)
        return runs[key]
    return get


def _resume_matches(tmp_path, uninterrupted, scene, overrides, stop_at):
    full, full_dir = uninterrupted(scene, overrides)
    out = tmp_path / f"part{stop_at}"
    part = api.run(scene, overrides, outdir=out, stop=_stop_after(stop_at))
    assert part.interrupted and part.table.shape[0] < full.table.shape[0]
    # a kill after the checkpoint: rows beyond it, and a torn line, were flushed
    with open(out / "timeseries.csv", "a") as fh:
        fh.write(",".join(["9"] * len(full.columns)) + "\n1,2")
    res = api.run(scene, overrides, outdir=out, resume=True)
    assert not res.interrupted and res.summary["complete"]
    assert np.array_equal(res.table, full.table)                     # bitwise
    assert res.summary["health"] == full.summary["health"]           # to the bit too
    assert (out / "timeseries.csv").read_bytes() == (full_dir / "timeseries.csv").read_bytes()
    assert not (out / run_folder.CHECKPOINT).exists()
    # the snapshots taken before the stop and after it, bit for bit
    assert _files(out) == _files(full_dir)
    for f in _files(full_dir):
        if f.endswith(".npz"):
            a, b = np.load(out / f), np.load(full_dir / f)
            for k in b.files:
                assert np.array_equal(a[k], b[k], equal_nan=a[k].dtype.kind == "f"), (f, k)
    return full, res, out


def test_a_resumed_wing_run_is_bitwise_the_uninterrupted_one(tmp_path, uninterrupted):
    """The free wake and its velocity history (rolled up every other step, stopped
    between two roll-ups) come back from the checkpoint."""
    _, res, out = _resume_matches(tmp_path, uninterrupted, WING, None, 17)
    times = [t for t, _ in snapshots.listing(out)]
    assert min(times) < 17 * 0.1 < max(times)        # taken before the stop and after it


class FullDisk:
    """The output folder's disk filling up once armed: from then on every file write of
    run_folder (its appends, atomic writes and checkpoints) fails with ENOSPC, the first
    append after writing part of its bytes (a torn row, as on a real full disk)."""

    def __init__(self, monkeypatch, checkpoint_fits=False):
        self.armed = False
        real_write, real_atomic, real_npz = os.write, run_folder.atomic_write, run_folder.write_npz
        torn = [False]

        def full():
            return OSError(errno.ENOSPC, "No space left on device")

        def write(fd, data):
            if not self.armed:
                return real_write(fd, data)
            if not torn[0] and len(data) > 1:
                torn[0] = True
                return real_write(fd, bytes(data[:len(data) // 2]))
            raise full()

        def atomic(path, data):
            if self.armed:
                raise full()
            real_atomic(path, data)

        def npz(path, arrays):
            if self.armed and not checkpoint_fits:
                raise full()
            real_npz(path, arrays)

        monkeypatch.setattr(run_folder.os, "write", write)
        monkeypatch.setattr(run_folder, "atomic_write", atomic)
        monkeypatch.setattr(run_folder, "write_npz", npz)

    def arm_at(self, step):
        def progress(done, total):
            if done == step:
                self.armed = True
        return progress


@pytest.mark.parametrize("checkpoint_fits", [False, True])
def test_a_full_disk_tears_nothing_and_the_run_resumes_once_space_is_freed(
        tmp_path, uninterrupted, monkeypatch, checkpoint_fits):
    """The disk fills after step 12 of a run that checkpoints every step (the checkpoint
    the first write to fail, or the last to fit, the rows' append then torn): the run
    stops with one line that says how to resume; the time series holds whole rows only
    (numpy reads it), as many as summary.json's steps; a checkpoint is kept; with space
    again, --resume gives the uninterrupted run's bytes."""
    full, full_dir = uninterrupted(WING, None)
    out = tmp_path / "full"
    disk = FullDisk(monkeypatch, checkpoint_fits)
    with pytest.raises(api.OutputError, match="No space left on device.*--resume"):
        api.run(WING, outdir=out, checkpoint_every=1e-9, progress=disk.arm_at(12))
    disk.armed = False
    summary = json.loads((out / "summary.json").read_text())
    rows = np.genfromtxt(out / "timeseries.csv", delimiter=",", skip_header=1, ndmin=2)
    assert rows.shape == (summary["steps"], len(full.columns)) and summary["steps"] >= 11
    assert not summary["complete"]
    np.testing.assert_allclose(rows, full.table[:len(rows)], rtol=1e-9, atol=1e-12)
    assert run_folder.read_checkpoint(out / run_folder.CHECKPOINT)["loop.table"].shape[0] >= 11
    res = api.run(WING, outdir=out, resume=True)
    assert np.array_equal(res.table, full.table)
    assert (out / "timeseries.csv").read_bytes() == (full_dir / "timeseries.csv").read_bytes()


def test_a_snapshot_that_cannot_be_written_is_a_warning_and_the_run_goes_on(
        tmp_path, monkeypatch, capsys):
    """Only the snapshots' disk is full: the run completes with its results (exit 0) and
    one warning line on stderr names what was not written."""
    from taichi_flap.files import snapshots as snaps

    real = snaps.write
    calls = [0]

    def write(path, arrays):
        calls[0] += 1
        if calls[0] > 2:
            raise OSError(errno.ENOSPC, "No space left on device")
        real(path, arrays)

    monkeypatch.setattr(snaps, "write", write)
    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump(WING))
    out = tmp_path / "out"
    capsys.readouterr()
    assert cli.main(["run", str(p), "-o", str(out), "--quiet"]) == 0
    err = capsys.readouterr().err
    assert "warning: the snapshots stopped after 2: No space left on device" in err
    summary, _, table = output.read_run(out)
    assert summary["complete"] and table.shape[0] == summary["steps"] == 41
    assert [f for f in _files(out) if f.startswith("snapshots/")] == [
        "snapshots/0000.npz", "snapshots/0001.npz"]


def test_an_interrupt_at_once_leaves_a_summary_marked_interrupted(tmp_path, monkeypatch):
    """A KeyboardInterrupt (a second Ctrl-C, or one in Taichi's start-up before the loop
    watches for signals) at any point: in start-up, before the results are begun, and in
    the loop between two flushes. summary.json is valid, says interrupted and not
    complete, and counts the rows on disk."""
    from taichi_flap.core import runtime
    from taichi_flap.engine import simulate

    def boom(*a, **k):
        raise KeyboardInterrupt

    out = tmp_path / "startup"
    with monkeypatch.context() as m:
        m.setattr(runtime, "ensure", boom)
        with pytest.raises(KeyboardInterrupt):
            api.run(WING, outdir=out)
    summary, _, _ = output.read_run(out) if (out / "timeseries.csv").exists() else (
        json.loads((out / "summary.json").read_text()), None, None)
    assert summary["interrupted"] is True and summary["complete"] is False
    assert summary["steps"] == 0
    out = tmp_path / "loop"
    real = simulate.run_wing

    def late(sc, **kw):
        def progress(done, total):
            if done == 23:
                raise KeyboardInterrupt
        return real(sc, **dict(kw, progress=progress))

    monkeypatch.setattr(simulate, "run_wing", late)
    with pytest.raises(KeyboardInterrupt):
        api.run(WING, outdir=out, checkpoint_every=0)
    summary, _, table = output.read_run(out)
    assert summary["interrupted"] is True and summary["complete"] is False
    assert table.shape[0] == summary["steps"]


SNAPSHOTS = {"output": {"snapshots": {"every": 0.0096}}}


@pytest.mark.parametrize("scene,over,stop_at", [
    ("tethered.yaml", SNAPSHOTS, 25),       # stopped in the warm-up
    ("tethered.yaml", SNAPSHOTS, 61),       # in the recording, between snapshots
    ("tumble.yaml", {}, 55),                # in free flight (Heun)
    # strongly coupled, with a computed feedforward (its rigid run's 80 steps are the first
    # 80 calls of stop()); stopped after recorded step 20, whose t + dt is not 21 dt to the
    # bit
    ("tumble_torsion.yaml", {}, 80 + 61),
])
def test_a_resumed_butterfly_run_is_bitwise_the_uninterrupted_one(tmp_path, uninterrupted,
                                                                   scene, over, stop_at):
    from taichi_flap.scene import read_yaml

    raw = read_yaml(ROOT / "scenes" / scene)
    raw.pop("output", None)                  # the free flight's video: not what is tested
    full, res, _ = _resume_matches(tmp_path, uninterrupted, raw, {**COARSE, **over}, stop_at)
    assert res.summary["steps"] == full.summary["steps"] == 41
    figure = {"tethered": "tethered.png", "free": "free_flight.png"}[full.scene.mode]
    assert figure in [p.name for p in res.figures]


def test_a_stop_in_the_rigid_feedforwards_run_stops_the_torsion_run(tmp_path):
    """A torsion scene first flies the rigid wing for its feedforward: a stop there ends
    the whole run, interrupted, with no rows and nothing to resume (no checkpoint)."""
    from taichi_flap.scene import read_yaml

    raw = read_yaml(ROOT / "scenes" / "tumble_torsion.yaml")
    raw.pop("output", None)
    res = api.run(raw, COARSE, outdir=tmp_path / "t", stop=_stop_after(5))
    assert res.interrupted and res.error is None and res.table.shape[0] == 0
    assert not (tmp_path / "t" / run_folder.CHECKPOINT).exists()


def test_resume_refuses_another_scene_and_a_finished_run(tmp_path):
    with pytest.raises(api.OutputError, match="no such run folder"):
        api.run(WING, outdir=tmp_path / "typo", resume=True)
    assert not (tmp_path / "typo").exists()
    out = tmp_path / "run"
    api.run(WING, outdir=out, stop=_stop_after(3))
    with pytest.raises(api.OutputError, match="another scene"):
        api.run(WING, {"time": {"dt": 0.05}}, outdir=out, resume=True)
    api.run(WING, outdir=out, resume=True)
    with pytest.raises(api.OutputError, match="nothing to resume"):
        api.run(WING, outdir=out, resume=True)


def test_a_run_refuses_an_occupied_folder_and_overwrite_removes_the_old_run_alone(
        tmp_path, capsys):
    """The stale folder: a run with snapshots, then a user's file beside it. Run again: the
    command refuses (exit 2, one line); with --overwrite the old run's snapshots go, the
    user's file stays and is not listed as the new run's."""
    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump(WING))
    out = tmp_path / "out"
    assert cli.main(["run", str(p), "-o", str(out), "--quiet"]) == 0
    assert (out / "snapshots" / "0000.npz").is_file()
    (out / "notes.txt").write_text("mine")
    capsys.readouterr()
    bare = dict(WING)
    bare.pop("output")
    p.write_text(yaml.safe_dump(bare))
    assert cli.main(["run", str(p), "-o", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--overwrite" in err
    (out / ".summary.json.k3j9x0ab.tmp").write_text("{")   # a kill in an atomic write
    assert cli.main(["run", str(p), "-o", str(out), "--quiet", "--overwrite"]) == 0
    assert not (out / "snapshots").exists() and not list(out.glob(".*"))
    assert (out / "notes.txt").read_text() == "mine"
    assert "notes.txt" not in run_folder.read_manifest(out)["files"]
    # the run's own scene.yaml, edited and run again into its folder: kept as edited
    edited = "# edited\n" + (out / "scene.yaml").read_text()
    (out / "scene.yaml").write_text(edited)
    assert cli.main(["run", str(out / "scene.yaml"), "-o", str(out), "--quiet",
                     "--overwrite"]) == 0
    assert (out / "scene.yaml").read_text() == edited
    # a folder of other files is never a run's, --overwrite or not, and nothing in it goes
    other = tmp_path / "other"
    other.mkdir()
    (other / "data.csv").write_text("1,2\n")
    (other / ".data.csv.a1b2c3d4.tmp").write_text("another program's")
    assert cli.main(["run", str(p), "-o", str(other), "--quiet", "--overwrite"]) == 2
    assert "holds no run of taichi_flap" in capsys.readouterr().err
    assert sorted(f.name for f in other.iterdir()) == [".data.csv.a1b2c3d4.tmp", "data.csv"]


def test_overwrite_takes_a_run_folder_from_before_manifests(tmp_path):
    """A run folder written before there were manifests (a convergence level's, with the
    study's level.json beside it): --overwrite removes the run's files, keeps the rest."""
    out = tmp_path / "level_00"
    out.mkdir()
    for name in ("summary.json", "timeseries.csv", "scene.yaml", "level.json"):
        (out / name).write_text("{}")
    with pytest.raises(api.OutputError, match="holds a run"):
        api.run(WING, outdir=out)
    api.run(WING, outdir=out, overwrite=True)
    assert (out / "level.json").read_text() == "{}"
    assert "level.json" not in run_folder.read_manifest(out)["files"]
    assert output.read_run(out)[0]["complete"] is True


def test_overwrite_removes_only_the_names_a_run_writes_whatever_the_manifest_lists(
        tmp_path):
    """A manifest edited to list a user's file (and one outside the folder) does not get
    them removed by --overwrite: only the names a run writes go."""
    out = tmp_path / "out"
    api.run(WING, outdir=out)
    (out / "thesis.tex").write_text("mine")
    (tmp_path / "outside.txt").write_text("mine too")
    m = run_folder.read_manifest(out)
    m["files"] += ["thesis.tex", "../outside.txt"]
    (out / run_folder.MANIFEST).write_text(json.dumps(m))
    api.run(WING, outdir=out, overwrite=True)
    assert (out / "thesis.tex").read_text() == "mine"
    assert (tmp_path / "outside.txt").read_text() == "mine too"
    assert "thesis.tex" not in run_folder.read_manifest(out)["files"]


@pytest.mark.parametrize("text", ["{\"program\": \"taichi_flap\", \"files\": [", "[]",
                                  "{\"program\": \"other\", \"files\": []}"])
def test_a_folder_whose_manifest_is_not_ours_is_refused_with_one_line(tmp_path, capsys,
                                                                       text):
    """A torn, foreign or edited-beyond-recognition manifest.json: the run is refused
    (exit 2, one line naming the file), --overwrite or not, and nothing is removed."""
    out = tmp_path / "out"
    api.run(WING, outdir=out)
    (out / run_folder.MANIFEST).write_text(text)
    before = _files(out)
    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump(WING))
    capsys.readouterr()
    assert cli.main(["run", str(p), "-o", str(out), "--quiet", "--overwrite"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "manifest.json is not a taichi_flap manifest" in err
    assert _files(out) == before


def test_an_unwritable_folder_is_found_before_anything_is_computed(tmp_path, monkeypatch):
    """(As root a read-only mode is no obstacle, so the probe's failure is made here.)"""
    from taichi_flap.engine import simulate

    def refuse(*a, **k):
        raise PermissionError(13, "Permission denied")

    def never(*a, **k):
        raise AssertionError("the run started")

    monkeypatch.setattr(run_folder.tempfile, "mkstemp", refuse)
    monkeypatch.setattr(simulate, "run_wing", never)
    with pytest.raises(api.OutputError, match="cannot write to the output folder.*Permission"):
        api.run(WING, outdir=tmp_path / "ro")


def test_every_column_has_its_unit_in_the_docs():
    """docs/outputs.md lists each column of each CSV with the unit summary.json gives it
    (angles in rad); that summary.json names every column is asserted on the runs above
    and below (a wing's, a butterfly's)."""
    from taichi_flap.butterfly import records
    from taichi_flap.engine import simulate

    doc = (ROOT / "docs" / "outputs.md").read_text()
    rows = {}
    for line in doc.splitlines():
        cells = [c.strip().strip("`") for c in line.strip().strip("|").split("|")]
        if line.startswith("| `") and len(cells) >= 3:
            rows.setdefault(cells[0], set()).add(cells[1])
    for name, unit in {**simulate.UNITS, **records.UNITS}.items():
        assert unit in rows.get(name, ()), (name, unit)
    for angle in ("th_t", "th_a", "beta", "eta", "th", "th_des"):
        assert records.UNITS[angle] == "rad"
    for csv in ("field_T.csv", "convergence.csv", "search.csv"):
        assert f"`{csv}`" in doc


def _flushed(out):
    """The rows summary.json counts (0 while it is not there)."""
    try:
        return json.loads((out / "summary.json").read_text())["steps"]
    except (OSError, ValueError, KeyError):
        return 0


def _poll(predicate, timeout):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if predicate():
            return True
        time.sleep(0.1)
    return False


LONG_WING = dict(WING, time={"dt": 0.02, "duration": 16.0}, wake={"free": True, "rows": 40},
                 output={})


@pytest.mark.parametrize("sig,code", [(signal.SIGINT, 130), (signal.SIGTERM, 143),
                                      (signal.SIGKILL, -9)])
def test_a_signal_stops_the_command_with_its_results_and_resume_finishes_it(
        tmp_path, sig, code):
    """SIGINT and SIGTERM: the run stops at the end of a step, writes what it has, says so
    in one line and exits 130 or 143. SIGKILL cannot be caught: the files hold what the
    last flush wrote, and the same command with --resume finishes the run from the last
    checkpoint (the in-process tests above show that a resumed run is the uninterrupted
    one)."""
    p = tmp_path / "long.yaml"
    p.write_text(yaml.safe_dump(LONG_WING))
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "taichi_flap", "run", str(p), "-o", str(out), "--quiet",
           "--checkpoint-every", "1"]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    try:
        assert _poll(lambda: _flushed(out) > 0 and (out / run_folder.CHECKPOINT).is_file(),
                     120), "no checkpoint"
        proc.send_signal(sig)
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == code, stderr
    summary, cols, table = output.read_run(out)
    steps = int(round(16.0 / 0.02)) + 1
    assert summary["complete"] is False and 0 < table.shape[0] == summary["steps"] < steps
    assert stdout == ""
    if sig != signal.SIGKILL:
        assert stderr.count("\n") == 1 and "--resume" in stderr, stderr
        assert summary["interrupted"] is True
    hidden = lambda: [f for f in _files(out) if f.rsplit("/", 1)[-1].startswith(".")]
    if sig != signal.SIGKILL:
        assert not hidden()                 # an orderly stop leaves no temporary file
        return
    # a kill may land in an atomic write and leave its temporary file: the resume removes it
    r = subprocess.run(cmd[:5] + ["--resume", str(out), "--quiet"], cwd=ROOT,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and r.stdout == r.stderr == "", r.stderr
    summary, _, table = output.read_run(out)
    assert summary["complete"] is True and table.shape[0] == steps
    assert np.array_equal(table[:, 0], np.arange(steps)) and not hidden()


def test_quiet_is_quiet_for_a_butterfly(tmp_path):
    from taichi_flap import scene

    p = tmp_path / "tethered.yaml"
    p.write_text(yaml.safe_dump(scene.merge(scene.read_yaml(ROOT / "scenes" / "tethered.yaml"),
                                            COARSE)))
    r = subprocess.run([sys.executable, "-m", "taichi_flap", "run", str(p), "-o",
                        str(tmp_path / "o"), "--quiet"], cwd=ROOT, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0 and r.stdout == "" and r.stderr == "", r.stderr
    summary, cols, _ = output.read_run(tmp_path / "o")
    assert summary["complete"] is True and set(summary["units"]) == set(cols)
