"""The butterfly runs (taichi_flap/butterfly/flight.py, butterfly/preset.py, engine/trajectory.py): the shipped scenes
end to end (shortened in time, same physics), the sensor without air, the preset's numbers
and scene errors."""
import json
import math

import numpy as np
import pytest
import yaml

from conftest import SCENES
from taichi_flap import cli, scene
from taichi_flap.butterfly import preset as butterfly, config, coupled, records, flight
from taichi_flap.engine import trajectory

SHORT = {"time": {"steps_per_period": 100, "periods": 1, "warmup_periods": 1}}


def test_preset_matches_table_1():
    """Table 1 of the paper: total mass 0.238 g, one wing of 1.18e-3 m^2 reaching
    y_tip = 0.049 m from the body axis (AR = (2 y_tip)^2 / (2 S_W) = 4.07); the wing plate's
    inertia obeys the perpendicular-axis theorem I_zz = I_xx + I_yy."""
    m = butterfly.parantica_sita()
    pf = butterfly.planform()
    assert m.total_mass == pytest.approx(0.238e-3, rel=1e-12)
    assert pf.half_area == pytest.approx(1.18e-3, rel=1e-12)
    assert pf.semispan + butterfly.JOINT_W[1] == pytest.approx(0.049, rel=1e-12)
    assert (2 * 0.049) ** 2 / (2 * pf.half_area) == pytest.approx(4.068, abs=2e-3)
    I = m.wing.inertia
    assert I[2, 2] == pytest.approx(I[0, 0] + I[1, 1], rel=1e-9)


def test_fourier_trajectory_derivatives_are_analytic():
    f = trajectory.Fourier(0.1, (0.3, -0.05), (0.2, 0.01), 0.096)
    t, h = 0.031, 1e-6
    a0, ad, add = f(t)
    assert ad == pytest.approx((f(t + h)[0] - f(t - h)[0]) / (2 * h), rel=1e-7)
    assert add == pytest.approx((f(t + h)[1] - f(t - h)[1]) / (2 * h), rel=1e-6)


def test_stacked_trajectories_are_each_series_with_analytic_derivatives():
    """Joints evaluated together (series of different lengths) give each series' own value,
    and their rates and accelerations are the derivatives of the angles."""
    fs = [trajectory.Fourier(0.1, (0.3, -0.05), (0.2, 0.01), 0.096),
          trajectory.Fourier(-0.4, (0.0, 0.0, 0.02), (), 0.096),
          trajectory.Fourier(0.0, (), (0.7,), 0.096)]
    st = trajectory.Stacked(fs)
    t, h = 0.047, 1e-6
    q, qd, qdd = st(t)
    for k, f in enumerate(fs):
        assert np.allclose((q[k], qd[k], qdd[k]), f(t), rtol=1e-12, atol=1e-12)
    assert np.allclose(qd, (st(t + h)[0] - st(t - h)[0]) / (2 * h), rtol=1e-7)
    assert np.allclose(qdd, (st(t + h)[1] - st(t - h)[1]) / (2 * h), rtol=1e-6)


def test_warped_stroke_has_the_papers_extremes_and_reversal():
    """beta: top 60 deg at t = 0, bottom -20 deg at the reversal t = 0.055 s of T = 0.096 s."""
    f = butterfly.warped_cosine(60.0, -20.0, 0.096, 0.055)
    lo, hi = f.extremes()
    assert math.degrees(hi) == pytest.approx(60.0, abs=0.1)
    assert math.degrees(lo) == pytest.approx(-20.0, abs=0.1)
    t = np.linspace(0, 0.096, 961)
    assert t[np.argmin([f(x)[0] for x in t])] == pytest.approx(0.055, abs=1e-3)


def test_tethered_scene_runs_and_writes_its_outputs(tmp_path):
    """scenes/tethered.yaml with 100 steps a period (instead of 1000) and one warm-up period:
    finite sensor readings, the summary's means, and the figure."""
    p = tmp_path / "tethered.yaml"
    d = yaml.safe_load((SCENES / "tethered.yaml").read_text())
    d["time"] = SHORT["time"]
    p.write_text(yaml.safe_dump(d))
    out = tmp_path / "out"
    assert cli.main(["run", str(p), "-o", str(out), "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["error"] is None
    for k in ("mean_L", "mean_D", "mean_M", "aero_mean_L", "aero_mean_D", "aero_mean_M",
              "inertial_peak_fraction_L"):
        assert math.isfinite(s[k])
    assert 0.0 < s["inertial_peak_fraction_L"] < 1.0
    assert (out / "tethered.png").stat().st_size > 10_000
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert {"beta", "L", "D", "M", "L_aero"} <= set(header)


def test_free_flight_scene_runs_and_records_the_thorax(tmp_path):
    """One free period at 100 steps a period, where the flight is still resolved (the
    pitch after it: 1.90 rad, against 1.95 and 1.96 rad at 200 and 400 steps a period; in
    a second period this untrimmed flight somersaults, and at 100 steps a period that
    tumble, 14 rad, hangs on the last bits of the arithmetic)."""
    p = tmp_path / "free.yaml"
    d = yaml.safe_load((SCENES / "tumble.yaml").read_text())
    d["time"] = {"steps_per_period": 100, "periods": 1, "warmup_periods": 1}
    p.write_text(yaml.safe_dump(d))
    out = tmp_path / "out"
    assert cli.main(["run", str(p), "-o", str(out), "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["error"] is None and len(s["period_states"]) == 2
    # untrimmed: 1.55 rad of pitch-up in the period, so it does not repeat its first period
    # and departs at that period's end
    d = s["departure"]
    assert d["departed"] and d["by"] == "pitch" and d["periods_on_orbit"] == pytest.approx(1.0)
    # the scene's output block: snapshots every T/20 (and the video's T/40 between them:
    # 41 over the period), two Fig. 6 fields, the video and the ParaView collection
    assert len(list((out / "snapshots").glob("*.npz"))) == 41
    for name in ("fields/field_0.000000.png", "fields/field_0.024000.csv", "wake.mp4",
                 "snapshots.pvd", "snapshots/0040.vtp"):
        assert (out / name).is_file(), name
    tb = np.genfromtxt(out / "timeseries.csv", delimiter=",", names=True)
    assert np.all(np.isfinite(tb["x"])) and tb["x"][-1] > tb["x"][0]     # it moves forward
    # released: the thorax is no longer held at its starting velocity and attitude
    assert np.ptp(tb["zd"]) > 0.05 and np.ptp(tb["th_t"]) > 1e-3
    assert (out / "free_flight.png").stat().st_size > 10_000


def test_tethered_in_vacuum_reads_pure_inertia_with_zero_mean():
    """With the air density at zero the aerodynamic parts vanish and the sensor reads the
    inertia of the flapping only; over a period of periodic motion the body's momentum
    returns to its start, so the mean inertial force over the period's samples is zero."""
    sc = scene.load(SCENES / "tethered.yaml", {**SHORT, "fluid": {"density": 0.0}})
    run = flight.run(sc)
    idx = {c: i for i, c in enumerate(run.columns)}
    tb = run.table
    assert np.all(tb[:, idx["L_aero"]] == 0.0) and np.all(tb[:, idx["D_aero"]] == 0.0)
    L = tb[:-1, idx["L"]]
    assert np.max(np.abs(L)) > 0.0
    assert abs(L.mean()) < 1e-3 * np.max(np.abs(L))


@pytest.mark.parametrize("change,key", [
    ({"kinematics": {"joints": {"wobble": {"mean": 1.0}}}}, "kinematics.joints.wobble"),
    ({"body": {"wing_mass": -1.0e-5}}, "body.wing_mass"),
    ({"kinematics": {"period": 0.0}}, "kinematics.period"),
    ({"wake": {"shed_per_period": 30}}, "wake.shed_per_period"),
    ({"wake": {"far_sums_per_period": 30}}, "wake.far_sums_per_period"),
    ({"wake": {"near_periods": 0}}, "wake.near_periods"),
    ({"wake": {"rollup_precision": "single"}}, "wake.rollup_precision"),
])
def test_scene_errors(tmp_path, capsys, change, key):
    d = yaml.safe_load((SCENES / "tethered.yaml").read_text())
    d = scene.merge(d, change)
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(d))
    assert cli.main(["run", str(p)]) == 2
    err = capsys.readouterr().err
    assert key in err and str(p) in err and len(err.strip().splitlines()) == 1


def test_tethered_aerodynamic_readings_are_the_engines_loads_on_both_wings():
    """The aerodynamic part of the sensor equals the vortex lattice's own totals for the pair
    of wings (the image half included): L_aero = F_z, D_aero = -F_x (the mainstream blows
    along -x), M_aero = the head-up moment about the thorax centre, -M_y; and the engine
    driven directly with the same wing motion (evaluate, then commit, each step) gives the
    same loads, step by step."""
    from taichi_flap.butterfly import multibody as mb
    sc = scene.load(SCENES / "tethered.yaml",
                    {"time": {"steps_per_period": 40, "periods": 1, "warmup_periods": 0},
                     "wake": {"shed_per_period": 20}})
    run = flight.run(sc)
    idx = {c: i for i, c in enumerate(run.columns)}
    cp = coupled.Coupled(sc)
    for n in range(run.table.shape[0]):
        t = n * sc.dt
        q = np.zeros(mb.NQ)
        q[:3] = sc.thorax
        cp.accel(t, q, np.zeros(mb.NQ), np.zeros(mb.NQ, bool), keep=True)
        loads = cp.pending
        P = mb.poses(sc.model, cp.last["q"])
        expect = (loads.force[2], -loads.force[0], -loads.moment_about(P.p_B)[1])
        got = run.table[n, [idx["L_aero"], idx["D_aero"], idx["M_aero"]]]
        np.testing.assert_allclose(got, expect, rtol=1e-9, atol=1e-15)
        cp.commit()


def test_free_flight_starts_from_the_scenes_thorax_state_without_warm_up():
    sc = scene.load(SCENES / "tumble.yaml",
                    {"time": {"steps_per_period": 20, "periods": 1, "warmup_periods": 0},
                     "wake": {"shed_per_period": 20}})
    row = flight.run(sc).table[0]
    cols = {c: i for i, c in enumerate(records.COLUMNS_COMMON)}
    assert row[cols["th_t"]] == pytest.approx(math.radians(20.0))
    assert row[cols["xd"]] == pytest.approx(1.0)


def test_dimensionless_numbers_follow_section_2_6():
    """C_beta = 40 deg (beta from 60 to -20 deg), f = 1/0.096 s, y_tip = 0.049 m, U = 1.54 m/s,
    nu = 1.5e-5: mean tip speed 4 C_beta f y_tip, Re, St and Fr as the paper defines them."""
    d = records.dimensionless(scene.load(SCENES / "tethered.yaml"))
    cb, f, y = math.radians(40.0), 1 / 0.096, 0.049
    assert d["C_beta_deg"] == pytest.approx(40.0, abs=0.05)
    assert d["mean_tip_speed"] == pytest.approx(4 * cb * f * y, rel=2e-3)
    assert d["Re"] == pytest.approx(4 * cb * f * y * y / 1.5e-5, rel=2e-3)
    assert d["St"] == pytest.approx(4 * cb * f * y / 1.54, rel=2e-3)
    assert d["Fr"] == pytest.approx(4 * cb * f * math.sqrt(y / 9.80665), rel=2e-3)


def test_free_flight_in_vacuum_puts_the_centre_of_mass_on_a_parabola():
    """Released in vacuum with the wings and abdomen moving, the centre of mass of the whole
    butterfly follows the ballistic parabola of its initial momentum (the joints are internal
    forces), to the integrator's second order: within 1e-5 m after one period of 200 steps
    (measured 6e-7 m)."""
    from taichi_flap.butterfly import multibody as mb
    sc = scene.load(SCENES / "tumble.yaml",
                    {"fluid": {"density": 0.0},
                     "time": {"steps_per_period": 200, "periods": 1, "warmup_periods": 0}})
    run = flight.run(sc)
    cols = {c: i for i, c in enumerate(run.columns)}
    rows = run.table

    def q_of(r):
        return np.array([r[cols[c]] for c in ("x", "z", "th_t", "th_a", "beta", "eta", "th")])

    def qd_of(r, t):
        qd = np.array([r[cols["xd"]], r[cols["zd"]], r[cols["th_t_d"]], 0, 0, 0, 0.0])
        for k, name in enumerate(config.JOINTS):
            qd[3 + k] = sc.joints[name](t)[1]
        return qd

    q0, qd0 = q_of(rows[0]), qd_of(rows[0], 0.0)
    M, _ = mb.dynamics(sc.model, q0, qd0)
    v0 = (M @ qd0)[[mb.X, mb.Z]] / sc.model.total_mass     # centre-of-mass velocity
    c0 = mb.centre_of_mass(sc.model, q0)
    T = rows[-1, cols["t"]]
    c1 = mb.centre_of_mass(sc.model, q_of(rows[-1]))
    expect = np.array([c0[0] + v0[0] * T, c0[2] + v0[1] * T - 0.5 * sc.model.g * T * T])
    np.testing.assert_allclose(c1[[0, 2]], expect, atol=1e-5)
    assert abs(c1[2] - c0[2]) > 0.01                          # it did fall


def test_multi_rate_far_wake_moves_the_tethered_loads_little():
    """The far wake summed at the wing every fifth step and extrapolated in between (the
    default at 1000 steps a period; here 500 and 100 sums a period, rows every T/20) against the
    whole wake summed every step: over a tethered period after one of warm-up, lift, drag
    and pitching moment move by less than 3e-3 of their peaks and their means by less than
    1e-4 of the mean magnitude (measured: 0.7e-3, 1.9e-3, 0.9e-3 and 2e-5, 3e-5, 1.5e-5; at
    1000 steps a period after two of warm-up 0.4e-3, 1.0e-3, 0.5e-3 and 5e-6; with the
    last 0.1 period summed every step rather than 0.4, 2 rows rather than 8, the peaks move
    by 3-9 %)."""
    tables = []
    for sums in (500, 100):
        sc = scene.load(SCENES / "tethered.yaml", {
            "time": {"steps_per_period": 500, "periods": 1, "warmup_periods": 1},
            "wake": {"far_sums_per_period": sums, "shed_per_period": 20}})
        assert sc.vortex.far_every == 500 // sums and sc.vortex.near_rows == 8
        r = flight.run(sc)
        assert r.error is None
        tables.append(r.table)
        cols = list(r.columns)
    for name in ("L", "D", "M"):
        whole, multi = (t[:, cols.index(name)] for t in tables)
        assert np.abs(multi - whole).max() < 3e-3 * np.abs(whole).max(), name
        assert abs(multi.mean() - whole.mean()) < 1e-4 * np.abs(whole).mean(), name


def test_the_mixed_precision_roll_up_moves_the_tethered_loads_by_float32_rounding():
    """The roll-up's direct sum in mixed precision (the default) against the double sum, over
    a tethered period at 200 steps a period after one of warm-up: lift, drag and pitching
    moment within 1e-4 of their peaks and their means within 1e-6 (measured 4e-6, 1e-5,
    8e-6 and 1e-7; at 1000 steps a period 4e-6, 7e-6, 7e-6 and 3e-8): the wake's
    vertices move by the rounding of float32 and nothing amplifies it."""
    tables = []
    for precision in ("double", "mixed"):
        sc = scene.load(SCENES / "tethered.yaml", {
            "time": {"steps_per_period": 200, "periods": 1, "warmup_periods": 1},
            "wake": {"rollup_precision": precision}})
        assert sc.vortex.aero_options()["rollup_precision"] == precision
        r = flight.run(sc)
        assert r.error is None and r.summary["settings"]["rollup_precision"] == precision
        tables.append(r.table)
        cols = list(r.columns)
    assert not np.array_equal(*tables)
    for name in ("L", "D", "M"):
        double, mixed = (t[:, cols.index(name)] for t in tables)
        assert np.abs(mixed - double).max() < 1e-4 * np.abs(double).max(), name
        assert abs(mixed.mean() - double.mean()) < 1e-6 * np.abs(double).mean(), name


def test_far_sums_keep_their_default_rate_when_the_roll_up_is_refined():
    """The far wake's sums default to 200 a period whatever wake.rollups_per_period says, so
    that the roll-up study of scenes/convergence/ refines the roll-up alone (at 20 roll-ups
    a period, far sums as rare would extrapolate over 50 steps)."""
    for rollups in (20, 200, 1000):
        sc = scene.load(SCENES / "tethered.yaml", {"time": {"steps_per_period": 1000},
                                                   "wake": {"rollups_per_period": rollups,
                                                            "shed_per_period": 20}})
        assert sc.vortex.rollup_every == 1000 // rollups and sc.vortex.far_every == 5


def test_a_tethered_runs_prescribed_motion_is_computed_once_a_phase(monkeypatch):
    """Tethered with rigid wings, every coordinate is prescribed and periodic: the body's
    kinematics, M, h and the wing's geometry are computed once a phase (at p dt) and reused.
    What is reused agrees with computing it at each step's own t to rounding (1e-12); the
    loads then agree to what two periods of free wake make of that rounding: 2e-10 of their
    range at the release, growing to 6e-8 within the recorded period (measured), bounded
    here by 1e-9 and 1e-6."""
    from taichi_flap.butterfly import multibody as mb

    sc = scene.load(SCENES / "tethered.yaml", {"time": {"steps_per_period": 100, "periods": 1,
                                                        "warmup_periods": 2}})
    made = []
    real_init = coupled.Coupled.__init__

    def keep(self, *a, **k):
        real_init(self, *a, **k)
        made.append(self)

    monkeypatch.setattr(coupled.Coupled, "__init__", keep)
    cached = flight.run(sc)
    cp = made[0]
    assert len(cp.phases) == sc.steps_per_period
    q0, qd0 = np.zeros(mb.NQ), np.zeros(mb.NQ)
    q0[:3] = sc.thorax
    for n in (-137, -1, 0, 42, 99):                   # steps of the warm-up and the record
        t = n * sc.dt
        q, qd, qdd, _ = cp.prescribed(t, q0, qd0)
        P = mb.poses(sc.model, q)
        M, h, _ = mb.dynamics_parts(sc.model, q, qd, P)
        X, Xd = cp._wing(t, P, qd)
        got = cp._phase(t, q0, qd0)
        assert got is cp._phase(t + 3 * sc.period, q0, qd0)        # computed once a phase
        for want, have in ((q, got[0]), (qd, got[1]), (qdd, got[2]), (M, got[5]),
                           (h, got[6]), (X, got[8][0]), (Xd, got[8][1])):
            assert np.allclose(have, want, rtol=1e-12, atol=1e-12 * np.max(np.abs(want)))

    def every_step(self, *a, **k):
        real_init(self, *a, **k)
        self.phases = None

    monkeypatch.setattr(coupled.Coupled, "__init__", every_step)
    plain = flight.run(sc)
    idx = {c: i for i, c in enumerate(cached.columns)}
    for k in ("L", "D", "M", "E"):
        a, b = cached.table[:, idx[k]], plain.table[:, idx[k]]
        assert np.max(np.abs(a - b)) <= 1e-6 * np.ptp(b), k
        assert abs(a[0] - b[0]) <= 1e-9 * np.ptp(b), k
