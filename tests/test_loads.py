"""The three load models of kernels/loads.py: ``kutta_joukowski`` (the whole force
rho G (U x l) of every bound segment, leading-edge suction included), ``normal`` (each panel's
own pressure jump along its own normal, no suction) and ``suction_analogy`` (the normal load
plus the suction's magnitude along the normal, Polhamus), on a flat plate and on cambered
wings, and the unsteady term rho (dphi/dt) A n that all add.

A flat plate has one normal n = (sin a, 0, cos a) (the wing's +z pitched nose up by a). A
force along n alone has CD / CL = tan a: that is the normal model, the force of a plate whose
flow leaves the leading edge without suction. The attached flow of the Kutta-Joukowski model
keeps the suction, so that only the induced drag remains (tests/test_induced_drag.py measures
it against the Trefftz plane); in 2D it would vanish (d'Alembert).

Note that under ``kutta_joukowski`` ``force_panel`` is the force of each vortex ring (its own
strength on each of its segments), not the pressure load of the panel: ring (i, j) of a row
other than the last carries only rho G_ij (U_front - U_aft) x l, the difference of the
velocities at its two spanwise segments; the totals are the same. Under ``normal`` it is the
pressure load of each panel.

A cambered wing tells the normal model's two forms apart: projecting every segment on the
normal of the ring it belongs to (the version before 2026-12-23) sends the whole force along
the trailing-edge ring's normal, a drag that does not converge; the per-panel pressure jump
converges to the Kutta-Joukowski drag where the flow has no suction to lose.
"""
import math

import numpy as np
import pytest

from taichi_flap import scene
from taichi_flap.engine import simulate

ALPHA_DEG = 5.0


def plate(loads, dt=2.0, duration=40.0, motion="steady", offset=0.25):
    """A flat rectangular half wing of aspect ratio 4 (c = 0.5 m, U = 3 m/s, rho = 1.2),
    4 x 8 cosine panels per semispan, prescribed planar wake of core 5e-5 m, with the given
    load model: (scene, lattice, X_W)."""
    d = {"name": "plate", "model": "wing", "fluid": {"density": 1.2, "speed": 3.0},
         "wing": {"planform": {"kind": "rectangle", "aspect_ratio": 4.0, "chord": 0.5},
                  "panels": {"chordwise": 4, "spanwise": 8, "spacing": "cosine"},
                  "symmetric": True},
         "motion": {"kind": motion, "alpha_deg": ALPHA_DEG},
         "time": {"dt": dt, "duration": duration},
         "wake": {"free": False, "core_radius": 5e-5, "shed_offset": offset},
         "loads": loads}
    sc = scene.parse(d)
    vl, X_W = simulate.build(sc)
    return sc, vl, X_W


def run_steady(loads):
    """The plate run to a steady state (40 s at 3 m/s: a wake of 240 chords, whose steady
    planar rows make the step irrelevant), the last step evaluated and not committed:
    (scene, lattice, last result, normals (3, npan), the committed circulation before it)."""
    sc, vl, X_W = plate(loads)
    for n in range(sc.steps - 1):
        vl.advance(vl.evaluate(*sc.motion.place(X_W, n * sc.dt)))
    prev = vl.gamma_prev.copy()
    res = vl.evaluate(*sc.motion.place(X_W, (sc.steps - 1) * sc.dt))
    return sc, vl, res, vl.panels()[2], prev


@pytest.fixture(scope="module")
def steady_pair():
    return run_steady("kutta_joukowski"), run_steady("normal")


def coefficients(sc, res):
    q, S, _ = simulate.reference(sc)
    return res.force[2] / (q * S), res.force[0] / (q * S)


def bound_segment_forces(sc, vl, res):
    """Kutta-Joukowski forces (3, m) of the wing's bound segments of the half wing, computed
    here from the lattice's induced velocity at their midpoints (vl.induced_velocity, an
    independent path through the Biot-Savart kernels), with their net strengths (the
    difference of the rings on either side). Returns (forces, is_spanwise, row)."""
    nc, ns = sc.nc, sc.ns
    R = res.ring
    G = res.gamma.reshape(nc, ns)
    a, b, g, span, row = [], [], [], [], []
    for L in range(nc):                       # spanwise line L: ring L's leading segment
        for j in range(ns):                   # (+y) and ring L-1's aft one (-y)
            a.append(R[:, L, j]); b.append(R[:, L, j + 1])
            g.append(G[L, j] - (G[L - 1, j] if L else 0.0)); span.append(True); row.append(L)
    for r in range(nc):                       # chordwise edge j of row r, along +x: the
        for j in range(ns + 1):               # right side of ring j-1, the left of ring j
            a.append(R[:, r, j]); b.append(R[:, r + 1, j])
            g.append((G[r, j - 1] if j else 0.0) - (G[r, j] if j < ns else 0.0))
            span.append(False); row.append(r)
    a, b, g = np.array(a).T, np.array(b).T, np.array(g)
    V = vl.v_inf[:, None] + vl.induced_velocity(0.5 * (a + b), res)     # the wing is at rest
    F = sc.density * g * np.cross(V.T, (b - a).T).T
    return F, np.array(span), np.array(row)


def test_normal_model_puts_every_panel_force_on_its_normal(steady_pair):
    """loads: normal: F_p x n_p = 0 on every panel (to round-off of the largest panel force),
    and the resultant of a flat plate satisfies CD / CL = tan(alpha) to round-off: no
    leading-edge suction."""
    _, (sc, _, res, n, _) = steady_pair
    F = res.force_panel
    cross = np.cross(F.T, n.T).T
    assert np.max(np.linalg.norm(cross, axis=0)) < 1e-14 * np.max(np.linalg.norm(F, axis=0))
    cl, cd = coefficients(sc, res)
    assert cd / cl == pytest.approx(math.tan(math.radians(ALPHA_DEG)), rel=1e-12)


def test_both_models_share_the_solution_and_on_a_flat_plate_the_normal_force(steady_pair):
    """The load model changes no circulation (bit for bit: the solve does not read it), and on
    a flat plate, whose panels share one normal, the normal model's resultant is the normal
    part of the Kutta-Joukowski resultant to round-off, as the ring-by-ring projection of the
    version before gave it: only a curved lattice tells the per-panel form apart."""
    (sc, _, kj, n, _), (_, _, nm, n2, _) = steady_pair
    np.testing.assert_array_equal(kj.gamma, nm.gamma)
    np.testing.assert_array_equal(n, n2)
    n0 = n[:, 0]
    np.testing.assert_allclose(n, n0[:, None] * np.ones(n.shape[1]), rtol=0, atol=1e-15)
    total_kj = kj.force_panel.sum(axis=1)
    np.testing.assert_allclose(nm.force_panel.sum(axis=1), (total_kj @ n0) * n0, rtol=0,
                               atol=1e-13 * np.linalg.norm(total_kj))


def test_kutta_joukowski_keeps_the_leading_edge_suction(steady_pair):
    """Kutta-Joukowski, rebuilt here segment by segment: the bound segments' forces (plus the
    small unsteady term of the last step) sum to the kernel's total to round-off (1e-12);
    their part in the plane of the plate is the suction, which points upstream along the
    chord and sits on the leading-edge line (measured 91 % of it at 4 chordwise panels;
    asserted > 80 %); the chordwise segments carry none. It removes most of the normal
    force's drag: CD = CL^2 / (pi AR e), far below CL tan(alpha) (their ratio
    CL / (pi AR e tan a) is 0.28 at AR 4 for e = 1; measured 0.268), with e within 10 % of 1
    (this 8-strip mesh's near-field e is 1.068; test_induced_drag.py shows it converging at
    first order to the Trefftz plane's 0.992). The differences of CD and CL between the
    models are the suction's x and z parts, S cos(alpha) and S sin(alpha)."""
    (sc, vl, kj, n, prev), (_, _, nm, _, _) = steady_pair
    a = math.radians(ALPHA_DEG)
    normal = np.array([math.sin(a), 0.0, math.cos(a)])
    chord_dir = np.array([math.cos(a), 0.0, -math.sin(a)])      # leading to trailing edge
    F, span, row = bound_segment_forces(sc, vl, kj)
    dg = (kj.gamma - prev).reshape(sc.nc, sc.ns)
    dphi = 0.5 * (dg + np.vstack([np.zeros((1, sc.ns)), dg[:-1]]))
    unsteady = sc.density * np.sum(dphi.ravel() * vl.area.to_numpy()) / sc.dt * normal
    total = kj.force_panel.sum(axis=1)
    np.testing.assert_allclose(F.sum(axis=1) + unsteady, total, rtol=0,
                               atol=1e-12 * np.linalg.norm(total))
    s = chord_dir @ F                                            # in-plane part of each
    assert np.max(np.abs(s[~span])) < 1e-12 * np.max(np.abs(s))
    suction = s.sum()
    assert suction < 0.0                                         # upstream
    assert s[span & (row == 0)].sum() < 0.8 * suction            # on the leading-edge line
    cl, cd = coefficients(sc, kj)
    cl_n, cd_n = coefficients(sc, nm)
    assert 0.0 < cd < 0.5 * cl * math.tan(a)
    assert 0.9 < cl * cl / (math.pi * 4.0 * cd) < 1.1
    q, area, _ = simulate.reference(sc)
    S = -2.0 * suction                                           # both halves, N
    assert (cd_n - cd) * q * area == pytest.approx(S * math.cos(a), rel=1e-10)
    assert (cl - cl_n) * q * area == pytest.approx(S * math.sin(a), rel=1e-10)


def theodorsen_heave(k):
    """|CL| / (h0 / b) of a 2D plate in plunge at reduced frequency k = omega b / U,
    |pi k^2 - 2 pi i k C(k)| with Theodorsen's C(k) = H1(k) / (H1(k) + i H0(k)), Hankel
    functions of the second kind (Theodorsen 1935; Bisplinghoff, Ashley & Halfman 1955,
    eq. 5-310). At k = 1 it is 4.2185 (the reference table of this project's validation
    numbers)."""
    from scipy.special import hankel2

    c = hankel2(1, k) / (hankel2(1, k) + 1j * hankel2(0, k))
    return abs(math.pi * k * k - 2j * math.pi * k * c)


@pytest.mark.parametrize("loads", ["kutta_joukowski", "normal"])
def test_the_unsteady_term_carries_the_added_mass_of_a_fast_plunge(loads):
    """At k = 2 a plunging plate's lift is mostly its added mass, the unsteady term
    rho (dphi/dt) A n (pi k^2 = 12.57 of Theodorsen's |CL| / (h0 / b) = 13.48; the circulatory
    part 2 pi k C(k) is smaller and out of phase). A rectangle of AR 60 (8 x 16 cosine panels
    per semispan, h0 = 0.02 c, 160 steps a period, prescribed wake) plunging at k = 2 has a
    lift amplitude within 7 % of the 2D value in both load models (the plate is flat and
    moves normal to itself, so they agree; measured +4.8 %, and +3.3 % with 16 chordwise
    panels, +8.1 / +6.2 / +3.6 % at k = 1 with 4 / 8 / 16). Broken on purpose: with the
    ring's own circulation for the potential jump instead of the panel-mean
    (G_ij + G_i-1,j) / 2 it was 12 % too large (1.121), without the unsteady term less than
    half."""
    k, h0 = 2.0, 0.02
    period = math.pi / k                                   # omega = 2 k U / c, c = U = 1
    d = {"name": "plunge", "model": "wing", "fluid": {"density": 1.0, "speed": 1.0},
         "wing": {"planform": {"kind": "rectangle", "aspect_ratio": 60.0, "chord": 1.0},
                  "panels": {"chordwise": 8, "spanwise": 16, "spacing": "cosine"},
                  "symmetric": True},
         "motion": {"kind": "heave", "amplitude": h0, "reduced_frequency": k},
         "time": {"dt": period / 160, "duration": 4 * period},
         "wake": {"free": False, "core_radius": 1e-3}, "loads": loads}
    tb = simulate.run_wing(scene.parse(d)).table
    last = tb[tb[:, 1] >= 3 * period, 2]
    amplitude = 0.5 * (last.max() - last.min()) / (2.0 * h0)       # per h0 / b, b = c / 2
    assert amplitude / theodorsen_heave(k) == pytest.approx(1.0, abs=0.07)


# ---------------------------------------------------------------- cambered wings

def steady_cambered(loads, nc, ns, alpha_deg, planform, height=0.05):
    """(CL, CD) of a wing of chord scale 1 m in a 1 m/s stream with a parabolic camber of
    the given height (chords), nc x ns cosine panels per semispan, prescribed planar wake,
    run impulsively to its steady state (thin_airfoil.steady_scene's settings: with a
    prescribed wake the steady circulation does not depend on the step)."""
    d = {"name": "cambered", "model": "wing", "fluid": {"density": 1.0, "speed": 1.0},
         "wing": {"planform": planform, "symmetric": True,
                  "panels": {"chordwise": nc, "spanwise": ns, "spacing": "cosine"},
                  "camber": {"kind": "parabolic", "height": height}},
         "motion": {"kind": "steady", "alpha_deg": alpha_deg},
         "time": {"dt": 4.0, "duration": 240.0}, "wake": {"free": False, "core_radius": 1e-4},
         "loads": loads}
    run = simulate.run_wing(scene.parse(d))
    assert run.summary["steady"]["converged"]
    return float(run.table[-1, 2]), float(run.table[-1, 3])


def elliptic(ar, n=65, tip=0.01):
    """An elliptic planform of root chord 1 m and aspect ratio ar (area pi c0 s / 2 for both
    halves: AR = 8 s / (pi c0)), its quarter-chord line straight; the tip chord is held at
    ``tip`` chords (the loader needs a chord at every station)."""
    s = ar * math.pi / 8.0
    phi = np.linspace(0.0, math.pi / 2.0, n)
    y, c = s * np.sin(phi), np.maximum(np.cos(phi), tip)
    return {"kind": "outline",
            "leading_edge": [[float(a), float(0.25 * (1.0 - b))] for a, b in zip(y, c)],
            "trailing_edge": [[float(a), float(0.25 + 0.75 * b)] for a, b in zip(y, c)]}


def test_normal_drag_of_a_cambered_rectangle_near_its_ideal_angle_converges():
    """A parabolic arc h = 0.05 c, AR 20, at alpha = 0 (the 2D ideal angle): each panel's
    pressure jump on its own normal makes CD / CL fall at about first order with the chordwise
    panels (measured 0.0545 / 0.0348 / 0.0237 at 4 / 8 / 16, observed order 0.83) towards the
    induced drag plus the suction that the downwash-shifted incidence leaves out, about
    (CL / pi AR)(1 + 2 / AR) = 0.0096 (an estimate: the rectangle's downwash is not uniform;
    the extrapolation gives 0.0094, asserted within 15 %). Kutta-Joukowski, which keeps the
    suction, gives the induced drag alone (measured CD / CL 0.0093 at every count). Fails on
    the version before, whose ring-by-ring projection put the whole force on the trailing-edge
    ring's normal: 0.175 / 0.187 / 0.194, rising towards the trailing-edge slope 4 h / c."""
    pf = {"kind": "rectangle", "aspect_ratio": 20.0, "chord": 1.0}
    r = {nc: steady_cambered("normal", nc, 16, 0.0, pf) for nc in (4, 8, 16)}
    ratio = {nc: cd / cl for nc, (cl, cd) in r.items()}
    d1, d2 = ratio[4] - ratio[8], ratio[8] - ratio[16]
    assert d1 > d2 > 0.0
    order = math.log2(d1 / d2)
    assert 0.5 < order < 1.5
    limit = ratio[16] - d2 * d2 / (d1 - d2)           # Richardson with the observed order
    cl = r[16][0]
    estimate = cl / (math.pi * 20.0) * (1.0 + 2.0 / 20.0)
    assert limit == pytest.approx(estimate, rel=0.15)


def test_normal_and_kutta_joukowski_agree_on_an_elliptic_cambered_wing_at_its_ideal_angle():
    """An elliptic wing (AR 8) with a parabolic camber h = 0.05 c at alpha = CL / (pi AR):
    the downwash is uniform and takes the whole incidence, so every section meets the flow at
    its ideal angle and no leading-edge suction is left for the normal model to lose. Its
    CD / CL then converges to Kutta-Joukowski's as the mesh is refined (4 x 8, 8 x 16, 16 x 32
    panels: the difference measured 0.0448 / 0.0240 / 0.0124, first order, its extrapolation
    2 d16 - d8 within 10 % of the drag; 16 x 32 is needed for the extrapolation to hold), and
    Kutta-Joukowski's is the elliptic wing's induced drag CL / (pi AR) (e = 1; measured
    0.02376 against 0.02379). Fails on the version before (a drag near the trailing-edge
    slope, growing with the mesh). The ideal angle is found from two Kutta-Joukowski runs
    (CL is linear in alpha)."""
    ar, pf = 8.0, elliptic(8.0)
    diff = {}
    for nc, ns in ((4, 8), (8, 16), (16, 32)):
        c0 = steady_cambered("kutta_joukowski", nc, ns, 0.0, pf)[0]
        c2 = steady_cambered("kutta_joukowski", nc, ns, 2.0, pf)[0]
        slope = (c2 - c0) / math.radians(2.0)
        alpha = c0 / (math.pi * ar - slope)           # alpha = (c0 + slope alpha) / (pi AR)
        cl, cd = steady_cambered("kutta_joukowski", nc, ns, math.degrees(alpha), pf)
        cl_n, cd_n = steady_cambered("normal", nc, ns, math.degrees(alpha), pf)
        assert cl == pytest.approx(math.pi * ar * alpha, rel=1e-3)   # CL nearly linear
        diff[nc] = cd_n / cl_n - cd / cl
    assert cd / cl == pytest.approx(cl / (math.pi * ar), rel=0.01)
    assert diff[4] > diff[8] > diff[16] > 0.0
    for coarse, fine in ((4, 8), (8, 16)):
        assert 0.4 < diff[fine] / diff[coarse] < 0.65     # first order
    assert abs(2.0 * diff[16] - diff[8]) < 0.1 * cd / cl


def heave_table(amplitude, height):
    """The time table of a rectangle (AR 8, 8 x 8 cosine panels per semispan) heaving with
    the given amplitude (chords; 0: at rest) at k = 0.5 and zero incidence, with a parabolic
    camber of the given height (0: flat), prescribed wake, normal loads, 1.5 periods."""
    d = {"name": "heave", "model": "wing", "fluid": {"density": 1.0, "speed": 1.0},
         "wing": {"planform": {"kind": "rectangle", "aspect_ratio": 8.0, "chord": 1.0},
                  "panels": {"chordwise": 8, "spanwise": 8, "spacing": "cosine"},
                  "symmetric": True},
         "motion": ({"kind": "heave", "amplitude": amplitude, "reduced_frequency": 0.5}
                    if amplitude else {"kind": "steady", "alpha_deg": 0.0}),
         "time": {"dt": 0.1, "duration": 1.5 * 2.0 * math.pi},
         "wake": {"free": False, "core_radius": 1e-3}, "loads": "normal"}
    if height:
        d["wing"]["camber"] = {"kind": "parabolic", "height": height}
    return simulate.run_wing(scene.parse(d)).table


def test_a_cambered_wings_unsteady_moment_is_the_flat_wings_to_second_order():
    """Thin-wing theory is linear: a cambered wing's load under a small motion, minus its
    steady load, is the flat wing's under the same motion. In the lattice (camber h = 0.02 c,
    heave at k = 0.5) the pitching moment's departure from that superposition is second
    order in the amplitude: it falls 3.6 times when the amplitude halves from 0.05 c to
    0.025 c (measured 2.2e-4 and 6.0e-5 of CM, against the flat wing's 0.39 and 0.20),
    asserted more than 3 times. Fails on the version before, whose ring-by-ring projection
    added a first-order error (7.6e-4 and 3.4e-4: 2.2 times). (The lift's departure is as
    small but its ratio falls towards 2 at small amplitude: the normals' tilt, the camber's
    slope, changes the heave's normal velocity by a relative O(slope^2), a term first order in
    the amplitude that thin-wing theory drops; the x-force has a first-order term of the same
    kind, the pressure of the heave on the tilted panels, and is not compared.)"""
    cm = 5
    steady = heave_table(0.0, 0.02)[:, cm]
    err = []
    for amp in (0.05, 0.025):
        cambered = heave_table(amp, 0.02)[:, cm] - steady
        flat = heave_table(amp, 0.0)[:, cm]
        assert np.abs(flat).max() > 0.1 * amp / 0.025
        err.append(np.abs(cambered - flat).max())
    assert err[1] < 1e-3 * np.abs(flat).max()
    assert err[0] / err[1] > 3.0


# ---------------------------------------------------------------- the suction analogy

def test_suction_analogy_turns_the_kutta_joukowski_suction_onto_the_normal(steady_pair):
    """Polhamus's analogy on the steady flat plate (AR 4, 5 deg): the force that
    Kutta-Joukowski keeps in the plane and the normal model drops (the suction S, upstream
    along the chord: CD_KJ = CD_N - S cos a, CL_KJ = CL_N + S sin a) is added with its
    magnitude along the normal (CL_SA = CL_N + S cos a, CD_SA = CD_N + S sin a). So the
    three models' coefficients obey CL_SA - CL_N = CD_N - CD_KJ and CD_SA - CD_N =
    CL_KJ - CL_N, to round-off: the strip's in-plane line forces are all the suction there is
    on an unswept flat plate (its chordwise segments carry none). The vortex lift is then
    positive and of the order of CL tan(a), and every panel's force still lies on its
    normal."""
    (sc, _, kj, _, _), (_, _, nm, _, _) = steady_pair
    sc_sa, vl, X_W = plate("suction_analogy")
    for n in range(sc_sa.steps - 1):
        vl.advance(vl.evaluate(*sc_sa.motion.place(X_W, n * sc_sa.dt)))
    sa = vl.evaluate(*sc_sa.motion.place(X_W, (sc_sa.steps - 1) * sc_sa.dt))
    np.testing.assert_array_equal(sa.gamma, kj.gamma)
    cl_kj, cd_kj = coefficients(sc, kj)
    cl_n, cd_n = coefficients(sc, nm)
    cl_sa, cd_sa = coefficients(sc, sa)
    assert cl_sa - cl_n == pytest.approx(cd_n - cd_kj, rel=1e-10)
    assert cd_sa - cd_n == pytest.approx(cl_kj - cl_n, rel=1e-10)
    a = math.radians(ALPHA_DEG)
    assert 0.3 * cl_n * math.tan(a) < cl_sa - cl_n < cl_n * math.tan(a)
    n = vl.panels()[2]
    F = sa.force_panel
    assert np.max(np.linalg.norm(np.cross(F.T, n.T), axis=1)) < 1e-14 * np.abs(F).max()


def test_the_load_models_named_by_a_scene_are_the_kernels():
    from taichi_flap.engine import config, lattice
    assert config.LOAD_MODELS == tuple(lattice.LOAD_MODELS)
