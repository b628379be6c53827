"""The departure rule (taichi_flap/butterfly/departure.py): a free flight leaves its orbit, its
first recorded period repeated, when its thorax pitch is 30 deg off it or its height one wing
length. Checked on flights whose departure time is known in closed form."""
import math

import numpy as np
import pytest

from conftest import SCENES
from taichi_flap import scene
from taichi_flap.butterfly import departure

T = 0.096                                  # s, the butterfly's period
N = 200                                    # samples a period
Y_TIP = 0.049                              # m


def flight(periods: int, extra_pitch=None, extra_z=None):
    """t, z, pitch of a periodic flight (pitch 30 +- 10 deg, z +- 5 mm; its x, which the
    rule ignores, is not needed) plus extra_pitch(t) rad and extra_z(t) m."""
    t = np.arange(periods * N + 1) * (T / N)
    w = 2.0 * math.pi / T
    pitch = np.radians(30.0 + 10.0 * np.sin(w * t) + 3.0 * np.cos(2 * w * t))
    z = 5e-3 * np.sin(w * t + 0.4)
    if extra_pitch is not None:
        pitch = pitch + extra_pitch(t)
    if extra_z is not None:
        z = z + extra_z(t)
    return t, z, pitch


def test_a_periodic_flight_never_departs_and_its_orbit_is_itself():
    t, z, pitch = flight(6)
    d = departure.departure(t, z, pitch, T, Y_TIP)
    assert d["departed"] is False and d["periods_on_orbit"] == pytest.approx(6.0)
    assert d["max_dpitch_deg"] < 1e-9 and d["max_dz_m"] < 1e-12
    z_o, p_o = departure.orbit(t, z, pitch, T)(t + 3 * T)      # any later time
    assert np.allclose(p_o, pitch) and np.allclose(z_o, z)


@pytest.mark.parametrize("rate_deg_s", [100.0, 400.0])
def test_a_pitch_deviation_growing_from_the_first_period_departs_when_it_reaches_30_deg(
        rate_deg_s):
    """The deviation is rate (t - T) after the first period: it departs at T + 30 / rate."""
    r = math.radians(rate_deg_s)
    t, z, pitch = flight(8, extra_pitch=lambda t: r * np.maximum(t - T, 0.0))
    d = departure.departure(t, z, pitch, T, Y_TIP)
    expected = T + 30.0 / rate_deg_s
    assert d["departed"] and d["by"] == "pitch"
    assert expected <= d["t_departure_s"] <= expected + T / N + 1e-12
    assert d["periods_on_orbit"] == pytest.approx(d["t_departure_s"] / T)
    # the largest deviation in each period grows as the ramp does, to the last sample
    per = d["max_dpitch_deg_per_period"]
    assert per[0] == pytest.approx(0.0, abs=1e-9)
    assert per[1] == pytest.approx(rate_deg_s * T, rel=1e-9)


def test_a_sinking_flight_departs_by_height_after_one_wing_length():
    w = 0.2                                                    # m/s, sinking
    t, z, pitch = flight(8, extra_z=lambda t: -w * np.maximum(t - T, 0.0))
    d = departure.departure(t, z, pitch, T, Y_TIP)
    expected = T + Y_TIP / w
    assert d["departed"] and d["by"] == "height"
    assert expected <= d["t_departure_s"] <= expected + T / N + 1e-12


def test_a_steady_pitch_over_is_not_an_orbit_it_departs_at_the_first_periods_end():
    """An untrimmed flight pitching over at 900 deg/s (scenes/tumble.yaml does about that)
    gains 86 deg a period, so its second period is 86 deg off the first at once."""
    r = math.radians(900.0)
    t, z, pitch = flight(3, extra_pitch=lambda t: r * t)
    d = departure.departure(t, z, pitch, T, Y_TIP)
    assert d["departed"] and d["by"] == "pitch"
    assert d["t_departure_s"] == pytest.approx(T, abs=T / N)


def test_a_record_shorter_than_a_period_is_its_own_orbit():
    t, z, pitch = flight(1)
    t, z, pitch = t[:N // 2], z[:N // 2], pitch[:N // 2]
    d = departure.departure(t, z, pitch, T, Y_TIP)
    assert d["departed"] is False and d["periods_on_orbit"] == pytest.approx(0.5, abs=0.01)


def test_the_height_limit_is_the_wing_tips_distance_from_the_body_axis():
    """The preset's wing (Table 1): semispan 45 mm on a shoulder 4 mm off the body axis,
    y_tip 49 mm (the length the paper's Re and tip speed use, records.dimensionless)."""
    sc = scene.load(SCENES / "free_flight.yaml")
    assert departure.height_limit(sc) == pytest.approx(0.049, rel=1e-12)
