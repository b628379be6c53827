"""Barnes-Hut treecode for the Biot-Savart sum of straight vortex segments.

Owns: a tree over the segments of a lattice and the walk that sums their velocity at target
points in less than quadratic cost: the quantity of ``biot_savart.velocity_at_points`` (the
Rosenhead-Moore regularised segments [0, n_seg) at points with cores of their own, with the
images in y = 0 when symmetric != 0), to a tolerance set by the opening angle theta. The
kernels know nothing of scenes or files; the tree's scratch lives in a :class:`SegmentTree`.
Units SI: lengths m, circulations m^2/s, cores squared m^2, velocities m/s.

Size: one algorithm in one module: the build, the multipole tables and the walk are Taichi
functions compiled together against the same compile-time tables (``tables``, ``depth_for``),
and the derivation below (about a sixth of the lines) is what a reader needs beside them.

Tree
----
A balanced binary tree over the segments sorted by the Morton code of their midpoints (21
bits a coordinate in the cube that bounds them): node h (1-based heap numbering, children 2h
and 2h+1) at level l holds the sorted segments [floor(k n / 2^l), floor((k+1) n / 2^l)),
k = h - 2^l, and the 2^D leaves (level D, the smallest D with n / 2^D <= LEAF) hold LEAF/2
to LEAF segments each. Why balanced binary rather than an octree: the layout is implicit (no
child or range arrays, no empty or lopsided cells, a fixed depth log2(n / LEAF)), it is
built with one sort and two loops, and the walk needs neither a stack nor stored skip
pointers: the node after h's subtree in depth-first order is h with its trailing 1 bits
shifted out, plus one (none when h is all ones). A Morton range is not always a compact
cluster (the Z curve jumps); such a node simply has a larger radius and is opened more
often: the cost rises a little, the accuracy is untouched.

Each node stores the centre c of its segments' bounding box, a radius R that bounds every
endpoint's distance from c (a leaf's is exact; a parent's is the smaller of its bounding
box's half diagonal and max(|c_child - c| + R_child)), the mid value c2m and half spread
dc2 of its segments' cores squared, and its moments about c.

Expansion
---------
The Rosenhead-Moore kernel is exactly the curl of a regularised vector potential:
v(x) = curl A, A(x) = 1/(4 pi) sum_seg G int dl phi(x - y), phi(r) = (|r|^2 + d2)^(-1/2),
d2 = c2_seg + c2_pt (the gradient of phi is -r / (|r|^2 + d2)^(3/2)). The far field keeps
the core: each cluster is expanded with d2 = c2m + c2_pt (the target's own core exactly) and
a first-order term for its segments' spread eps = c2_seg - c2m. Taylor-expanding phi about
the cluster centre, r = x - c, y = c + s,

    v(x) = 1/(4 pi) [ sum_{|alpha| <= p} (-1)^|alpha| g^alpha(r) x M^alpha
                      + grad psi x E^0 - sum_n grad d_n psi x E^(e_n) ],
    M^alpha_i = sum_seg G (b - a)_i int_0^1 s(t)^alpha dt,     (line moments)
    E^alpha_i = sum_seg eps G (b - a)_i int_0^1 s(t)^alpha dt,  |alpha| <= 1,
    g^alpha_m = (alpha_m + 1) a_{alpha + e_m}(r),   a_beta = d^beta phi / beta!,
    psi = d phi / d(d2) = -(|r|^2 + d2)^(-3/2) / 2,

alpha a multi-index, s^alpha = s_x^a1 s_y^a2 s_z^a3. The moments are the segments' exact
line moments (Gauss-Legendre along each segment, exact for degree p), not point elements at
the midpoints. The a_beta come from the recurrence of the Plummer potential
|k| (|r|^2 + d2) a_k + (2|k| - 1) sum_i x_i a_{k - e_i} + (|k| - 1) sum_i a_{k - 2 e_i} = 0
(one square root, one division a cluster); the sum over alpha is folded at build time into
curl moments C^beta, so that the walk evaluates v = sum_beta a_beta C^beta. Parents get
their moments from their children's by the binomial shift (s + t)^alpha =
sum_{beta <= alpha} C(alpha, beta) s^beta t^(alpha - beta) (and E by eps_parent =
eps_child + c2m_child - c2m_parent). Order p = ORDER = 5 (moments of degree <= 5,
coefficients to degree 6: 56 moments, 83 curl moments a node): the truncation error of one
cluster is of relative order (R/d)^(p+1) against that cluster's own field ((R/d)^p for a
closed ring, whose degree-0 moment vanishes).

Why not the singular far field with a "distance >> core" condition: on a rolled-up sheet
with wake cores of a fraction of a panel that condition kept a fifth of all segments in
the near field (10^4 segments, cores 0.0025-0.012 m, factor 30: 2300 direct evaluations a
target against 670 here) and still left a core error near 1e-4; with the core in the
expansion only the cores' spread matters.

MAC (acceptance criterion)
--------------------------
A target x takes node h's expansion when

    R < theta |x - c|   and   |x - c|^2 > CORE_FACTOR^2 dc2,

so that every segment of the cluster is at least (1 - theta) |x - c| away and the spread
of the cores, kept to first order, leaves at most 3/8 (dc2 / rho^2)^2 plus
(dc2 / rho^2) (R / d)^2 of relative error (rho >= (1 - theta) d; below 1e-4 of the
cluster's field with CORE_FACTOR = 30, theta = 0.3). Otherwise a leaf is summed directly
with ``biot_savart.segment_velocity`` (the same cores as the direct sum, delta^2 = c2_seg +
c2_pt) and an inner node is opened. theta = 0 accepts nothing: the walk then sums every
segment directly and reproduces velocity_at_points to round-off (in another order).

Parallelism: the walk, a loop over the targets, and the leaves' moments are parallel loops;
the bounding boxes of the Morton keys and the inner nodes (n / LEAF of them, children before
parents, through one scratch row) run in one thread, cheap on a CPU, slow on a GPU, where
the inner nodes would want one parallel loop a level.

Images in y = 0: the image system's velocity at p is M w(Mp), M = diag(1, -1, 1), w the
segments' own velocity (biot_savart module docstring), so a symmetric target walks the same
tree twice, at p and at Mp.

Cost and error
--------------
Build: a Morton sort of the segments (NumPy argsort, a few ms at 1e5), the leaves' moments
O(n p^3) in parallel, the inner nodes' shift O((n / LEAF) p^6) in one thread (~10 ms at 1e5
segments all told). Walk: per target O(log n) clusters plus a near field of a few thousand
segments on a sheet at theta = 0.3, in one parallel loop over the targets, visited in their
own Morton order for locality: O(n_pts log n_seg) against O(n_pts n_seg) for the direct sum.
Measured on the rolled-up sheet (tools/bench_tree.py, symmetric, targets the ~n/2 vertices,
2 cores, 2026-12-16): max |v - v_direct| / max |v_direct| = 2e-5 to 4e-5 at theta = 0.3
for 2e3 to 1e5 segments; 4e-3 at theta = 0.5 and 5e-2 at 0.7 (the error grows about as
theta^(p+1) times a large constant: the sheet's clusters, cut out of a lattice, carry
degree-0 moments). The tree is 0.94 times as fast as the direct sum at 1e4 segments, 1.52
times at 2e4, 3.19 at 5e4 and 5.53 at 1e5 (docs/performance.md, "Large wakes"). The result is deterministic
(a fixed summation order at every target; inner nodes built in one thread).

Device: the scratch is NumPy (zero-copy on the CPU backend, the project's); on a GPU backend
every launch would copy it.
"""

import collections
import functools
import math

import numpy as np
import taichi as ti

from . import F64_1, F64_2
from .biot_savart import FOUR_PI_INV, segment_velocity

ORDER = 5           # default expansion order p (moments of degree <= p)
THETA = 0.3         # default opening angle: accept when R < theta * distance
CORE_FACTOR = 30.0  # accept only beyond CORE_FACTOR * sqrt(the cluster's spread of c2)
LEAF = 64           # at most this many segments a leaf (at least LEAF / 2)
MORTON_BITS = 21    # bits a coordinate of the Morton code (3 * 21 = 63 bits)
NODE_FIELDS = 12    # node row: cx cy cz R c2m minx miny minz maxx maxy maxz dc2

I64_1 = ti.types.ndarray(dtype=ti.i64, ndim=1)
I32_2 = ti.types.ndarray(dtype=ti.i32, ndim=2)


# ---------------------------------------------------------------------- static tables
def _multi_indices(p):
    """Multi-indices of degree 0..p, grouped by degree: [[(0,0,0)], [(1,0,0), ...], ...]."""
    return [[(i, j, k - i - j) for i in range(k, -1, -1) for j in range(k - i, -1, -1)]
            for k in range(p + 1)]


Tables = collections.namedtuple(
    "Tables", "n_mom n_coef mono coef curl_idx curl_coef m2m_idx m2m_coef gauss")


@functools.lru_cache(maxsize=None)
def tables(p):
    """Tables of the expansion of order p, in one numbering of the multi-indices of degree
    <= p + 1 (degree by degree, index 0 the zero index):

    n_mom: multi-indices of degree <= p: the moments M^alpha (3 n_mom a node);
    n_coef: multi-indices of degree <= p + 1: the Taylor coefficients a_beta of 1/r, and
        n_coef - 1 curl moments C^beta (|beta| >= 1, 3 components each) a node;
    mono: per degree 1..p, (index, parent index, axis): s^alpha = s^parent s_axis;
    coef: per degree 1..p+1, (index, c1, ((axis, index of beta - e_axis), ...), c2, (index
        of beta - 2 e_axis, ...)) of the recurrence for a_beta;
    curl_idx, curl_coef: rows (beta index - 1, m, index of beta - e_m) and (-1)^(|beta|-1)
        beta_m of the curl moments C^beta = (-1)^(|beta|-1) sum_m beta_m e_m x
        M^(beta - e_m), with which the expansion is v = 1/(4 pi) sum_beta a_beta(r) C^beta;
    m2m_idx, m2m_coef: rows (alpha, beta, gamma) and binomials C(alpha, beta),
        gamma = alpha - beta, of the shift M'^alpha = sum C(alpha, beta) t^gamma M^beta;
    gauss: (nq, 2) Gauss-Legendre nodes and weights on [-1/2, 1/2], exact for degree p.

    mono and coef are tuples for ti.static (the unrolled code); the rest are NumPy arrays
    that the build loops over at run time (cold code, kept out of the compiler's way).
    """
    deg = _multi_indices(p + 1)
    flat = [a for group in deg for a in group]
    idx = {a: n for n, a in enumerate(flat)}
    n_mom = sum(len(g) for g in deg[:p + 1])

    def sub(a, axis, by=1):
        b = list(a)
        b[axis] -= by
        return tuple(b)

    mono = []
    for group in deg[1:p + 1]:
        row = []
        for a in group:
            axis = next(i for i in range(3) if a[i] > 0)
            row.append((idx[a], idx[sub(a, axis)], axis))
        mono.append(tuple(row))
    coef = []
    curl = []
    for k, group in enumerate(deg[1:], start=1):
        row = []
        for b in group:
            t1 = tuple((i, idx[sub(b, i)]) for i in range(3) if b[i] >= 1)
            t2 = tuple(idx[sub(b, i, 2)] for i in range(3) if b[i] >= 2)
            row.append((idx[b], -(2.0 * k - 1.0) / k, t1, -(k - 1.0) / k, t2))
            for m in range(3):
                if b[m] >= 1:
                    curl.append((idx[b] - 1, m, idx[sub(b, m)], (-1.0) ** (k - 1) * b[m]))
        coef.append(tuple(row))
    rows = []
    coefs = []
    for a in flat[:n_mom]:
        for bx in range(a[0] + 1):
            for by in range(a[1] + 1):
                for bz in range(a[2] + 1):
                    g = (a[0] - bx, a[1] - by, a[2] - bz)
                    rows.append((idx[a], idx[(bx, by, bz)], idx[g]))
                    coefs.append(float(math.comb(a[0], bx) * math.comb(a[1], by)
                                       * math.comb(a[2], bz)))
    nq = p // 2 + 1
    u, w = np.polynomial.legendre.leggauss(nq)
    return Tables(n_mom=n_mom, n_coef=len(flat), mono=tuple(mono), coef=tuple(coef),
                  curl_idx=np.array([c[:3] for c in curl], dtype=np.int32),
                  curl_coef=np.array([c[3] for c in curl]),
                  m2m_idx=np.array(rows, dtype=np.int32), m2m_coef=np.array(coefs),
                  gauss=np.stack([0.5 * u, 0.5 * w], axis=1))


def _chunks(n, size=16):
    """range(n) in ranges of at most size, for nested static loops (Taichi warns about any
    one unrolled loop of more than 32 iterations)."""
    return [range(i, min(i + size, n)) for i in range(0, n, size)]


def depth_for(n_seg: int, leaf: int = LEAF) -> int:
    """Tree depth D: the smallest D >= 0 with ceil(n_seg / 2^D) <= leaf."""
    d = 0
    while (n_seg + (1 << d) - 1) >> d > leaf:
        d += 1
    return d


# ---------------------------------------------------------------------- Taichi functions
# The unrolled code keeps its values in Python lists (each entry becomes a Taichi local
# variable), which keeps the front end's work, paid at every process start even with
# Taichi's offline cache, to a few hundred statements. Global accumulations are written
# x[i] = x[i] + y: "x[i] += y" in a parallel loop compiles to an atomic add, many times
# slower, and no two tasks here share an entry.
@ti.func
def _monomials(sx, sy, sz, order: ti.template()):
    """List of s^alpha for the multi-indices of degree <= order (tables(order) numbering)."""
    T = ti.static(tables(order))
    s = [sx, sy, sz]
    m = [1.0] + [0.0] * (T.n_mom - 1)
    for row in ti.static(T.mono):
        for e in ti.static(row):
            m[e[0]] = m[e[1]] * s[e[2]]
    return m


@ti.func
def _far_velocity(rx, ry, rz, d2, cmom: ti.template(), h, order: ti.template()):
    """sum_beta a_beta(r) C^beta of node h at r = x - c (without the 1/(4 pi)), a_beta the
    Taylor coefficients of (|r|^2 + d2)^(-1/2): the truncated expansion of the module
    docstring with the core d2 (m^2)."""
    T = ti.static(tables(order))
    r = [rx, ry, rz]
    inv_r2 = 1.0 / (rx * rx + ry * ry + rz * rz + d2)
    a = [ti.sqrt(inv_r2)] + [0.0] * (T.n_coef - 1)
    v = [0.0, 0.0, 0.0]
    for row in ti.static(T.coef):
        for e in ti.static(row):
            s1 = [0.0]
            for t in ti.static(e[2]):
                s1[0] = s1[0] + r[t[0]] * a[t[1]]
            s2 = [0.0]
            for t in ti.static(e[4]):
                s2[0] = s2[0] + a[t]
            n = ti.static(e[0])
            a[n] = (e[1] * s1[0] + e[3] * s2[0]) * inv_r2
            for c in ti.static(range(3)):
                v[c] = v[c] + a[n] * cmom[h, 3 * (n - 1) + c]
    # the cores' spread: + grad psi x E^0 - sum_n grad d_n psi x E^(e_n), psi = d phi / d d2
    q = ti.static(3 * (T.n_coef - 1))
    b5 = 1.5 * a[0] * inv_r2 * inv_r2
    b7 = 5.0 * b5 * inv_r2
    ex = cmom[h, q]
    ey = cmom[h, q + 1]
    ez = cmom[h, q + 2]
    ux = rx * cmom[h, q + 6] + ry * cmom[h, q + 9] + rz * cmom[h, q + 12]
    uy = rx * cmom[h, q + 7] + ry * cmom[h, q + 10] + rz * cmom[h, q + 13]
    uz = rx * cmom[h, q + 8] + ry * cmom[h, q + 11] + rz * cmom[h, q + 14]
    vx = v[0] + b5 * (ry * ez - rz * ey - cmom[h, q + 3]) + b7 * (ry * uz - rz * uy)
    vy = v[1] + b5 * (rz * ex - rx * ez - cmom[h, q + 4]) + b7 * (rz * ux - rx * uz)
    vz = v[2] + b5 * (rx * ey - ry * ex - cmom[h, q + 5]) + b7 * (rx * uy - ry * ux)
    return vx, vy, vz


@ti.func
def _leaf_range(k, n_seg, depth):
    """Sorted segments [lo, hi) of leaf k of a tree of the given depth over n_seg."""
    lo = ti.cast((ti.cast(k, ti.i64) * n_seg) >> depth, ti.i32)
    hi = ti.cast((ti.cast(k + 1, ti.i64) * n_seg) >> depth, ti.i32)
    return lo, hi


@ti.func
def _walk(px, py, pz, pc2, seg: ti.template(), node: ti.template(), cmom: ti.template(),
          n_seg, depth, theta2, kc2, order: ti.template()):
    """Velocity (without 1/(4 pi)) at p, own core squared pc2, of every segment
    of the tree, and the numbers of direct segment evaluations and cluster expansions: a
    depth-first walk from the root with implicit skip pointers (module docstring)."""
    sx = 0.0
    sy = 0.0
    sz = 0.0
    n_dir = 0
    n_far = 0
    first_leaf = 1 << depth
    h = 1
    while h > 0:
        rx = px - node[h, 0]
        ry = py - node[h, 1]
        rz = pz - node[h, 2]
        d2 = rx * rx + ry * ry + rz * rz
        rad = node[h, 3]
        down = False
        if rad * rad < theta2 * d2 and d2 > kc2 * node[h, 11]:
            vx, vy, vz = _far_velocity(rx, ry, rz, node[h, 4] + pc2, cmom, h, order)
            sx += vx
            sy += vy
            sz += vz
            n_far += 1
        elif h >= first_leaf:
            lo, hi = _leaf_range(h - first_leaf, n_seg, depth)
            for j in range(lo, hi):
                vx, vy, vz = segment_velocity(px, py, pz, seg[0, j], seg[1, j], seg[2, j],
                                              seg[3, j], seg[4, j], seg[5, j], seg[6, j],
                                              seg[7, j] + pc2)
                sx += vx
                sy += vy
                sz += vz
            n_dir += hi - lo
        else:
            down = True
        if down:
            h = 2 * h
        else:
            while h & 1:
                h >>= 1
            if h > 0:
                h += 1
    return sx, sy, sz, n_dir, n_far


# ---------------------------------------------------------------------- kernels
@ti.func
def _morton(x, y, z, box: ti.template(), row):
    """63-bit Morton code of (x, y, z) in the cube box[row, 0:3] + [0, box[row, 3]]."""
    top = 2.0 ** MORTON_BITS - 1.0
    scale = top / box[row, 3]
    qx = ti.cast(ti.min(ti.max((x - box[row, 0]) * scale, 0.0), top), ti.i64)
    qy = ti.cast(ti.min(ti.max((y - box[row, 1]) * scale, 0.0), top), ti.i64)
    qz = ti.cast(ti.min(ti.max((z - box[row, 2]) * scale, 0.0), top), ti.i64)
    key = ti.cast(0, ti.i64)
    for b in range(MORTON_BITS):
        key |= (((qx >> b) & 1) << (3 * b)) | (((qy >> b) & 1) << (3 * b + 1)) \
            | (((qz >> b) & 1) << (3 * b + 2))
    return key


@ti.kernel
def _morton_keys(a: F64_2, b: F64_2, n: ti.i32, box: F64_2, row: ti.i32, keys: I64_1):
    """keys[j] = Morton code of the midpoint of a[:, j] -> b[:, j], j < n (a segment's; a
    point's own with b = a: 0.5 (p + p) = p exactly), in the cube bounding those midpoints,
    written to box[row, :] (row 0: the segments, 1: the targets)."""
    ti.loop_config(serialize=True)
    for _ in range(1):
        lo = ti.Vector([1e300, 1e300, 1e300])
        hi = -lo
        for j in range(n):
            for k in ti.static(range(3)):
                m = 0.5 * (a[k, j] + b[k, j])
                lo[k] = ti.min(lo[k], m)
                hi[k] = ti.max(hi[k], m)
        ext = ti.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-300)
        for k in ti.static(range(3)):
            box[row, k] = lo[k]
        box[row, 3] = ext
    for j in range(n):
        keys[j] = _morton(0.5 * (a[0, j] + b[0, j]), 0.5 * (a[1, j] + b[1, j]),
                          0.5 * (a[2, j] + b[2, j]), box, row)


@ti.kernel
def _build(seg_a: F64_2, seg_b: F64_2, seg_g: F64_1, seg_c2: F64_1, n_seg: ti.i32,
           depth: ti.i32, perm: I64_1, seg: F64_2, node: F64_2, mom: F64_2, cmom: F64_2,
           m2m_idx: I32_2, m2m_coef: F64_1, curl_idx: I32_2, curl_coef: F64_1, gauss: F64_2,
           tmono: F64_1, order: ti.template()):
    """The tree of segments [0, n_seg) in the order perm (their Morton order): seg[:, q] =
    (a, b, g, c2) of segment perm[q]; node[h, :], the moments mom[h, :] and the curl moments
    cmom[h, :] of every node h in [1, 2^(depth+1)) (module docstring), with the tables of
    tables(order); tmono: scratch of n_mom entries."""
    T = ti.static(tables(order))
    for q in range(n_seg):
        j = perm[q]
        for k in ti.static(range(3)):
            seg[k, q] = seg_a[k, j]
            seg[3 + k, q] = seg_b[k, j]
        seg[6, q] = seg_g[j]
        seg[7, q] = seg_c2[j]
    n_leaf = 1 << depth
    n_gauss = gauss.shape[0]
    # leaves: exact line moments, one leaf a task
    for k in range(n_leaf):
        h = n_leaf + k
        lo, hi = _leaf_range(k, n_seg, depth)
        bmin = ti.Vector([1e300, 1e300, 1e300])
        bmax = -bmin
        c2min = 1e300
        c2max = 0.0
        for j in range(lo, hi):
            for c in ti.static(range(3)):
                bmin[c] = ti.min(bmin[c], seg[c, j], seg[3 + c, j])
                bmax[c] = ti.max(bmax[c], seg[c, j], seg[3 + c, j])
            c2min = ti.min(c2min, seg[7, j])
            c2max = ti.max(c2max, seg[7, j])
        cen = 0.5 * (bmin + bmax)
        c2mid = 0.5 * (c2min + c2max)
        for q in range(mom.shape[1]):
            mom[h, q] = 0.0
        r2 = 0.0
        for jq in range(lo * n_gauss, hi * n_gauss):
            j = jq // n_gauss
            u = gauss[jq % n_gauss, 0]
            w = gauss[jq % n_gauss, 1] * seg[6, j]
            e = ti.Vector([seg[3, j] - seg[0, j], seg[4, j] - seg[1, j], seg[5, j] - seg[2, j]])
            s = ti.Vector([seg[0, j], seg[1, j], seg[2, j]]) + (0.5 + u) * e - cen
            r2 = ti.max(r2, (s - (0.5 + u) * e).norm_sqr(), (s + (0.5 - u) * e).norm_sqr())
            mono = _monomials(s[0], s[1], s[2], order)
            for chunk in ti.static(_chunks(T.n_mom)):
                for n in ti.static(chunk):
                    wm = w * mono[n]
                    for c in ti.static(range(3)):
                        mom[h, 3 * n + c] = mom[h, 3 * n + c] + wm * e[c]
            we = w * (seg[7, j] - c2mid)
            for c in ti.static(range(3)):
                mom[h, 3 * T.n_mom + c] = mom[h, 3 * T.n_mom + c] + we * e[c]
                for n in ti.static(range(3)):
                    q = ti.static(3 * T.n_mom + 3 * (n + 1) + c)
                    mom[h, q] = mom[h, q] + we * s[n] * e[c]
        for c in ti.static(range(3)):
            node[h, c] = cen[c]
            node[h, 5 + c] = bmin[c]
            node[h, 8 + c] = bmax[c]
        node[h, 3] = ti.sqrt(r2)
        node[h, 4] = c2mid
        node[h, 11] = 0.5 * (c2max - c2min)
    # inner nodes, children first, in one thread (n / LEAF nodes): the children's moments
    # shifted to the parent's centre
    ti.loop_config(serialize=True)
    for t in range(n_leaf - 1):
        h = n_leaf - 1 - t
        bmin = ti.Vector([1e300, 1e300, 1e300])
        bmax = -bmin
        c2min = 1e300
        c2max = 0.0
        for ch in ti.static(range(2)):
            for c in ti.static(range(3)):
                bmin[c] = ti.min(bmin[c], node[2 * h + ch, 5 + c])
                bmax[c] = ti.max(bmax[c], node[2 * h + ch, 8 + c])
            c2min = ti.min(c2min, node[2 * h + ch, 4] - node[2 * h + ch, 11])
            c2max = ti.max(c2max, node[2 * h + ch, 4] + node[2 * h + ch, 11])
        cen = 0.5 * (bmin + bmax)
        c2mid = 0.5 * (c2min + c2max)
        rad = 0.5 * (bmax - bmin).norm()
        rch = 0.0
        for q in range(mom.shape[1]):
            mom[h, q] = 0.0
        for ch in range(2):
            hc = 2 * h + ch
            tv = ti.Vector([node[hc, 0], node[hc, 1], node[hc, 2]]) - cen
            rch = ti.max(rch, tv.norm() + node[hc, 3])
            tm = _monomials(tv[0], tv[1], tv[2], order)
            for chunk in ti.static(_chunks(T.n_mom)):
                for n in ti.static(chunk):
                    tmono[n] = tm[n]
            for q in range(m2m_idx.shape[0]):
                al = m2m_idx[q, 0]
                be = m2m_idx[q, 1]
                w = m2m_coef[q] * tmono[m2m_idx[q, 2]]
                for c in ti.static(range(3)):
                    mom[h, 3 * al + c] = mom[h, 3 * al + c] + w * mom[hc, 3 * be + c]
            # the cores' spread moments E^alpha, |alpha| <= 1, about the parent's centre
            # and mid core: E + dc M with eps_parent = eps_child + dc
            dc = node[hc, 4] - c2mid
            b = ti.static(3 * T.n_mom)
            for c in ti.static(range(3)):
                mom[h, b + c] = mom[h, b + c] + mom[hc, b + c] + dc * mom[hc, c]
                for n in ti.static(range(1, 4)):
                    q = ti.static(b + 3 * n + c)
                    mom[h, q] = (mom[h, q] + mom[hc, q] + tv[n - 1] * mom[hc, b + c]
                                 + dc * (mom[hc, 3 * n + c] + tv[n - 1] * mom[hc, c]))
        for c in ti.static(range(3)):
            node[h, c] = cen[c]
            node[h, 5 + c] = bmin[c]
            node[h, 8 + c] = bmax[c]
        node[h, 3] = ti.min(rad, rch)
        node[h, 4] = c2mid
        node[h, 11] = 0.5 * (c2max - c2min)
    # curl moments C^beta = (-1)^(|beta|-1) sum_m beta_m e_m x M^(beta - e_m), where
    # (e_m x M)_l = eps_lmi M_i
    for h in range(1, 2 * n_leaf):
        for q in range(3 * (T.n_coef - 1)):
            cmom[h, q] = 0.0
        for q in range(curl_idx.shape[0]):
            b = curl_idx[q, 0]
            m = curl_idx[q, 1]
            al = curl_idx[q, 2]
            for l in ti.static(range(3)):
                if m != l:
                    eps = 1.0 if m == (l + 1) % 3 else -1.0
                    k = 3 * b + l
                    cmom[h, k] = cmom[h, k] + eps * curl_coef[q] * mom[h, 3 * al + 3 - l - m]
        # the spread moments: E^0, w = sum_n e_n x E^(e_n), E^(e_n) (n = x, y, z)
        qc = ti.static(3 * (T.n_coef - 1))
        qm = ti.static(3 * T.n_mom)
        for c in ti.static(range(3)):
            cmom[h, qc + c] = mom[h, qm + c]
            for n in ti.static(range(3)):
                cmom[h, qc + 6 + 3 * n + c] = mom[h, qm + 3 * (n + 1) + c]
        cmom[h, qc + 3] = mom[h, qm + 3 * 2 + 2] - mom[h, qm + 3 * 3 + 1]
        cmom[h, qc + 4] = mom[h, qm + 3 * 3 + 0] - mom[h, qm + 3 * 1 + 2]
        cmom[h, qc + 5] = mom[h, qm + 3 * 1 + 1] - mom[h, qm + 3 * 2 + 0]


@ti.kernel
def _evaluate(pts: F64_2, pt_c2: F64_1, n_pts: ti.i32, perm: I64_1, symmetric: ti.i32,
              seg: F64_2, node: F64_2, cmom: F64_2, n_seg: ti.i32, depth: ti.i32,
              theta: ti.f64, core_factor: ti.f64, out: F64_2, counts: I32_2,
              order: ti.template()):
    """out[:, i] = velocity at pts[:, i] (m/s), i < n_pts, of the tree's segments (and their
    images when symmetric != 0: the walk at Mp, M = diag(1, -1, 1), mapped back by M), the
    targets visited in the order perm; counts[i, :] = the direct segment evaluations and
    cluster expansions it took."""
    theta2 = theta * theta
    kc2 = core_factor * core_factor
    n_img = 2 if symmetric != 0 else 1
    for t in range(n_pts):
        i = perm[t]
        pc2 = pt_c2[i]
        sx = 0.0
        sy = 0.0
        sz = 0.0
        nd = 0
        nf = 0
        for im in range(n_img):
            sgn = 1.0 - 2.0 * im
            wx, wy, wz, md, mf = _walk(pts[0, i], sgn * pts[1, i], pts[2, i], pc2, seg, node,
                                       cmom, n_seg, depth, theta2, kc2, order)
            sx += wx
            sy += sgn * wy
            sz += wz
            nd += md
            nf += mf
        out[0, i] = sx * FOUR_PI_INV
        out[1, i] = sy * FOUR_PI_INV
        out[2, i] = sz * FOUR_PI_INV
        counts[i, 0] = nd
        counts[i, 1] = nf


@ti.kernel
def _zero(out: F64_2, n_pts: ti.i32):
    ti.loop_config(serialize=True)
    for i in range(n_pts):
        for k in ti.static(range(3)):
            out[k, i] = 0.0


# ---------------------------------------------------------------------- Python entry point
def _grow(cap: int, need: int) -> int:
    """A capacity for need items: cap when it suffices, else at least 1.5 cap."""
    return cap if need <= cap else max(need, int(1.5 * cap) + 1)


class SegmentTree:
    """A treecode for the Biot-Savart sum of vortex segments, with its scratch.

    tree = SegmentTree(order=3, leaf=16, theta=0.5, core_factor=30.0)
    tree.velocity(pts, pt_c2, n_pts, seg_a, seg_b, seg_g, seg_c2, n_seg, symmetric, out)

    does what ``biot_savart.velocity_at_points`` does (same arrays: component-major (3, n)
    float64 points and segment ends, (n,) circulations and cores squared, NumPy arrays or
    Taichi ndarrays; out (3, >= n_pts) overwritten, m/s), to the tolerance theta sets (module
    docstring). Or in two steps, to evaluate one tree at several sets of targets:
    tree.build(seg_a, seg_b, seg_g, seg_c2, n_seg), then tree.evaluate(pts, pt_c2, n_pts,
    symmetric, out).

    Scratch (NumPy, sized on first use and grown by at least 1.5x only when a call needs more,
    so a series of calls of the same or smaller sizes allocates nothing but NumPy's argsort
    result): the sorted segments (cap, 8), node rows (2^(D+1), NODE_FIELDS), moments
    (2^(D+1), 3 n_mom + 12) and curl moments (2^(D+1), 3 n_curl + 15), Morton keys of
    segments and targets, and per-target counts (cap, 2) of direct evaluations and cluster
    expansions (:attr:`counts`, after evaluate).

    order and leaf are compile-time choices (each order compiles its own kernels); theta and
    core_factor may change from call to call.
    """

    def __init__(self, order: int = ORDER, leaf: int = LEAF, theta: float = THETA,
                 core_factor: float = CORE_FACTOR):
        if order < 0 or leaf < 1:
            raise ValueError("order must be >= 0 and leaf >= 1")
        self.order = int(order)
        self.leaf = int(leaf)
        self.theta = float(theta)
        self.core_factor = float(core_factor)
        tab = tables(self.order)
        self.n_mom = tab.n_mom
        self.n_curl = tab.n_coef - 1
        self._m2m_idx = tab.m2m_idx
        self._m2m_coef = tab.m2m_coef
        self._curl_idx = tab.curl_idx
        self._curl_coef = tab.curl_coef
        self._gauss = tab.gauss
        self._tmono = np.zeros(tab.n_mom)
        self._seg_cap = 0
        self._pt_cap = 0
        self._node_cap = 0
        self.seg = np.zeros((8, 0))
        self.node = np.zeros((0, NODE_FIELDS))
        self.mom = np.zeros((0, 3 * self.n_mom + 12))
        self.cmom = np.zeros((0, 3 * self.n_curl + 15))
        self.seg_keys = np.zeros(0, np.int64)
        self.pt_keys = np.zeros(0, np.int64)
        self.box = np.zeros((2, 4))
        self._counts = np.zeros((0, 2), np.int32)
        self.n_seg = 0
        self.depth = 0
        self._n_eval = 0

    # -- scratch
    def reserve(self, n_seg: int = 0, n_pts: int = 0) -> None:
        """Make room for n_seg segments and n_pts targets (geometric growth)."""
        cap = _grow(self._seg_cap, n_seg)
        if cap != self._seg_cap:
            self._seg_cap = cap
            self.seg = np.zeros((8, cap))
            self.seg_keys = np.zeros(cap, np.int64)
        nodes = 2 << depth_for(max(n_seg, 1), self.leaf)
        if nodes > self._node_cap:
            self._node_cap = max(nodes, self._node_cap)
            self.node = np.zeros((self._node_cap, NODE_FIELDS))
            self.mom = np.zeros((self._node_cap, 3 * self.n_mom + 12))
            self.cmom = np.zeros((self._node_cap, 3 * self.n_curl + 15))
        cap = _grow(self._pt_cap, n_pts)
        if cap != self._pt_cap:
            self._pt_cap = cap
            self.pt_keys = np.zeros(cap, np.int64)
            self._counts = np.zeros((cap, 2), np.int32)

    # -- the two steps
    def build(self, seg_a, seg_b, seg_g, seg_c2, n_seg: int) -> None:
        """The tree of segments [0, n_seg): ends seg_a, seg_b (3, >= n_seg) m, circulations
        seg_g (>= n_seg,) m^2/s, cores squared seg_c2 (>= n_seg,) m^2."""
        n_seg = int(n_seg)
        self.reserve(n_seg=n_seg)
        self.n_seg = n_seg
        self.depth = depth_for(max(n_seg, 1), self.leaf)
        if n_seg == 0:
            return
        _morton_keys(seg_a, seg_b, n_seg, self.box, 0, self.seg_keys)
        perm = np.argsort(self.seg_keys[:n_seg])
        _build(seg_a, seg_b, seg_g, seg_c2, n_seg, self.depth, perm, self.seg, self.node,
               self.mom, self.cmom, self._m2m_idx, self._m2m_coef, self._curl_idx,
               self._curl_coef, self._gauss, self._tmono, self.order)

    def evaluate(self, pts, pt_c2, n_pts: int, symmetric: int, out, theta: float | None = None,
                 core_factor: float | None = None) -> None:
        """out[:, i] = velocity (m/s) at pts[:, i], i < n_pts (own cores squared pt_c2, m^2),
        of the built tree's segments, with their images in y = 0 when symmetric != 0."""
        n_pts = int(n_pts)
        self.reserve(n_pts=n_pts)
        self._n_eval = n_pts
        if n_pts == 0:
            return
        if self.n_seg == 0:
            _zero(out, n_pts)
            self._counts[:n_pts] = 0
            return
        _morton_keys(pts, pts, n_pts, self.box, 1, self.pt_keys)
        perm = np.argsort(self.pt_keys[:n_pts])
        _evaluate(pts, pt_c2, n_pts, perm, int(symmetric), self.seg, self.node, self.cmom,
                  self.n_seg, self.depth, self.theta if theta is None else float(theta),
                  self.core_factor if core_factor is None else float(core_factor), out,
                  self._counts, self.order)

    def velocity(self, pts, pt_c2, n_pts, seg_a, seg_b, seg_g, seg_c2, n_seg, symmetric, out,
                 theta: float | None = None) -> None:
        """build + evaluate: velocity_at_points' quantity (class docstring)."""
        self.build(seg_a, seg_b, seg_g, seg_c2, n_seg)
        self.evaluate(pts, pt_c2, n_pts, symmetric, out, theta)

    @property
    def counts(self) -> np.ndarray:
        """(n_pts, 2) int32 of the last evaluate: per target, direct segment evaluations and
        cluster expansions (images included)."""
        return self._counts[:self._n_eval]
