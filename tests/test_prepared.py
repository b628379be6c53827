"""Bound launches (kernels/prepared.py): the same bits as the plain kernel call, launch after
launch, with inputs rewritten in place and scalars changed between launches; and the
mistakes a caller can make with them named."""
import numpy as np
import pytest
import taichi as ti

from taichi_flap.core import runtime
from taichi_flap.engine import wing
from taichi_flap.engine.config import AeroConfig
from taichi_flap.engine.lattice import VortexLattice
from taichi_flap.kernels import biot_savart, fused, lattice, prepared

runtime.ensure()


def _taichi_zeros(shape):
    a = ti.ndarray(dtype=ti.f64, shape=shape)
    a.fill(0.0)
    return a


class Lattice:
    """The arrays of fused.lattice_velocity for a random wing of nc x ns rings and a wake
    of up to `rows` rows (the wake in NumPy, the segment table and scratch in Taichi
    ndarrays, as the solver holds them), at n random targets."""

    def __init__(self, rng, nc=3, ns=4, rows=6, n=50):
        self.rng, self.nc, self.ns, self.rows = rng, nc, ns, rows
        grid = (3, nc + 1, ns + 1)
        self.ring, self.gamma = np.zeros(grid), np.zeros(nc * ns)
        self.shed_line = np.zeros((3, ns + 1))
        self.wake_lines, self.wake_gamma = np.zeros((3, rows, ns + 1)), np.zeros((rows, ns))
        self.line_c2 = np.zeros(nc + 2 + rows)
        self.pts, self.pt_c2 = np.zeros((3, n)), np.zeros(n)
        nseg = lattice.segment_count(nc + 1 + rows, ns)
        self.seg = [_taichi_zeros((3, nseg)), _taichi_zeros((3, nseg)), _taichi_zeros((nseg,)),
                    _taichi_zeros((nseg,))]
        self.partial = _taichi_zeros(biot_savart.SCRATCH_SHAPE)

    def draw(self):
        """New values in every input, written in place."""
        r = self.rng
        for a in (self.ring, self.shed_line, self.wake_lines, self.pts):
            a[...] = r.standard_normal(a.shape)
        for a in (self.gamma, self.wake_gamma):
            a[...] = r.standard_normal(a.shape)
        self.line_c2[...] = r.uniform(1e-4, 1e-2, self.line_c2.shape)
        self.pt_c2[...] = r.uniform(0.0, 1e-3, self.pt_c2.shape)

    def args(self, r1, n_pts, out):
        return (self.ring, self.gamma, self.shed_line, self.wake_lines, self.wake_gamma,
                self.line_c2, 0, r1, self.pts, self.pt_c2, n_pts, 1, *self.seg, out,
                self.partial)


def test_a_bound_launch_gives_the_plain_calls_bits_launch_after_launch():
    """Eight launches of the roll-up's kernel with every input redrawn in place and the rows
    and targets changed: each equals the plain call on the same values bit for bit. The
    segment table and the chunk scratch are Taichi ndarrays, which Taichi's CPU launcher
    rewrites inside a launch context (its docstring): a context reused without binding them
    again writes through a stale pointer from the second launch on."""
    lat = Lattice(np.random.default_rng(5))
    out_bound = np.zeros((3, 50))
    launch = prepared.Prepared(fused.lattice_velocity, *lat.args(lat.nc + 1, 50, out_bound))
    if runtime.backend() == "cpu":
        assert launch.fast
    for k in range(8):
        lat.draw()
        r1, n_pts = lat.nc + 1 + k % (lat.rows + 1), 50 - 3 * k
        launch(r1=r1, n_pts=n_pts)
        plain = np.zeros((3, 50))
        fused.lattice_velocity(*lat.args(r1, n_pts, plain))
        assert np.abs(plain[:, :n_pts]).max() > 0.0
        np.testing.assert_array_equal(out_bound[:, :n_pts], plain[:, :n_pts])


def test_scalars_stay_until_changed_and_the_plain_path_gives_the_same_bits():
    """A scalar set by one launch holds for the next; the fallback (the plain call with the
    bound arguments, as on a GPU or another Taichi) gives the fast path's bits."""
    lat = Lattice(np.random.default_rng(6))
    lat.draw()
    outs = [np.zeros((3, 50)), np.zeros((3, 50))]
    fast = prepared.Prepared(fused.lattice_velocity, *lat.args(lat.nc + 1, 50, outs[0]))
    slow = prepared.Prepared(fused.lattice_velocity, *lat.args(lat.nc + 1, 50, outs[1]))
    slow._ctx = None                       # the fallback
    assert not slow.fast
    for p in (fast, slow):
        p(r1=lat.nc + 1 + lat.rows, n_pts=20)
    first = [o.copy() for o in outs]
    for o in outs:
        o.fill(0.0)
    for p in (fast, slow):
        p()                                 # the same rows and targets as before
    np.testing.assert_array_equal(outs[0], first[0])
    np.testing.assert_array_equal(outs[0], outs[1])
    assert np.all(outs[0][:, 20:] == 0.0) and np.abs(outs[0][:, :20]).min() > 0.0


def test_mistakes_are_named():
    lat = Lattice(np.random.default_rng(7))
    out = np.zeros((3, 50))
    args = list(lat.args(lat.nc + 1, 50, out))
    with pytest.raises(TypeError, match="takes 18 arguments, got 17"):
        prepared.Prepared(fused.lattice_velocity, *args[:-1])
    strided = np.zeros((3, 100))[:, ::2]
    with pytest.raises(ValueError, match="pts is not C-contiguous"):
        prepared.Prepared(fused.lattice_velocity, *args[:8], strided, *args[9:])
    launch = prepared.Prepared(fused.lattice_velocity, *args)
    with pytest.raises(TypeError, match="out is an array argument"):
        launch(out=np.zeros((3, 50)))
    with pytest.raises(TypeError, match="n_pts takes an integer, got 2.5"):
        launch(n_pts=2.5)
    with pytest.raises(TypeError, match="lattice_velocity has no argument n_points"):
        launch(n_points=3)
    launch(n_pts=np.int64(3))               # NumPy's scalars are Python's
    launch(n_pts=np.int64(4))
    assert launch.args[10] == 4 and type(launch.args[10]) is int


def _rect_lattice():
    cfg = AeroConfig(nc=3, ns=4, rho=1.2, v_inf=(1.0, 0.0, 0.0), dt=0.05,
                          core_radius=0.02, wake_rows=12, symmetric=True, shed_every=1)
    X, _ = wing.mesh(wing.rectangle(4.0, 1.0), 3, 4)
    X[1] = np.abs(X[1]) + 0.05
    return VortexLattice(cfg), X


def _camber(vl, height):
    """A steady parabolic camber of the given height (m) at mid-chord of the 1 m chord, as
    the kernel takes it (kernels/geometry.py): heights at the ring vertices (the panels'
    quarter chords, then the trailing edge), at the collocation points (three quarters)
    with the chordwise slope there, and at the panels' centres; no rates, no spanwise
    slope."""
    nc, ns = vl.nc, vl.ns
    bump = lambda xi: 4.0 * height * xi * (1.0 - xi)
    xi_ring = np.minimum((np.arange(nc + 1) + 0.25) / nc, 1.0)[:, None] * np.ones(ns + 1)
    xi_col = np.repeat((np.arange(nc) + 0.75) / nc, ns)
    cz_ring = np.zeros((2, nc + 1, ns + 1))
    cz_pan = np.zeros((5, nc * ns))
    cz_ring[0] = bump(xi_ring)
    cz_pan[0] = bump(xi_col)
    cz_pan[2] = 4.0 * height * (1.0 - 2.0 * xi_col)
    cz_pan[4] = bump(np.repeat((np.arange(nc) + 0.5) / nc, ns))
    return cz_ring, cz_pan


def test_an_evaluations_results_are_its_own():
    """The one-launch evaluation reuses its bound output arrays, so what it returns must be
    copies: a first result is unchanged by a second evaluation of another geometry, and a
    flat evaluation after a cambered one is that of a lattice that never saw the camber."""
    vl, X = _rect_lattice()
    assert vl.one_launch
    Xd = np.zeros_like(X)
    Xd[2] = -0.3
    first = vl.evaluate(X, Xd)
    kept = {k: np.array(getattr(first, k))
            for k in ("gamma", "force_panel", "moment_panel", "ring", "shed_line")}
    X2 = X.copy()
    X2[2] += 0.1 * X[0]
    vl.evaluate(X2, Xd, _camber(vl, 0.05))
    for k, v in kept.items():
        np.testing.assert_array_equal(getattr(first, k), v)
    flat_after = vl.evaluate(X, Xd)
    fresh, _ = _rect_lattice()
    flat_fresh = fresh.evaluate(X, Xd)
    np.testing.assert_array_equal(flat_after.gamma, flat_fresh.gamma)
    np.testing.assert_array_equal(flat_after.force, flat_fresh.force)
    assert not np.array_equal(flat_after.gamma, vl.evaluate(X, Xd, _camber(vl, 0.05)).gamma)


def test_the_bound_evaluation_is_the_plain_calls_bits():
    """Over a moving wing's first steps (its wake growing, rolled up every step), each
    evaluation through the bound launch gives the plain call of fused.evaluate_small on the
    same arguments bit for bit: circulation, panel loads, ring vertices, shed line."""
    vl, X = _rect_lattice()
    small = None
    for n in range(6):
        Xn = X.copy()
        Xn[2] += 0.02 * n * X[0]            # pitching up about the leading edge
        Xd = np.zeros_like(X)
        Xd[2] = 0.4 * X[0]
        res = vl.evaluate(Xn, Xd)
        small = vl._small
        outs = {"gamma": small.gamma, "force": small.force, "moment": small.moment,
                "ring": small.ring, "shed_line": small.shed_line}
        fresh = {k: np.zeros_like(v) for k, v in outs.items()}
        swap = {id(v): fresh[k] for k, v in outs.items()}
        fused.evaluate_small(*(swap.get(id(a), a) for a in small.launch.args))
        for got, k in ((res.gamma, "gamma"), (res.force_panel, "force"),
                       (res.moment_panel, "moment"), (res.ring, "ring"),
                       (res.shed_line, "shed_line")):
            np.testing.assert_array_equal(got, fresh[k])
        vl.advance(res)
    assert small.launch.fast == (runtime.backend() == "cpu") and vl.n_rows == 6
