"""Checks of the lattice-to-segments kernel (kernels/lattice.py): the segment list with shared
edges merged (Katz & Plotkin 2001, sec. 12.3) must induce the same velocity as the lattice
evaluated ring by ring, each ring closed, and the segment count must match what is written."""
import numpy as np
import pytest

from taichi_flap.core import runtime

runtime.ensure()

from taichi_flap.kernels.biot_savart import SCRATCH_SHAPE, velocity_at_points  # noqa: E402

SCRATCH = np.zeros(SCRATCH_SHAPE)  # the kernel's chunk sums
from taichi_flap.kernels.lattice import build_segments, segment_count  # noqa: E402

NC, NS, N_ROWS, CAP = 3, 4, 3, 5


def random_lattice(seed):
    """A jittered, non-planar lattice: wing ring lines on a cambered, twisted grid, wake lines
    trailing aft of the trailing edge, random strengths. Unused wake capacity holds NaN so that
    reading it would poison the result."""
    rng = np.random.default_rng(seed)
    x = np.linspace(0.0, 1.0, NC + 1)
    y = np.linspace(0.0, 2.0, NS + 1)
    ring = np.zeros((3, NC + 1, NS + 1))
    ring[0] = x[:, None] + 0.1 * y[None, :]
    ring[1] = y[None, :]
    ring[2] = 0.1 * np.sin(np.pi * x)[:, None] + 0.05 * y[None, :] * x[:, None]
    ring += rng.uniform(-0.04, 0.04, size=ring.shape)
    wake_lines = np.full((3, CAP + 1, NS + 1), np.nan)
    for k in range(N_ROWS + 1):
        wake_lines[:, k, :] = ring[:, NC, :] + np.array([0.4 * (k + 1), 0.0, 0.05 * (k + 1)])[:, None]
    wake_lines[:, :N_ROWS + 1] += rng.uniform(-0.04, 0.04, size=(3, N_ROWS + 1, NS + 1))
    gamma = rng.uniform(-1.0, 1.0, size=NC * NS)
    wake_gamma = np.full((CAP, NS), np.nan)
    wake_gamma[:N_ROWS] = rng.uniform(-1.0, 1.0, size=(N_ROWS, NS))
    return ring, gamma, wake_lines, wake_gamma


def vertex(ring, wake_lines, L, j):
    """Vertex j of line L: wing ring line L <= nc, else wake line L - nc - 1 (wake line 0 is
    the end of the nascent row, the kernel's shed_line; lines 1.. are the material lines)."""
    return ring[:, L, j] if L <= NC else wake_lines[:, L - NC - 1, j]


def row_strength(gamma, wake_gamma, r, j):
    """Strength of ring (r, j): wing rows, the nascent row nc (trailing-edge strength, Kutta
    condition), frozen wake rows r = nc + 1 + k."""
    if r < NC:
        return gamma[r * NS + j]
    if r == NC:
        return gamma[(NC - 1) * NS + j]
    return wake_gamma[r - NC - 1, j]


def segment_velocity_np(p, a, b, g):
    """Singular straight-segment velocity (Katz & Plotkin 2001, eq. 10.115):
    v = G/(4 pi) (r1 x r2)/|r1 x r2|^2 r0.(r1/|r1| - r2/|r2|), r1 = p - a, r2 = p - b,
    r0 = b - a. p: (3, n)."""
    r0 = (b - a)[:, None]
    r1 = p - a[:, None]
    r2 = p - b[:, None]
    c = np.cross(r1, r2, axis=0)
    c2 = np.sum(c * c, axis=0)
    k = np.sum(r0 * (r1 / np.linalg.norm(r1, axis=0) - r2 / np.linalg.norm(r2, axis=0)), axis=0)
    return g / (4.0 * np.pi) * c * (k / c2)


def ring_by_ring_velocity(p, ring, gamma, wake_lines, wake_gamma, r0, r1):
    """Velocity at p of ring rows [r0, r1), each ring as its own four segments
    V(r,j) -> V(r,j+1) -> V(r+1,j+1) -> V(r+1,j) -> V(r,j) with its own strength."""
    v = np.zeros_like(p)
    for r in range(r0, r1):
        for j in range(NS):
            g = row_strength(gamma, wake_gamma, r, j)
            corners = [vertex(ring, wake_lines, r, j), vertex(ring, wake_lines, r, j + 1),
                       vertex(ring, wake_lines, r + 1, j + 1), vertex(ring, wake_lines, r + 1, j)]
            for m in range(4):
                v += segment_velocity_np(p, corners[m], corners[(m + 1) % 4], g)
    return v


def point_segment_distance(p, a, b):
    t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
    return np.linalg.norm(p - (a + t * (b - a)))


def field_points(ring, wake_lines, n, seed, min_dist=0.05):
    """Random points in the lattice's bounding box, at least min_dist from every filament."""
    rng = np.random.default_rng(seed)
    edges = []
    for L in range(NC + 2 + N_ROWS):
        for j in range(NS + 1):
            if j < NS:
                edges.append((vertex(ring, wake_lines, L, j), vertex(ring, wake_lines, L, j + 1)))
            if L < NC + 1 + N_ROWS:
                edges.append((vertex(ring, wake_lines, L, j), vertex(ring, wake_lines, L + 1, j)))
    lo = np.array([-0.5, -0.5, -0.5])
    hi = np.array([3.5, 2.5, 0.8])
    pts = []
    while len(pts) < n:
        p = rng.uniform(lo, hi)
        if min(point_segment_distance(p, a, b) for a, b in edges) > min_dist:
            pts.append(p)
    return np.array(pts).T.copy()


def line_cores(tiny=1e-20):
    """Cores squared of every vertex line (m^2): tiny (effectively singular), distinct per
    line so that the segments' rule can be checked."""
    return tiny * (1.0 + np.arange(NC + 2 + CAP + 1, dtype=float))


def build(ring, gamma, wake_lines, wake_gamma, r0, r1, extra=3, line_c2=None):
    """Run build_segments into NaN-filled arrays with `extra` spare slots; return them and the
    number of leading slots written."""
    n_max = segment_count(r1 - r0, NS) + extra
    seg_a = np.full((3, n_max), np.nan)
    seg_b = np.full((3, n_max), np.nan)
    seg_g = np.full(n_max, np.nan)
    seg_c2 = np.full(n_max, np.nan)
    # the kernel takes the end of the nascent row (line nc+1) apart from the material lines
    shed_line = np.ascontiguousarray(wake_lines[:, 0, :])
    material = np.ascontiguousarray(wake_lines[:, 1:, :])
    line_c2 = line_cores() if line_c2 is None else line_c2
    build_segments(ring, gamma, shed_line, material, wake_gamma, line_c2, r0, r1, seg_a, seg_b,
                   seg_g, seg_c2)
    written = (np.isfinite(seg_g) & np.all(np.isfinite(seg_a), axis=0)
               & np.all(np.isfinite(seg_b), axis=0) & np.isfinite(seg_c2))
    build.seg_c2 = seg_c2
    return seg_a, seg_b, seg_g, written


def kernel_velocity(pts, seg_a, seg_b, seg_g, n_seg):
    out = np.zeros_like(pts)
    velocity_at_points(pts, np.zeros(pts.shape[1]), pts.shape[1], seg_a, seg_b, seg_g,
                       build.seg_c2, n_seg, 0, out, SCRATCH)
    return out


@pytest.mark.parametrize("r0,r1", [(0, 7), (4, 7), (2, 4)])
def test_segment_cores_follow_their_lines(r0, r1):
    """A spanwise segment on vertex line L has that line's core; a chordwise segment of a
    wing row r < nc its leading line's (the wing's own core), one of the nascent row or the
    wake, from line r to line r+1, the mean of the two lines' cores squared
    (kernels/lattice.py)."""
    ring, gamma, wake_lines, wake_gamma = random_lattice(0)
    c2 = line_cores(1e-6)
    build(ring, gamma, wake_lines, wake_gamma, r0, r1, line_c2=c2)
    got = build.seg_c2
    nr = r1 - r0
    rows = np.arange(r0, r1)
    spanwise = np.repeat(c2[r0:r1 + 1], NS)
    chordwise = np.repeat(np.where(rows < NC, c2[rows], 0.5 * (c2[rows] + c2[rows + 1])), NS + 1)
    np.testing.assert_array_equal(got[:(nr + 1) * NS], spanwise)
    np.testing.assert_array_equal(got[(nr + 1) * NS:segment_count(nr, NS)], chordwise)


@pytest.mark.parametrize("which", ["whole", "wake"])
@pytest.mark.parametrize("seed", [0, 1])
def test_segment_list_induces_the_ring_by_ring_velocity(which, seed):
    """The merged segment list of rows [r0, r1) induces the same velocity as the rings summed
    one by one (each with its own strength, including the nascent row at the trailing-edge
    strength), to 1e-10 relative: whole lattice r0 = 0, r1 = nc+1+n_rows, and the wake alone
    r0 = nc+1 (superposition of closed rings, Katz & Plotkin 2001 sec. 12.3)."""
    ring, gamma, wake_lines, wake_gamma = random_lattice(seed)
    r0 = 0 if which == "whole" else NC + 1
    r1 = NC + 1 + N_ROWS
    n = segment_count(r1 - r0, NS)
    seg_a, seg_b, seg_g, written = build(ring, gamma, wake_lines, wake_gamma, r0, r1)
    assert np.all(written[:n])
    pts = field_points(ring, wake_lines, 30, seed + 100)
    v = kernel_velocity(pts, seg_a, seg_b, seg_g, n)
    ref = ring_by_ring_velocity(pts, ring, gamma, wake_lines, wake_gamma, r0, r1)
    scale = np.linalg.norm(ref, axis=0)
    assert np.all(np.linalg.norm(v - ref, axis=0) <= 1e-10 * scale)


def test_wing_plus_wake_superpose_to_the_whole():
    """Rows [0, nc+1) (wing and nascent row) plus rows [nc+1, r1) (frozen wake) induce the
    velocity of the whole lattice [0, r1) (linearity of Biot-Savart in the strengths), to
    1e-12 relative."""
    ring, gamma, wake_lines, wake_gamma = random_lattice(5)
    r1 = NC + 1 + N_ROWS
    pts = field_points(ring, wake_lines, 20, 7)
    parts = []
    for a, b in ((0, NC + 1), (NC + 1, r1), (0, r1)):
        seg_a, seg_b, seg_g, _ = build(ring, gamma, wake_lines, wake_gamma, a, b)
        parts.append(kernel_velocity(pts, seg_a, seg_b, seg_g, segment_count(b - a, NS)))
    scale = np.linalg.norm(parts[2], axis=0)
    assert np.all(np.linalg.norm(parts[0] + parts[1] - parts[2], axis=0) <= 1e-12 * scale)


@pytest.mark.parametrize("rows", [(0, NC + 1 + N_ROWS), (NC + 1, NC + 1 + N_ROWS), (0, NC),
                                  (1, NC + 2)])
def test_every_ring_is_closed(rows):
    """Each strip's spanwise segment strengths sum to zero over the sub-lattice, and each row's
    chordwise strengths sum to zero (telescoping differences of closed rings with G = 0 outside
    [r0, r1)); every spanwise segment's strength is the difference of the rings it separates."""
    ring, gamma, wake_lines, wake_gamma = random_lattice(2)
    r0, r1 = rows
    nr = r1 - r0
    seg_a, seg_b, seg_g, _ = build(ring, gamma, wake_lines, wake_gamma, r0, r1)
    span = seg_g[:(nr + 1) * NS].reshape(nr + 1, NS)
    chord = seg_g[(nr + 1) * NS:segment_count(nr, NS)].reshape(nr, NS + 1)
    assert np.all(np.abs(span.sum(axis=0)) < 1e-13)
    assert np.all(np.abs(chord.sum(axis=1)) < 1e-13)

    def G(r, j):
        return row_strength(gamma, wake_gamma, r, j) if (r0 <= r < r1 and 0 <= j < NS) else 0.0

    for m in range(nr + 1):
        for j in range(NS):
            L = r0 + m
            assert span[m, j] == pytest.approx(G(L, j) - G(L - 1, j), abs=1e-15)
            np.testing.assert_array_equal(seg_a[:, m * NS + j], vertex(ring, wake_lines, L, j))
            np.testing.assert_array_equal(seg_b[:, m * NS + j], vertex(ring, wake_lines, L, j + 1))
    for m in range(nr):
        for j in range(NS + 1):
            r = r0 + m
            assert chord[m, j] == pytest.approx(G(r, j - 1) - G(r, j), abs=1e-15)


@pytest.mark.parametrize("r0,r1", [(0, NC + 1 + N_ROWS), (NC + 1, NC + 1 + N_ROWS), (0, 1),
                                   (2, NC + 1)])
def test_segment_count_matches_segments_written(r0, r1):
    """segment_count(n_rows, ns) = (n_rows+1) ns + n_rows (ns+1) is exactly the number of
    leading slots build_segments fills; the slots after it are left untouched."""
    ring, gamma, wake_lines, wake_gamma = random_lattice(3)
    n = segment_count(r1 - r0, NS)
    assert n == (r1 - r0 + 1) * NS + (r1 - r0) * (NS + 1)
    seg_a, seg_b, seg_g, written = build(ring, gamma, wake_lines, wake_gamma, r0, r1, extra=4)
    assert np.all(written[:n])
    assert not np.any(written[n:])
    assert np.all(np.isnan(seg_g[n:])) and np.all(np.isnan(seg_a[:, n:]))
