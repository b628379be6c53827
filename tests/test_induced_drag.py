"""Induced drag of steady flat rectangular wings (Kutta-Joukowski loads): the near-field drag,
the x-component of the sum of rho G (U x l) over the bound segments, against the
Trefftz-plane drag of the same lattice.

The Trefftz plane far behind the wing sees the wake's trailing lines as 2D point vortices:
at the strip edges y_k (the trailing-edge ring vertices) with strengths g_k = G_(k-1) - G_k
(G_j the trailing-edge ring circulation of strip j; G_ns = 0 at the tip; at the root the
mirror cancels the root line), and their images -g_k at -y_k. Their upwash at station y is
w(y) = sum_k g_k / (2 pi (y - y_k)) (images included), and the drag of the whole wing is
D_T = -(rho/2) * 2 * sum_j G_j w(y_j) dy_j over the half wing (Munk's Trefftz-plane drag of
a planar wake). The station y_j is the strip's collocation station (for a cosine mesh the
cosine-angle midpoint of wing.span_stations): with it an elliptic loading gives e = 1 exactly
(test below), with the geometric midpoints it does not.

What the lattice does (AR 4 and 8, 4 chordwise panels, cosine spanwise, measured with this
file's settings): the Trefftz drag is converged to 1e-3 at 8 strips (span efficiency e_T =
CL^2 / (pi AR CD_T) = 0.9924 / 0.9923 / 0.9922 at AR 4 with 8 / 16 / 32 strips; 0.9712 /
0.9713 / 0.9713 at AR 8), below Munk's bound e = 1 as a rectangle must be. The near-field
drag is low by 7.1 / 3.7 / 1.9 % (AR 4) and 7.8 / 4.1 / 2.1 % (AR 8): first order in the
strip width, so that its e (1.068 / 1.031 / 1.012 at AR 4) exceeds 1 on coarse meshes. Why,
measured: the near-field drag is the Trefftz sum with the downwash sampled where the bound
segments' forces are taken, their midpoints, the geometric midpoints of the strips (the
streamwise position of the segments does not matter, as Munk's stagger theorem says). On a
uniform mesh, where those are the collocation stations, near field and Trefftz plane agree
to 1.2e-5; on a cosine mesh that sampling is a first-order quadrature of the Trefftz
integral (the near field is 0.51 / 0.27 / 0.14 % off the midpoint sum at AR 4, 7.1 / 3.7 /
1.9 % off the collocation-station one).
No published e for these wings was found to copy in; the assertions are Munk's bound, the
elliptic identity, and the convergence of the near field to the Trefftz plane.

Every run here is a prescribed planar wake of 100 chords (U dt = 2 c, 51 steps: a steady
planar wake's strengths are all equal, so the step changes nothing but the start: U dt =
0.25 c and 1 c give the same near-field / Trefftz ratio to 2e-6 at 4 x 16) with a core of
1e-4 c. The finite wake's error falls as 1/L^2 (test below): about 5e-5 of CD at 100 chords.
"""
import math

import numpy as np
import pytest

from taichi_flap import scene
from taichi_flap.engine import simulate, wing
from taichi_flap.studies import converge


def trefftz_drag(G, y, frac, rho=1.0):
    """Trefftz-plane drag (N, whole wing) of a half-wing lattice: G (ns,) trailing-edge ring
    circulations, m^2/s; y (ns+1,) strip edges from the root, m; frac (ns,) the station of
    each strip as a fraction of its width (module docstring)."""
    G = np.asarray(G, float)
    y = np.asarray(y, float)
    g = G - np.append(G[1:], 0.0)                   # at y[1:], g_k = G_(k-1) - G_k
    ys = y[:-1] + np.asarray(frac, float) * np.diff(y)
    d_real = ys[:, None] - y[None, 1:]
    d_image = ys[:, None] + y[None, 1:]
    w = (g[None, :] * (1.0 / d_real - 1.0 / d_image)).sum(axis=1) / (2.0 * math.pi)
    return -rho * float(np.sum(G * w * np.diff(y)))


def steady_wing(ar, ns, nc=4, spacing="cosine", chords=100.0, record=()):
    """A flat rectangle (c = 1 m, U = 1 m/s, rho = 1) at 5 deg started impulsively and run
    for ``chords`` chords with a prescribed wake. Returns {L: (CL, CD near field, CD Trefftz
    at the collocation stations, CD Trefftz at the geometric midpoints)} at the wake lengths
    L in ``record`` (chords travelled) and at the end."""
    d = {"name": "drag", "model": "wing", "fluid": {"density": 1.0, "speed": 1.0},
         "wing": {"planform": {"kind": "rectangle", "aspect_ratio": ar, "chord": 1.0},
                  "panels": {"chordwise": nc, "spanwise": ns, "spacing": spacing},
                  "symmetric": True},
         "motion": {"kind": "steady", "alpha_deg": 5.0},
         "time": {"dt": 2.0 if not record else 1.0, "duration": chords},
         "wake": {"free": False, "core_radius": 1e-4}}
    sc = scene.parse(d)
    vl, X_W = simulate.build(sc)
    q, S, _ = simulate.reference(sc)
    _, frac = wing.span_stations(sc.planform.semispan, ns, spacing)
    out = {}
    for n in range(sc.steps):
        res = vl.evaluate(*sc.motion.place(X_W, n * sc.dt))
        vl.advance(res)
        travelled = n * sc.dt
        if n == sc.steps - 1 or any(abs(travelled - L) < 1e-9 for L in record):
            G = res.gamma[(nc - 1) * ns:]
            y = res.ring[1, nc, :]
            out[round(travelled, 6)] = (res.force[2] / (q * S), res.force[0] / (q * S),
                                        trefftz_drag(G, y, frac) / (q * S),
                                        trefftz_drag(G, y, np.full(ns, 0.5)) / (q * S))
    return out


def span_efficiency(cl, cd, ar):
    return cl * cl / (math.pi * ar * cd)


@pytest.mark.parametrize("ns", [8, 64])
def test_trefftz_sum_is_exact_for_elliptic_loading(ns):
    """The helper against Prandtl's closed form: an elliptic loading G = G0 sqrt(1 - (y/s)^2)
    sampled at the collocation stations of a cosine mesh has e = L^2 / (pi q b^2 D) = 1 to
    round-off (with L = 2 rho U sum G dy); sampled at the geometric midpoints it does not."""
    s = 2.0
    y, frac = wing.span_stations(s, ns, "cosine")
    ys = y[:-1] + frac * np.diff(y)
    G = np.sqrt(1.0 - (ys / s) ** 2)
    lift = 2.0 * np.sum(G * np.diff(y))                 # rho = U = 1
    e = lift ** 2 / (0.5 * math.pi * (2 * s) ** 2 * trefftz_drag(G, y, frac))
    assert e == pytest.approx(1.0, abs=1e-12)
    e_mid = lift ** 2 / (0.5 * math.pi * (2 * s) ** 2 * trefftz_drag(G, y, np.full(ns, 0.5)))
    assert abs(e_mid - 1.0) > 1e-4


@pytest.fixture(scope="module")
def meshes():
    """{(AR, ns): final (CL, CD, CD_T, CD_T at midpoints)} for AR 4 and 8, ns 8 / 16 / 32."""
    return {(ar, ns): steady_wing(ar, ns)[100.0] for ar in (4.0, 8.0) for ns in (8, 16, 32)}


@pytest.mark.parametrize("ar", [4.0, 8.0])
def test_near_field_drag_converges_to_the_trefftz_plane(meshes, ar):
    """As the strips are halved (8, 16, 32 cosine strips): the Trefftz drag stays within
    1e-3 (converged), its e is below 1 (Munk's bound; a rectangle is not elliptic); the
    near-field drag approaches it (from below) at an observed order within 0.2 of 1 (measured
    0.90 at AR 4 and at AR 8), and its Richardson extrapolation meets the finest Trefftz drag
    within 0.5 % (measured +0.19 % and +0.22 %; e = 0.990 and 0.969), whereas the finest
    near field itself is 1.9 % and 2.1 % off. The near field is an order of magnitude closer
    to the Trefftz sum sampled at the strips' geometric midpoints (0.51 / 0.27 / 0.14 % at
    AR 4) than to the collocation-station sum: see the next test."""
    rows = [meshes[(ar, ns)] for ns in (8, 16, 32)]
    cl = np.array([r[0] for r in rows])
    cd = np.array([r[1] for r in rows])
    cdt = np.array([r[2] for r in rows])
    assert np.ptp(cdt) < 1e-3 * cdt[-1]
    assert np.all(span_efficiency(cl, cdt, ar) < 1.0)
    assert np.all(np.diff(np.abs(cd / cdt - 1.0)) < 0.0)
    h = np.array([4.0, 2.0, 1.0])
    p = converge.observed_order(h, cd)
    assert p is not None and abs(p - 1.0) < 0.2
    cd_ext = converge.richardson(1.0, 2.0, cd[2], cd[1], p)
    assert cd_ext == pytest.approx(cdt[-1], rel=0.005)
    assert span_efficiency(cl[-1], cd_ext, ar) < 1.0
    cdm = np.array([r[3] for r in rows])
    assert np.all(np.abs(cd / cdm - 1.0) < 0.1 * np.abs(cd / cdt - 1.0))


def test_near_field_is_the_trefftz_sum_at_the_segment_midpoints():
    """Munk's stagger theorem on the lattice: the near-field drag equals the Trefftz sum with
    the downwash sampled at the strips' geometric midpoints (where the bound segments' KJ
    forces are evaluated). On a uniform mesh, whose collocation stations are those
    midpoints, near field and Trefftz plane agree within 2e-4 (measured 1.2e-5 at 16 strips;
    the finite wake alone accounts for about 5e-5), where on the cosine mesh of the same
    strip count they differ by 3.7 %."""
    cl, cd, cdt, cdm = steady_wing(4.0, 16, spacing="uniform")[100.0]
    assert cd == pytest.approx(cdt, rel=2e-4)


def test_finite_wake_error_falls_as_the_inverse_square_of_its_length():
    """The wake of an impulsive start is L chords long; its starting vortex and the missing
    rest of the trailing lines change the wing's loading by O((b / L)^2) for L >> b. CL and
    the near-field CD at L = 25, 50 and 100 chords (AR 4, 8 strips): observed order in 1/L
    within 0.3 of 2 (measured 2.05 for CL, 2.08 for CD)."""
    out = steady_wing(4.0, 8, chords=100.0, record=(25.0, 50.0))
    h = np.array([4.0, 2.0, 1.0])                   # 100 / L
    for k in (0, 1):
        phi = np.array([out[L][k] for L in (25.0, 50.0, 100.0)])
        p = converge.observed_order(h, phi)
        assert p is not None and abs(p - 2.0) < 0.3, (k, phi, p)
