"""Panel loads of a vortex-ring lattice: three load models over the same solution.

Notation. Ring (i, j) of strength G_ij (kernels/geometry.py's numbering and traversal), n_ij the
unit normal of panel (i, j) at its collocation point (the surface's normal on a cambered
wing), U_s the velocity of the air relative to bound segment s at its midpoint (freestream +
induced - motion), l_s its vector. The bound vorticity lies on two kinds of line:

- spanwise line i of strip j (ring vertices (i, j) -> (i, j+1)), the quarter-chord line of
  panel (i, j), with net strength G_ij - G_(i-1)j (G_-1,j = 0): the leading segment of ring
  (i, j) and the aft one of ring (i-1, j). The trailing edge (line nc) is not bound: it
  cancels against the nascent wake row;
- chordwise segment (i, j) (ring vertices (i, j) -> (i+1, j)), on the edge between panels
  (i, j-1) and (i, j), with net strength G_i(j-1) - G_ij (zero beyond a free edge).

The unsteady term rho (d phi_p/dt) A_p n_p of every model acts at the panel's centre along
its normal (Katz & Plotkin 2001, sec. 13.12, its dG/dt term; Simpson, Palacios & Murua 2013,
J. Aircraft 50(6), eq. 24), with phi_p the potential jump at the middle of the panel,
(G_ij + G_(i-1)j) / 2 (this project's choice: Katz & Plotkin take the ring's own dG_ij/dt):
the bound vortex of the panel sits at its quarter chord, so the ring value would over-count
the jump on the panel's front part (over a steady flat-plate loading
the ring value gives 4/3 of the exact integral of the jump for one panel, the mid value
2/3; both converge to the same load as the chordwise mesh is refined).

``kutta_joukowski`` (model 0). The force of the attached flow: every bound segment carries
rho G (U_s x l_s), the ring's own strength on each of its segments (Simpson et al. 2013,
eqs. 21-24; Katz & Plotkin 2001, sec. 12.3), the aft segment of a trailing-edge ring
excepted. Shared segments receive the difference of their rings' strengths through the sum
over rings, so ``force_panel`` is the force of each ring, not the pressure load of the panel
(ring (i, j) of a row other than the last carries only rho G_ij (U_front - U_aft) x l). It
keeps the in-plane part of the segments' forces: the leading-edge suction, with which a flat
plate's drag is the induced drag of its near field (tests/test_induced_drag.py converges it
to the Trefftz plane's) and a 2D one's zero (d'Alembert).

``normal`` (model 1). Each panel's own pressure jump, along its own normal:

    F_p = [rho (G_ij - G_(i-1)j) (U x l)_line . n_p
           + sum over its two chordwise edges e of w_e rho G_e (U x l)_e . n_p
           + rho (d phi_p/dt) A_p] n_p,

with G_e the edge's net strength and w_e its share: 1/2 on each side of an edge between two
panels, 1 at a free edge (tip, or a root off the mirror plane), 0 at a root on the mirror
plane of a symmetric wing (its image carries the opposite vorticity: the net strength is
zero). On a flat wing (U x l) . n = U . (l x n) keeps only the velocity along the surface,
and this is Katz & Plotkin's pressure jump of a vortex-ring panel (2001, sec. 13.12;
sec. 12.3 for the steady case), rho [(U + u_w) . tau_i dG/dc + (U + u_w) . tau_j dG/db +
dG/dt]: the chordwise difference is the spanwise line's net strength, the spanwise one the
chordwise edges' (the wing's own induced velocity is normal to a flat wing at its midpoints
and drops out). Generalised to a curved lattice, every bound line acts on the normal of the
panel it lies on: line i is panel i's quarter chord. An edge is split half and half because
it is the common boundary of its two panels: Katz & Plotkin's one-sided difference gives it
all to the panel on its +j side, which shifts the spanwise part of the load by half a strip;
the even split is centred and symmetric under a reflection of the span. (The version before
projected every segment on the normal of the ring it belongs to: on a cambered wing the
interior lines' contributions then cancel on the wrong normals and the whole force ends up
along the trailing-edge ring's normal, a drag that heads for the trailing-edge slope as the
mesh is refined instead of converging; tests/test_loads.py.)

Meaning: the force of a thin plate's pressure difference without the leading-edge
singularity, i.e. with the leading-edge suction lost. That is the potential-flow term
K_p sin(a) cos^2(a) of Polhamus's analogy (1966, NASA TN D-3767; 1971, J. Aircraft 8(4)), a
zero-suction bound: the load of a flow that separates at the leading edge and does not
reattach to give the suction back as vortex lift. On a flat plate CD / CL = tan(a) exactly.

``suction_analogy`` (model 2). Polhamus's leading-edge suction analogy: the normal load plus
the magnitude of the leading-edge suction turned onto the normal (the vortex lift term
K_v sin^2(a) cos(a)). Its suction for strip j is the in-plane part of the Kutta-Joukowski
forces of the strip's spanwise lines,

    S_j = sum_i [f_ij - (f_ij . n_ij) n_ij],   f_ij = rho (G_ij - G_(i-1)j) (U x l)_line i,

the force that ``kutta_joukowski`` keeps and ``normal`` drops on those lines. The whole
strip, not the leading-edge line alone: the lattice spreads the leading edge's singular
suction over the first rows (at 4 chordwise panels the leading-edge line carries about 91 %
of a flat plate's, tests/test_loads.py), and the strip's sum is what converges to the
edge's suction. The chordwise edges' in-plane forces (a side edge's suction) are left out.
The suction is S_j's component along the leading edge's forward normal in the plane of the
leading-edge panel (perpendicular to the edge, pointing out of the wing), the edge-normal
suction of Polhamus (1971), T / cos(sweep) for a chordwise thrust T; an in-plane force that
points aft is none (0). It is added along n_0j at the midpoint of the leading-edge line, on
the side of that line's own normal force: both vanish with the line's strength, so the
added force passes through zero with it rather than jumping where an added-mass load turns
the panel's total. Meaning: the
separated leading-edge vortex that reattaches on the surface (a sharp-edged delta wing's;
for an insect wing the leading-edge vortex of the downstroke), with the suction recovered
as normal force.

The midpoints and their numbering are those of kernels/geometry.py (midpoint_loops).
"""
import taichi as ti

from . import settings

# the load models, the runtime argument ``model`` of load_loop (module docstring)
KUTTA_JOUKOWSKI, NORMAL, SUCTION_ANALOGY = 0, 1, 2
# a root chordwise segment of a symmetric wing whose two ends are within this fraction of its
# length of the mirror plane y = 0 lies on it: its image cancels its vorticity
ON_MIRROR = 1e-9


@ti.func
def _kj(rho_g, vinf: ti.template(), u_ind: ti.template(), mid: ti.template(),
        mid_d: ti.template(), q, a, b):
    """rho G (U x l) for the segment a -> b with midpoint index q (rho_g = rho G); returns
    (force, the midpoint)."""
    U = ti.Vector([vinf[0] + u_ind[0, q] - mid_d[0, q], vinf[1] + u_ind[1, q] - mid_d[1, q],
                   vinf[2] + u_ind[2, q] - mid_d[2, q]])
    return rho_g * U.cross(b - a), ti.Vector([mid[0, q], mid[1, q], mid[2, q]])


@ti.func
def _vertex(ring: ti.template(), i, j):
    return ti.Vector([ring[0, i, j], ring[1, i, j], ring[2, i, j]])


@ti.func
def _normal(normal: ti.template(), p):
    return ti.Vector([normal[0, p], normal[1, p], normal[2, p]])


@ti.func
def _ring_forces(p, i, j, nc, ns, rho, ring: ti.template(), mid: ti.template(),
                 mid_d: ti.template(), u_ind: ti.template(), q0, vinf: ti.template(),
                 gamma: ti.template()):
    """Kutta-Joukowski: the force and moment about the origin of ring p = (i, j) carrying its
    own strength on each of its bound segments."""
    rho_g = rho * gamma[p]
    v00 = _vertex(ring, i, j)
    v01 = _vertex(ring, i, j + 1)
    v11 = _vertex(ring, i + 1, j + 1)
    v10 = _vertex(ring, i + 1, j)
    f, r = _kj(rho_g, vinf, u_ind, mid, mid_d, q0 + i * ns + j, v00, v01)
    m = r.cross(f)
    f2, r2 = _kj(rho_g, vinf, u_ind, mid, mid_d, q0 + nc * ns + i * (ns + 1) + j + 1, v01, v11)
    f3, r3 = _kj(rho_g, vinf, u_ind, mid, mid_d, q0 + nc * ns + i * (ns + 1) + j, v10, v00)
    f += f2 + f3
    m += r2.cross(f2) + r3.cross(f3)
    if i < nc - 1:
        f4, r4 = _kj(rho_g, vinf, u_ind, mid, mid_d, q0 + (i + 1) * ns + j, v11, v10)
        f += f4
        m += r4.cross(f4)
    return f, m


@ti.func
def _line_force(i, j, ns, rho, ring: ti.template(), mid: ti.template(), mid_d: ti.template(),
                u_ind: ti.template(), q0, vinf: ti.template(), gamma: ti.template()):
    """The Kutta-Joukowski force of spanwise bound line i of strip j (ring row i's leading
    segment, +y) with its net strength G_ij - G_(i-1)j, and its midpoint."""
    g = gamma[i * ns + j]
    if i > 0:
        g -= gamma[(i - 1) * ns + j]
    return _kj(rho * g, vinf, u_ind, mid, mid_d, q0 + i * ns + j, _vertex(ring, i, j),
               _vertex(ring, i, j + 1))


@ti.func
def _edge_force(i, j, nc, ns, rho, ring: ti.template(), mid: ti.template(),
                mid_d: ti.template(), u_ind: ti.template(), q0, vinf: ti.template(), g, w, n):
    """The normal part, with the share w, of the Kutta-Joukowski force of chordwise segment
    (i, j) (ring vertex (i, j) -> (i + 1, j)) of net strength g: (force, moment)."""
    f, r = _kj(rho * g, vinf, u_ind, mid, mid_d, q0 + nc * ns + i * (ns + 1) + j,
               _vertex(ring, i, j), _vertex(ring, i + 1, j))
    fn = w * f.dot(n) * n
    return fn, r.cross(fn)


@ti.func
def _panel_forces(p, i, j, nc, ns, rho, X: ti.template(), ring: ti.template(),
                  mid: ti.template(), mid_d: ti.template(), u_ind: ti.template(), q0,
                  vinf: ti.template(), gamma: ti.template(), normal: ti.template(), symmetric,
                  model):
    """The normal load (module docstring) of panel p = (i, j): the normal parts of the forces
    of its spanwise bound line and of its shares of its two chordwise segments, each with
    its net strength, along the panel's own normal. Returns (force, moment about the origin,
    the midpoint of its spanwise line, and with the suction analogy in the leading-edge row
    the signed suction to add along the normal, else 0)."""
    n = _normal(normal, p)
    f, r = _line_force(i, j, ns, rho, ring, mid, mid_d, u_ind, q0, vinf, gamma)
    force = f.dot(n) * n
    moment = r.cross(force)
    g = gamma[p]
    # the edge at station j (the right side of ring (i, j - 1), the left of ring (i, j)): net
    # strength G_i(j-1) - G_ij, half on each neighbour, whole at a free edge, none at a root
    # on the mirror plane (judged on the flat grid, which the camber does not lift)
    w_left = 1.0
    g_left = 0.0
    if j > 0:
        w_left = 0.5
        g_left = gamma[p - 1]
    elif symmetric != 0 and ti.abs(X[1, i, 0]) + ti.abs(X[1, i + 1, 0]) <= ON_MIRROR * ti.sqrt(
            (X[0, i + 1, 0] - X[0, i, 0]) ** 2 + (X[2, i + 1, 0] - X[2, i, 0]) ** 2):
        w_left = 0.0
    if w_left != 0.0:
        f2, m2 = _edge_force(i, j, nc, ns, rho, ring, mid, mid_d, u_ind, q0, vinf,
                             g_left - g, w_left, n)
        force += f2
        moment += m2
    # the edge at station j + 1: net strength G_ij - G_i(j+1)
    w_right = 1.0
    g_right = 0.0
    if j + 1 < ns:
        w_right = 0.5
        g_right = gamma[p + 1]
    f3, m3 = _edge_force(i, j + 1, nc, ns, rho, ring, mid, mid_d, u_ind, q0, vinf,
                         g - g_right, w_right, n)
    force += f3
    moment += m3
    suction = 0.0
    if model == SUCTION_ANALOGY and i == 0:
        # the strip's suction: the in-plane parts of its spanwise lines' forces, summed, along
        # the leading edge's forward normal in the wing's plane (the edge-normal suction; an
        # in-plane force that points aft is no suction)
        s = ti.Vector([0.0, 0.0, 0.0])
        for L in range(nc):
            fl, _ = _line_force(L, j, ns, rho, ring, mid, mid_d, u_ind, q0, vinf, gamma)
            nl = _normal(normal, L * ns + j)
            s += fl - fl.dot(nl) * nl
        fwd = n.cross(_vertex(ring, 0, j + 1) - _vertex(ring, 0, j))
        aft = _vertex(ring, 1, j) + _vertex(ring, 1, j + 1) - _vertex(ring, 0, j) \
            - _vertex(ring, 0, j + 1)
        if fwd.dot(aft) > 0.0:
            fwd = -fwd
        suction = ti.max(s.dot(fwd) / fwd.norm(), 0.0)
        # on the side of the leading-edge line's own normal force, which vanishes with it
        if f.dot(n) < 0.0:
            suction = -suction
    return force, moment, r, suction


@ti.func
def load_loop(X: ti.template(), lift: ti.template(), ring: ti.template(), mid: ti.template(),
              mid_d: ti.template(), u_ind: ti.template(), q0, vinf: ti.template(),
              gamma: ti.template(), gamma_prev: ti.template(), normal: ti.template(),
              area: ti.template(), rho, dt, model, symmetric, force: ti.template(),
              moment: ti.template()):
    """Per-panel force (3, npan), N, and its moment about the aero-frame origin (3, npan), N m.

    X: (3, nc+1, ns+1) the flat panel vertices and lift (3, npan) the camber's lift of each
    panel's centre off them (kernels/geometry.py); ring: ring vertices; mid, mid_d, u_ind: the bound
    segments' midpoints (from column q0 on, kernels/geometry.py), their velocities and the
    induced velocity there; vinf: (3,) freestream; gamma, gamma_prev: this and the committed
    step's ring circulations; dt: their interval; model: KUTTA_JOUKOWSKI, NORMAL or
    SUCTION_ANALOGY (module docstring); symmetric != 0: y = 0 is a mirror plane. A loop to be
    called at a kernel's top level.
    """
    nc = ring.shape[1] - 1
    ns = ring.shape[2] - 1
    ti.loop_config(serialize=settings.SERIAL_LIGHT)  # light (kernels/settings.py)
    for p in range(nc * ns):
        i = p // ns
        j = p % ns
        n = _normal(normal, p)
        f = ti.Vector([0.0, 0.0, 0.0])
        m = ti.Vector([0.0, 0.0, 0.0])
        le = ti.Vector([0.0, 0.0, 0.0])
        suction = 0.0
        if model == KUTTA_JOUKOWSKI:
            f, m = _ring_forces(p, i, j, nc, ns, rho, ring, mid, mid_d, u_ind, q0, vinf, gamma)
        else:
            f, m, le, suction = _panel_forces(p, i, j, nc, ns, rho, X, ring, mid, mid_d,
                                              u_ind, q0, vinf, gamma, normal, symmetric, model)
        dphi = gamma[p] - gamma_prev[p]
        if i > 0:
            dphi += gamma[p - ns] - gamma_prev[p - ns]
        fu = rho * 0.5 * dphi / dt * area[p] * n
        centre = ti.Vector([0.0, 0.0, 0.0])
        for k in ti.static(range(3)):
            centre[k] = 0.25 * (X[k, i, j] + X[k, i + 1, j] + X[k, i, j + 1] + X[k, i + 1, j + 1])
        # a branch, not an added zero: the flat wing's moments stay those of the code before
        # camber bit for bit (an unconditional sum let the compiler round them differently)
        if lift[0, p] != 0.0 or lift[1, p] != 0.0 or lift[2, p] != 0.0:
            for k in ti.static(range(3)):
                centre[k] += lift[k, p]
        f += fu
        m += centre.cross(fu)
        if suction != 0.0:
            # Polhamus: the suction turned onto the normal
            fs = suction * n
            f += fs
            m += le.cross(fs)
        for k in ti.static(range(3)):
            force[k, p] = f[k]
            moment[k, p] = m[k]
