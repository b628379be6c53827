"""The butterfly's periodic flight (taichi_flap/studies/periodic.py, the warm-up path of
taichi_flap/engine/trajectory.py and taichi_flap/butterfly/flight.py): the path's fit, the held and the
released thorax, the release of a perturbed state without an impulse, eq. (6)'s energy
term against the energy balance, the search block's errors, the search's parallel and
serial evaluations, and the shipped periodic scene."""
import copy
import csv

import numpy as np
import pytest
import yaml

from conftest import SCENES
from taichi_flap import cli, scene
from taichi_flap.butterfly import records, flight
from taichi_flap.engine import trajectory
from taichi_flap.scene import search_block
from taichi_flap.studies import period_map, runner, trim

FREE = SCENES / "tumble.yaml"
PERIODIC = SCENES / "periodic_flight.yaml"


def small_raw(**search) -> dict:
    """The free-flight scene at a resolution for tests (2 x 3 panels, T/40), no output."""
    raw = yaml.safe_load(FREE.read_text())
    raw.pop("output")
    raw["wing"] = {"panels": {"chordwise": 2, "spanwise": 3}}
    raw["time"] = {"steps_per_period": 40, "periods": 1, "warmup_periods": 1}
    raw["wake"] = {"shed_per_period": 20, "periods": 1}
    raw["search"] = search or {"joints": {"th.mean": [-20.0, 30.0]},
                               "thorax": {"pitch_rate_deg": [-3000.0, 3000.0]},
                               "evaluations": 9, "rounds": 1}
    return raw


def test_fit_path_reproduces_a_path_through_its_samples():
    """A path with drift and three harmonics, sampled over a period, is fitted back to
    rounding: the positions and the rates at any time, the warm-up's too (t < 0)."""
    T = 0.096
    f = lambda a, b: trajectory.Fourier(0.0, a, b, T)
    true = trajectory.ThoraxPath((0.1, -0.02, 0.3), (1.1, -0.05, 0.4),
                                 (f((0.01, 0.002), (0.0, 0.001, 0.0005)),
                                  f((0.004,), (0.003, 0.0, 0.001)), f((0.2, 0.05), (0.1,))))
    t = np.linspace(0.0, T, 101)
    q = np.stack([true(x)[0] for x in t], axis=1)
    fit = trajectory.fit_path(t, q, T, 8)
    for x in (-0.13, -0.05, 0.0, 0.031, 0.09):
        assert np.allclose(fit(x)[0], true(x)[0], atol=1e-12)
        assert np.allclose(fit(x)[1], true(x)[1], atol=1e-10)


def _scene(raw, **thorax):
    raw = copy.deepcopy(raw)
    raw["thorax"].update(thorax)
    return scene.parse(raw, "test")


def test_a_held_flight_moves_on_its_warmup_path_and_reports_the_holding_force():
    """hold=True keeps the thorax on the warm-up path through the recording; a released
    flight needs no holding force (the F_hold columns are zero)."""
    raw = small_raw()
    path = {"x": {"rate": 0.9, "cos": [0.002]}, "z": {"rate": 0.0, "sin": [0.001]},
            "pitch_deg": {"rate": 0.0, "cos": [5.0], "sin": [2.0]}}
    raw["thorax"]["warmup_path"] = path
    sc = scene.parse(raw, "test")
    held = flight.run(sc, hold=True)
    idx = {c: i for i, c in enumerate(held.columns)}
    for row in held.table[::7]:
        q, qd = sc.warmup_path(row[idx["t"]])
        assert np.allclose([row[idx["x"]], row[idx["z"]], row[idx["th_t"]]], q, atol=1e-14)
        assert np.allclose([row[idx["xd"]], row[idx["zd"]], row[idx["th_t_d"]]], qd,
                           atol=1e-12)
    assert np.abs(held.table[:, idx["F_hold_z"]]).max() > 1e-4
    free = flight.run(sc)
    assert np.abs(free.table[:, [idx["F_hold_x"], idx["F_hold_z"], idx["M_hold"]]]).max() \
        < 1e-12


def test_a_perturbed_release_is_not_an_impulse():
    """Released 0.05 m/s faster upward than its warm-up, the butterfly's first
    acceleration changes by an amount that does not depend on the step (the perturbed
    state carries its own bound circulation: Coupled.rebase). Without the rebase the
    circulation's jump would enter dGamma/dt as an impulse, growing as 1/dt."""
    change = {}
    for spp in (40, 80):
        raw = small_raw()
        raw["time"]["steps_per_period"] = spp
        raw["thorax"]["warmup_path"] = {"x": {"rate": 1.0}, "z": {"rate": 0.0},
                                        "pitch_deg": {"rate": 0.0}}
        acc = []
        for zd in (0.0, 0.05):
            sc = _scene(raw, zd=zd)
            tb = flight.run(sc).table
            idx = {c: i for i, c in enumerate(records.columns(sc))}
            acc.append((tb[1, idx["zd"]] - tb[0, idx["zd"]]) / sc.dt)
        change[spp] = acc[1] - acc[0]
    assert abs(change[40]) > 0.0
    assert change[80] == pytest.approx(change[40], rel=0.3)


def test_the_energy_term_is_the_energy_the_air_takes():
    """Eq. (6)'s energy term, loss = W_joints - (E_f - E_s), equals -W_air over the period
    (the energy balance: the air's work from its own power), to the balance's residual."""
    sc = scene.parse(period_map.scene_with(small_raw(), search_block.parse_search(small_raw(), "t"),
                                         search_block.start_values(small_raw(),
                                                               search_block.parse_search(
                                                                   small_raw(), "t"), "t"),
                                         None), "t")
    out = period_map.evaluate((sc, None))
    run = flight.run(sc)
    W_air = run.summary["energy"]["work"]["air"]
    assert out["loss"] > 0
    assert out["loss"] == pytest.approx(-W_air, rel=2e-3)


BAD = [
    ({"joints": {"wing.mean": [0, 1]}}, "search.joints.wing.mean"),
    ({"joints": {"beta.cos0": [0, 1]}}, "search.joints.beta.cos0"),
    ({"joints": {"beta.mean": [20, 10]}}, "low < high"),
    ({"thorax": {"z": [-1, 1]}}, "cyclic"),
    ({"joints": {}, "thorax": {}}, "no free parameters"),
    ({"joints": {"beta.mean": [30, 40]}}, "starting value 15"),
    ({"joints": {"beta.mean": "wide"}}, "bounds [low, high]"),
]


@pytest.mark.parametrize("block,says", BAD, ids=[b[1] for b in BAD])
def test_bad_search_blocks_exit_2_with_one_line(tmp_path, capsys, block, says):
    raw = small_raw(**block)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(raw))
    assert cli.main(["trim", str(path), "-o", str(tmp_path / "out"), "--workers", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and says in err and "bad.yaml" in err


def test_a_tethered_scene_cannot_be_searched(tmp_path, capsys):
    raw = yaml.safe_load((SCENES / "tethered.yaml").read_text())
    raw["search"] = {"joints": {"beta.mean": [0, 30]}}
    path = tmp_path / "t.yaml"
    path.write_text(yaml.safe_dump(raw))
    assert cli.main(["trim", str(path), "-o", str(tmp_path / "o")]) == 2
    assert "free-flight" in capsys.readouterr().err


def test_parallel_and_serial_searches_give_the_same_cost():
    """A short butterfly search run in two worker processes and in this process: every
    evaluation's J agrees to 1e-12 (the same flights, whatever the process)."""
    raw = small_raw()
    spec = search_block.parse_search(raw, "t")
    w0 = search_block.start_values(raw, spec, "t")
    sc0 = scene.parse(period_map.scene_with(raw, spec, w0, None), "t")
    cost = period_map.Cost.of(sc0, spec.weights)
    lo, hi = spec.bounds

    def job(w):
        return scene.parse(period_map.scene_with(raw, spec, w, period_map.TRANSLATE), "t"), 1

    def search(executor):
        p = trim.Problem(spec.names, lo, hi, w0, job, period_map.evaluate, cost.residuals, 6,
                         period_map.OUTPUTS, 1e-3)
        s = trim.Search(p, executor, trim.Log(None, p.names, p.outputs))
        s.run(p.u(w0), 9)
        return {ev.u: s.J(ev.outputs) for ev in s.log.known.values()}

    pool = runner.ProcessPool(2, threads=1)
    try:
        par = search(pool)
    finally:
        pool.close()
    ser = search(runner.InProcess())
    assert par.keys() == ser.keys() and len(par) >= 3
    for u in par:
        assert par[u] == pytest.approx(ser[u], rel=1e-12, abs=0)


def test_the_shipped_orbit_repeats_its_state_after_a_period():
    """scenes/periodic_flight.yaml (trim's result on tumble.yaml), flown alone for one
    period: |dz| < 1 mm, |d pitch| < 1 deg, |d xd|, |d zd| < 0.02 m/s, |d pitch rate| < 30
    deg/s, mean forward speed > 0.5 m/s."""
    sc = scene.load(PERIODIC, {"time": {"periods": 1}, "output": None})
    out = period_map.evaluate((sc, None))
    assert out["error"] is None
    for s, tol in period_map.TOLERANCE.items():
        assert abs(out[f"end.{s}"] - out[f"start.{s}"]) < tol, s
    assert out["dx"] / sc.period > 0.5


def test_floquet_needs_a_scene_that_warms_up_on_its_orbit(capsys):
    """The period map perturbs the body in the orbit's own wake: a scene without
    thorax.warmup_path is refused in one line (exit 2)."""
    assert cli.main(["floquet", str(FREE), "--workers", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "warmup_path" in err


def test_a_round_moves_the_initial_state_alone_before_every_parameter(tmp_path, monkeypatch):
    """A periodic round's two stages (studies/periodic.py): the first least squares holds the
    joints at their start and moves only the initial thorax state, and lowers J; the second
    frees every parameter and starts from the first's best, whose J it finds again bitwise
    (the first stage's flights resume from one shared warm-up)."""
    from taichi_flap.studies import periodic

    raw = small_raw(joints={"th.mean": [-20.0, 30.0]},
                    thorax={"pitch_deg": [-40.0, 80.0], "pitch_rate_deg": [-3000.0, 3000.0]},
                    evaluations=6, rounds=1, held_trim=False)
    # a warm-up path of its own, so the first stage flies it once and resumes each flight
    # at the release: the second stage's first evaluation, the same point flown whole, agrees
    raw["thorax"]["warmup_path"] = {"start": {"x": 0.0, "z": 0.0, "pitch_deg": 20.0},
                                    "x": {"rate": raw["thorax"]["xd"]}, "z": {"rate": 0.0},
                                    "pitch_deg": {"rate": 0.0}}
    path = tmp_path / "t.yaml"
    path.write_text(yaml.safe_dump(raw))
    warmups = []
    real = periodic.stability.warmup_checkpoint
    monkeypatch.setattr(periodic.stability, "warmup_checkpoint",
                        lambda job: warmups.append(1) or real(job))
    summary = periodic.search(str(path), tmp_path / "o", runner.InProcess())
    assert warmups == [1]                                   # the first stage's one warm-up
    stages = summary["rounds"][0]["stages"]
    assert [st["free"] for st in stages] == ["initial state", "every parameter"]
    with open(tmp_path / "o" / periodic.STATE_LOG) as fh:
        first = list(csv.DictReader(fh))
    with open(tmp_path / "o" / trim.LOG) as fh:
        second = list(csv.DictReader(fh))
    assert not any(k.startswith("th.") for k in first[0])          # only the state moves
    J = [float(r["J"]) for r in first]
    assert min(J) < J[0]                                            # the state alone helps
    best = first[int(np.argmin(J))]
    for key in ("thorax.pitch_deg", "thorax.pitch_rate_deg"):
        assert float(second[0][key]) == pytest.approx(float(best[key]), rel=1e-12)
    start_th = raw["kinematics"]["joints"]["th"]["mean"]
    assert float(second[0]["th.mean"]) == pytest.approx(start_th, rel=1e-12)
    assert float(second[0]["J"]) == min(J)
