"""The passive torsion wing (taichi_flap/butterfly/torsion.py, its coupling in butterfly/coupled.py and
integrate.trapezoidal): section 5 of the paper, eqs. (7)-(8).

The feathering joint is a spring-damper about the desired angle theta_d; what must hold:
the model's numbers against closed forms, the damped oscillator in vacuum, the rigid
feedforward giving back the rigid run, the stiff limit, the energy balance with the air,
and a coupling that stays stable and converges in dt where the air's added inertia is five
times the wing's (where the paper's loose modified Euler blows up).
"""
import math

import numpy as np
import pytest
import yaml
from scipy.optimize import least_squares

from conftest import SCENES
from taichi_flap import api, cli, scene
from taichi_flap.butterfly import preset as butterfly, flight, integrate, multibody as mb, torsion
from taichi_flap.engine import wing

K_PAPER = 6.0e-4                    # N m/rad, section 5.1 (measured on living butterflies)


def _table(run):
    return {c: run.table[:, i] for i, c in enumerate(run.columns)}


def _tethered(overrides):
    return scene.load(SCENES / "tethered.yaml", overrides)


# --- the model's numbers -------------------------------------------------------------------

def test_feathering_inertia_of_a_rectangular_plate_is_m_c2_over_3():
    """A uniform rectangular plate hinged at its leading edge: I = m c^2 / 3 about it."""
    c, m = 0.02, 1.0e-5
    link = butterfly.plate(wing.rectangle(4.0, c), m, n=200)
    assert torsion.feathering_inertia(link) == pytest.approx(m * c * c / 3.0, rel=1e-4)


def test_feathering_inertia_is_the_mass_matrix_entry_at_every_pose():
    """The multibody's M[th, th] is both wings' inertia about the feathering axis: 2 I_theta
    at any pose (pose independent, as the issue says: G_D is computed once)."""
    model = butterfly.parantica_sita()
    I = torsion.feathering_inertia(model.wing)
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = rng.uniform(-1.0, 1.0, mb.NQ)
        M, _ = mb.dynamics(model, q, np.zeros(mb.NQ))
        assert M[mb.TH, mb.TH] == pytest.approx(2.0 * I, rel=1e-12)


def test_added_inertia_of_a_rectangle_about_its_leading_edge():
    """Strip theory for a rectangle of half chord b pivoting about its leading edge (mid-chord
    b aft): rho pi b^2 (b^2/8 + b^2) s = 9/8 rho pi b^4 s (Theodorsen's a = -1)."""
    pf = wing.rectangle(5.0, 0.02)
    b, s, rho = 0.01, pf.semispan, 1.225
    assert torsion.added_inertia_strip(pf, rho) == pytest.approx(
        9.0 / 8.0 * rho * math.pi * b ** 4 * s, rel=1e-9)


def test_the_butterflys_torsion_numbers_are_the_issues_estimates():
    """The preset wing at K = 6.0e-4 N m/rad: about 63 Hz in vacuum; the air's added inertia
    about 1.4 times the wing's, which lowers zeta = 0.7 to about 0.45 (the issue's numbers,
    a check of the inputs, not of a result)."""
    sc = _tethered({"torsion": {"stiffness": K_PAPER, "damping_ratio": 0.7}})
    s = sc.torsion.summary()
    assert s["natural_frequency_hz"] == pytest.approx(63.0, rel=0.02)
    assert s["added_inertia_ratio"] == pytest.approx(1.4, rel=0.05)
    assert s["damping_ratio_in_air"] == pytest.approx(0.45, rel=0.03)


# --- vacuum: a damped oscillator -------------------------------------------------------------

def _vacuum(zeta, offset_deg=10.0, extra=None):
    d = {"fluid": {"density": 0.0}, "body": {"gravity": 0.0},
         "kinematics": {"joints": {j: {"mean": m, "cos": [], "sin": []} for j, m in
                                   (("beta", 20.0), ("th", 5.0), ("th_a", 0.0), ("eta", 0.0))}},
         "time": {"steps_per_period": 1000, "periods": 1, "warmup_periods": 0},
         "torsion": {"damping_ratio": zeta, "feedforward": "inertial",
                     "initial_offset_deg": offset_deg}}
    return flight.run(_tethered(scene.merge(d, extra or {})))


@pytest.mark.parametrize("zeta", [0.1, 0.7])
def test_in_vacuum_the_twist_is_the_damped_oscillator_of_the_reported_inertia(zeta):
    """Thorax held, other joints still, no air, no gravity: I e'' + G_D e' + K e = 0 from
    e(0) = 10 deg, e'(0) = 0. A least-squares fit of the analytic response gives back
    sqrt(K / I) with the reported I within 1 % and the damping ratio within 2 %."""
    run = _vacuum(zeta)
    tb = _table(run)
    t, e = tb["t"], tb["th"] - tb["th_des"]
    e0 = math.radians(10.0)

    def response(p):
        wn, z = p
        wd = wn * math.sqrt(1.0 - z * z)
        return e0 * np.exp(-z * wn * t) * (np.cos(wd * t) + z / math.sqrt(1 - z * z)
                                           * np.sin(wd * t))

    fit = least_squares(lambda p: response(p) - e, x0=[300.0, 0.5], bounds=([1, 0], [1e4, 0.99]))
    wn, z = fit.x
    s = run.summary["torsion"]
    assert wn == pytest.approx(math.sqrt(s["stiffness"] / s["inertia"]), rel=0.01)
    assert z == pytest.approx(zeta, rel=0.02)
    assert np.max(np.abs(fit.fun)) < 0.01 * e0
    assert s["max_abs_twist_deg"] == pytest.approx(10.0, rel=1e-9)


def test_in_vacuum_the_coupled_step_is_second_order():
    """The twist of the vacuum oscillator against its closed form at T/250, T/500, T/1000:
    the error falls fourfold at each halving of dt (the trapezoidal rule)."""
    err = []
    for spp in (250, 500, 1000):
        run = _vacuum(0.3, extra={"time": {"steps_per_period": spp},
                                  "wake": {"shed_per_period": 10}})
        tb = _table(run)
        s = run.summary["torsion"]
        wn, z = math.sqrt(s["stiffness"] / s["inertia"]), 0.3
        wd, t = wn * math.sqrt(1 - z * z), tb["t"]
        exact = math.radians(10.0) * np.exp(-z * wn * t) * (np.cos(wd * t) + z / math.sqrt(
            1 - z * z) * np.sin(wd * t))
        err.append(np.max(np.abs(tb["th"] - tb["th_des"] - exact)))
    assert err[0] / err[1] == pytest.approx(4.0, rel=0.1)
    assert err[1] / err[2] == pytest.approx(4.0, rel=0.1)


def test_in_vacuum_the_inertial_feedforward_follows_the_desired_motion_exactly():
    """Every joint flapping, gravity on, no air: the "inertial" feedforward is the torque that
    follows theta_d in vacuum, so the released wing, starting on theta_d, never leaves it (the
    twist is the state: it stays at rounding), and the spring and damper do no work."""
    d = {"fluid": {"density": 0.0},
         "time": {"steps_per_period": 200, "periods": 1, "warmup_periods": 0},
         "torsion": {"feedforward": "inertial"}}
    run = flight.run(_tethered(d))
    tb = _table(run)
    assert np.max(np.abs(tb["th"] - tb["th_des"])) < 1e-12
    assert np.max(np.abs(tb["tau_spring"])) < 1e-14
    # and the feedforward is the rigid model's feathering torque in vacuum
    rigid = _table(flight.run(_tethered({k: v for k, v in d.items() if k != "torsion"})))
    np.testing.assert_allclose(tb["tau_ff"], rigid["tau_th"], rtol=1e-9, atol=1e-15)


# --- with the air ---------------------------------------------------------------------------

SHORT = {"time": {"steps_per_period": 200, "periods": 1, "warmup_periods": 1}}
# two runs that should fly the same path, compared below float32's rounding: the roll-up in
# double precision (in mixed, kernels/biot_savart.py, two runs whose wakes differ by rounding
# differ by about 2.5e-7 of the loads, and the twist follows)
DOUBLE = {"wake": {"rollup_precision": "double"}}


def test_the_rigid_feedforward_reproduces_the_rigid_run(tmp_path):
    """Section 5.3's set-up: tau_ff is the feathering torque of the rigid run over its first
    recorded period. Undisturbed, the torsion wing then flies the rigid run: loads within
    1e-6 N (and N m), theta within 1e-6 rad, both from a rigid run's folder and computed,
    over the period [0, T) the feedforward was taken from (at t = T it starts again from the
    torque at 0, and the rigid run, one warm-up period old, is not yet quite periodic)."""
    short = scene.merge(SHORT, DOUBLE)
    rigid = api.run(_tethered(short), outdir=tmp_path / "rigid")
    m = 200
    r = {k: v[:m] for k, v in _table(rigid).items()}
    for ff in ({"from": str(tmp_path / "rigid")}, "rigid"):
        run = flight.run(_tethered(scene.merge(short, {"torsion": {"feedforward": ff}})))
        assert run.error is None
        t = {k: v[:m] for k, v in _table(run).items()}
        for k in ("L", "D", "M"):
            np.testing.assert_allclose(t[k], r[k], rtol=0, atol=1e-6)
        np.testing.assert_allclose(t["th"], r["th"], rtol=0, atol=1e-6)
        # the twist stays at the coupling iteration's tolerance (1e-12 rad a step)
        assert np.max(np.abs(t["th"] - t["th_des"])) < 1e-10
        np.testing.assert_allclose(t["tau_th"], r["tau_th"], rtol=1e-6, atol=1e-12)


PAPER_DT = {"time": {"steps_per_period": 1000, "periods": 1, "warmup_periods": 1}}


@pytest.fixture(scope="module")
def rigid_paper_dt():
    return flight.run(_tethered(PAPER_DT))


@pytest.mark.parametrize("factor", [1e2, 1e4])
def test_a_stiff_torsion_joint_gives_back_the_rigid_loads(rigid_paper_dt, factor):
    """K x 100 (about 630 Hz) and K x 1e4 (6.3 kHz, omega dt = 3.8: past any explicit
    scheme's limit) at the paper's dt with the inertial feedforward (the air twists the
    wing): the loads are the rigid run's within 1 % of their peak (the period means, and the
    root mean square of the difference), and the twist shrinks like 1/K."""
    run = flight.run(_tethered(scene.merge(PAPER_DT, {"torsion": {
        "stiffness": K_PAPER * factor, "feedforward": "inertial"}})))
    assert run.error is None
    t, r = _table(run), _table(rigid_paper_dt)
    # after the release: the spring, relaxed when the joint is let go at t = 0, cannot hold
    # the air's torque at once; that transient decays in 1 / (zeta omega) = 0.9 ms in air at K x 100
    after = t["t"] > 0.05 * 0.096
    for k in ("L", "D", "M"):
        peak = np.max(np.abs(r[k]))
        assert abs(t[k][:-1].mean() - r[k][:-1].mean()) < 0.01 * peak, k
        rms = np.sqrt(np.mean((t[k] - r[k])[after] ** 2))
        assert rms < 0.01 * peak, k
    # (the largest single-step differences, 2-4 % of the peak at K x 100, sit at the steps
    # right after a wake row is shed: the lumped release kicks a stiff joint; tests/test_wake)
    twist = np.degrees(np.max(np.abs(t["th"] - t["th_des"])[after]))
    assert twist < 4.1 / factor * 1.5          # 4.1 deg at K: the twist is about tau_air / K


@pytest.fixture(scope="module")
def torsion_paper_dt():
    return flight.run(_tethered(scene.merge(PAPER_DT, {"torsion": {"feedforward": "inertial"}})))


def test_energy_balance_over_a_tethered_period(rigid_paper_dt, torsion_paper_dt):
    """Work of the prescribed joints' torques, of the feathering torque's feedforward, spring
    and damper parts (reported apart) and of the air equals the change of the mechanical
    energy within 1e-3 of the work done, rigid and with torsion (the rigid run's balance
    holds by construction, every coordinate being prescribed; the torsion run's rests on the
    integrated twist and the recorded parts)."""
    for run in (rigid_paper_dt, torsion_paper_dt):
        e = run.summary["energy"]
        W = e["work"]
        assert abs(e["residual"]) < 1e-3 * sum(abs(v) for v in W.values())
        assert W["air"] < 0.0 < W["joints"]           # the wings work on the air
    W = torsion_paper_dt.summary["energy"]["work"]
    assert set(W) == {"joints", "air", "ff", "spring", "damper"}
    # tau_th, the torque the solve applied, is the sum of eq. (8)'s parts as recorded
    tb = _table(torsion_paper_dt)
    np.testing.assert_allclose(tb["tau_th"], tb["tau_ff"] + tb["tau_spring"] + tb["tau_damper"],
                               rtol=1e-12, atol=1e-18)


def test_in_free_flight_the_rigid_feedforward_flies_the_rigid_run():
    """Free flight, undisturbed: with the rigid run's feathering torque (that run integrated
    as the torsion run is, strongly coupled) the torsion butterfly flies its path: thorax
    within 1e-7 m and 1e-7 rad, the twist below 1e-7 rad (the iterations stop at 1e-6 of a
    step's change, and the two runs iterate different sets of coordinates: 1.6e-9 m after a
    period, growing with the flight's instability)."""
    d = scene.merge({"time": {"steps_per_period": 100, "periods": 1, "warmup_periods": 1},
                     "wake": {"shed_per_period": 20}}, DOUBLE)
    sc = scene.load(SCENES / "tumble.yaml", d)
    rigid = _table(flight.run(sc, coupling="strong"))
    run = flight.run(scene.load(SCENES / "tumble.yaml", scene.merge(d, {"torsion": {
        "feedforward": "rigid"}})))
    assert run.error is None
    t = _table(run)
    m = 100
    for k in ("x", "z", "th_t"):
        np.testing.assert_allclose(t[k][:m], rigid[k][:m], rtol=0, atol=1e-7)
    assert np.max(np.abs(t["th"] - t["th_des"])[:m]) < 1e-7



def test_a_plain_function_monitor_stops_a_run_whose_feedforward_is_flown_first():
    """flight.run's monitor may be a plain function (the studies' are): with the rigid
    feedforward, the rigid run flown first watches only a monitor's ``stop``, and the torsion
    run stops where the function says, 5 recorded steps in."""
    d = {"time": {"steps_per_period": 100, "periods": 1, "warmup_periods": 1},
         "wake": {"shed_per_period": 20}, "torsion": {"feedforward": "rigid"}}
    sc = scene.load(SCENES / "tumble.yaml", d)
    run = flight.run(sc, monitor=lambda rows, table, partial, state: rows == 5)
    assert run.error is None and run.summary["interrupted"]
    assert run.table.shape[0] == 5

# --- added mass: the coupling --------------------------------------------------------------

DENSE = {"fluid": {"density": 4.0 * 1.225}, "wake": {"shed_per_period": 10},
         "kinematics": {"joints": {"th": {"mean": 12.0, "sin": [-15.0]}}},
         "torsion": {"feedforward": "inertial"}}


def _dense(spp):
    return _tethered(scene.merge(DENSE, {"time": {"steps_per_period": spp, "periods": 1,
                                                  "warmup_periods": 1}}))


def test_the_papers_loose_modified_euler_blows_up_at_an_added_inertia_ratio_of_5():
    """Air four times as dense (added inertia 5.5 times the wing's): the loose scheme, each
    stage with the air's loads of its own trial state, diverges within a few steps."""
    sc = _dense(1000)
    assert sc.torsion.added_inertia_ratio == pytest.approx(5.5, rel=0.05)
    run = flight.run(sc, coupling="heun")
    assert run.error is not None and run.table.shape[0] < 50


def test_the_strong_coupling_is_stable_and_second_order_at_an_added_inertia_ratio_of_5():
    """The same run strongly coupled (shedding at T/10 to keep it short): stable over the
    period at T/250, T/500 and the paper's T/1000, and the twist converges in dt: going from
    T/500 to T/1000 changes it by far less than 1 % of its peak. The observed order is below
    2 (0.22 % and 0.13 % of the peak from T/500 to T/1000 to T/2000 at T/20 shedding): the lattice's unsteady term dG/dt is a backward
    difference (first order) and each shed row arrives at once; the coupling itself is second
    order (the vacuum test below)."""
    tw = {}
    for spp in (250, 500, 1000):
        run = flight.run(_dense(spp))
        assert run.error is None
        tb = _table(run)
        tw[spp] = (tb["th"] - tb["th_des"])[::spp // 250]
    peak = np.max(np.abs(tw[1000]))
    d1 = np.max(np.abs(tw[250] - tw[500]))
    d2 = np.max(np.abs(tw[500] - tw[1000]))
    assert d2 < 0.01 * peak
    assert d1 / d2 > 1.4                       # it converges: order above 0.5


def test_the_quasi_newton_iteration_converges_where_plain_iteration_diverges():
    """A linear oscillator with an added-mass-like load -mu x_d' / dt on its rate (the
    corrector's gain -mu / 2): plain fixed-point iteration diverges for mu > 2, the
    quasi-Newton one converges to the trapezoidal rule's solution."""
    mu, dt, w = 6.0, 1e-3, 50.0

    def accel(t, q, v):
        return -w * w * q - mu * (v - state["v0"]) / dt

    state = {"v0": np.array([0.3])}
    q, v = np.array([1.0]), state["v0"]
    a0 = -w * w * q
    free = np.array([True])
    q1, v1, a1, k = integrate.trapezoidal(accel, 0.0, q, v, a0, dt, free, tol=1e-14)
    # the trapezoidal rule's step, solved directly
    A = 1.0 + 0.5 * dt * (0.5 * dt * w * w + mu / dt)
    b = v + 0.5 * dt * (a0 - w * w * (q + 0.5 * dt * v) + mu * v / dt)
    assert v1[0] == pytest.approx(b[0] / A, rel=1e-10)
    assert k < 10
    # plain iteration of the corrector (Heun's, repeated) runs away from it
    x = v + dt * a0
    errors = []
    for _ in range(6):
        x = v + 0.5 * dt * (a0 + accel(dt, q + 0.5 * dt * (v + x), x))
        errors.append(abs(x[0] - v1[0]))
    assert errors[-1] > 100.0 * errors[0]


def test_the_quasi_newton_iteration_solves_a_coupled_linear_step_in_n_plus_2_evaluations():
    """Three coupled coordinates with gains of both signs (where one relaxation factor for all
    cannot converge every mode) and one prescribed: the trapezoidal step of a linear system
    a = -K q - C (v - v0) / dt is found to 1e-10 within n + 2 = 5 evaluations."""
    rng = np.random.default_rng(7)
    n, dt = 4, 1e-3
    K = rng.normal(size=(n, n)) * 100.0
    C = np.diag([6.0, -1.5, 3.0, 0.0]) + 0.3 * rng.normal(size=(n, n))
    free = np.array([True, True, True, False])
    q, v0 = rng.normal(size=n), rng.normal(size=n)

    def accel(t, qq, vv):
        return -K @ qq - C @ (vv - v0) / dt

    a0 = accel(0.0, q, v0)
    q1, v1, a1, k = integrate.trapezoidal(accel, 0.0, q, v0, a0, dt, free, tol=1e-16)
    assert k <= 5
    f = free
    # the exact step: v1_f solves the linear trapezoidal equations (prescribed v1 = Heun's)
    v_p = v0 + dt * a0
    A = np.eye(n) + 0.5 * dt * (0.5 * dt * K + C / dt)
    b = v0 + 0.5 * dt * (a0 - K @ (q + 0.5 * dt * v0) + C @ v0 / dt)
    Aff, bf = A[np.ix_(f, f)], b[f] - A[np.ix_(f, ~f)] @ v_p[~f]
    np.testing.assert_allclose(v1[f], np.linalg.solve(Aff, bf), rtol=1e-10)


# --- scenes ----------------------------------------------------------------------------------

@pytest.mark.parametrize("block,key", [
    ({"stiffness": -1e-4}, "torsion.stiffness"),
    ({"damping_ratio": -0.1}, "torsion.damping_ratio"),
    ({"feedforward": "active"}, "torsion.feedforward"),
    ({"feedforward": {"from": "/nonexistent/run"}}, "torsion.feedforward.from"),
    ({"feedforward": {"form": "x"}}, "torsion.feedforward.form"),
    ({"spring": 1.0}, "torsion.spring"),
])
def test_bad_torsion_values_exit_2_naming_the_key(tmp_path, capsys, block, key):
    d = yaml.safe_load((SCENES / "tethered.yaml").read_text())
    d["torsion"] = block
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(d))
    assert cli.main(["run", str(p)]) == 2
    err = capsys.readouterr().err
    assert key in err and str(p) in err and len(err.strip().splitlines()) == 1


def test_a_feedforward_folder_must_be_a_rigid_run_of_the_same_scene(tmp_path, capsys):
    """Not a rigid run (a torsion run's folder), another mode, other kinematics: exit 2."""
    base = scene.merge(yaml.safe_load((SCENES / "tethered.yaml").read_text()),
                       {"fluid": {"density": 0.0},
                        "time": {"steps_per_period": 20, "periods": 1, "warmup_periods": 0},
                        "wake": {"shed_per_period": 20}})
    api.run(scene.merge(base, {"torsion": {"feedforward": "none"}}), outdir=tmp_path / "tors")
    api.run(scene.merge(base, {"kinematics": {"joints": {"eta": {"mean": 1.0}}}}),
            outdir=tmp_path / "other")
    for folder, what in (("tors", "rigid"), ("other", "kinematics")):
        d = scene.merge(base, {"torsion": {"feedforward": {"from": str(tmp_path / folder)}}})
        p = tmp_path / f"{folder}.yaml"
        p.write_text(yaml.safe_dump(d))
        assert cli.main(["run", str(p)]) == 2
        err = capsys.readouterr().err
        assert "torsion.feedforward.from" in err and what in err
        assert len(err.strip().splitlines()) == 1
