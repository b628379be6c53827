"""Panel geometry: vertex grid of a wing -> vortex rings, collocation points, normals, areas.

A wing surface is a structured grid of panel vertices X[:, i, j], i = 0..nc chordwise (leading
edge to trailing edge), j = 0..ns spanwise, in the aero frame (m); Xd holds their velocities
(m/s). The grid may move and deform every step. Following Katz & Plotkin (2001, sec. 12.3):

- ring vertex row i (< nc) lies on the quarter-chord line of panel row i; row nc is the
  trailing edge, where the wake leaves the wing (the nascent wake row starts there);
- the collocation point of panel (i, j) is at three-quarter chord, at the spanwise fraction
  s[j] of its strip (0.5 for a midpoint, or the cosine-angle midpoint of a cosine mesh);
- the unit normal is the normalised cross product of the panel diagonals,
  n = (X[i+1,j+1] - X[i,j]) x (X[i,j+1] - X[i+1,j]), which points to +z for a grid with i along
  +x and j along +y; the area is half the norm of that cross product.

Camber (Katz & Plotkin 2001, sec. 12.3, with the surface itself carrying the lattice): the
grid X is the flat plate placed in the aero frame, and the camber surface is data, its height
zeta along the flat panel's unit normal n0 (the normal above) in each panel's local frame
(e_x along the grid's chordwise edge, i increasing, e_y = n0 x e_x, n0). Two arrays carry it,
both in m, m/s and dimensionless slopes:

- cz_ring (2, nc+1, ns+1): zeta and d zeta/dt at each ring vertex (the wing-frame point of the
  flat ring vertex: its quarter chord point, or the trailing edge);
- cz_pan (5, nc*ns): zeta and d zeta/dt at each collocation point, the surface's slopes
  d zeta/dx and d zeta/dy there (along e_x and e_y), and zeta at the panel's centre.

A ring vertex moves to r + zeta n_v, its velocity to v + zeta_t n_v + zeta dn_v/dt, n_v the
unit mean of the normals of the (one or two) panels of its ring row that share it (the flat
normal of a plane wing; the bisector on a V-shaped one) and dn/dt its rate from Xd (exact
for a rigid motion of the flat grid). A collocation point moves the same way along its
panel's n0; its normal is that of the surface, (n0 - zeta_x e_x - zeta_y e_y) normalised,
and its area the flat area times the surface's metric sqrt(1 + zeta_x^2 + zeta_y^2). The
centre (where the unsteady load acts, kernels/loads.py) is lifted by its zeta along n0 (the
array lift, (3, nc*ns), zero for a flat wing). Where the camber is zero the flat arithmetic
is untouched, bit for bit.

Ring (i, j) is traversed X[i,j] -> X[i,j+1] -> X[i+1,j+1] -> X[i+1,j] (leading segment along
+j): a positive circulation is clockwise about n and lifts towards +n.

The loads need the velocity at the midpoints of the bound segments (kernels/loads.py):
spanwise midpoint (L, j), L = 0..nc-1, has index L*ns + j; chordwise midpoint (r, j),
r = 0..nc-1, j = 0..ns, has index nc*ns + r*(ns+1) + j, both counted from an offset q0 in a
points array (the solver keeps collocation points and midpoints in one array, so that one
Biot-Savart sum serves both).
"""
import taichi as ti

from . import F64_1, F64_2, F64_3, settings


@ti.func
def _flat_normal(X: ti.template(), Xd: ti.template(), i, j):
    """The flat panel (i, j)'s cross product of its diagonals c, |c|, unit normal n and the
    rate dn/dt of n as the grid moves with Xd (3-vectors, |c| a scalar)."""
    d1 = ti.Vector([X[0, i + 1, j + 1] - X[0, i, j], X[1, i + 1, j + 1] - X[1, i, j],
                    X[2, i + 1, j + 1] - X[2, i, j]])
    d2 = ti.Vector([X[0, i, j + 1] - X[0, i + 1, j], X[1, i, j + 1] - X[1, i + 1, j],
                    X[2, i, j + 1] - X[2, i + 1, j]])
    d1d = ti.Vector([Xd[0, i + 1, j + 1] - Xd[0, i, j], Xd[1, i + 1, j + 1] - Xd[1, i, j],
                     Xd[2, i + 1, j + 1] - Xd[2, i, j]])
    d2d = ti.Vector([Xd[0, i, j + 1] - Xd[0, i + 1, j], Xd[1, i, j + 1] - Xd[1, i + 1, j],
                     Xd[2, i, j + 1] - Xd[2, i + 1, j]])
    c = d1.cross(d2)
    nrm = c.norm()
    n = c / nrm
    cd = d1d.cross(d2) + d1.cross(d2d)
    return c, nrm, n, (cd - n * n.dot(cd)) / nrm


@ti.func
def geometry_loops(X: ti.template(), Xd: ti.template(), s_frac: ti.template(),
                   cz_ring: ti.template(), cz_pan: ti.template(), ring: ti.template(),
                   ring_d: ti.template(), colloc: ti.template(), colloc_d: ti.template(),
                   normal: ti.template(), area: ti.template(), lift: ti.template()):
    """The loops of panel_geometry, to be called at a kernel's top level."""
    nc = X.shape[1] - 1
    ns = X.shape[2] - 1
    ti.loop_config(serialize=settings.SERIAL_LIGHT)  # light (kernels/settings.py)
    for i, j in ti.ndrange(nc + 1, ns + 1):
        i0 = ti.min(i, nc - 1)
        # quarter point of panel row i0; row nc is the trailing edge itself
        w = 0.25 if i < nc else 1.0
        for k in ti.static(range(3)):
            ring[k, i, j] = X[k, i0, j] + w * (X[k, i0 + 1, j] - X[k, i0, j])
            ring_d[k, i, j] = Xd[k, i0, j] + w * (Xd[k, i0 + 1, j] - Xd[k, i0, j])
        z = cz_ring[0, i, j]
        zt = cz_ring[1, i, j]
        if z != 0.0 or zt != 0.0:
            _, _, na, na_d = _flat_normal(X, Xd, i0, ti.max(j - 1, 0))
            _, _, nb, nb_d = _flat_normal(X, Xd, i0, ti.min(j, ns - 1))
            m = na + nb
            m_d = na_d + nb_d
            mn = m.norm()
            nv = m / mn
            nv_d = (m_d - nv * nv.dot(m_d)) / mn
            for k in ti.static(range(3)):
                ring[k, i, j] += z * nv[k]
                ring_d[k, i, j] += zt * nv[k] + z * nv_d[k]
    ti.loop_config(serialize=settings.SERIAL_LIGHT)  # light (kernels/settings.py)
    for i, j in ti.ndrange(nc, ns):
        p = i * ns + j
        s = s_frac[j]
        for k in ti.static(range(3)):
            left = 0.25 * X[k, i, j] + 0.75 * X[k, i + 1, j]
            right = 0.25 * X[k, i, j + 1] + 0.75 * X[k, i + 1, j + 1]
            colloc[k, p] = (1.0 - s) * left + s * right
            left_d = 0.25 * Xd[k, i, j] + 0.75 * Xd[k, i + 1, j]
            right_d = 0.25 * Xd[k, i, j + 1] + 0.75 * Xd[k, i + 1, j + 1]
            colloc_d[k, p] = (1.0 - s) * left_d + s * right_d
            lift[k, p] = 0.0
        c, nrm, n0, n0_d = _flat_normal(X, Xd, i, j)
        area[p] = 0.5 * nrm
        for k in ti.static(range(3)):
            normal[k, p] = c[k] / nrm
        z = cz_pan[0, p]
        zt = cz_pan[1, p]
        zx = cz_pan[2, p]
        zy = cz_pan[3, p]
        zm = cz_pan[4, p]
        if z != 0.0 or zt != 0.0 or zm != 0.0:
            for k in ti.static(range(3)):
                colloc[k, p] += z * n0[k]
                colloc_d[k, p] += zt * n0[k] + z * n0_d[k]
                lift[k, p] = zm * n0[k]
        if zx != 0.0 or zy != 0.0:
            e = ti.Vector([X[0, i + 1, j] - X[0, i, j], X[1, i + 1, j] - X[1, i, j],
                           X[2, i + 1, j] - X[2, i, j]])
            e -= n0 * n0.dot(e)
            ex = e / e.norm()
            ey = n0.cross(ex)
            ns_ = n0 - zx * ex - zy * ey
            ns_ /= ns_.norm()
            area[p] *= ti.sqrt(1.0 + zx * zx + zy * zy)
            for k in ti.static(range(3)):
                normal[k, p] = ns_[k]


@ti.func
def midpoint_loops(ring: ti.template(), ring_d: ti.template(), q0, mid: ti.template(),
                   mid_d: ti.template()):
    """Midpoints of the wing's bound segments and their velocities into mid, mid_d (3, ...)
    from column q0 on (module docstring), nc*ns + nc*(ns+1) of them. Loops to be called at a
    kernel's top level."""
    nc = ring.shape[1] - 1
    ns = ring.shape[2] - 1
    ti.loop_config(serialize=settings.SERIAL_LIGHT)  # light (kernels/settings.py)
    for L, j in ti.ndrange(nc, ns):
        q = q0 + L * ns + j
        for k in ti.static(range(3)):
            mid[k, q] = 0.5 * (ring[k, L, j] + ring[k, L, j + 1])
            mid_d[k, q] = 0.5 * (ring_d[k, L, j] + ring_d[k, L, j + 1])
    ti.loop_config(serialize=settings.SERIAL_LIGHT)
    for r, j in ti.ndrange(nc, ns + 1):
        q = q0 + nc * ns + r * (ns + 1) + j
        for k in ti.static(range(3)):
            mid[k, q] = 0.5 * (ring[k, r, j] + ring[k, r + 1, j])
            mid_d[k, q] = 0.5 * (ring_d[k, r, j] + ring_d[k, r + 1, j])


@ti.func
def shed_line_loop(ring: ti.template(), ring_d: ti.template(), v_inf: ti.template(),
                   u_te: ti.template(), travel, shed_line: ti.template()):
    """The end of the nascent wake row, shed_line = TE + travel (v_inf + u_TE - v_TE)
    (3, ns+1): the trailing edge moved by the air's velocity relative to it (freestream plus
    the induced velocity u_te (3, ns+1) at the TE vertices) over the time ``travel`` (s)."""
    nc = ring.shape[1] - 1
    ti.loop_config(serialize=settings.SERIAL_LIGHT)  # light (kernels/settings.py)
    for j in range(ring.shape[2]):
        d = ti.Vector([0.0, 0.0, 0.0])
        e = ti.Vector([0.0, 0.0, 0.0])
        for k in ti.static(range(3)):
            d[k] = travel * (v_inf[k] + u_te[k, j] - ring_d[k, nc, j])
            e[k] = ring[k, nc, j] - ring[k, nc - 1, j]
        # the air moving onto the wing (the trailing edge moving edge-first): keep the shed
        # line off the wing by dropping the travel's upstream part along the last ring's chord
        along = d.dot(e)
        if along < 0.0:
            d -= along / e.dot(e) * e
        for k in ti.static(range(3)):
            shed_line[k, j] = ring[k, nc, j] + d[k]


@ti.kernel
def panel_geometry(
    X: F64_3,
    Xd: F64_3,
    s_frac: F64_1,
    cz_ring: F64_3,
    cz_pan: F64_2,
    ring: F64_3,
    ring_d: F64_3,
    colloc: F64_2,
    colloc_d: F64_2,
    normal: F64_2,
    area: F64_1,
    lift: F64_2,
):
    """Fill ring vertices/velocities (3, nc+1, ns+1) and per-panel collocation point and its
    velocity, unit normal, the lift of its centre off the flat grid (3, nc*ns, panel
    p = i*ns + j) and area (nc*ns,) from the flat grid X, Xd and the camber cz_ring, cz_pan
    (module docstring; zeros: a flat wing)."""
    geometry_loops(X, Xd, s_frac, cz_ring, cz_pan, ring, ring_d, colloc, colloc_d, normal, area,
                   lift)
