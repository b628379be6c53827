"""Panel loads: Kutta-Joukowski on every bound segment plus the unsteady term, or their
normal part only.

Following Simpson, Palacios & Murua (2013, J. Aircraft 50(6), eqs. 21-24), the force on wing
panel p of ring circulation G_p is

    F_p = rho G_p sum_s (U_s x l_s) + rho (d phi_p/dt) A_p n_p,

where s runs over the ring's bound segments in traversal order (l_s their vectors), U_s is the
velocity of the air relative to the segment at its midpoint (freestream + induced - motion),
and the unsteady term acts along the normal towards which a positive G lifts (the ring is
clockwise about n_p, so the potential jump across the panel is positive). The aft segment of
a trailing-edge ring is not bound: it cancels against the nascent wake row. Shared segments
receive the difference of their rings' strengths through the sum over panels.

phi_p is the potential jump at the middle of panel (i, j), (G_ij + G_i-1,j) / 2 with G_-1,j = 0,
as in Katz & Plotkin (2001, sec. 13.12), rather than the ring's own G_ij: the bound vortex of
the panel sits at its quarter chord, so the ring value over-counts the jump on the panel's
front part. Over a flat plate the ring value puts the centre of each panel's vorticity at the
panel's leading edge, the mid value at its middle (for one panel the ring value gives 4/3 of
the exact integral of the potential jump over a steady flat-plate loading, 3 c G / 4, the mid
value 2/3). Both converge to the same load as the chordwise mesh is refined.

Two load models (``normal`` a runtime flag):

- Kutta-Joukowski (normal = 0): F_p as above, the whole force rho G (U x l) of every bound
  segment, which keeps its part in the plane of the wing (leading-edge suction, and with it
  the induced drag of the near field);
- normal (normal = 1): only the pressure jump across each panel, acting along its normal,

      F_p = [rho G_p sum_s (U_s x l_s) . n_p + rho (d phi_p/dt) A_p] n_p,

  each segment's force projected on the normal of the ring it belongs to, applied at the
  same midpoint (the moments change with the forces, not the points they act at). For a flat wing (U_s x l_s) . n_p
  = U_s . (l_s x n_p) keeps only the velocity along the wing's surface, and this is the
  pressure jump of a vortex-ring panel in Katz & Plotkin (2001, sec. 13.12),
  rho [(U + u_w) . tau_i dG/dc + (U + u_w) . tau_j dG/db + dG/dt]: the wing's own induced
  velocity is normal to a flat wing at its midpoints, so it drops out. It carries no leading-edge suction: the force of a
  thin plate whose flow separates at the leading edge (Polhamus's analogy) rather than of
  an attached flow.

The midpoints and their numbering are those of kernels/geometry.py (midpoint_loops).
"""
import taichi as ti

from . import settings


@ti.func
def _kj(rho_g, vinf: ti.template(), u_ind: ti.template(), mid: ti.template(),
        mid_d: ti.template(), q, a, b, n, normal):
    """rho G (U x l) for the segment a -> b with midpoint index q, or its part along the
    panel normal n when normal != 0; returns (force, moment about the origin)."""
    U = ti.Vector([vinf[0] + u_ind[0, q] - mid_d[0, q], vinf[1] + u_ind[1, q] - mid_d[1, q],
                   vinf[2] + u_ind[2, q] - mid_d[2, q]])
    f = rho_g * U.cross(b - a)
    if normal != 0:
        f = f.dot(n) * n
    r = ti.Vector([mid[0, q], mid[1, q], mid[2, q]])
    return f, r.cross(f)


@ti.func
def load_loop(X: ti.template(), lift: ti.template(), ring: ti.template(), mid: ti.template(), mid_d: ti.template(),
              u_ind: ti.template(), q0, vinf: ti.template(), gamma: ti.template(),
              gamma_prev: ti.template(), normal: ti.template(), area: ti.template(), rho, dt,
              normal_only, force: ti.template(), moment: ti.template()):
    """Per-panel force (3, npan), N, and its moment about the aero-frame origin (3, npan), N m.

    X: (3, nc+1, ns+1) the flat panel vertices and lift (3, npan) the camber's lift of each
    panel's centre off them (kernels/geometry.py); ring: ring vertices; mid, mid_d, u_ind: the bound
    segments' midpoints (from column q0 on, kernels/geometry.py), their velocities and the
    induced velocity there; vinf: (3,) freestream; gamma, gamma_prev: this and the committed
    step's ring circulations; dt: their interval; normal_only != 0: the normal load model
    (module docstring). A loop to be called at a kernel's top level.
    """
    nc = ring.shape[1] - 1
    ns = ring.shape[2] - 1
    ti.loop_config(serialize=settings.SERIAL_LIGHT)  # light (kernels/settings.py)
    for p in range(nc * ns):
        i = p // ns
        j = p % ns
        rho_g = rho * gamma[p]
        n = ti.Vector([normal[0, p], normal[1, p], normal[2, p]])
        v00 = ti.Vector([ring[0, i, j], ring[1, i, j], ring[2, i, j]])
        v01 = ti.Vector([ring[0, i, j + 1], ring[1, i, j + 1], ring[2, i, j + 1]])
        v11 = ti.Vector([ring[0, i + 1, j + 1], ring[1, i + 1, j + 1], ring[2, i + 1, j + 1]])
        v10 = ti.Vector([ring[0, i + 1, j], ring[1, i + 1, j], ring[2, i + 1, j]])
        f, m = _kj(rho_g, vinf, u_ind, mid, mid_d, q0 + i * ns + j, v00, v01, n, normal_only)
        f2, m2 = _kj(rho_g, vinf, u_ind, mid, mid_d, q0 + nc * ns + i * (ns + 1) + j + 1, v01,
                     v11, n, normal_only)
        f3, m3 = _kj(rho_g, vinf, u_ind, mid, mid_d, q0 + nc * ns + i * (ns + 1) + j, v10,
                     v00, n, normal_only)
        f += f2 + f3
        m += m2 + m3
        if i < nc - 1:
            f4, m4 = _kj(rho_g, vinf, u_ind, mid, mid_d, q0 + (i + 1) * ns + j, v11, v10, n,
                         normal_only)
            f += f4
            m += m4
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
        for k in ti.static(range(3)):
            force[k, p] = f[k]
            moment[k, p] = m[k]
