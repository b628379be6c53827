"""Checks of the panel-geometry kernel (kernels/geometry.py) on flat and moved wing grids:
ring placement at the quarter chord (Katz & Plotkin 2001, sec. 12.3), collocation at the
three-quarter chord, normals, areas, rigid-motion covariance and exactness of the bilinear
map for linear (rigid-body) velocity fields."""
import numpy as np
import pytest

from taichi_flap.core import runtime
from taichi_flap.engine import wing

runtime.ensure()

from taichi_flap.kernels.geometry import panel_geometry  # noqa: E402

AR, CHORD = 6.0, 0.4  # semispan s = AR c / 2 = 1.2 m


def geometry(X, Xd=None, s_frac=None, cz_ring=None, cz_pan=None):
    """Run panel_geometry on the grid X (3, nc+1, ns+1) (camber cz_ring, cz_pan: zeros, a
    flat wing) and return a dict of its outputs."""
    X = np.ascontiguousarray(X, dtype=np.float64)
    nc, ns = X.shape[1] - 1, X.shape[2] - 1
    Xd = np.zeros_like(X) if Xd is None else np.ascontiguousarray(Xd, dtype=np.float64)
    s_frac = np.full(ns, 0.5) if s_frac is None else np.ascontiguousarray(s_frac, dtype=np.float64)
    o = dict(ring=np.full((3, nc + 1, ns + 1), np.nan), ring_d=np.full((3, nc + 1, ns + 1), np.nan),
             colloc=np.full((3, nc * ns), np.nan), colloc_d=np.full((3, nc * ns), np.nan),
             normal=np.full((3, nc * ns), np.nan), area=np.full(nc * ns, np.nan),
             lift=np.full((3, nc * ns), np.nan))
    cz_ring = np.zeros((2, nc + 1, ns + 1)) if cz_ring is None else cz_ring
    cz_pan = np.zeros((5, nc * ns)) if cz_pan is None else cz_pan
    panel_geometry(X, Xd, s_frac, np.ascontiguousarray(cz_ring, dtype=np.float64),
                   np.ascontiguousarray(cz_pan, dtype=np.float64), o["ring"], o["ring_d"],
                   o["colloc"], o["colloc_d"], o["normal"], o["area"], o["lift"])
    return o


def rotation(axis, angle):
    """Rotation matrix about a unit axis (Rodrigues' formula)."""
    k = np.asarray(axis, dtype=float)
    k = k / np.linalg.norm(k)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * K @ K


def jittered_grid(nc, ns, seed):
    """A rectangular grid with random in- and out-of-plane vertex jitter (non-planar panels)."""
    X, frac = wing.mesh(wing.rectangle(AR, CHORD), nc, ns)
    rng = np.random.default_rng(seed)
    X = X + rng.uniform(-0.02, 0.02, size=X.shape)
    return X, frac


@pytest.mark.parametrize("nc,ns", [(1, 1), (4, 6), (5, 3)])
def test_flat_rectangle_rings_collocation_normals_areas(nc, ns):
    """On a flat rectangular grid (i along +x from the leading edge, j along +y from the
    root): ring row i < nc is on the quarter chord of panel row i, x = (i + 1/4) c/nc; ring row
    nc is the trailing edge x = c; ring y equals the grid y; collocation points are at the
    three-quarter chord x = (i + 3/4) c/nc and at mid-strip y; normals are +z; each area is
    (c/nc)(s/ns) and they sum to the planform (half) area s c."""
    pf = wing.rectangle(AR, CHORD)
    X, frac = wing.mesh(pf, nc, ns)
    o = geometry(X, s_frac=frac)
    s = pf.semispan
    dx = CHORD / nc
    y = np.linspace(0.0, s, ns + 1)
    x_ring = np.concatenate([(np.arange(nc) + 0.25) * dx, [CHORD]])
    np.testing.assert_allclose(o["ring"][0], np.broadcast_to(x_ring[:, None], (nc + 1, ns + 1)),
                               rtol=0, atol=1e-15)
    np.testing.assert_allclose(o["ring"][1], np.broadcast_to(y[None, :], (nc + 1, ns + 1)),
                               rtol=0, atol=1e-15)
    np.testing.assert_array_equal(o["ring"][2], 0.0)
    i, j = np.divmod(np.arange(nc * ns), ns)  # panel p = i*ns + j
    np.testing.assert_allclose(o["colloc"][0], (i + 0.75) * dx, rtol=0, atol=1e-15)
    np.testing.assert_allclose(o["colloc"][1], 0.5 * (y[j] + y[j + 1]), rtol=0, atol=1e-15)
    np.testing.assert_array_equal(o["colloc"][2], 0.0)
    np.testing.assert_allclose(o["normal"], np.array([[0.0], [0.0], [1.0]]) * np.ones(nc * ns),
                               rtol=0, atol=1e-15)
    np.testing.assert_allclose(o["area"], dx * s / ns, rtol=1e-13)
    np.testing.assert_allclose(o["area"].sum(), pf.half_area, rtol=1e-13)
    np.testing.assert_allclose(pf.half_area, s * CHORD, rtol=1e-14)
    # a grid at rest has resting rings and collocation points
    np.testing.assert_array_equal(o["ring_d"], 0.0)
    np.testing.assert_array_equal(o["colloc_d"], 0.0)


def test_collocation_follows_the_given_spanwise_fraction():
    """The collocation point of strip j is at y_j + s_j (y_{j+1} - y_j) for any fractions s_j,
    still at the three-quarter chord."""
    nc, ns = 3, 5
    X, _ = wing.mesh(wing.rectangle(AR, CHORD), nc, ns)
    s_frac = np.array([0.0, 0.1, 0.5, 0.8, 1.0])
    o = geometry(X, s_frac=s_frac)
    y = X[1, 0]
    i, j = np.divmod(np.arange(nc * ns), ns)
    np.testing.assert_allclose(o["colloc"][1], y[j] + s_frac[j] * (y[j + 1] - y[j]), rtol=0,
                               atol=1e-15)
    np.testing.assert_allclose(o["colloc"][0], (i + 0.75) * CHORD / nc, rtol=0, atol=1e-15)


def test_cosine_mesh_collocation_at_mid_angle():
    """On a cosine mesh (y_j = s sin(phi_j), phi_j = j pi/(2 ns)), the collocation points lie at
    y = s sin((phi_j + phi_{j+1})/2), the cosine-angle midpoint (wing.span_stations), and at the
    three-quarter chord; the areas still sum to s c."""
    nc, ns = 2, 8
    pf = wing.rectangle(AR, CHORD)
    X, frac = wing.mesh(pf, nc, ns, spacing="cosine")
    o = geometry(X, s_frac=frac)
    s = pf.semispan
    phi = np.arange(ns + 1) * 0.5 * np.pi / ns
    np.testing.assert_allclose(X[1, 0], s * np.sin(phi), rtol=0, atol=1e-15)
    i, j = np.divmod(np.arange(nc * ns), ns)
    y_mid_angle = s * np.sin(0.5 * (phi[j] + phi[j + 1]))
    np.testing.assert_allclose(o["colloc"][1], y_mid_angle, rtol=0, atol=1e-14)
    # the mid-angle point is not the mid-strip point (the check is not vacuous)
    assert np.all(np.abs(y_mid_angle - 0.5 * s * (np.sin(phi[j]) + np.sin(phi[j + 1]))) > 1e-5)
    np.testing.assert_allclose(o["colloc"][0], (i + 0.75) * CHORD / nc, rtol=0, atol=1e-15)
    np.testing.assert_allclose(o["area"].sum(), s * CHORD, rtol=1e-13)


def test_rigid_motion_rotates_normals_and_moves_points():
    """For X' = R X + t (R a rotation): rings and collocation points map as R x + t, normals as
    R n, and areas are unchanged (the construction is frame-independent), on a non-planar
    jittered grid."""
    nc, ns = 4, 5
    X, frac = jittered_grid(nc, ns, seed=11)
    R = rotation([0.3, -0.8, 0.5], 0.9)
    t = np.array([0.5, -1.2, 2.0])
    o = geometry(X, s_frac=frac)
    X2 = np.einsum("ab,bij->aij", R, X) + t[:, None, None]
    o2 = geometry(X2, s_frac=frac)
    np.testing.assert_allclose(o2["ring"], np.einsum("ab,bij->aij", R, o["ring"]) + t[:, None, None],
                               rtol=0, atol=1e-14)
    np.testing.assert_allclose(o2["colloc"], R @ o["colloc"] + t[:, None], rtol=0, atol=1e-14)
    np.testing.assert_allclose(o2["normal"], R @ o["normal"], rtol=0, atol=1e-14)
    np.testing.assert_allclose(o2["area"], o["area"], rtol=1e-13)


def test_normals_are_unit_cross_product_of_diagonals_on_warped_grid():
    """On a non-planar panel the normal is the unit vector of the diagonals' cross product
    (X[i+1,j+1] - X[i,j]) x (X[i,j+1] - X[i+1,j]): unit length, orthogonal to both diagonals,
    pointing to +z for a grid with i along +x and j along +y; the area is half that cross
    product's norm (exact for a planar quadrilateral)."""
    nc, ns = 3, 4
    X, frac = jittered_grid(nc, ns, seed=4)
    o = geometry(X, s_frac=frac)
    for i in range(nc):
        for j in range(ns):
            p = i * ns + j
            d1 = X[:, i + 1, j + 1] - X[:, i, j]
            d2 = X[:, i, j + 1] - X[:, i + 1, j]
            n = o["normal"][:, p]
            assert abs(np.linalg.norm(n) - 1.0) < 1e-14
            assert abs(np.dot(n, d1)) < 1e-14 * np.linalg.norm(d1)
            assert abs(np.dot(n, d2)) < 1e-14 * np.linalg.norm(d2)
            assert n[2] > 0.8
            assert abs(o["area"][p] - 0.5 * np.linalg.norm(np.cross(d1, d2))) < 1e-15
    # planar quadrilateral: half the diagonals' cross product is the exact area (shoelace)
    Xq = np.zeros((3, 2, 2))
    Xq[:2, 0, 0], Xq[:2, 1, 0], Xq[:2, 1, 1], Xq[:2, 0, 1] = [0, 0], [1.0, 0.1], [1.2, 0.9], [-0.1, 0.7]
    quad = np.array([Xq[:2, 0, 0], Xq[:2, 1, 0], Xq[:2, 1, 1], Xq[:2, 0, 1]])
    shoelace = 0.5 * abs(np.dot(quad[:, 0], np.roll(quad[:, 1], -1))
                         - np.dot(quad[:, 1], np.roll(quad[:, 0], -1)))
    oq = geometry(Xq)
    np.testing.assert_allclose(oq["area"][0], shoelace, rtol=1e-14)


def test_rigid_body_velocity_field_is_interpolated_exactly():
    """Vertex velocities Xd = V + omega x (X - x0) (a rigid-body motion, linear in X) give
    collocation velocities V + omega x (colloc - x0) and ring-vertex velocities
    V + omega x (ring - x0): the bilinear map is exact for linear fields because its weights
    sum to 1 (jittered non-planar grid, non-uniform spanwise fractions)."""
    nc, ns = 4, 6
    X, _ = jittered_grid(nc, ns, seed=21)
    s_frac = np.linspace(0.2, 0.7, ns)
    omega = np.array([1.5, -0.7, 2.2])
    V = np.array([-3.0, 0.4, 0.9])
    x0 = np.array([0.1, 0.3, -0.2])
    Xd = V[:, None, None] + np.cross(omega, X - x0[:, None, None], axis=0)
    o = geometry(X, Xd, s_frac)
    np.testing.assert_allclose(
        o["colloc_d"], V[:, None] + np.cross(omega, o["colloc"] - x0[:, None], axis=0),
        rtol=0, atol=1e-13)
    np.testing.assert_allclose(
        o["ring_d"], V[:, None, None] + np.cross(omega, o["ring"] - x0[:, None, None], axis=0),
        rtol=0, atol=1e-13)
    # ring vertices interpolate the grid at the quarter chord (and the trailing edge) as well
    np.testing.assert_allclose(o["ring"][:, :nc], 0.75 * X[:, :nc] + 0.25 * X[:, 1:], rtol=0,
                               atol=1e-15)
    np.testing.assert_allclose(o["ring"][:, nc], X[:, nc], rtol=0, atol=0)


@pytest.mark.parametrize("mirror", [False, True])
def test_camber_puts_rings_collocation_points_and_normals_on_the_moving_surface(mirror):
    """A time-varying two-plane camber on a swept, tapered outline, placed by a rigid motion
    (rotation R, translation p, angular velocity w, velocity v): every ring vertex and
    collocation point is the placed point of the camber surface z_c(x, y, t) in the planform
    frame, its velocity is the rigid velocity plus the deformation rate R z_t e_z, each normal
    is the placed surface normal (-z_x, -z_y, 1) and each area the flat one times the metric.
    mirror: the butterfly's wing frame, whose chord runs along -x (the kernel's flat normal is
    then -z_P, and the sampler's sign -1 says so)."""
    from taichi_flap.butterfly import preset as butterfly
    from taichi_flap.engine import camber
    from taichi_flap.engine.trajectory import Fourier

    pf = butterfly.planform()
    nc, ns = 4, 6
    X_P, frac = wing.mesh(pf, nc, ns)
    cam = camber.Camber("two_plane", {"front": Fourier(0.1, (0.2,), (), 0.1),
                                      "rear": Fourier(0.25, (), (-0.1,), 0.1),
                                      "fold_root": camber.constant(0.3),
                                      "fold_tip": camber.constant(0.55),
                                      "sharpness": camber.constant(4.0)})
    sign = -1.0 if mirror else 1.0
    Mr = np.diag([sign, 1.0, 1.0])
    s = camber.Sampler(cam, X_P, frac, sign=sign)
    t = 0.031
    cz_ring, cz_pan = s.sample(t)
    R = rotation([0.3, -0.5, 0.8], 0.7)
    p = np.array([0.01, -0.02, 0.03])
    w = np.array([4.0, -7.0, 2.0])
    v = np.array([0.5, 0.1, -0.3])
    place = lambda r_P: (R @ Mr @ r_P) + p[:, None]                  # noqa: E731
    X = place(X_P.reshape(3, -1)).reshape(X_P.shape)
    Xd = (np.cross(w, (X.reshape(3, -1) - p[:, None]).T).T + v[:, None]).reshape(X.shape)
    o = geometry(X, Xd, frac, cz_ring, cz_pan)
    par, rates = cam.values(t)
    e = 1e-30
    for pts, got, got_d in ((slice(0, s.n_ring), o["ring"].reshape(3, -1),
                             o["ring_d"].reshape(3, -1)),
                            (slice(s.n_ring, s.n_ring + s.n_pan), o["colloc"], o["colloc_d"])):
        x, y = s.x[pts], s.y[pts]
        z = np.real(s.height(x, y, par))
        zt = np.imag(s.height(x, y, {k: q + 1j * e * rates[k] for k, q in par.items()})) / e
        want = place(np.stack([x, y, z]))
        want_d = (np.cross(w, (want - p[:, None]).T).T + v[:, None]
                  + R @ Mr @ np.stack([0 * z, 0 * z, zt]))
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-15)
        np.testing.assert_allclose(got_d, want_d, rtol=0, atol=1e-13)
    col = slice(s.n_ring, s.n_ring + s.n_pan)
    x, y = s.x[col], s.y[col]
    zx = np.imag(s.height(x + 1j * e, y, par)) / e
    zy = np.imag(s.height(x, y + 1j * e, par)) / e
    up = np.stack([-zx, -zy, np.ones_like(zx)]) / np.sqrt(1 + zx ** 2 + zy ** 2)
    want_n = sign * (R @ Mr @ up)        # the kernel's normal: +z_P, or -z_P when mirrored
    np.testing.assert_allclose(o["normal"], want_n, rtol=0, atol=1e-14)
    flat = geometry(X, Xd, frac)
    np.testing.assert_allclose(o["area"], flat["area"] * np.sqrt(1 + zx ** 2 + zy ** 2),
                               rtol=1e-14)
    # the centre (where the unsteady load acts) is lifted onto the surface too
    cen = slice(s.n_ring + s.n_pan, None)
    z_c = np.real(s.height(s.x[cen], s.y[cen], par))
    centre = 0.25 * (X[:, :-1, :-1] + X[:, 1:, :-1] + X[:, :-1, 1:] + X[:, 1:, 1:])
    np.testing.assert_allclose(centre.reshape(3, -1) + o["lift"],
                               place(np.stack([s.x[cen], s.y[cen], z_c])), rtol=0, atol=1e-15)
