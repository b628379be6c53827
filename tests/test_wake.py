"""The free wake (taichi_flap/engine/lattice.py): its vertices move with the local flow at second order,
its cores grow as the scene asks, and nothing crosses the mirror plane."""
import numpy as np
import pytest

from taichi_flap import scene
from taichi_flap.engine import simulate
from test_aero import BASE as AERO_BASE

# the flapping wing of tests/test_aero.py, shedding every step, with a visible core
BASE = {**AERO_BASE, "wake": {"free": True, "shed_every": 1, "core_radius": 0.02}}


def make(**wake):
    sc = scene.parse({**BASE, "wake": {**BASE["wake"], **wake}})
    vl, X_W = simulate.build(sc)
    return sc, vl, X_W


@pytest.mark.parametrize("shed_every,rollup_every,precision", [
    (1, 1, "double"), (2, 2, "double"), (2, 1, "double"), (2, 1, "mixed")])
def test_material_vertices_move_with_the_local_velocity_at_second_order(shed_every, rollup_every,
                                                                         precision):
    """Every wake vertex moves over a step by dt (U + u(t_n + dt/2)), u the induced velocity of
    the whole lattice (wing, nascent row, wake, images) extrapolated linearly from its two
    latest roll-up evaluations (two-step Adams-Bashforth over the roll-up interval), where u
    is computed here independently by the velocity query at the committed state (float64),
    with each vertex's own core: to 1e-9 of the step's largest induced displacement with
    the roll-up's sum in double precision, to 1e-5 in mixed (kernels/biot_savart.py).
    Catches a missing roll-up, a scaled one, one without the wing's influence or without
    the images, and a first-order (Euler) integration."""
    sc, vl, X_W = make(shed_every=shed_every, rollup_every=rollup_every,
                       rollup_precision=precision)
    tol = 1e-9 if precision == "double" else 1e-5
    m = rollup_every
    cur = None             # the last roll-up's velocities (3, lines, ns+1), and the one's before
    checked = 0
    for n in range(sc.steps):
        res = vl.evaluate(*sc.motion.place(X_W, n * sc.dt))
        before = vl.wake_state()["lines"]
        # a shedding is always a roll-up step (rollup_every divides shed_every)
        lines = (np.concatenate([res.shed_line[:, None], before], axis=1)
                 if n % shed_every == 0 else before)
        if n % m == 0:
            u = vl.induced_velocity(lines.reshape(3, -1), res,
                                    core_radius=sc.core_radius).reshape(lines.shape)
            # the previous roll-up's velocities of the same material lines; a line released
            # since then starts with its first one (Euler)
            pre = u.copy()
            if cur is not None:
                pre[:, lines.shape[1] - cur.shape[1]:] = cur
            cur, n_roll = u, n
        w = (n - n_roll + 0.5) / m
        expect = lines + sc.dt * ((1.0 + w) * cur - w * pre + vl.v_inf[:, None, None])
        vl.advance(res)
        after = vl.wake_state()["lines"]
        assert after.shape == expect.shape
        scale = sc.dt * np.abs(cur).max()
        np.testing.assert_allclose(after, expect, rtol=0, atol=tol * scale)
        checked += after.shape[1]
    assert checked > 50
    # the roll-up is not negligible: the induced displacement is a sizeable part of the motion
    assert np.abs(cur).max() > 0.05 * sc.speed


def test_the_tumble_flies_through_reversed_flow_with_its_books_balanced():
    """scenes/tumble.yaml, the untrimmed free flight, at 200 steps a period and the paper's
    rows every T/20 (the scene ships T/1000 and T/100): it pitches up and
    over, and in its second period the trailing edge moves edge-first through the air. The
    shed line then keeps off the wing (kernels/geometry.py drops the upstream part of its
    travel along the last ring's chord), so the two periods close the energy balance to
    0.1 % of the gross work (measured 2.2e-4; 1.2e-4 at 500, 1.9e-5 at 1000 steps a period),
    the influence matrix's condition number stays within 10 times its first (measured
    1.06) and no step's largest |Gamma| is 3 times its neighbours' (measured 1.12). Fails on
    the version before, whose nascent row folded over the wing: residual 3.9e-3, condition
    77 times its first (cond 873), a jump of 7.9 (14.7 at 500 steps, 0.58 % of the energy)."""
    from conftest import SCENES
    from taichi_flap.butterfly import flight

    sc = scene.load(SCENES / "tumble.yaml", {"time": {"steps_per_period": 200},
                                             "wake": {"shed_per_period": 20}})
    run = flight.run(sc)
    assert run.error is None
    assert abs(run.summary["energy"]["relative_residual"]) < 1e-3
    h = run.summary["health"]
    assert h["condition"]["largest"] < 10.0
    assert h["circulation_jump"]["largest"] < 3.0


def test_wake_cores_grow_with_age_as_squire_says():
    """With core_growth: squire, a wake line of age a has the core r^2 = r0^2 + 4 alpha delta
    nu a (Squire 1965, alpha = 1.25643, delta Squire's factor, nu the kinematic viscosity),
    and a line's age is the time since its vorticity was shed: at its release, half the
    time since the previous shedding (the mean age of the vorticity lumped on the shed
    line), growing by dt a step."""
    nu, delta = 1.5e-3, 3.0
    d = {**BASE, "fluid": {**BASE["fluid"], "kinematic_viscosity": nu}}
    d["wake"] = {**BASE["wake"], "shed_every": 4, "core_growth": "squire", "squire_delta": delta}
    sc = scene.parse(d)
    vl, X_W = simulate.build(sc)
    for n in range(sc.steps):
        vl.advance(vl.evaluate(*sc.motion.place(X_W, n * sc.dt)))
    st = vl.wake_state()
    n_done = sc.steps
    k = np.arange(st["age"].size)
    shed_steps = 4 * (np.arange((n_done - 1) // 4 + 1))[::-1][k]       # newest first
    tau = np.where(shed_steps == 0, 0.0, 3 * sc.dt)                     # 4 steps an interval
    age = (n_done - shed_steps) * sc.dt + 0.5 * tau
    np.testing.assert_allclose(st["age"], age, rtol=1e-12)
    r0 = sc.core_radius
    np.testing.assert_allclose(st["core"] ** 2, r0 ** 2 + 4 * 1.25643 * delta * nu * age,
                               rtol=1e-12)
    assert st["core"][-1] > 1.5 * r0


def test_the_starting_vortex_has_the_scenes_core():
    """The starting vortex of an impulsive start (the oldest wake line, carrying the whole
    initial circulation G) induces beside the middle of its long spanwise segment the
    Rosenhead-Moore profile of the scene's wake.core_radius r: half the velocity difference
    across it at rho = +-r is G r / (2 pi (r^2 + r^2)) = G / (4 pi r), within 5 % (the other,
    weaker lines and the segment's finite length perturb it by a few per cent). A core ten
    times larger would give 1/25 of it, one ten times smaller 1/5."""
    r = 0.01
    d = {**BASE, "motion": {"kind": "impulsive", "alpha_deg": 5.0},
         "wing": {**BASE["wing"], "panels": {"chordwise": 1, "spanwise": 1}},
         "wake": {"free": False, "core_radius": r}}
    sc = scene.parse(d)
    vl, X_W = simulate.build(sc)
    for n in range(8):
        res = vl.evaluate(*sc.motion.place(X_W, n * sc.dt))
        vl.advance(res)
    st = vl.wake_state()
    np.testing.assert_allclose(st["core"], r, rtol=1e-12)
    line = st["lines"][:, -1]            # the starting vortex
    g = abs(st["gamma"][-1, 0])
    mid = 0.5 * (line[:, 0] + line[:, 1])
    v = vl.induced_velocity(mid[:, None] + np.array([[0.0, 0.0], [0.0, 0.0], [r, -r]]), res)
    half_jump = 0.5 * np.linalg.norm(v[:, 0] - v[:, 1])
    assert half_jump == pytest.approx(g / (4.0 * np.pi * r), rel=0.05)


@pytest.mark.parametrize("free", [False, True])
def test_the_shed_line_sits_at_the_centroid_of_what_left_the_trailing_edge(free):
    """Between sheddings (every 4 steps) the nascent row ends at E = TE + (f dt + tau / 2)
    (U + u_TE - v_TE): what left the trailing edge over the time tau since the last shedding
    has travelled with the air relative to the edge (mainstream U, induced velocity u_TE,
    the edge's own velocity v_TE), and E sits at its centroid, plus the offset f dt of the
    newest (engine/lattice.py; the plate's flow never reverses, so kernels/geometry.py's guard against
    an edge-first trailing edge stays idle). u_TE is the velocity query at the trailing edge at
    the last roll-up
    (every shedding here; zero for a prescribed wake), with the shed core (the roll-up's sum
    in double precision, as the query's)."""
    sc, vl, X_W = make(shed_every=4, free=free, rollup_precision="double")
    f = sc.shed_offset
    u_te = np.zeros((3, sc.ns + 1))
    checked = 0
    for n in range(sc.steps):
        X, Xd = sc.motion.place(X_W, n * sc.dt)
        res = vl.evaluate(X, Xd)
        tau = 0.0 if n == 0 else ((n - 1) % 4) * sc.dt
        te, v_te = X[:, -1, :], Xd[:, -1, :]
        expect = te + (f * sc.dt + 0.5 * tau) * (vl.v_inf[:, None] + u_te - v_te)
        np.testing.assert_allclose(res.shed_line, expect, rtol=0, atol=1e-12)
        checked += tau > 0
        if free and n % 4 == 0:
            u_te = vl.induced_velocity(te, res, core_radius=sc.core_radius)
        vl.advance(res)
    assert checked > 10 and (not free or np.abs(u_te).max() > 0.05 * sc.speed)


def test_a_trailing_edge_moving_edge_first_keeps_its_shed_line_off_the_wing():
    """The flapping plate of test_aero, its grid moved edge-first: each vertex's velocity is
    the mainstream plus 1.5 times it along the chord, so the air meets the trailing edge from
    behind at half the mainstream. The shed line then keeps the travel's normal and spanwise
    parts and loses the part along the last ring's chord (kernels/geometry.py): E - TE is
    the travel (f dt + tau / 2)(U - v_TE) less its component along the chord, and lies
    downstream of the trailing edge (or on it), never over the wing. Without the guard E
    would land up to 0.28 of the last ring's chord upstream, over the wing."""
    sc, vl, X_W = make(shed_every=4, free=False)
    f = sc.shed_offset
    for n in range(9):
        X, Xd = sc.motion.place(X_W, n * sc.dt)
        chord = X[:, -1, :] - X[:, 0, :]
        chord /= np.linalg.norm(chord, axis=0)
        Xd = Xd + 1.5 * sc.speed * chord[:, None, :]          # edge-first, at 1.5 U
        res = vl.evaluate(X, Xd)
        tau = 0.0 if n == 0 else ((n - 1) % 4) * sc.dt
        ring = res.ring
        e = ring[:, -1, :] - ring[:, -2, :]                    # the last ring's chord
        travel = (f * sc.dt + 0.5 * tau) * (vl.v_inf[:, None] - Xd[:, -1, :])
        along = np.einsum("kj,kj->j", travel, e)
        assert np.all(along < 0.0)                             # the flow is reversed there
        expect = ring[:, -1, :] + travel - along / np.einsum("kj,kj->j", e, e) * e
        np.testing.assert_allclose(res.shed_line, expect, rtol=0, atol=1e-12)
        assert np.all(np.einsum("kj,kj->j", res.shed_line - ring[:, -1, :], e) > -1e-12)
        vl.advance(res)


# ---------------------------------------------------------------- the tethered butterfly
from taichi_flap.butterfly import coupled, flight  # noqa: E402

SHORT_TETHERED = {"time": {"steps_per_period": 500, "periods": 1, "warmup_periods": 1}}


def run_recording_the_wake(overrides, every=5):
    """A tethered butterfly run (scenes/tethered.yaml with overrides), recording after every
    ``every``-th commit the wake's minimum y, its vertices' induced speed, the segments'
    lengths with the age of their line, the vertices' displacement since the previous record
    and the trailing-edge circulations. Returns (run, records, coupled lattice)."""
    from conftest import SCENES

    sc = scene.load(SCENES / "tethered.yaml", overrides)
    rec = {"ymin": [], "speed": [], "span_len": [], "chord_len": [], "age": [], "step": [],
           "gamma_te": [], "lines": [], "te_speed": [], "te_strip": []}
    original = coupled.Coupled.commit
    holder = {}

    def commit(self):
        original(self)
        holder["vl"] = vl = self.vl
        te = vl.gamma_prev[(vl.nc - 1) * vl.ns:]
        rec["gamma_te"].append(te.copy())
        if vl.steps % every:
            return
        st = vl.wake_state()
        L = st["lines"]
        rec["ymin"].append(L[1].min())
        rec["speed"].append(np.linalg.norm(st["velocity"], axis=0).max())
        rec["span_len"].append(np.linalg.norm(np.diff(L, axis=2), axis=0).max(axis=1))
        rec["chord_len"].append(np.linalg.norm(np.diff(L, axis=1), axis=0).max(axis=1))
        rec["age"].append(st["age"])
        rec["step"].append(vl.steps)
        rec["lines"].append(L)
        te, te_d = vl.last.ring[:, -1, :], vl.ring_d.to_numpy()[:, -1, :]
        rec["te_speed"].append(np.linalg.norm(te_d, axis=0).max())
        rec["te_strip"].append(np.linalg.norm(np.diff(te, axis=1), axis=0).max())

    coupled.Coupled.commit = commit
    try:
        run = flight.run(sc)
    finally:
        coupled.Coupled.commit = original
    return sc, run, rec, holder["vl"]


@pytest.fixture(scope="module")
def tethered_wake():
    return run_recording_the_wake(SHORT_TETHERED)


def test_the_half_wake_stays_on_its_side_of_the_mirror_plane(tethered_wake):
    """The butterfly's half model: the induced velocity normal to the mirror plane y = 0
    vanishes there to round-off (wing, wake and images), and no wake vertex ever crosses it,
    with nothing clamping them (engine/lattice.py moves every vertex with its velocity only)."""
    sc, run, rec, vl = tethered_wake
    assert run.error is None
    assert min(rec["ymin"]) > 0.0
    lines = rec["lines"][-1]
    rng = np.random.default_rng(0)
    lo, hi = lines.reshape(3, -1).min(axis=1), lines.reshape(3, -1).max(axis=1)
    pts = rng.uniform(lo, hi, size=(200, 3)).T
    pts[1] = 0.0
    v = vl.induced_velocity(pts, core_radius=sc.core_radius)
    assert np.max(np.abs(v[1])) <= 1e-13 * np.max(np.linalg.norm(v, axis=0))
    assert np.max(np.linalg.norm(v, axis=0)) > 0.1          # the field there is not nothing


def speed_bound(sc, rec):
    """How fast the core model lets a wake vertex be induced to move, m/s: a vertex carries
    at least the core r0 of newly shed vorticity, so a straight vortex of circulation G
    induces at most G / (4 pi r0) on it (the Rosenhead-Moore peak: half of G / (2 pi r0));
    the largest circulation a rolled-up structure can gather is the range of the
    trailing-edge circulation over the run (Kelvin: the wake holds what the trailing edge
    shed), and its mirror image can add as much again: 2 dG / (4 pi r0). A physical bound of
    a concentrated structure, not a rigorous one (a curved vortex, or many weak ones close
    by, can add more)."""
    g = np.array(rec["gamma_te"])
    dG = g.max() - g.min()
    return 2.0 * dG / (4.0 * np.pi * sc.core_radius)


def test_wake_speeds_and_segments_stay_below_what_the_cores_allow(tethered_wake):
    """The induced speed of every wake vertex at every recorded step stays below the core
    model's bound (speed_bound: measured 1.8 against 10.7 m/s; an unstable wake of small
    cores ran at 16 times the mainstream). It follows that no segment is longer than
    it was at shedding plus twice that speed times its age (its ends cannot part faster): a
    spanwise one is shed as a strip of the trailing edge, a chordwise one as the travel over
    a shedding interval relative to the trailing edge (mainstream, trailing-edge speed and
    induced speed)."""
    sc, run, rec, vl = tethered_wake
    vb = speed_bound(sc, rec)
    vmax = max(rec["speed"])
    assert vmax < vb, (vmax, vb)
    T_s = sc.period / sc.shed_per_period
    strip, v_te = max(rec["te_strip"]), max(rec["te_speed"])
    for span, chord, age in zip(rec["span_len"], rec["chord_len"], rec["age"]):
        assert np.all(span <= strip + 2.0 * vb * age)
        assert np.all(chord <= (sc.speed + v_te + vb) * T_s + 2.0 * vb * age[:-1])


def release_kinks(sc, table, columns):
    """Per recorded step i, |L_(i+1) - 2 L_i + L_(i-1)| (N), and whether step i is the last
    evaluation before a wake row is released (the next one is the first after it)."""
    L = table[:, list(columns).index("L")]
    i = np.arange(1, L.size - 1)
    kink = np.abs(L[i + 1] - 2.0 * L[i] + L[i - 1])
    k = sc.steps_per_period // sc.shed_per_period
    return L, kink, (i % k) == 0


def test_the_step_in_the_loads_at_each_release_is_a_first_order_lumping_error():
    """Lumping the vorticity shed over an interval T_s on one line (engine/lattice.py) leaves a step in
    the loads at each release, when the newest vorticity moves from the line's centroid back
    to the trailing edge: a change of slope in L at those steps, at most what a delay of half
    an interval would make, max|dL/dt| T_s / 2, and shrinking at least in proportion to T_s
    as the rows are shed more often: first order, a halving of the interval at least 1.8
    times smaller (measured at 400 steps a period: 0.34, 0.14, 0.05 mN at 20, 40, 80 rows a
    period, ratios 2.5 and 2.8)."""
    from conftest import SCENES

    jumps = []
    for ns in (20, 40, 80):
        sc = scene.load(SCENES / "tethered.yaml",
                        {"time": {"steps_per_period": 400, "periods": 1, "warmup_periods": 1},
                         "wake": {"shed_per_period": ns}})
        run = flight.run(sc)
        L, kink, rel = release_kinks(sc, run.table, run.columns)
        slope = np.max(np.abs(np.diff(L))) / sc.dt
        jumps.append(kink[rel].max())
        assert jumps[-1] <= slope * (sc.period / ns) / 2.0
    assert jumps[0] >= 1.8 * jumps[1] and jumps[1] >= 1.8 * jumps[2], jumps


def tethered_means(overrides):
    from conftest import SCENES

    base = {"time": {"periods": 1, "warmup_periods": 1}, "wake": {"periods": 1.0}}
    sc = scene.load(SCENES / "tethered.yaml", scene.merge(base, overrides))
    s = flight.run(sc).summary
    assert s["error"] is None
    return s["mean_L"], s["mean_D"]


def test_mean_loads_converge_as_the_wake_is_shed_more_often_and_the_step_shrinks():
    """The tethered butterfly's mean L and D over a period at T/100 and T/200 shedding (1000
    steps a period), and at T/200 with 2000 steps a period, agree within 1 % (L) and
    0.05 mN (D) (a one-period wake and one warm-up period, to keep the test short; the
    shipped studies, scenes/convergence/, use the paper's two)."""
    runs = [tethered_means({"wake": {"shed_per_period": 100}}),
            tethered_means({"wake": {"shed_per_period": 200}}),
            tethered_means({"time": {"steps_per_period": 2000}, "wake": {"shed_per_period": 200}})]
    L = np.array([r[0] for r in runs])
    D = np.array([r[1] for r in runs])
    assert np.ptp(L) <= 0.01 * np.abs(L).max(), L
    assert np.ptp(D) <= 0.05e-3, D


def test_the_free_flights_first_period_converges_as_the_wake_is_refined():
    """Free flight (scenes/tumble.yaml, untrimmed: it pitches up and over) released after
    one warm-up period, 500 steps a period, a one-period wake: the thorax state after the
    first period with rows shed at T/20, T/50 and T/100. Pitch, height and climb rate move
    less from T/50 to T/100 than from T/20 to T/50, and every component (pitch, height,
    forward and climb speed) agrees within 5 % between the two finest (measured: pitch 1.945,
    1.863, 1.821 rad; the forward speed, 0.654, 0.662, 0.670 m/s, is not yet in its
    asymptotic range)."""
    from conftest import SCENES

    states = []
    for ns in (20, 50, 100):
        sc = scene.load(SCENES / "tumble.yaml",
                        {"time": {"steps_per_period": 500, "periods": 1, "warmup_periods": 1},
                         "wake": {"periods": 1.0, "shed_per_period": ns}})
        run = flight.run(sc)
        assert run.error is None
        states.append(run.summary["period_states"][1])
    for k in ("th_t", "z", "zd"):
        d1 = abs(states[1][k] - states[0][k])
        d2 = abs(states[2][k] - states[1][k])
        assert d2 < d1, (k, [s[k] for s in states])
    for k in ("th_t", "z", "xd", "zd"):
        assert abs(states[2][k] - states[1][k]) <= 0.05 * abs(states[2][k]), k


def test_the_unsteady_term_uses_the_step_not_the_shedding_interval():
    """The time derivative of the potential jump in the loads (rho dphi/dt A n) is taken over
    the step dt, whatever the shedding interval: the first step of an impulsive start (no
    wake yet, so the same solve) gives the same added-mass spike, bit for bit, shedding every
    step or every fourth (over the interval it would be a quarter of it), and it is the
    spike of a sudden start, several times the next step's lift."""
    from conftest import SCENES, run_scene

    cl0 = []
    for every in (1, 4):
        run = run_scene(SCENES / "validation" / "impulsive_ar8.yaml",
                        {"time": {"dt": 1.0 / 64, "duration": 4.0 / 64},
                         "wake": {"shed_every": every}})
        cl0.append(run.table[0, 2])
        assert run.table[0, 2] > 4.0 * run.table[1, 2] > 0.0
    assert cl0[1] == cl0[0]


def test_the_butterflys_shed_core_is_as_thick_as_the_trailing_edge_boundary_layers():
    """The core of newly shed vorticity is a physical length: the sheet that leaves the
    trailing edge is as thick as the boundary layers that meet there. For the butterfly's
    default (scenes/tethered.yaml) it lies between the displacement thickness 1.72 c /
    sqrt(Re_c) and the 99 % thickness 5.0 c / sqrt(Re_c) of a Blasius layer over the mean
    chord c at Re_c = U c / nu (Schlichting, Boundary-Layer Theory, ch. 7: 0.87 and 2.5 mm
    here); and the wing's own lattice core is far below the panels (under 1 % of the
    smallest panel chord), where the core's (r/rho)^2 tail cannot touch the solve."""
    from conftest import SCENES

    sc = scene.load(SCENES / "tethered.yaml")
    c = sc.planform.mean_chord
    re_c = sc.speed * c / sc.viscosity
    assert 1.72 * c / np.sqrt(re_c) < sc.core_radius < 5.0 * c / np.sqrt(re_c)
    assert sc.vortex.bound_core < 0.01 * sc.planform.chord(sc.planform.semispan) / sc.nc


def test_the_treecode_rolls_the_wake_up_as_the_direct_sum_does():
    """wake.method: tree replaces the roll-up's direct sum by the Barnes-Hut treecode
    (kernels/treecode.py): over a flapping run whose wake rolls up through its own starting
    vortex, the loads (which feel the roll-up through the wake's geometry) stay within 1e-5
    of the direct double sum's at the
    default opening angle 0.3 (the treecode's velocity error is about 4e-5 of the largest
    velocity, and the loads feel it through the wake's positions only), and with theta = 0
    (every cluster opened: the same sum in another order) to 1e-11. Catches a treecode that
    drops the images, the cores or a part of the lattice (the wing, the nascent row). The
    direct sum in mixed precision (the default) stays within 1e-6 (measured 8e-9)."""
    wake = {"shed_every": 1, "core_radius": 0.02}
    over = {"time": {"dt": 0.02, "duration": 0.6}, "wing": {**BASE["wing"],
            "panels": {"chordwise": 4, "spanwise": 8}}}
    runs = {}
    for name, extra in (("direct", {"method": "direct", "rollup_precision": "double"}),
                        ("mixed", {"method": "direct"}), ("tree", {"method": "tree"}),
                        ("tree0", {"method": "tree", "tree_theta": 0.0})):
        sc = scene.parse({**BASE, **over, "wake": {**BASE["wake"], **wake, **extra}})
        run = simulate.run_wing(sc)
        assert run.error is None
        runs[name] = run.table[:, 2:12]             # CL .. Mz (simulate.COLUMNS)
    ref = runs["direct"]
    scale = np.abs(ref).max(axis=0)
    lift = scale > 0.0                                # CY, Fy, Mx, Mz vanish by symmetry
    err = lambda k: float(np.max(np.abs(runs[k] - ref)[:, lift] / scale[lift]))
    assert err("tree0") < 1e-11, err("tree0")
    assert 0.0 < err("tree") < 1e-5, err("tree")
    assert 0.0 < err("mixed") < 1e-6, err("mixed")


@pytest.mark.parametrize("extra,key", [({"method": "fmm"}, "wake.method"),
                                       ({"tree_theta": 1.5}, "wake.tree_theta"),
                                       ({"tree_theta": -0.1}, "wake.tree_theta")])
def test_a_bad_wake_method_names_its_key(extra, key):
    from taichi_flap.core.errors import SceneError
    with pytest.raises(SceneError, match=key.replace(".", r"\.")):
        scene.parse({**BASE, "wake": {**BASE["wake"], **extra}})


def test_auto_takes_the_tree_from_its_size_on_and_the_settings_agree(monkeypatch):
    """method auto rolls up with the direct sum below bindings.TREE_MIN_SEGMENTS segments and with
    the treecode from there on (the threshold lowered here to the run's size); the scene's
    names and default match the engine's, and the summary records them."""
    from taichi_flap.engine import bindings, config
    from taichi_flap.kernels import treecode
    assert config.TREE_THETA == treecode.THETA == config.AeroConfig.tree_theta
    assert config.VortexModel.tree_theta == config.TREE_THETA
    assert config.VortexModel.rollup_precision == config.AeroConfig.rollup_precision
    sc = scene.parse({**BASE, "time": {"dt": 0.02, "duration": 0.2}})
    assert sc.vortex.summary()["wake_method"] == "auto"
    assert simulate.run_wing(sc).summary["settings"]["wake_method"] == "auto"
    used = []
    monkeypatch.setattr(treecode.SegmentTree, "velocity",
                        lambda self, *a, **k: used.append(a[7]) or a[9].fill(0.0))
    vl, X_W = simulate.build(sc)
    n_full = vl.n_block + 2 * (2 * sc.ns + 1)       # the lattice after two sheddings
    monkeypatch.setattr(bindings, "TREE_MIN_SEGMENTS", n_full)
    for n in range(4):
        vl.advance(vl.evaluate(*sc.motion.place(X_W, n * sc.dt)))
    assert used and min(used) >= n_full
    assert vl.tree is not None


def test_a_butterfly_scene_takes_the_wake_method():
    d = {"name": "b", "model": "butterfly", "preset": "parantica_sita", "mode": "tethered",
         "fluid": {"density": 1.225, "speed": 1.54},
         "kinematics": {"period": 0.096, "joints": {"beta": {"mean": 20.0, "cos": [30.0]}}},
         "time": {"steps_per_period": 100, "periods": 1, "warmup_periods": 0},
         "wake": {"method": "tree", "tree_theta": 0.25}}
    sc = scene.parse(d)
    assert sc.vortex.aero_options()["wake_method"] == "tree"
    assert sc.vortex.aero_options()["tree_theta"] == 0.25
