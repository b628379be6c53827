"""The cost of eq. (6) (taichi_flap/studies/period_map.py) on made-up flights whose cost is
known in closed form. studies/periodic.py's docstring measures every state in the
butterfly's own scales, the mean chord c, the period T and the mass m:
J = sum_i q_i (s_f,i - s_s,i)^2 / ref_i^2 + r loss / (m c^2 / T^2), ref = (c, 1 rad, c / T,
c / T, 1 / T) for (z, th_t, xd, zd, th_t_d). So a flight that ends two chords higher than it
started costs 4 q_z, whatever the butterfly's size, and a flight that ends where it started
costs only its energy loss."""
import pytest

from taichi_flap import scene
from taichi_flap.scene.search_block import DEFAULT_WEIGHTS, STATES
from taichi_flap.studies.period_map import Cost

SC = scene.load("scenes/periodic_flight.yaml")          # parsed only: nothing flies here
C, T, M = SC.planform.mean_chord, SC.period, SC.model.total_mass
WEIGHTS = dict(DEFAULT_WEIGHTS, z=2.0, th_t=3.0, xd=5.0, zd=7.0, th_t_d=11.0, energy=13.0)
START = {"z": 0.31, "th_t": -0.2, "xd": 1.1, "zd": 0.05, "th_t_d": 0.7}   # off zero


def flight(end: dict, loss: float = 0.0) -> dict:
    out = {f"start.{s}": START[s] for s in STATES}
    out.update({f"end.{s}": end.get(s, START[s]) for s in STATES})
    out["loss"] = loss
    return out


# two of each state's natural unit: two chords, two radians, two chords a period, two
# radians a period
TWO_UNITS = {"z": 2.0 * C, "th_t": 2.0, "xd": 2.0 * C / T, "zd": 2.0 * C / T,
             "th_t_d": 2.0 / T}


@pytest.mark.parametrize("state", STATES)
def test_a_departure_of_two_natural_units_costs_four_times_its_weight(state):
    cost = Cost.of(SC, WEIGHTS)
    terms = cost.terms(flight({state: START[state] + TWO_UNITS[state]}))
    assert terms[state] == pytest.approx(4.0 * WEIGHTS[state], rel=1e-12)
    assert all(terms[s] == 0.0 for s in STATES if s != state)
    assert terms["energy"] == 0.0


def test_a_flight_that_ends_where_it_started_costs_only_its_energy_loss():
    """The loss of one unit of energy m c^2 / T^2 costs r; a periodic flight's periodicity
    terms are zero wherever the period starts."""
    cost = Cost.of(SC, WEIGHTS)
    terms = cost.terms(flight({}, loss=M * C * C / (T * T)))
    assert terms["energy"] == pytest.approx(WEIGHTS["energy"], rel=1e-12)
    assert all(terms[s] == 0.0 for s in STATES)
    # an energy gain is no cost (the residual's square root would not exist)
    assert cost.terms(flight({}, loss=-1.0))["energy"] == 0.0
