"""tools/tethered_readings.py, the readings of the paper's unpublished references for the
tethered experiment (docs/tethered.md): its incidence is the geometry's. (Finding 5 of issue 25,
that the shipped reading's lift is mostly glide lift, was a missing table, not a code defect:
the tool and docs/tethered.md are that table; on the version before there was no tool.)"""
import importlib.util
import sys
from pathlib import Path

import pytest

from taichi_flap import scene

ROOT = Path(__file__).resolve().parents[1]


def tool():
    spec = importlib.util.spec_from_file_location("tethered_readings",
                                                  ROOT / "tools" / "tethered_readings.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules.setdefault(spec.name, mod)     # its dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("pitch,th", [(28.1, 5.0), (0.0, -10.0), (61.9, 20.0)])
def test_a_level_wings_incidence_is_the_pitch_plus_the_feathering(pitch, th):
    """With the stroke and the lead-lag held at zero the wing lies level in the body's
    plane, and its chord meets the mainstream at the body's pitch plus the feathering angle
    (both nose up positive), whatever the abdomen does; the tool's mid-downstroke instant of
    the shipped stroke lies in its downstroke (beta falling through its mean before the
    reversal at 0.573 T)."""
    mod = tool()
    d = scene.read_yaml(ROOT / "scenes" / "tethered.yaml")
    d.pop("output", None)
    d["thorax"]["pitch_deg"] = pitch
    j = d["kinematics"]["joints"]
    j["beta"] = {"mean": 0.0}
    j["eta"] = {"mean": 0.0}
    j["th"] = {"mean": th}
    sc = scene.parse(d, "tethered.yaml")
    inc, _ = mod.incidence(sc, 0.013)
    assert inc == pytest.approx(pitch + th, abs=1e-9)
    shipped = scene.load(ROOT / "scenes" / "tethered.yaml")
    t_star = mod.mid_downstroke(shipped.joints["beta"])
    assert 0.0 < t_star / shipped.period < 0.573
    b, b_rate, _ = shipped.joints["beta"](t_star)
    assert b == pytest.approx(shipped.joints["beta"].mean, abs=1e-9) and b_rate < 0.0
