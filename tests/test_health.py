"""The run's health (taichi_flap/core/health.py): a run whose numbers are broken but finite says so,
softly (it finishes, one warning line, summary.json's health) or hard (it stops at the step,
exit 1 with one line, what was computed written)."""
import json

import numpy as np
import pytest

from taichi_flap import cli, scene
from taichi_flap.core import health
from taichi_flap.core.errors import NumericalError
from taichi_flap.engine import simulate

# a valid heave scene that no resolution can carry: 2 chords of heave at k = 50 (a vertical
# speed of 200 times the mainstream), 6 steps a period, a wake core of 1e-9 chords. Before
# the health existed it ran to the end with exit 0 and CL from -1.9e12 to 4.6e14 (its trailing
# edge's induced velocity folded the nascent row over the wing; with the shed line kept off
# the wing it still reaches 67 times its quasi-steady scale)
DEGENERATE_HEAVE = {
    "name": "degenerate_heave", "model": "wing", "fluid": {"density": 1.2, "speed": 1.0},
    "wing": {"planform": {"kind": "rectangle", "aspect_ratio": 4.0, "chord": 1.0},
             "panels": {"chordwise": 4, "spanwise": 8}, "symmetric": True},
    "motion": {"kind": "heave", "amplitude": 2.0, "reduced_frequency": 50.0},
    "time": {"dt": 0.01, "duration": 1.0}, "wake": {"core_radius": 1e-9}}


def write(tmp_path, d):
    import yaml

    p = tmp_path / f"{d['name']}.yaml"
    p.write_text(yaml.safe_dump(d))
    return p


def test_a_finite_blow_up_stops_at_its_step_with_exit_1_and_one_line(tmp_path, capsys):
    """The degenerate heave exits 1 with one line naming the step and the quantity (the load
    past 20 times its quasi-steady scale, at step 11), and the steps before it are written."""
    out = tmp_path / "run"
    assert cli.main(["run", str(write(tmp_path, DEGENERATE_HEAVE)), "-o", str(out),
                     "--quiet"]) == 1
    err = [line for line in capsys.readouterr().err.splitlines() if line.startswith("error")]
    assert len(err) == 1
    assert "step 11" in err[0] and "quasi-steady scale" in err[0] and "hard limit" in err[0]
    s = json.loads((out / "summary.json").read_text())
    assert s["steps"] == 11 and "health" in s["error"]
    rows = np.genfromtxt(out / "timeseries.csv", delimiter=",", names=True)
    assert rows.shape == (11,)
    assert s["health"]["load"]["first_past_soft"] is not None


def test_a_resolved_run_is_healthy_with_room_to_spare():
    """The steady AR 8 start of the validation scenes stays far inside every limit: its
    load under a tenth of the scale (measured 0.064), no jump (1.000), the condition number
    as at the start."""
    from conftest import SCENES

    run = simulate.run_wing(scene.load(SCENES / "validation" / "steady_ar8.yaml"))
    h = run.summary["health"]
    assert h["ok"] is True
    assert h["load"]["largest"] < 0.1 * health.LIMITS["load"].soft
    assert h["circulation_jump"]["largest"] < 1.01
    assert h["condition"]["largest"] < 1.01


def test_past_a_soft_limit_the_run_finishes_and_says_so_on_one_line(tmp_path, capsys,
                                                                    monkeypatch):
    """With the load's soft limit lowered below what a steady start reaches, the run ends
    normally (exit 0), one warning line names the quantity, and summary.json's health says
    not ok with the first step past it."""
    monkeypatch.setitem(health.LIMITS, "load", health.Limit(1e-3, 20.0, "the load"))
    from conftest import SCENES

    out = tmp_path / "run"
    assert cli.main(["run", str(SCENES / "validation" / "steady_ar8.yaml"), "-o", str(out),
                     "--quiet"]) == 0
    warn = [line for line in capsys.readouterr().err.splitlines() if "health" in line]
    assert len(warn) == 1 and warn[0].startswith("warning") and "the load" in warn[0]
    s = json.loads((out / "summary.json").read_text())
    assert s["health"]["ok"] is False and s["health"]["load"]["first_past_soft"] == 0
    assert s["error"] is None


def test_a_jump_of_the_circulation_is_judged_against_both_neighbours():
    """A step whose largest |Gamma| is 5 times its neighbours' is past the soft limit (3),
    judged when the next step is known; a circulation that steps up and stays (a start, a
    change of regime) is no jump, nor is round-off against the motion's circulation scale;
    one 40 times its neighbours' stops the run (hard 30)."""
    h = health.Health()
    for n, g in enumerate([1.0, 1.0, 5.0, 1.0, 1.0]):
        h.step(n, 0.01 * n, g, 0.1, None)
    assert h.summary()["circulation_jump"]["first_past_soft"] == 2
    assert h.summary()["circulation_jump"]["largest"] == pytest.approx(5.0)
    h = health.Health()
    for n, g in enumerate([0.0, 0.0, 1.0, 5.0, 5.0, 2.5, 2.5, 2.5]):
        h.step(n, 0.01 * n, g, 0.1, None)
    assert h.summary()["ok"] is True
    # round-off circulations (a flat wing at zero incidence) are judged against V c
    h = health.Health()
    for n, g in enumerate([1e-17, 1e-16, 1e-18, 4e-17]):
        h.step(n, 0.01 * n, g, 0.0, None, g_scale=1.0)
    assert h.summary()["ok"] is True
    h = health.Health()
    with pytest.raises(NumericalError, match="step 2 .*hard limit 30"):
        for n, g in enumerate([1.0, 1.0, 40.0, 1.0]):
            h.step(n, 0.01 * n, g, 0.1, None)


def test_the_condition_number_is_judged_against_the_runs_first():
    """A matrix whose condition number grows 20 times since the run's first check passes the
    soft limit (10); 200 times stops the run (hard 100)."""
    h = health.Health()
    for n, c in enumerate([12.0, 13.0, 240.0]):
        h.step(n, 0.0, 1.0, 0.1, c)
    assert h.summary()["condition"]["first_past_soft"] == 2
    with pytest.raises(NumericalError, match="condition number"):
        h.step(3, 0.0, 1.0, 0.1, 2400.0)


def test_a_checkpoint_keeps_the_record():
    """state() and restore() carry the record, steps of a warm-up (negative) and 'none yet'
    included, so that a resumed run's summary is the uninterrupted run's."""
    h = health.Health(origin=100)
    for n, g in enumerate([1.0, 1.0, 5.0, 1.0]):
        h.step(n, 0.0, g, 0.05 * n, 10.0 + n if n % 2 == 0 else None)
    h2 = health.Health(origin=100)
    h2.restore(h.state())
    assert h2.summary() == h.summary()
    assert h2.summary()["circulation_jump"]["first_past_soft"] == 2 - 100
    assert h2.summary()["energy"]["step"] is None
