"""Influence matrix of the wing's vortex rings on its collocation points.

A[i, p] is the normal velocity n_i . v at collocation point i induced by ring p with unit
circulation (m/s per m^2/s, i.e. 1/m), including the image ring when the plane y = 0 is a
symmetry plane. A trailing-edge ring (row nc-1) carries the nascent wake row with it: by the
Kutta condition that row has the same strength, so the ring's aft segment cancels the row's
leading one and the pair acts as one loop that runs out to the last shed line
(Katz & Plotkin 2001, sec. 13.12, here with the implicit nascent row).
"""
import taichi as ti

from .biot_savart import FOUR_PI_INV, segment_velocity


@ti.func
def _add(px, py, pz, a, b, rc4, symmetric):
    vx, vy, vz = segment_velocity(px, py, pz, a[0], a[1], a[2], b[0], b[1], b[2], 1.0, rc4)
    v = ti.Vector([vx, vy, vz])
    if symmetric != 0:
        wx, wy, wz = segment_velocity(px, -py, pz, a[0], a[1], a[2], b[0], b[1], b[2], 1.0, rc4)
        v += ti.Vector([wx, -wy, wz])
    return v


@ti.func
def influence_loop(ring: ti.template(), shed_line: ti.template(), colloc: ti.template(),
                   normal: ti.template(), rc4, symmetric, A: ti.template()):
    """Fill A (npan, npan). ring: (3, nc+1, ns+1) ring vertices; shed_line: (3, ns+1) the end
    of the nascent row; colloc, normal: (3, npan), panel p = r*ns + s. Loops to be called at
    a kernel's top level (kernels/fused.py)."""
    nc = ring.shape[1] - 1
    ns = ring.shape[2] - 1
    npan = nc * ns
    for i, p in ti.ndrange(npan, npan):
        px = colloc[0, i]
        py = colloc[1, i]
        pz = colloc[2, i]
        r = p // ns
        s = p % ns
        v00 = ti.Vector([ring[0, r, s], ring[1, r, s], ring[2, r, s]])
        v01 = ti.Vector([ring[0, r, s + 1], ring[1, r, s + 1], ring[2, r, s + 1]])
        v11 = ti.Vector([ring[0, r + 1, s + 1], ring[1, r + 1, s + 1], ring[2, r + 1, s + 1]])
        v10 = ti.Vector([ring[0, r + 1, s], ring[1, r + 1, s], ring[2, r + 1, s]])
        v = _add(px, py, pz, v00, v01, rc4, symmetric)
        v += _add(px, py, pz, v01, v11, rc4, symmetric)
        v += _add(px, py, pz, v10, v00, rc4, symmetric)
        if r == nc - 1:
            w1 = ti.Vector([shed_line[0, s + 1], shed_line[1, s + 1], shed_line[2, s + 1]])
            w0 = ti.Vector([shed_line[0, s], shed_line[1, s], shed_line[2, s]])
            v += _add(px, py, pz, v11, w1, rc4, symmetric)
            v += _add(px, py, pz, w1, w0, rc4, symmetric)
            v += _add(px, py, pz, w0, v10, rc4, symmetric)
        else:
            v += _add(px, py, pz, v11, v10, rc4, symmetric)
        A[i, p] = FOUR_PI_INV * (normal[0, i] * v[0] + normal[1, i] * v[1] + normal[2, i] * v[2])
