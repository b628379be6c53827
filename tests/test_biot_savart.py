"""Checks of the straight-segment Biot-Savart kernel (kernels/biot_savart.py) against closed
forms: the finite segment, the square ring, the far-field dipole, the Rosenhead-Moore core
(beside a straight filament and on a circular ring), the absence of singular evaluations,
the image system and the target count; and the roll-up's mixed-precision sum against the
double one."""
import numpy as np
import pytest

from taichi_flap.core import runtime

runtime.ensure()

from taichi_flap.kernels.biot_savart import (  # noqa: E402
    FEW_POINTS, SCRATCH_SHAPE, velocity_at_points)

SCRATCH = np.zeros(SCRATCH_SHAPE)  # the kernel's chunk sums

TINY_CORE = 1e-20  # delta^2, m^2: effectively singular for all distances used here


def induced(pts, seg_a, seg_b, seg_g, d2=TINY_CORE, symmetric=0, pt_d2=0.0):
    """Velocity (3, n) at pts (3, n) of the segments (3, m), (3, m), (m,) via the kernel, the
    segments' cores squared d2 (scalar or (m,)), the points' own pt_d2 (scalar or (n,))."""
    pts = np.ascontiguousarray(pts, dtype=np.float64)
    seg_a = np.ascontiguousarray(np.reshape(seg_a, (3, -1)), dtype=np.float64)
    seg_b = np.ascontiguousarray(np.reshape(seg_b, (3, -1)), dtype=np.float64)
    seg_g = np.ascontiguousarray(np.atleast_1d(seg_g), dtype=np.float64)
    seg_c2 = np.ascontiguousarray(np.broadcast_to(d2, seg_g.shape), dtype=np.float64)
    pt_c2 = np.ascontiguousarray(np.broadcast_to(pt_d2, (pts.shape[1],)), dtype=np.float64)
    out = np.zeros_like(pts)
    velocity_at_points(pts, pt_c2, pts.shape[1], seg_a, seg_b, seg_g, seg_c2, seg_g.shape[0],
                       int(symmetric), out, SCRATCH)
    return out


def closed_form_segment(p, a, b, g):
    """Singular velocity of segment a -> b at p in the angle form
    v = G/(4 pi h) (cos t1 - cos t2) e (Katz & Plotkin 2001, eq. 2.72 / 10.115):
    h the distance of p from the line, t1, t2 the angles between a -> b and the rays from a
    and b to p, e the unit vector of (b - a) x (p - a) (right-hand rule)."""
    r0 = b - a
    r1 = p - a
    r2 = p - b
    L = np.linalg.norm(r0)
    t = r0 / L
    foot = a + np.dot(r1, t) * t
    h = np.linalg.norm(p - foot)
    cos1 = np.dot(t, r1) / np.linalg.norm(r1)
    cos2 = np.dot(t, r2) / np.linalg.norm(r2)
    e = np.cross(r0, r1)
    e /= np.linalg.norm(e)
    return g / (4.0 * np.pi * h) * (cos1 - cos2) * e


def square_ring(a, centre=(0.0, 0.0, 0.0)):
    """Square ring of side a in the plane z = c_z, traversed counter-clockwise seen from +z
    (right-hand normal +z): returns seg_a, seg_b (3, 4)."""
    h = 0.5 * a
    c = np.asarray(centre, dtype=float)
    corners = np.array([[-h, -h, 0.0], [h, -h, 0.0], [h, h, 0.0], [-h, h, 0.0]]) + c
    return corners.T.copy(), np.roll(corners, -1, axis=0).T.copy()


def test_single_segment_matches_angle_closed_form():
    """A straight segment of circulation G induces v = G/(4 pi h)(cos t1 - cos t2) along the
    right-hand-rule direction at any point off its line (relative error < 1e-12)."""
    rng = np.random.default_rng(1)
    a = np.array([0.3, -0.2, 0.1])
    b = np.array([1.4, 0.7, -0.5])
    g = 2.7
    pts = rng.uniform(-2.0, 2.0, size=(3, 25))
    v = induced(pts, a, b, g)
    for i in range(pts.shape[1]):
        ref = closed_form_segment(pts[:, i], a, b, g)
        assert np.linalg.norm(v[:, i] - ref) < 1e-12 * np.linalg.norm(ref)


def test_single_segment_right_hand_rule_direction():
    """A segment along +x with G > 0 induces +z velocity at a point on +y and -z on -y
    (right-hand rule: v along dl x r)."""
    a = np.array([-1.0, 0.0, 0.0])
    b = np.array([1.0, 0.0, 0.0])
    pts = np.array([[0.0, 0.0], [0.5, -0.5], [0.0, 0.0]])
    v = induced(pts, a, b, 1.0)
    # at the midpoint, h = 0.5, cos t1 = -cos t2 = 2/sqrt(5): |v| = 1/(4 pi 0.5) * 4/sqrt(5)
    mag = 1.0 / (2.0 * np.pi) * 4.0 / np.sqrt(5.0)
    np.testing.assert_allclose(v[:, 0], [0.0, 0.0, mag], rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(v[:, 1], [0.0, 0.0, -mag], rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("side", [0.1, 1.0, 3.0])
def test_square_ring_centre_velocity(side):
    """At the centre of a square ring of side a, |v| = 2 sqrt(2) G/(pi a), along the
    right-hand normal of the traversal (four segments, each at h = a/2 with angles 45 and 135
    degrees in eq. 2.72 of Katz & Plotkin 2001)."""
    g = 1.3
    centre = np.array([0.2, -0.4, 0.7])
    sa, sb = square_ring(side, centre)
    v = induced(centre[:, None], sa, sb, np.full(4, g))[:, 0]
    expected = 2.0 * np.sqrt(2.0) * g / (np.pi * side)
    np.testing.assert_allclose(v, [0.0, 0.0, expected], rtol=1e-13, atol=1e-13 * expected)
    # reversing the traversal reverses the velocity
    v_rev = induced(centre[:, None], sb, sa, np.full(4, g))[:, 0]
    np.testing.assert_allclose(v_rev, [0.0, 0.0, -expected], rtol=1e-13, atol=1e-13 * expected)


def dipole_velocity(p, m):
    """Far field of a vortex ring of moment m = G A n: v = (3 (m.rhat) rhat - m)/(4 pi r^3)
    (the doublet / magnetic-dipole field of a small closed filament, Saffman 1992 sec. 3.2;
    Katz & Plotkin 2001 sec. 3.5 for the doublet)."""
    r = np.linalg.norm(p)
    rh = p / r
    return (3.0 * np.dot(m, rh) * rh - m) / (4.0 * np.pi * r ** 3)


def test_square_ring_far_field_is_dipole_with_second_order_error():
    """A small square ring (side a, strength G) seen from distance r has the dipole field of
    moment G a^2 n: relative error < 1e-3 at r = 100 a, and the error falls as (a/r)^2, i.e.
    by a factor between 3 and 5 each time r doubles (the quadrupole term of a centred square
    vanishes; the next one is O((a/r)^2) relative)."""
    a = 0.01
    g = 1.7
    sa, sb = square_ring(a)
    m = g * a * a * np.array([0.0, 0.0, 1.0])
    directions = np.array([[0.3, 0.5, 0.8], [1.0, 0.2, 0.1], [-0.4, 0.7, -0.6]])
    for d in directions:
        d = d / np.linalg.norm(d)
        errs = []
        for k in (100.0, 200.0, 400.0):
            p = k * a * d
            v = induced(p[:, None], sa, sb, np.full(4, g))[:, 0]
            ref = dipole_velocity(p, m)
            errs.append(np.linalg.norm(v - ref) / np.linalg.norm(ref))
        assert errs[0] < 1e-3
        for e0, e1 in zip(errs[:-1], errs[1:]):
            assert 3.0 < e0 / e1 < 5.0, errs


@pytest.mark.parametrize("ratio", [0.1, 1.0, 3.0, 10.0])
def test_rosenhead_moore_core_profile(ratio):
    """Beside the middle of a long segment (length L = 1e4 max(rho, delta)), |v| = G rho /
    (2 pi (rho^2 + delta^2)), the Rosenhead-Moore profile of a straight filament (the
    regularised integral of the module docstring over an infinite line), to 1e-6 relative
    (the finite length changes it by ~2 (rho^2 + delta^2) / L^2 <= 4e-8)."""
    delta = 0.02
    rho = ratio * delta
    L = 1e4 * max(rho, delta)
    g = 0.9
    a = np.array([-0.5 * L, 0.0, 0.0])
    b = np.array([0.5 * L, 0.0, 0.0])
    p = np.array([[0.0], [rho], [0.0]])
    v = induced(p, a, b, g, d2=delta ** 2)[:, 0]
    expected = g * rho / (2.0 * np.pi * (rho ** 2 + delta ** 2))
    assert abs(np.linalg.norm(v) - expected) < 1e-6 * expected
    # direction: dl = +x, r = +y -> +z
    assert v[2] > 0.0 and abs(v[0]) < 1e-12 * expected and abs(v[1]) < 1e-12 * expected


def test_point_core_adds_to_the_segment_core():
    """A point's own core adds to the segment's in quadrature: cores (d2_seg, d2_pt) induce
    exactly what (d2_seg + d2_pt, 0) does (kernels/biot_savart.py: delta^2 = c2_seg + c2_pt)."""
    rng = np.random.default_rng(4)
    sa = rng.uniform(-1.0, 1.0, size=(3, 5))
    sb = sa + rng.uniform(-0.5, 0.5, size=(3, 5))
    sg = rng.uniform(-1.0, 1.0, size=5)
    pts = rng.uniform(-1.0, 1.0, size=(3, 9))
    d_seg = rng.uniform(1e-3, 4e-2, size=5)
    d_pt = rng.uniform(1e-3, 4e-2, size=9)
    for sym in (0, 1):
        both = induced(pts, sa, sb, sg, d2=d_seg, pt_d2=d_pt, symmetric=sym)
        ref = np.stack([induced(pts[:, i:i + 1], sa, sb, sg, d2=d_seg + d_pt[i],
                                symmetric=sym)[:, 0] for i in range(9)], axis=1)
        np.testing.assert_allclose(both, ref, rtol=1e-14, atol=1e-14 * np.abs(ref).max())


def test_far_from_the_filament_the_core_fades_as_delta_squared():
    """Away from the filament the regularised velocity approaches the singular closed form
    with a relative error of order (delta / rho)^2 (the algebraic tail of the Rosenhead-Moore
    kernel): below 2e-6 at rho = 1000 delta, and about 100 times larger at rho = 100 delta,
    at generic points near a segment."""
    rng = np.random.default_rng(7)
    a = np.array([0.0, 0.0, 0.0])
    b = np.array([1.0, 0.5, -0.25])
    g = 1.1
    t = b - a
    t /= np.linalg.norm(t)
    for _ in range(10):
        # a point whose distance from the line is exactly rho
        u = np.cross(t, rng.normal(size=3))
        u /= np.linalg.norm(u)
        rho = rng.uniform(0.05, 0.5)
        p = a + rng.uniform(0.2, 0.8) * (b - a) + rho * u
        ref = closed_form_segment(p, a, b, g)
        err = [np.linalg.norm(induced(p[:, None], a, b, g, d2=(rho / k) ** 2)[:, 0] - ref)
               / np.linalg.norm(ref) for k in (100.0, 1000.0)]
        assert err[1] < 2e-6
        assert 80.0 < err[0] / err[1] < 120.0


def ring_speed_rosenhead_moore(R, G, delta):
    """Self-induced speed of a thin circular ring of radius R and circulation G with the
    Rosenhead-Moore kernel, evaluated on its centre line:

        U = G / (4 pi R) (ln(8 R / delta) - 1) + O((delta/R)^2 ln).

    Derivation: at the point phi = 0 of the ring the axial component of the regularised
    integral is U = G/(4 pi) int_0^2pi 2 R^2 s^2 / (4 R^2 s^2 + delta^2)^(3/2) dphi with
    s = sin(phi/2); with theta = phi/2 and eps = delta/(2R) this is G/(4 pi R) * 2
    int_0^(pi/2) sin^2 / (sin^2 + eps^2)^(3/2) dtheta. Split at a theta_1 with
    eps << theta_1 << 1: near zero sin theta ~ theta and int_0^theta_1 theta^2/(theta^2 +
    eps^2)^(3/2) = asinh(theta_1/eps) - theta_1/sqrt(theta_1^2+eps^2) -> ln(2 theta_1/eps) - 1;
    beyond, int_theta_1^(pi/2) dtheta / sin theta = -ln tan(theta_1/2) -> -ln(theta_1/2). The
    sum is ln(4/eps) - 1 = ln(8R/delta) - 1, and the factor 2 cancels against the half-range
    (int_0^pi = 2 int_0^(pi/2) of the symmetric integrand, over the 2 of the half angle).
    (Kelvin's thin uniform core of radius a moves at ln(8R/a) - 1/4 instead: the same law
    with delta = a exp(-3/4).)"""
    return G / (4.0 * np.pi * R) * (np.log(8.0 * R / delta) - 1.0)


@pytest.mark.parametrize("delta", [0.1, 0.03])
def test_polygonal_ring_translates_at_the_regularised_speed(delta):
    """A circular ring of radius R = 1 discretised into N straight segments: the induced
    velocity at its vertices is along the axis, equal at every vertex, and converges to the
    Rosenhead-Moore ring speed as N grows, within 2 % once the segments are shorter than the
    core (N = 256 at delta = 0.1 R, 1024 at 0.03 R), the error shrinking at every doubling."""
    R, G = 1.0, 1.3
    ref = ring_speed_rosenhead_moore(R, G, delta)
    errs = []
    for N in (64, 128, 256, 512, 1024):
        th = np.linspace(0.0, 2.0 * np.pi, N + 1)
        P = np.stack([R * np.cos(th), R * np.sin(th), 0.0 * th])
        v = induced(P[:, :-1], P[:, :-1], P[:, 1:], np.full(N, G), d2=delta ** 2)
        np.testing.assert_allclose(v[2], v[2].mean(), rtol=1e-10)
        assert np.max(np.abs(v[:2])) < 1e-10 * abs(v[2]).max()
        errs.append(abs(v[2].mean() / ref - 1.0))
    assert all(e1 < e0 for e0, e1 in zip(errs[:-1], errs[1:])), errs
    assert errs[2 if delta == 0.1 else 4] < 0.02


@pytest.mark.parametrize("d2", [0.0, 1e-20, 1e-4])
def test_no_singular_evaluation(d2):
    """The velocity is finite and exactly zero at a point on the filament, at either end
    point, on the filament's line outside the segment, and for a zero-length segment."""
    a = np.array([0.25, 0.5, -1.0])
    b = np.array([2.25, 0.5, -1.0])  # along +x: the cross product is exactly 0 on its line
    pts = np.array([[1.0, 0.5, -1.0],      # interior point of the filament
                    [0.25, 0.5, -1.0],     # end point a
                    [2.25, 0.5, -1.0],     # end point b
                    [3.0, 0.5, -1.0]]).T   # on the line, beyond b
    v = induced(pts, a, b, 3.0, d2=d2)
    assert np.all(np.isfinite(v))
    assert np.all(v == 0.0)
    # zero-length segment: nothing induced anywhere, including at its own location
    c = np.array([0.3, -0.7, 0.2])
    pts2 = np.array([[0.3, -0.7, 0.2], [1.0, 2.0, 3.0], [0.3001, -0.7, 0.2]]).T
    v2 = induced(pts2, c, c.copy(), 3.0, d2=d2)
    assert np.all(np.isfinite(v2))
    assert np.all(v2 == 0.0)


def test_point_on_oblique_filament_is_finite_and_negligible():
    """With a core (delta > 0), a point on an oblique filament (where the cross product is
    only round-off) gets a finite velocity far below the core's peak G/(4 pi delta) (it
    vanishes linearly in rho on the filament)."""
    a = np.array([0.1, 0.2, 0.3])
    b = np.array([1.3, -0.7, 0.9])
    rc = 1e-3
    pts = np.stack([a + s * (b - a) for s in (0.1, 0.37, 0.5, 0.93)], axis=1)
    v = induced(pts, a, b, 1.0, d2=rc ** 2)
    assert np.all(np.isfinite(v))
    assert np.max(np.abs(v)) < 1e-9 / (4.0 * np.pi * rc)


def test_image_system_is_the_mirrored_segment_with_opposite_strength():
    """symmetric = 1 gives the velocity of the segments plus their images in y = 0,
    (a, b, G) -> (Ma, Mb, -G) with M = diag(1, -1, 1), summed explicitly with symmetric = 0,
    to 1e-13 relative."""
    rng = np.random.default_rng(3)
    n_seg = 6
    sa = rng.uniform(-1.0, 1.0, size=(3, n_seg))
    sb = sa + rng.uniform(-0.5, 0.5, size=(3, n_seg))
    sg = rng.uniform(-2.0, 2.0, size=n_seg)
    pts = rng.uniform(-1.5, 1.5, size=(3, 20))
    d2 = 1e-3
    M = np.array([1.0, -1.0, 1.0])[:, None]
    v_sym = induced(pts, sa, sb, sg, d2=d2, symmetric=1)
    v_expl = induced(pts, np.hstack([sa, M * sa]), np.hstack([sb, M * sb]),
                     np.concatenate([sg, -sg]), d2=d2, symmetric=0)
    scale = np.linalg.norm(v_expl, axis=0)
    assert np.all(np.linalg.norm(v_sym - v_expl, axis=0) <= 1e-13 * scale)
    # and the image really contributes (the test is not vacuous)
    v_half = induced(pts, sa, sb, sg, d2=d2, symmetric=0)
    assert np.all(np.linalg.norm(v_sym - v_half, axis=0) > 1e-3 * scale)


def test_symmetric_velocity_has_no_normal_component_on_the_plane():
    """With the image system, the flow through the symmetry plane vanishes: v_y = 0 at every
    point with y = 0 (mirror symmetry of the segment + image system)."""
    rng = np.random.default_rng(5)
    sa = rng.uniform(0.1, 1.0, size=(3, 5))
    sb = sa + rng.uniform(-0.3, 0.3, size=(3, 5))
    sg = rng.uniform(-1.0, 1.0, size=5)
    pts = rng.uniform(-1.0, 1.0, size=(3, 12))
    pts[1] = 0.0
    v = induced(pts, sa, sb, sg, d2=1e-4, symmetric=1)
    assert np.all(np.abs(v[1]) <= 1e-14 * np.linalg.norm(v, axis=0))


def test_only_n_pts_targets_and_n_seg_segments_are_used():
    """Entries of out beyond n_pts are left untouched, and segments beyond n_seg are ignored
    (the first n_pts entries equal a square ring's centre value 2 sqrt(2) G/(pi a))."""
    side, g = 1.0, 1.0
    sa, sb = square_ring(side)
    # two extra, strong segments beyond n_seg that must not contribute
    sa = np.hstack([sa, [[0.0, 1.0], [0.0, 0.0], [0.1, 0.2]]])
    sb = np.hstack([sb, [[1.0, 2.0], [0.0, 0.0], [0.1, 0.2]]])
    sg = np.concatenate([np.full(4, g), [1e6, -1e6]])
    n_pts, cap = 3, 7
    pts = np.zeros((3, cap))
    pts[0, n_pts:] = np.nan  # never read
    sentinel = -12345.678
    out = np.full((3, cap), sentinel)
    for sym in (0, 1):
        out[:] = sentinel
        velocity_at_points(pts, np.zeros(cap), n_pts, sa, sb, sg, np.full(6, TINY_CORE), 4, sym,
                           out, SCRATCH)
        assert np.all(out[:, n_pts:] == sentinel)
        if sym == 0:
            expected = 2.0 * np.sqrt(2.0) * g / (np.pi * side)
            np.testing.assert_allclose(out[2, :n_pts], expected, rtol=1e-13)
            np.testing.assert_allclose(out[:2, :n_pts], 0.0, atol=1e-13)


def test_few_points_many_segments_is_chunked_deterministically():
    """Few points and many segments take the chunked path (segment sums added in a fixed
    order): the result equals the unchunked evaluation (the same points repeated past
    FEW_POINTS) to round-off, and two calls agree bit for bit."""
    rng = np.random.default_rng(11)
    n, m = 7, 5000
    pts = rng.uniform(-1.0, 1.0, (3, n))
    a = rng.uniform(-1.0, 1.0, (3, m))
    b = a + rng.uniform(-0.05, 0.05, (3, m))
    g = rng.standard_normal(m)
    for sym in (0, 1):
        many = induced(pts, a, b, g, 1e-4, sym)
        again = induced(pts, a, b, g, 1e-4, sym)
        np.testing.assert_array_equal(many, again)
        reps = FEW_POINTS // n + 1
        unchunked = induced(np.tile(pts, reps), a, b, g, 1e-4, sym)[:, :n]
        np.testing.assert_allclose(many, unchunked, rtol=1e-12, atol=1e-12 * np.abs(many).max())


def test_the_chunk_scratch_holds_the_largest_chunked_sum():
    """Just below FEW_POINTS points, with segments for two chunks, the chunked sum fills the
    scratch (SCRATCH_SHAPE) nearly to its end: it equals the unchunked sum of the same
    points at FEW_POINTS (one more point) to round-off."""
    from taichi_flap.kernels.biot_savart import FEW_POINTS, MIN_CHUNK, PARALLEL_ITEMS
    rng = np.random.default_rng(5)
    n, m = FEW_POINTS - 1, 2 * MIN_CHUNK + 3
    assert 2 * n <= SCRATCH_SHAPE[1] and -(-PARALLEL_ITEMS // n) == 2
    pts = rng.uniform(-1.0, 1.0, (3, n + 1))
    a = rng.uniform(-1.0, 1.0, (3, m))
    b = a + rng.uniform(-0.05, 0.05, (3, m))
    g = rng.standard_normal(m)
    chunked = induced(pts[:, :n], a, b, g, 1e-4, 1)
    whole = induced(pts, a, b, g, 1e-4, 1)[:, :n]
    np.testing.assert_allclose(chunked, whole, rtol=1e-12, atol=1e-12 * np.abs(whole).max())


# ---------------------------------------------------------------- mixed precision (roll-up)
from taichi_flap.kernels.biot_savart import mixed_scratch, velocity_at_points_mixed  # noqa: E402

from sheets import rolled_up_sheet  # noqa: E402


def mixed(pts, pt_c2, seg, symmetric):
    sa, sb, sg, sc = seg
    n, m = pts.shape[1], sg.size
    out = np.zeros_like(pts)
    velocity_at_points_mixed(pts, pt_c2, n, sa, sb, sg, sc, m, symmetric, out, SCRATCH,
                             *mixed_scratch(n, m))
    return out


def double(pts, pt_c2, seg, symmetric):
    sa, sb, sg, sc = seg
    out = np.zeros_like(pts)
    velocity_at_points(pts, pt_c2, pts.shape[1], sa, sb, sg, sc, sg.size, symmetric, out,
                       SCRATCH)
    return out


@pytest.fixture(scope="module")
def sheet_targets():
    """A rolled-up sheet of about 5e3 segments, its 2501 vertices as targets (their own
    cores) and 1700 points without cores in its box: the first 300 of those with the
    vertices take the chunked sum, all of them (4201, from FEW_POINTS on) the unchunked one."""
    seg, verts, vc2 = rolled_up_sheet(60, 40)
    rng = np.random.default_rng(3)
    lo, hi = verts.min(axis=1), verts.max(axis=1)
    off = lo[:, None] + (hi - lo)[:, None] * rng.uniform(size=(3, 1700))
    pts = np.ascontiguousarray(np.hstack([verts, off]))
    pc2 = np.concatenate([vc2, np.zeros(1700)])
    return seg, pts, pc2, verts.shape[1]


@pytest.mark.parametrize("symmetric", [0, 1])
@pytest.mark.parametrize("shift", [0.0, 1000.0])
@pytest.mark.parametrize("off", [300, 1700])
def test_the_mixed_sum_is_the_double_sum_to_float32_rounding(sheet_targets, symmetric, shift,
                                                             off):
    """The roll-up's mixed-precision sum (float32 terms from the targets' centre, float64 over
    blocks) against the double one on a rolled-up sheet, chunked and not: within 1e-5 of the
    largest velocity (measured 1-2e-6, about ten float32 roundings) and not within 1e-9 (it
    is float32), the images included, and as close with the whole sheet moved 1 km
    downstream and up (in float32 there, without the shift to the targets' centre, a
    coordinate's rounding of 6e-5 m is a few per cent of the 2.5 mm cores)."""
    seg, pts, pc2, nv = sheet_targets
    n = nv + off
    assert (n < FEW_POINTS) == (off == 300)
    move = np.array([shift, 0.0, shift])[:, None]
    seg = (np.ascontiguousarray(seg[0] + move), np.ascontiguousarray(seg[1] + move),
           seg[2], seg[3])
    pts = np.ascontiguousarray(pts[:, :n] + move)
    pc2 = np.ascontiguousarray(pc2[:n])
    ref = double(pts, pc2, seg, symmetric)
    err = np.abs(mixed(pts, pc2, seg, symmetric) - ref).max() / np.abs(ref).max()
    assert 1e-9 < err < 1e-5
