"""The period map's central-difference steps (taichi_flap/studies/stability.py): each state
moved by the same fraction fd of its natural scale, the butterfly's mean chord c and period T
(studies/periodic.py's docstring), so that the difference quotients are equally accurate and
the eigenvectors' components compare. Concretely: a pitch-rate step held for one period turns
the body through the pitch step, a speed step held for one period carries it fd chords, and a
torsion wing's twist rate step held for one period twists it through the twist step."""
import pytest

from taichi_flap import scene
from taichi_flap.studies import stability

FD = 1e-3


@pytest.mark.parametrize("path", ["scenes/periodic_flight.yaml",
                                  "scenes/periodic_flight_torsion.yaml"])
def test_every_state_is_stepped_by_the_same_fraction_of_its_scale(path):
    sc = scene.load(path)
    T, c = sc.period, sc.planform.mean_chord
    names = stability.map_states(sc)
    h = dict(zip(names, stability.map_steps(sc, FD)))
    assert h["th_t"] == pytest.approx(FD)                 # rad
    assert h["th_t_d"] * T == pytest.approx(h["th_t"])    # rad/s over one period
    assert h["xd"] * T == pytest.approx(FD * c)           # m/s over one period: fd chords
    assert h["zd"] == pytest.approx(h["xd"])
    if sc.torsion is not None:
        assert h["e"] == pytest.approx(FD)
        assert h["e_d"] * T == pytest.approx(h["e"])
    else:
        assert "e" not in h


def test_a_flight_along_the_leading_eigenvector_grows_by_its_multiplier_over_a_period():
    """The body block M (central differences of one period, each state moved alone) against
    flights moved along M's leading eigenvector v at another amplitude: the odd part of the
    +-delta pair after one period, (P(s0 + d) - P(s0 - d)) / 2 with d = delta Re(v), is
    Re(mu v) delta to within 10 % of its size (the linear window covers the first period;
    docs/periodic.md), in double precision with the direct sum (the scene at T/100, whose
    map need not have s0 as a fixed point for this to hold)."""
    import numpy as np

    from taichi_flap.studies import runner

    sc = scene.load("scenes/periodic_flight.yaml", {
        "time": {"steps_per_period": 100}, "wake": {"rollup_precision": "double",
                                                    "method": "direct"}})
    ex = runner.InProcess()
    block = stability.multipliers_of(sc, ex, FD)
    scale = np.array(block["steps"]) / FD
    lead = block["modes"][0]
    mu = complex(*lead["mu"])
    v = np.array([complex(*lead["vector"][k]) for k in block["states"]])
    sc, template, s0 = stability.release_of(sc, ex)
    d = 3e-4 * np.real(v) / np.linalg.norm(np.real(v) / scale)
    plus, minus = (np.array(stability.resumed_states((sc, template, s, 1, None))[0])
                   for s in (s0 + d, s0 - d))
    odd = 0.5 * (plus - minus) / scale
    want = np.real(mu * v) * 3e-4 / np.linalg.norm(np.real(v) / scale) / scale
    assert np.linalg.norm(odd - want) < 0.1 * np.linalg.norm(want)


@pytest.mark.parametrize("path", ["scenes/periodic_flight.yaml",
                                  "scenes/periodic_flight_torsion.yaml"])
def test_a_flight_resumed_at_the_release_is_the_flight_that_warms_up_alone(path):
    """The map's perturbed flights share one warm-up (stability.release_of): resumed from
    the release checkpoint and released at a perturbed state, a flight ends its period
    bitwise where the same perturbed scene flown from the start does (the warm-up does not
    depend on the state released)."""
    import numpy as np

    from taichi_flap.studies import period_map, runner

    sc = scene.load(path, {"time": {"steps_per_period": 100}})
    sc, template, s0 = stability.release_of(sc, runner.InProcess())
    s = s0 + stability.map_steps(sc, FD)
    resumed = stability.resumed_states((sc, template, s, 1, None))[0]
    alone = period_map.evaluate((stability.perturbed(sc, s), None))
    assert alone["error"] is None
    want = [alone[f"end.{k}"] for k in stability.map_states(sc)]
    if sc.torsion is not None:
        # evaluate reads the twist as theta - theta_d, the loop holds it: equal to the
        # rounding of that subtraction
        assert np.array(resumed)[:4].tolist() == want[:4]
        assert resumed[4:] == pytest.approx(want[4:], rel=1e-12, abs=1e-15)
    else:
        assert resumed == want
