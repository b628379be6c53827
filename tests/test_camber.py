"""Cambered and deforming wings (taichi_flap/engine/camber.py, kernels/geometry.py): the camber lines,
the thin-airfoil limit, chordwise convergence, the deformation pathway against rigid heave and
pitch, the quasi-steady limit, the butterfly's flat limit and bad camber blocks."""
import math

import numpy as np
import pytest
import yaml
from taichi_flap import cli, scene
from taichi_flap.butterfly import flight
from taichi_flap.engine import camber, simulate, wing
from taichi_flap.engine.trajectory import Fourier
from taichi_flap.studies import thin_airfoil

C = camber.constant


steady_cl, zero_lift_angle = thin_airfoil.steady_cl, thin_airfoil.zero_lift_angle


# ---------------------------------------------------------------- the camber lines


def section(cam, xi, y=0.3, pf=None):
    """zeta(xi) (z / c) of a camber at t = 0 on a rectangle of chord 1 m."""
    pf = pf or wing.rectangle(6.0, 1.0)
    X, frac = wing.mesh(pf, 4, 3)
    s = camber.Sampler(cam, X, frac)
    return np.real(s.height(np.asarray(xi, float), np.full(np.size(xi), y), cam.values(0.0)[0]))


def two_plane(front, rear, fold=0.4, w=3.0):
    return camber.Camber("two_plane", {"front": C(front), "rear": C(rear), "fold_root": C(fold),
                                       "fold_tip": C(fold), "sharpness": C(w)})


def test_camber_lines_match_their_definitions():
    """The parabolic arc is 4 h x (1 - x); the NACA 2412 mean line peaks at 0.02 at x = 0.4
    and is continuous with a continuous slope there (Abbott & von Doenhoff 1959, sec. 6.4)."""
    xi = np.linspace(0.0, 1.0, 41)
    z = section(camber.Camber("parabolic", {"height": C(0.05)}), xi)
    np.testing.assert_allclose(z, 0.2 * xi * (1 - xi), rtol=0, atol=1e-15)
    naca = camber.Camber("naca4", {"max": C(0.02), "position": C(0.4)})
    z = section(naca, xi)
    assert z.max() == pytest.approx(0.02, abs=1e-15) and xi[z.argmax()] == pytest.approx(0.4)
    e = 1e-7
    slope = (section(naca, [0.4 + e]) - section(naca, [0.4 - e]))[0] / (2 * e)
    assert abs(slope) < 1e-6


def test_two_plane_airfoil_is_flat_when_the_planes_coincide_and_tangent_to_them():
    """Planes at zero: the wing is the flat plate, exactly. Coincident planes (the front plane
    turned by a, the rear by -a): a plane, straight to rounding. Otherwise the section leaves
    the leading edge along the front plane and meets the trailing edge along the rear plane,
    and its apex approaches the fold as the sharpness grows (the hyperbola's asymptotes)."""
    xi = np.linspace(0.0, 1.0, 101)
    assert np.all(section(two_plane(0.0, 0.0), xi) == 0.0)
    z = section(two_plane(0.2, -0.2), xi)
    np.testing.assert_allclose(z, math.tan(0.2) * (xi - 0.4), rtol=0, atol=1e-14)
    a, b = 0.2, 0.3
    e = 1e-7
    for w in (1.0, 3.0, 30.0):
        cam = two_plane(a, b, w=w)
        lead = (section(cam, [e]) - section(cam, [0.0]))[0] / e
        trail = (section(cam, [1.0]) - section(cam, [1.0 - e]))[0] / e
        assert lead == pytest.approx(math.tan(a), rel=1e-5)
        assert trail == pytest.approx(-math.tan(b), rel=1e-5)
    apex = [section(two_plane(a, b, w=w), [0.4])[0] for w in (1.0, 3.0, 30.0, 300.0)]
    assert apex[0] < apex[1] < apex[2] < apex[3] < 0.0 and abs(apex[3]) < 1e-3


@pytest.mark.parametrize("cam", [
    camber.Camber("parabolic", {"height": Fourier(0.03, (0.02,), (0.01,), 0.7)}),
    camber.Camber("naca4", {"max": Fourier(0.02, (), (0.01,), 0.7),
                            "position": Fourier(0.4, (0.1,), (), 0.7)}),
    camber.Camber("two_plane", {"front": Fourier(0.1, (0.2,), (), 0.7),
                                "rear": Fourier(0.2, (), (-0.1,), 0.7),
                                "fold_root": Fourier(0.35, (0.05,), (), 0.7),
                                "fold_tip": C(0.6), "sharpness": Fourier(3.0, (), (1.0,), 0.7)}),
])
def test_sampled_rates_and_slopes_are_the_derivatives(cam):
    """The samples' dz/dt, dz/dx and dz/dy (complex step) equal central differences of the
    heights, at every kernel point of a swept, tapered butterfly planform."""
    from taichi_flap.butterfly import preset as butterfly

    pf = butterfly.planform()
    X, frac = wing.mesh(pf, 4, 10)
    s = camber.Sampler(cam, X, frac)
    t, h = 0.13, 1e-6
    ring, pan = s.sample(t)
    up, dn = s.sample(t + h), s.sample(t - h)
    np.testing.assert_allclose(ring[1], (up[0][0] - dn[0][0]) / (2 * h), rtol=0,
                               atol=1e-6 * np.abs(ring[1]).max())
    np.testing.assert_allclose(pan[1], (up[1][0] - dn[1][0]) / (2 * h), rtol=0,
                               atol=1e-6 * np.abs(pan[1]).max())
    p = cam.values(t)[0]
    n0, n1 = s.n_ring, s.n_ring + s.n_pan
    x, y = s.x[n0:n1], s.y[n0:n1]
    hx = 1e-7
    fdx = (np.real(s.height(x + hx, y, p)) - np.real(s.height(x - hx, y, p))) / (2 * hx)
    fdy = (np.real(s.height(x, y + hx, p)) - np.real(s.height(x, y - hx, p))) / (2 * hx)
    np.testing.assert_allclose(pan[2], fdx, rtol=0, atol=1e-6)
    np.testing.assert_allclose(pan[3], fdy, rtol=0, atol=1e-6)


def test_samples_sit_on_the_lattice_of_a_full_span_with_an_odd_strip_count():
    """A full-span swept, tapered outline with 5 strips has no station at the root: the strip
    across it keeps its edges' leading edge and chord (the lattice is linear between its
    vertices), and every collocation point's height is the camber at its own chord fraction
    (i + 3/4) / nc of its own local chord, the root strip's included."""
    pf = wing.outline([[0.0, 0.0], [0.5, 0.3], [1.0, 0.6]], [[0.0, 1.0], [0.5, 1.1], [1.0, 1.0]])
    nc, ns, h = 4, 5, 0.05
    X, frac = wing.mesh(pf, nc, ns, full_span=True)
    s = camber.Sampler(camber.Camber("parabolic", {"height": C(h)}), X, frac, planform=pf)
    _, pan = s.sample(0.0)
    chord = X[0, nc] - X[0, 0]
    c_col = (1.0 - frac) * chord[:-1] + frac * chord[1:]
    xi = (np.arange(nc) + 0.75) / nc
    want = c_col[None, :] * 4.0 * h * (xi * (1.0 - xi))[:, None]
    np.testing.assert_allclose(pan[0], want.ravel(), rtol=0, atol=1e-15)


# ---------------------------------------------------------------- thin-airfoil limit


def test_parabolic_arc_zero_lift_angle_is_exact_at_every_chordwise_count():
    """alpha_L0 = -2 h / c rad (thin-airfoil theory: Abbott & von Doenhoff 1959, sec. 4.3;
    Anderson, Fundamentals of Aerodynamics, sec. 4.8; as in ../shared/reference/uvlm.md,
    sec. 6) at AR 60, h = 0.02 c, to 1 % at 1, 2, 4 and 8 chordwise panels (measured +0.03,
    +0.22, +0.27, +0.29 %), and to 0.1 % at one panel: the lumped vortex at the
    quarter chord with its collocation point at three quarters is exact for the parabolic arc
    at any count (in 2D). What is left at AR 60 is three-dimensional; at AR 240 all four counts agree to 0.03 % (measured). A single-panel NACA
    2412 is 7 % off (test below): only the parabola is exact with one panel."""
    errs = [zero_lift_angle(nc, {"kind": "parabolic", "height": 0.02}) / -0.04 - 1.0
            for nc in (1, 2, 4, 8)]
    assert max(abs(e) for e in errs) < 0.01
    assert abs(errs[0]) < 1e-3


def test_naca2412_zero_lift_angle_converges_at_second_order_to_thin_airfoil_theory():
    """NACA 2412's mean line: alpha_L0 = -2.077 deg (the thin-airfoil integral of Abbott &
    von Doenhoff 1959, sec. 4.3, by quadrature, as in ../shared/reference/uvlm.md, sec. 6). At AR 60 the lattice gives it within 1 % from 10
    chordwise panels on; as the panels double (5, 10, 20, 40, so that p = 0.4 is a panel edge)
    the changes fall by about 4 each time: second order (measured orders 1.8 and 1.9; the
    curvature jumps at p, which the 3/4-point slope meets at second order). One panel is 7 %
    off."""
    cam = {"kind": "naca4", "max": 0.02, "position": 0.4}
    ref = math.radians(-2.077)
    a = {nc: zero_lift_angle(nc, cam) for nc in (1, 5, 10, 20, 40)}
    assert abs(a[1] / ref - 1.0) > 0.05
    for nc in (10, 20, 40):
        assert abs(a[nc] / ref - 1.0) < 0.01
    d = [a[5] - a[10], a[10] - a[20], a[20] - a[40]]
    orders = [math.log2(d[i] / d[i + 1]) for i in range(2)]
    assert all(1.6 < p < 2.4 for p in orders), orders


def test_camber_leaves_the_lift_slope_unchanged():
    """Thin-airfoil theory: camber shifts the lift curve, its slope stays (2 pi in 2D). The
    lattice's slope between 0 and 2 deg with a NACA 2412 line equals the flat wing's to 1 %
    (measured 0.04 %)."""
    cam = {"kind": "naca4", "max": 0.02, "position": 0.4}
    cambered = steady_cl(10, 2.0, cam) - steady_cl(10, 0.0, cam)
    flat = steady_cl(10, 2.0)
    assert cambered == pytest.approx(flat, rel=0.01)


# ---------------------------------------------------------------- the deformation pathway


class _Custom(camber.Sampler):
    """A Sampler of an arbitrary analytic surface z = f(x, y, p) (m, +z_P)."""

    def __init__(self, f, params, X, frac):
        super().__init__(camber.Camber("custom", params), X, frac)
        self.f = f

    def height(self, x, y, p, geo=None):
        return self.f(x, y, p)


FREE = {"name": "d", "model": "wing", "fluid": {"density": 1.2, "speed": 2.0},
        "wing": {"planform": {"kind": "rectangle", "aspect_ratio": 4.0, "chord": 0.5},
                 "panels": {"chordwise": 3, "spanwise": 5}, "symmetric": True},
        "time": {"dt": 0.02, "duration": 0.5}, "wake": {"free": True, "shed_every": 2}}


def _pair(motion, f, params, steps):
    """Loads of a rigid motion, and of the steady wing at the motion's mean incidence with
    the camber f instead: lists of (gamma, force, moment about the origin) per step."""
    sc_m = scene.parse({**FREE, "motion": motion})
    sc_c = scene.parse({**FREE, "motion": {"kind": "steady",
                                           "alpha_deg": motion.get("alpha_deg", 0.0)}})
    out = []
    for sc, deform in ((sc_m, False), (sc_c, True)):
        vl, X_W = simulate.build(sc)
        shape = _Custom(f, params, X_W, vl.cfg.span_fraction) if deform else None
        rows = []
        for n in range(steps):
            t = n * sc.dt
            res = vl.evaluate(*sc.motion.place(X_W, t), None if shape is None
                              else shape.sample(t))
            rows.append((res.gamma, res.force, res.moment))
            vl.advance(res)
        out.append(rows)
    return out


def test_a_uniform_camber_is_the_heave_motion():
    """z_c = h(t) over the whole wing moves every point as heave does: the ring vertices, the
    collocation points' velocity and with them the circulation, the free wake and the loads
    (the unsteady term included) equal the heave motion's to 1e-10, step by step."""
    sc = scene.parse({**FREE, "motion": {"kind": "heave", "amplitude": 0.1,
                                         "reduced_frequency": 0.4}})
    m = sc.motion
    h = Fourier(0.0, (), (m.h_amp,), m.period)
    rigid, deformed = _pair({"kind": "heave", "amplitude": 0.1, "reduced_frequency": 0.4,
                             },
                            lambda x, y, p: p["h"] + 0.0 * x, {"h": h}, 25)
    for (g1, f1, m1), (g2, f2, m2) in zip(rigid, deformed):
        np.testing.assert_allclose(g2, g1, rtol=0, atol=1e-10 * np.abs(g1).max())
        np.testing.assert_allclose(f2, f1, rtol=0, atol=1e-10 * np.abs(f1).max())
        np.testing.assert_allclose(m2, m1, rtol=0, atol=1e-10 * np.abs(m1).max())


def _pitch_difference(amp_deg):
    """max |dFz| / max |Fz| and max |dMy| / max |My| between the pitch motion of amplitude
    amp_deg about the quarter chord and its shear camber, over 25 free-wake steps."""
    a = math.radians(amp_deg)
    motion = {"kind": "pitch", "amplitude_deg": amp_deg, "reduced_frequency": 0.3,
              "pivot": 0.25}
    xp = 0.25 * FREE["wing"]["planform"]["chord"]
    period = scene.parse({**FREE, "motion": motion}).motion.period
    rigid, deformed = _pair(motion, lambda x, y, p: -p["a"] * (x - xp),
                            {"a": Fourier(0.0, (), (a,), period)}, 25)
    out = []
    for part, k in ((1, 2), (2, 1)):
        f = np.array([r[part][k] for r in rigid])
        d = np.array([q[part][k] for q in deformed]) - f
        out.append(np.abs(d).max() / np.abs(f).max())
    return out


def test_a_shear_camber_is_the_pitch_motion_to_second_order():
    """A pitch a(t) about x_p as the shear camber z_c = -a(t) (x - x_p): the points differ from
    the rotated ones by (x - x_p)(1 - cos a) along the chord, the normals by O(a^3), so the
    lift and the pitching moment (both of order a) differ by O(a^2) of themselves. At 1 and
    2 deg the relative differences stay below 0.1 a^2 (measured 0.030 a^2 for the lift, 0.015
    a^2 for the moment) and grow 4 x from one to the other: second order, not rounding."""
    small, large = _pitch_difference(1.0), _pitch_difference(2.0)
    for amp, diff in ((1.0, small), (2.0, large)):
        assert max(diff) <= 0.1 * math.radians(amp) ** 2
    for d1, d2 in zip(small, large):
        assert 3.5 < d2 / d1 < 4.5


def test_oscillating_camber_approaches_the_quasi_steady_lift_as_k_falls():
    """A parabolic camber h(t) = 0.02 c sin(w t) on an AR 6 wing at zero incidence, reduced
    frequency k = w c / 2U: the largest difference from the steady cambered lift of each
    instant, CL_s = (dCL/dh) h(t), over a period after the start's transient, as a fraction
    of the amplitude, falls with k as the unsteady deficiency does: in 2D |1 - C(k)|
    (Theodorsen), 0.137, 0.049, 0.016 at k = 0.04, 0.01, 0.0025. The 3D wing's is smaller (its
    wake acts over a span, not the chord's whole wavelength) and falls at least 2.5 x per
    quartering of k; below 1 % at k = 0.0025 (measured 5.7 %, 1.5 %, 0.47 %). One chordwise
    panel (the parabolic arc is exact with one, test above), U dt = c, a wake of 60 rows."""
    ks = (0.04, 0.01, 0.0025)
    errs = thin_airfoil.quasi_steady_errors(ks)
    for k, e in zip(ks, errs):
        assert e < thin_airfoil.theodorsen_deficiency(k)
    assert errs[0] / errs[1] > 2.5 and errs[1] / errs[2] > 2.5
    assert errs[2] < 0.01


# ---------------------------------------------------------------- the butterfly


def test_butterfly_with_camber_held_at_zero_is_the_flat_wing_bit_for_bit(tmp_path):
    """The tethered butterfly with a two-plane camber at zero angles (and a parabolic one of
    zero height) gives the flat wing's table exactly: the camber adds nothing where it is
    zero."""
    over = {"time": {"steps_per_period": 100, "periods": 1, "warmup_periods": 0}}
    flat = flight.run(scene.load("scenes/tethered.yaml", over)).table
    for cam in ({"kind": "two_plane", "front_deg": 0.0, "rear_deg": 0.0},
                {"kind": "parabolic", "height": {"mean": 0.0}}):
        sc = scene.load("scenes/tethered.yaml", scene.merge(over, {"wing": {"camber": cam}}))
        assert sc.camber is not None
        np.testing.assert_array_equal(flight.run(sc).table, flat)


def test_butterfly_wing_cambered_dorsally_lifts_in_the_tunnel():
    """The tethered butterfly with its wings held still in the plane of the body at zero
    pitch: the flat wing reads no lift, a wing cambered convex dorsally (parabolic, 0.03 c) a
    positive one, as a cambered airfoil lifts towards its convex side (measured 0.62 mN after
    two periods; -0.62 mN for the camber turned ventral). The order of magnitude is
    lifting-line's, q S 2 pi (2 h) AR / (AR + 2) = 0.88 mN at AR 3.4, which the growing wake
    of an impulsive start approaches from below. A sign error in the butterfly's mirrored wing
    frame would read a negative lift."""
    still = {"mean": 0.0, "cos": [], "sin": []}
    held = {"kinematics": {"joints": {j: still for j in ("beta", "th_a", "eta", "th")}},
            "thorax": {"pitch_deg": 0.0},
            "time": {"steps_per_period": 100, "periods": 1, "warmup_periods": 1}}
    lifts = []
    for cam in (None, {"kind": "parabolic", "height": 0.03}):
        over = held if cam is None else scene.merge(held, {"wing": {"camber": cam}})
        run = flight.run(scene.load("scenes/tethered.yaml", over))
        lifts.append(run.table[-1, list(run.columns).index("L")])
    assert abs(lifts[0]) < 1e-9
    assert 0.3e-3 < lifts[1] < 1.2e-3, lifts


# ---------------------------------------------------------------- bad blocks


BAD = [
    ({"kind": "parabolic", "height": 0.6}, "wing.camber.height"),
    ({"kind": "parabolic", "height": {"mean": 0.3, "sin": [0.3]}}, "wing.camber.height"),
    ({"kind": "parabolic"}, "wing.camber.height"),
    ({"kind": "naca4", "max": 0.02, "position": 1.0}, "wing.camber.position"),
    ({"kind": "naca4", "max": 0.02, "position": 0.0}, "wing.camber.position"),
    ({"kind": "two_plane", "front_deg": 50.0}, "wing.camber.front_deg"),
    ({"kind": "two_plane", "rear_deg": {"cos": [60.0]}}, "wing.camber.rear_deg"),
    ({"kind": "two_plane", "fold": [0.5, 1.2]}, "wing.camber.fold"),
    ({"kind": "two_plane", "sharpness": 0.5}, "wing.camber.sharpness"),
    ({"kind": "wavy"}, "wing.camber.kind"),
    ({"kind": "parabolic", "height": 0.1, "span": 2}, "wing.camber.span"),
    ("flat", "wing.camber"),
    ({"kind": "parabolic", "height": "0.1"}, "wing.camber.height"),
    # a harmonic so high that 2000 samples would see only its zeros
    ({"kind": "parabolic", "height": {"mean": 0.3, "sin": [0.0] * 999 + [0.3]}},
     "wing.camber.height"),
]


@pytest.mark.parametrize("block,key", BAD)
def test_bad_camber_blocks_exit_2_with_one_line_naming_the_key(tmp_path, capsys, block, key):
    """Heights beyond 0.5 c (at any instant of the series), p outside (0, 1), planes steep
    enough to fold the wing, a fold off the chord, an ellipse instead of the hyperbola, an
    unknown kind or key: exit 2 and one line naming the file and the key. For the butterfly
    too."""
    with open("scenes/tethered.yaml") as fh:
        d = yaml.safe_load(fh)
    d["wing"]["camber"] = block
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(d))
    assert cli.main(["run", str(p), "-o", str(tmp_path / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and key in err[0] and "bad.yaml" in err[0], err


def test_a_series_without_a_period_is_refused_for_a_steady_wing(tmp_path, capsys):
    """A steady wing has no period of its own: a camber series there needs camber.period."""
    d = {**FREE, "motion": {"kind": "steady", "alpha_deg": 2.0},
         "wing": {**FREE["wing"], "camber": {"kind": "parabolic", "height": {"sin": [0.02]}}}}
    p = tmp_path / "w.yaml"
    p.write_text(yaml.safe_dump(d))
    assert cli.main(["run", str(p), "-o", str(tmp_path / "o"), "--quiet"]) == 2
    assert "wing.camber.height" in capsys.readouterr().err


def test_shipped_camber_scene_follows_the_papers_description_by_phase():
    """scenes/tethered_camber.yaml's two planes are butterfly.bending(15, 10, T, reversal)
    (its coefficients to the 3 decimals written), the flat scene's in all else; convex upward
    through the downstroke (top at t = 0 to the reversal at 0.055 s, where beta is lowest),
    flat at the reversal and the top, convex downward in the upstroke."""
    from taichi_flap.butterfly import preset as butterfly

    sc = scene.load("scenes/tethered_camber.yaml")
    flat = scene.load("scenes/tethered.yaml")
    same = lambda d: {k: v for k, v in d.items() if k not in ("name", "wing")}  # noqa: E731
    assert same(sc.raw) == same(flat.raw)
    assert {**sc.raw["wing"], "camber": None} == {**flat.raw["wing"], "camber": None}
    ref = butterfly.bending(15.0, 10.0, sc.period, 0.055)
    for name in ("front", "rear"):
        f = sc.camber.params[name]
        np.testing.assert_allclose(np.degrees([f.mean, *f.cos, *f.sin]),
                                   np.degrees([ref.mean, *ref.cos, *ref.sin]), atol=6e-4)
    t = np.linspace(0.0, sc.period, 97)
    beta = np.array([sc.joints["beta"](x)[0] for x in t])
    assert t[beta.argmin()] == pytest.approx(0.055, abs=0.002)
    ang = np.degrees([sc.camber.params["front"](x)[0] for x in t])
    down = (t > 0.1 * 0.055) & (t < 0.9 * 0.055)
    up = (t > 0.055 + 0.1 * 0.041) & (t < 0.096 - 0.1 * 0.041)
    assert ang[down].min() > 3.0 and ang[up].max() < -2.0
    assert abs(ang[0]) < 0.5 and abs(np.interp(0.055, t, ang)) < 0.5
