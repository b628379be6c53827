"""Vortex lattices as flat lists of straight segments.

The wing, its nascent wake row and the shed wake form one structured lattice of ring rows:

    row r = 0 .. nc-1       wing rings            strength gamma[r*ns + j]
    row r = nc              nascent wake row      strength gamma[(nc-1)*ns + j] (Kutta condition)
    row r = nc+1+k          shed wake row k       strength wake_gamma[k, j] (k = 0 newest)

bounded by vertex lines L = 0 .. nc (the wing's ring lines, ring[:, L, :]; line nc is the
trailing edge), L = nc+1 (the end of the nascent row, shed_line[:, :], which moves with the
wing) and L = nc+2+k (the material wake lines, wake_lines[:, k, :], k = 0 the last shed).
A sub-lattice of rows [r0, r1) is emitted segment by segment, each interior segment once with
the difference of its two rings' strengths (Katz & Plotkin 2001, sec. 12.3):

- spanwise segment on line L, strip j, from V(L, j) to V(L, j+1): G(L, j) - G(L-1, j);
- chordwise segment on strip edge j, row r, from V(r, j) to V(r+1, j): G(r, j-1) - G(r, j);

with G = 0 outside the sub-lattice. From the first slot written (q0 of segment_loops), the
(r1-r0+1)*ns spanwise segments come first, in line-major order, and the (r1-r0)*(ns+1)
chordwise ones follow.

Every vertex line L has a core (squared, m^2) line_c2[L], in the same numbering (wing lines,
shed line, wake lines): a spanwise segment takes its line's; a chordwise one of a wing row
(r < nc) its leading line's (the wing's own core), one of the nascent row or the wake the
mean of its two lines' (kernels/biot_savart.py). The trailing-edge line nc belongs to both:
its spanwise segment carries nothing (the Kutta condition), so its core is that of newly shed
vorticity, which the nascent row's legs share with the rows they become. The wake's cores
grow with its age (taichi_flap/engine/lattice.py).
"""
import taichi as ti

from . import F64_1, F64_2, F64_3, settings


@ti.func
def rows_segment_count(n_rows, ns):
    """Segments of a sub-lattice of n_rows ring rows and ns strips (segment_count, in Taichi
    scope); the wing block is rows_segment_count(nc + 1, ns)."""
    return (n_rows + 1) * ns + n_rows * (ns + 1)


@ti.func
def _wing_gamma(r, j, nc, ns, gamma: ti.template()):
    """Strength of ring row r in strip j within the wing block, rows 0..nc (the wing, then the
    nascent row r = nc); zero outside it."""
    g = 0.0
    if r >= 0 and r <= nc and j >= 0 and j < ns:
        g = gamma[ti.min(r, nc - 1) * ns + j]
    return g


@ti.func
def _row_gamma(r, j, r0, r1, nc, ns, gamma: ti.template(), wake_gamma: ti.template()):
    g = 0.0
    if r >= r0 and r < r1 and j >= 0 and j < ns:
        if r <= nc:
            g = _wing_gamma(r, j, nc, ns, gamma)
        else:
            g = wake_gamma[r - nc - 1, j]
    return g


@ti.func
def _vertex(L, j, nc, ring: ti.template(), shed_line: ti.template(), wake_lines: ti.template()):
    v = ti.Vector([0.0, 0.0, 0.0])
    if L <= nc:
        v = ti.Vector([ring[0, L, j], ring[1, L, j], ring[2, L, j]])
    elif L == nc + 1:
        v = ti.Vector([shed_line[0, j], shed_line[1, j], shed_line[2, j]])
    else:
        k = L - nc - 2
        v = ti.Vector([wake_lines[0, k, j], wake_lines[1, k, j], wake_lines[2, k, j]])
    return v


@ti.func
def segment_loops(ring: ti.template(), gamma: ti.template(), shed_line: ti.template(),
                  wake_lines: ti.template(), wake_gamma: ti.template(), line_c2: ti.template(),
                  r0, r1, q0, seg_a: ti.template(), seg_b: ti.template(), seg_g: ti.template(),
                  seg_c2: ti.template()):
    """The loops of build_segments, writing from slot q0 on; to be called at a kernel's top
    level."""
    nc = ring.shape[1] - 1
    ns = ring.shape[2] - 1
    nr = r1 - r0
    ti.loop_config(serialize=settings.SERIAL_LIGHT)  # light (kernels/settings.py)
    for m, j in ti.ndrange(nr + 1, ns):
        L = r0 + m
        q = q0 + m * ns + j
        a = _vertex(L, j, nc, ring, shed_line, wake_lines)
        b = _vertex(L, j + 1, nc, ring, shed_line, wake_lines)
        for k in ti.static(range(3)):
            seg_a[k, q] = a[k]
            seg_b[k, q] = b[k]
        seg_g[q] = (_row_gamma(L, j, r0, r1, nc, ns, gamma, wake_gamma)
                    - _row_gamma(L - 1, j, r0, r1, nc, ns, gamma, wake_gamma))
        seg_c2[q] = line_c2[L]
    ti.loop_config(serialize=settings.SERIAL_LIGHT)  # light (kernels/settings.py)
    for m, j in ti.ndrange(nr, ns + 1):
        r = r0 + m
        q = q0 + (nr + 1) * ns + m * (ns + 1) + j
        a = _vertex(r, j, nc, ring, shed_line, wake_lines)
        b = _vertex(r + 1, j, nc, ring, shed_line, wake_lines)
        for k in ti.static(range(3)):
            seg_a[k, q] = a[k]
            seg_b[k, q] = b[k]
        seg_g[q] = (_row_gamma(r, j - 1, r0, r1, nc, ns, gamma, wake_gamma)
                    - _row_gamma(r, j, r0, r1, nc, ns, gamma, wake_gamma))
        seg_c2[q] = line_c2[r] if r < nc else 0.5 * (line_c2[r] + line_c2[r + 1])


@ti.func
def wing_strength_loops(gamma: ti.template(), nc, ns, seg_g: ti.template()):
    """Strengths of the wing block, ring rows [0, nc+1) from slot 0 (the wing and its nascent
    row, as segment_loops writes them with r0 = 0, r1 = nc+1), for new circulations gamma
    with the positions left as they are. To be called at a kernel's top level."""
    ti.loop_config(serialize=settings.SERIAL_LIGHT)  # light (kernels/settings.py)
    for L, j in ti.ndrange(nc + 2, ns):
        seg_g[L * ns + j] = _wing_gamma(L, j, nc, ns, gamma) - _wing_gamma(L - 1, j, nc, ns, gamma)
    ti.loop_config(serialize=settings.SERIAL_LIGHT)
    for r, j in ti.ndrange(nc + 1, ns + 1):
        seg_g[(nc + 2) * ns + r * (ns + 1) + j] = (_wing_gamma(r, j - 1, nc, ns, gamma)
                                                    - _wing_gamma(r, j, nc, ns, gamma))


@ti.kernel
def build_segments(
    ring: F64_3,
    gamma: F64_1,
    shed_line: F64_2,
    wake_lines: F64_3,
    wake_gamma: F64_2,
    line_c2: F64_1,
    r0: ti.i32,
    r1: ti.i32,
    seg_a: F64_2,
    seg_b: F64_2,
    seg_g: F64_1,
    seg_c2: F64_1,
):
    """Write the segments of ring rows [r0, r1) into seg_a, seg_b (3, >=n), seg_g and seg_c2
    (>=n,), n = (r1-r0+1)*ns + (r1-r0)*(ns+1). ring: (3, nc+1, ns+1); gamma: (nc*ns,);
    shed_line: (3, ns+1); wake_lines: (3, capacity, ns+1); wake_gamma: (capacity, ns);
    line_c2: (nc+2+capacity,) the lines' cores squared, m^2."""
    segment_loops(ring, gamma, shed_line, wake_lines, wake_gamma, line_c2, r0, r1, 0, seg_a,
                  seg_b, seg_g, seg_c2)


def wing_block_count(nc: int, ns: int) -> int:
    """Segments of the wing block, ring rows [0, nc+1): the wing and its nascent row."""
    return segment_count(nc + 1, ns)


def segment_count(n_rows: int, ns: int) -> int:
    """Number of segments of a lattice of n_rows ring rows and ns strips."""
    return (n_rows + 1) * ns + n_rows * (ns + 1)
