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
