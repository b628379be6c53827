"""The preset parantica_sita (taichi_flap/butterfly/preset.py) against its own definition: Table 1 of
Senda et al. and the shapes stated in butterfly/preset.py's docstring, with every mass, centre of
mass and inertia derived here from those shapes by closed forms, not read back from the code.

Sizes (Table 1): thorax 2 l_Bt = 15 mm long, 2 w_Bt = 8 mm wide; abdomen 2 l_Ba = 20 mm
long, w_Ba = 5 mm wide; one wing reaches y_tip = 49 mm from the body axis and has the area
S_W = 1.18e-3 m^2. The docstring's choices: the thorax a uniform ellipsoid 7.5 x 4 x 4 mm
centred on the thorax frame; the abdomen a uniform ellipsoid 10 x 2.5 x 2.5 mm hinged at its
front end at the thorax's rear end; the wing joint 1 mm ahead of, w_Bt = 4 mm beside and
3 mm above the thorax centre; the wing a uniform thin plate of the outline butterfly._Y,
_LE, _TE (mm, x aft), its span stretched to y_tip - 4 mm = 45 mm and its x scaled so that
its area is exactly S_W, in the wing frame x_W = -x (chord along -x_W, span along +y_W, root
leading edge at the origin).
"""
import numpy as np
import pytest

from taichi_flap.butterfly import preset as butterfly

MM = 1e-3
# Table 1
M_BT, L_BT, W_BT = 0.095e-3, 15.0 * MM, 8.0 * MM        # thorax: mass, 2 l_Bt, 2 w_Bt
M_BA, L_BA, W_BA = 0.105e-3, 20.0 * MM, 5.0 * MM        # abdomen: mass, 2 l_Ba, w_Ba
M_W, Y_TIP, S_W = 0.019e-3, 0.049, 1.18e-3               # one wing
N_PLATE = 200                   # butterfly.plate's default midpoint mesh (n x n cells)


def uniform_ellipsoid_inertia(m, a, b, c):
    """Inertia about the centre of a uniform solid ellipsoid of semi-axes a, b, c along x, y,
    z: I_xx = m (b^2 + c^2) / 5 and cyclically (the sphere's 2/5 m r^2 when a = b = c)."""
    return m / 5.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])


def polygon_moments(x, y):
    """Area integrals of a simple polygon (vertices in order, either sense) by Green's
    theorem, exact: A, int x, int y, int x^2, int y^2, int x y over the enclosed area."""
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cr = x * y1 - x1 * y
    A = cr.sum() / 2.0
    Sx = ((x + x1) * cr).sum() / 6.0
    Sy = ((y + y1) * cr).sum() / 6.0
    Sxx = ((x * x + x * x1 + x1 * x1) * cr).sum() / 12.0
    Syy = ((y * y + y * y1 + y1 * y1) * cr).sum() / 12.0
    Sxy = ((x * y1 + 2.0 * x * y + 2.0 * x1 * y1 + x1 * y) * cr).sum() / 24.0
    s = np.sign(A)                  # clockwise vertices give all of them negated
    return tuple(s * v for v in (A, Sx, Sy, Sxx, Syy, Sxy))


def wing_outline_polygon():
    """The wing's outline as a polygon in the wing frame (m): the leading edge from the root
    to the tip, then the trailing edge back to the root; span stretched to 45 mm, x scaled to
    the area S_W, x_W = -x."""
    span = Y_TIP - W_BT / 2.0                                # the joint is w_Bt off the axis
    y = np.asarray(butterfly._Y, float) / butterfly._Y[-1] * span
    le = np.asarray(butterfly._LE, float) * MM
    te = np.asarray(butterfly._TE, float) * MM
    ys = np.r_[y, y[::-1]]
    xs = np.r_[le, te[::-1]]                                 # planform x (aft), unscaled
    k = S_W / polygon_moments(xs, ys)[0]                     # x scale giving area S_W
    return -k * xs, ys


def wing_plate_exact():
    """Centre of mass (3,) and inertia about it (3, 3) of a uniform plate of mass m_W on the
    outline, in the wing frame, from the polygon's exact moments."""
    x, y = wing_outline_polygon()
    A, Sx, Sy, Sxx, Syy, Sxy = polygon_moments(x, y)
    xc, yc = Sx / A, Sy / A
    rho = M_W / A
    Ixx = rho * (Syy - A * yc * yc)                          # int (y - yc)^2 dm (z = 0)
    Iyy = rho * (Sxx - A * xc * xc)
    Ixy = -rho * (Sxy - A * xc * yc)
    I = np.array([[Ixx, Ixy, 0.0], [Ixy, Iyy, 0.0], [0.0, 0.0, Ixx + Iyy]])
    return np.array([xc, yc, 0.0]), I


def test_polygon_moments_of_a_unit_square_and_a_triangle():
    """The Green's-theorem formulas themselves, on shapes with known moments."""
    A, Sx, Sy, Sxx, Syy, Sxy = polygon_moments(np.array([0, 1, 1, 0.0]), np.array([0, 0, 1, 1.0]))
    assert (A, Sx, Sy, Sxx, Syy, Sxy) == pytest.approx((1, 0.5, 0.5, 1 / 3, 1 / 3, 0.25))
    # right triangle (0,0), (0,2), (3,0), clockwise: A = 3, centroid (1, 2/3),
    # int x^2 = b^3 h / 12 = 27 * 2 / 12, int y^2 = 3 * 8 / 12, int xy = b^2 h^2 / 24
    A, Sx, Sy, Sxx, Syy, Sxy = polygon_moments(np.array([0, 0, 3.0]), np.array([0, 2, 0.0]))
    assert (A, Sx / A, Sy / A, Sxx, Syy, Sxy) == pytest.approx((3, 1, 2 / 3, 4.5, 2, 1.5))


def test_masses_are_table_1():
    m = butterfly.parantica_sita()
    assert m.thorax.mass == M_BT
    assert m.abdomen.mass == M_BA
    assert m.wing.mass == M_W


def test_joint_positions_are_the_stated_choices():
    """Abdomen hinge at the thorax's rear end (-l_Bt, 0, 0); wing joint 1 mm ahead, w_Bt
    beside, 3 mm above the thorax centre; the wing's root-to-tip length reaches y_tip."""
    m = butterfly.parantica_sita()
    np.testing.assert_allclose(m.hinge_A, [-L_BT / 2, 0.0, 0.0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(m.joint_W, [1.0 * MM, W_BT / 2, 3.0 * MM], rtol=0, atol=1e-15)


def test_thorax_is_a_uniform_ellipsoid_centred_on_its_frame():
    m = butterfly.parantica_sita()
    np.testing.assert_array_equal(m.thorax.com, np.zeros(3))
    I = uniform_ellipsoid_inertia(M_BT, L_BT / 2, W_BT / 2, W_BT / 2)
    np.testing.assert_allclose(m.thorax.inertia, I, rtol=1e-12, atol=1e-12 * I.max())


def test_abdomen_is_a_uniform_ellipsoid_hinged_at_its_front_end():
    """Its centre is one semi-axis l_Ba = 10 mm aft of the hinge (the abdomen frame's
    origin); inertia about that centre."""
    m = butterfly.parantica_sita()
    np.testing.assert_allclose(m.abdomen.com, [-L_BA / 2, 0.0, 0.0], rtol=0, atol=1e-15)
    I = uniform_ellipsoid_inertia(M_BA, L_BA / 2, W_BA / 2, W_BA / 2)
    np.testing.assert_allclose(m.abdomen.inertia, I, rtol=1e-12, atol=1e-12 * I.max())


def test_wing_is_a_uniform_plate_of_the_outline():
    """Centre of mass and inertia of the wing link against the outline polygon's exact
    moments. butterfly.plate integrates by the midpoint rule on a 200 x 200 mesh, an error
    ~ C/n^2 with C of order one (the next test measures it falling 4x per halving): allowed
    4/n^2 = 1e-4 of the largest inertia, and 1/n^2 of the span for the centre of mass (1.1
    um; measured 2e-5 of the inertia and 5e-8 m). The plate is flat: no xz, yz products."""
    m = butterfly.parantica_sita()
    com, I = wing_plate_exact()
    assert -30 * MM < com[0] < 0.0 and 0.0 < com[1] < 45 * MM     # aft of the LE, on the span
    span = Y_TIP - W_BT / 2
    np.testing.assert_allclose(m.wing.com, com, rtol=0, atol=span / N_PLATE ** 2)
    np.testing.assert_allclose(m.wing.inertia, I, rtol=0,
                               atol=4.0 / N_PLATE ** 2 * np.abs(I).max())
    assert m.wing.inertia[0, 2] == 0.0 and m.wing.inertia[1, 2] == 0.0


def test_wing_plate_quadrature_converges_to_the_polygon_at_second_order():
    """The tolerance above rests on butterfly.plate's midpoint rule converging to the exact
    plate at second order: halving the cell (n = 100 -> 200) divides the error about by 4."""
    com, I = wing_plate_exact()
    errs = []
    for n in (100, 200):
        L = butterfly.plate(butterfly.planform(), M_W, n)
        errs.append((np.abs(L.com - com).max(), np.abs(L.inertia - I).max()))
    (c1, i1), (c2, i2) = errs
    assert 3.0 < c1 / c2 < 5.5 and 3.0 < i1 / i2 < 5.5, errs
