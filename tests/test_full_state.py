"""The whole flight's period map (taichi_flap/studies/full_state.py): its state holds what the
next step reads, it factors out the flight's translation, and the subspace iteration finds a
known operator's dominant eigenvalues. The orbit is scenes/periodic_flight.yaml coarsened to
100 steps a period (the map's properties do not depend on the resolution)."""
import numpy as np
import pytest

from taichi_flap.butterfly import multibody as mb
from taichi_flap.studies import full_state as fs

SCENE = "scenes/periodic_flight.yaml"
COARSE = {"time": {"steps_per_period": 100}, "wake": {"shed_per_period": 20}}


@pytest.fixture(scope="module")
def orbit():
    sc = fs.flight_scene(SCENE, COARSE)
    start = fs.section(sc, 1)
    lay = fs.layout(sc, start)
    end = fs.section(sc, 1 + sc.steps_per_period)       # the same flight, one period on
    return sc, start, lay, end


def test_a_checkpoint_at_the_section_continues_the_flight_to_the_bit(orbit):
    sc, start, lay, end = orbit
    again = fs.section(sc, 1 + sc.steps_per_period, resume=start)
    assert np.array_equal(fs.pack(again, lay), fs.pack(end, lay))


def test_the_state_vector_holds_what_the_next_step_reads(orbit):
    """P of the packed state is the flight a period on. Packing and unpacking round the
    state by 1e-17 of its scales, which the wake amplifies over a period to about 1e-9 of the
    largest entry (docs/periodic.md, the sensitivity): equal to 1e-7. What the vector leaves
    out is not read: with the last evaluation's arrays (vl.last.*) zeroed, P is the same to
    the bit."""
    sc, start, lay, end = orbit
    v = fs.pack(start, lay)
    got = fs.period_map((SCENE, COARSE, v, start, lay, None))
    want = fs.pack(end, lay)
    assert np.max(np.abs(got - want)) < 1e-7 * np.max(np.abs(want))
    blank = {k: (np.zeros_like(x) if k.startswith("vl.last.") else x) for k, x in start.items()}
    assert np.array_equal(fs.period_map((SCENE, COARSE, v, blank, lay, None)), got)


def test_the_map_does_not_see_where_the_flight_is(orbit):
    """Moving the whole flight, thorax and wake, 0.3 m forward and 0.1 m down leaves the map's
    output the same to rounding: the state is relative to the thorax."""
    sc, start, lay, end = orbit
    moved = dict(start)
    q = np.array(start["loop.q"], float)
    q[mb.X] += 0.3
    q[mb.Z] -= 0.1
    moved["loop.q"] = q
    v = fs.pack(start, lay)
    got = fs.period_map((SCENE, COARSE, v, moved, lay, None))
    want = fs.pack(end, lay)
    assert np.max(np.abs(got - want)) < 1e-7 * np.max(np.abs(want))


def test_subspace_iteration_finds_a_known_operators_dominant_eigenvalues():
    """A non-normal 60 x 60 operator with eigenvalues 3, -2.5, 1.2 +- 0.9i, then 0.8 ... 0.05:
    the block of 6 returns the four leading ones to 1e-8, their vectors as eigenvectors."""
    rng = np.random.default_rng(7)
    lam = np.concatenate([[3.0, -2.5, 1.2, 1.2], np.linspace(0.8, 0.05, 56)])
    S = rng.standard_normal((60, 60)) + 3.0 * np.eye(60)
    D = np.diag(lam)
    D[2:4, 2:4] = [[1.2, 0.9], [-0.9, 1.2]]               # the pair 1.2 +- 0.9i
    A = S @ D @ np.linalg.inv(S)
    mu, X, res, its = fs.subspace_iteration(lambda V: A @ V, 60, 6, 300, tol=1e-12)
    want = sorted([3.0, -2.5, 1.2 + 0.9j, 1.2 - 0.9j], key=lambda z: (-abs(z), z.imag))
    got = sorted(mu[:4], key=lambda z: (-abs(z), z.imag))
    assert np.allclose(got, want, rtol=1e-8, atol=0)
    for i in range(4):
        assert np.linalg.norm(A @ X[:, i] - mu[i] * X[:, i]) < 1e-6 * np.linalg.norm(X[:, i])


def test_floquet_whole_reports_both_maps_and_the_largest_flight_mode(tmp_path, capsys):
    """``floquet --whole -o f.json``: the body block (labelled) and the whole system's modes,
    largest |mu| first, each classed by its body part; body_dominant_abs is the largest |mu|
    of a flight mode (none: null); along_flight holds the body's response carried along the
    flight. Coarse (100 steps a period), a block of 2, 2 iterations, one period along."""
    import json

    from taichi_flap import cli

    out = tmp_path / "f.json"
    argv = ["floquet", SCENE, "--set", "time.steps_per_period=100", "--whole", "--block", "2",
            "--iterations", "2", "--along", "1", "--workers", "1", "-o", str(out)]
    assert cli.main(argv) == 0
    doc = json.loads(out.read_text())
    assert doc["map"].startswith("body block")
    whole = doc["whole_system"]
    assert whole["state_size"] == 5586 and whole["body_states"] == 4
    absolute = [m["abs"] for m in whole["modes"]]
    assert absolute == sorted(absolute, reverse=True)
    for m in whole["modes"]:
        assert m["kind"] == ("flight" if m["body_part_primary"] > fs.BODY_DOMINANT else "wake")
        assert m["body_part"] <= m["body_part_primary"] <= 1.0
        assert sum(m["parts"].values()) + m["body_part"] == pytest.approx(1.0)
    flight = [m["abs"] for m in whole["modes"] if m["kind"] == "flight"]
    assert doc["body_dominant_abs"] == (max(flight) if flight else None)
    assert doc["along_flight"]["error"] is None
    along = doc["along_flight"]["periods"]
    assert [t["period"] for t in along] == [1] and np.shape(along[0]["body_response"]) == (4, 4)
    shown = capsys.readouterr().out
    assert "whole system" in shown and "carried along the flight" in shown


def test_the_tangent_along_the_flight_is_the_odd_part_of_perturbed_flights():
    """A +-1e-8 rad pitch departure at the section, flown three periods in double: the odd
    part of the body's departure, (p - m) / 2 delta, is the tangent map's body response
    Phi_n's pitch column at every period end, within 1 %. (Measured: 0.5, 0.1 and 0.3 %,
    while the departure grows 190 times.) The body block alone, the same period's map from
    the orbit's wake, misses the second period by an order of magnitude: the perturbation's
    own wake, shed in the first period, acts in the second."""
    sc, start, lay, s0 = fs.orbit_section(SCENE, COARSE)
    delta = 1e-8
    e = np.zeros(lay.size)
    e[0] = 1.0                                            # pitch, in radians
    p, m = (fs.states_along((SCENE, COARSE, s, start, lay, None, 3))
            for s in (s0 + delta * e, s0 - delta * e))
    from taichi_flap.studies import runner

    tangent = fs.tangent_along(SCENE, runner.InProcess(), COARSE, periods=3)
    phi = [np.array(t["body_response"]) for t in tangent["periods"]]
    for n in range(3):
        odd = (p[n] - m[n])[:lay.n_body] / (2.0 * delta)
        assert np.linalg.norm(odd - phi[n][:, 0]) < 0.01 * np.linalg.norm(odd)
    block = phi[0]                                        # the first period is the body block
    odd2 = (p[1] - m[1])[:lay.n_body] / (2.0 * delta)
    assert np.linalg.norm(block @ block[:, 0]) < 0.2 * np.linalg.norm(odd2)
