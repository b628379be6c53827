"""Checks of the Barnes-Hut treecode (kernels/treecode.py) against the direct Biot-Savart sum
(kernels/biot_savart.py) on a rolled-up vortex sheet, with and without the images in y = 0,
its limit theta -> 0, the order of its far-field expansion against a closed form, and the
reuse of its scratch."""
import numpy as np
import pytest

from taichi_flap.core import runtime

runtime.ensure()

import taichi as ti  # noqa: E402

from taichi_flap.kernels import biot_savart as bs  # noqa: E402
from taichi_flap.kernels import treecode as tc  # noqa: E402

from sheets import rolled_up_sheet  # noqa: E402

# the direct kernel's chunk-sum scratch (its shape has changed over time)
SCRATCH = np.zeros(bs.SCRATCH_SHAPE)


def direct(pts, pt_c2, seg, symmetric):
    sa, sb, sg, sc = seg
    out = np.zeros_like(pts)
    bs.velocity_at_points(pts, pt_c2, pts.shape[1], sa, sb, sg, sc, sg.size, symmetric, out,
                          SCRATCH)
    return out


def rel_err(v, ref):
    """max |v - ref| / max |ref| over the components of (3, n) arrays."""
    return float(np.abs(v - ref).max() / np.abs(ref).max())


@pytest.fixture(scope="module")
def sheet():
    """~1e4 segments; targets: every third vertex (own cores) and 600 points without cores
    in the sheet's box (some close to it)."""
    seg, verts, vc2 = rolled_up_sheet(100, 50)
    pts = np.ascontiguousarray(verts[:, ::3])
    pc2 = np.ascontiguousarray(vc2[::3])
    rng = np.random.default_rng(0)
    lo, hi = verts.min(axis=1), verts.max(axis=1)
    off = np.ascontiguousarray(lo[:, None] + (hi - lo)[:, None] * rng.uniform(size=(3, 600)))
    ref = {sym: (direct(pts, pc2, seg, sym), direct(off, np.zeros(600), seg, sym))
           for sym in (0, 1)}
    return seg, pts, pc2, off, ref


@pytest.fixture(scope="module")
def tree():
    return tc.SegmentTree()


def tree_velocity(tree, pts, pt_c2, seg, symmetric, theta):
    sa, sb, sg, sc = seg
    out = np.zeros_like(pts)
    tree.velocity(pts, pt_c2, pts.shape[1], sa, sb, sg, sc, sg.size, symmetric, out, theta)
    return out


@pytest.mark.parametrize("symmetric", [0, 1])
def test_matches_the_direct_sum_on_a_rolled_up_sheet(sheet, tree, symmetric):
    """At the default theta the treecode agrees with the direct sum to 1e-4 of the largest
    velocity, on the sheet's own vertices (with their cores) and off it (without), while
    summing directly only a fraction of the segments; the error falls as theta does."""
    seg, pts, pc2, off, ref = sheet
    v_on, v_off = ref[symmetric]
    n_seg = seg[2].size
    errs = []
    for theta in (0.6, 0.45, tc.THETA):  # the default last
        e_on = rel_err(tree_velocity(tree, pts, pc2, seg, symmetric, theta), v_on)
        e_off = rel_err(tree_velocity(tree, off, np.zeros(off.shape[1]), seg, symmetric,
                                      theta), v_off)
        errs.append(max(e_on, e_off))
    assert errs[-1] <= 1e-4, errs
    assert errs[0] > errs[1] > errs[2], errs
    # the tree did skip most of the direct work (off-sheet targets, last call)
    counts = tree.counts
    assert counts.shape == (off.shape[1], 2)
    assert counts[:, 0].mean() < 0.5 * (1 + symmetric) * n_seg
    assert counts[:, 1].min() > 0


@pytest.mark.parametrize("symmetric", [0, 1])
def test_theta_zero_is_the_direct_sum(sheet, tree, symmetric):
    """theta = 0 accepts no cluster: every segment (and image) is summed directly, and the
    result equals velocity_at_points to round-off."""
    seg, pts, pc2, off, ref = sheet
    v = tree_velocity(tree, pts, pc2, seg, symmetric, 0.0)
    assert rel_err(v, ref[symmetric][0]) < 1e-12
    assert np.all(tree.counts[:, 1] == 0)
    assert np.all(tree.counts[:, 0] == (1 + symmetric) * seg[2].size)


def polygon_ring(corners, g, n_per_side):
    """A closed polygonal ring through corners (k, 3), each side in n_per_side segments."""
    c = np.vstack([corners, corners[:1]])
    t = np.arange(n_per_side) / n_per_side
    pts = np.vstack([c[k] + t[:, None] * (c[k + 1] - c[k]) for k in range(len(corners))])
    a = np.ascontiguousarray(pts.T)
    b = np.ascontiguousarray(np.roll(pts, -1, axis=0).T)
    return a, b, np.full(a.shape[1], g), np.full(a.shape[1], 1e-20)


def test_far_field_of_a_small_ring_is_its_dipole_and_converges_at_the_expected_order():
    """One cluster (a small closed ring, one leaf, accepted whole) seen from far.
    (1) A square ring of side a: the expansion gives the point-dipole field of moment G a^2 z
    (the ring's own far field to O((a/r)^2), Saffman 1992 sec. 3.2) to 1e-3 at r = 50 a.
    (2) A triangular ring (no symmetry that would cancel a degree of moments) against the
    exact sum of its segments: the first term left out is of degree p + 1 in the moments,
    O(R^(p+1) / r^(p+3)), against the field of a dipole, O(R / r^3) (a closed ring has no
    moment of degree 0): the relative error falls at least as (R/r)^p, by 2^p / 1.6 or more
    each time r doubles, p = ORDER (measured: 50 to 70 at these distances, where the next
    degrees still count; a dropped moment of degree k < p would leave (R/r)^k, 2^k)."""
    g = 1.3
    centre = np.array([0.1, -0.2, 0.05])
    rng = np.random.default_rng(2)
    d = rng.normal(size=(3, 40))
    d /= np.linalg.norm(d, axis=0)
    tree = tc.SegmentTree(leaf=16)
    side = 0.02
    h = 0.5 * side
    square = polygon_ring(np.array([[-h, -h, 0.0], [h, -h, 0.0], [h, h, 0.0], [-h, h, 0.0]])
                          + centre, g, 3)
    pts = np.ascontiguousarray(centre[:, None] + 50.0 * side * d)
    v = tree_velocity(tree, pts, np.zeros(40), square, 0, 0.99)
    assert np.all(tree.counts[:, 1] == 1) and np.all(tree.counts[:, 0] == 0)
    m = g * side * side * np.array([0.0, 0.0, 1.0])
    r = pts - centre[:, None]
    rn = np.linalg.norm(r, axis=0)
    dip = (3.0 * (m @ r) * r / rn ** 2 - m[:, None]) / (4.0 * np.pi * rn ** 3)
    assert rel_err(v, dip) < 1e-3
    tri = polygon_ring(np.array([[0.0, 0.0, 0.0], [0.02, 0.004, 0.003], [0.006, 0.017, -0.002]])
                       + centre, g, 4)
    errs = []
    for k in (3.0, 6.0, 12.0):
        pts = np.ascontiguousarray(centre[:, None] + k * side * d)
        v = tree_velocity(tree, pts, np.zeros(40), tri, 0, 0.99)
        assert np.all(tree.counts[:, 1] == 1) and np.all(tree.counts[:, 0] == 0)
        errs.append(rel_err(v, direct(pts, np.zeros(40), tri, 0)))
    expected = 2.0 ** tc.ORDER
    for e0, e1 in zip(errs[:-1], errs[1:]):
        assert expected / 1.6 < e0 / e1 < 2.0 * expected * 1.6, errs


def test_cores_in_the_far_field():
    """A cluster of segments with different cores at a target with its own: the regularised
    expansion (mid core plus the first-order spread term) matches the direct sum far better
    than the same cluster with every core set to the mid value would (the spread's first-order
    term is in the expansion), at a distance of only a few cores: the error is at least five
    times smaller than the spread's own effect."""
    rng = np.random.default_rng(5)
    n = 16
    a = rng.uniform(-0.02, 0.02, (3, n))
    b = a + rng.uniform(-0.01, 0.01, (3, n))
    g = rng.normal(size=n)
    c2 = rng.uniform(0.5, 1.5, n) * 0.03 ** 2          # cores ~ 0.03, spread +-50 % in c2
    seg = (a, b, g, c2)
    d = rng.normal(size=(3, 30))
    d /= np.linalg.norm(d, axis=0)
    pts = np.ascontiguousarray(0.2 * d)
    pc2 = np.full(30, 0.02 ** 2)
    tree = tc.SegmentTree(leaf=16)
    v = tree_velocity(tree, pts, pc2, seg, 0, 0.99)
    tree.evaluate(pts, pc2, 30, 0, v, theta=0.99, core_factor=0.0)
    assert np.all(tree.counts[:, 1] == 1)
    ref = direct(pts, pc2, seg, 0)
    mid = np.full(n, 0.5 * (c2.min() + c2.max()))
    ref_mid = direct(pts, pc2, (a, b, g, mid), 0)
    spread = rel_err(ref_mid, ref)          # what ignoring the spread would cost
    assert spread > 1e-3
    assert rel_err(v, ref) < 0.2 * spread


def test_scratch_is_reused_and_grows_geometrically(sheet):
    """Calls of the same or smaller sizes keep the scratch (the same arrays); a larger call
    grows it by at least 1.5x; results stay right either way; Taichi ndarrays are accepted
    as inputs like NumPy arrays."""
    seg, pts, pc2, off, ref = sheet
    sa, sb, sg, sc = seg
    tree = tc.SegmentTree()
    n = 2000
    small = tuple(np.ascontiguousarray(x[..., :n]) for x in seg)
    out = np.zeros((3, 300))
    tree.velocity(pts, pc2, 300, *small, n, 1, out)
    arrays = (tree.seg, tree.node, tree.cmom, tree.pt_keys)
    cap = tree.seg.shape[1]
    out2 = np.zeros((3, 200))
    tree.velocity(pts, pc2, 200, *small, n - 500, 1, out2)
    assert all(x is y for x, y in zip(arrays, (tree.seg, tree.node, tree.cmom, tree.pt_keys)))
    ref_small = direct(np.ascontiguousarray(pts[:, :200]), np.ascontiguousarray(pc2[:200]),
                       tuple(np.ascontiguousarray(x[..., :n - 500]) for x in seg), 1)
    assert rel_err(out2[:, :200], ref_small) < 1e-3
    tree.velocity(pts, pc2, pts.shape[1], sa, sb, sg, sc, sg.size, 1, np.zeros_like(pts))
    assert tree.seg.shape[1] >= max(sg.size, int(1.5 * cap))
    # Taichi ndarrays in, NumPy out
    nd = []
    for x in (pts, pc2) + small:
        y = ti.ndarray(ti.f64, x.shape)
        y.from_numpy(x)
        nd.append(y)
    out3 = np.zeros((3, 300))
    tree.velocity(nd[0], nd[1], 300, *nd[2:], n, 1, out3)
    np.testing.assert_array_equal(out3, out)
