"""Influence matrix of the wing's vortex rings on its collocation points.

A[i, p] is the normal velocity n_i . v at collocation point i induced by ring p with unit
circulation (m/s per m^2/s, i.e. 1/m), including the image ring when the plane y = 0 is a
symmetry plane. A trailing-edge ring (row nc-1) carries the nascent wake row with it: by the
Kutta condition that row has the same strength, so the ring's aft segment cancels the row's
leading one and the pair acts as one loop that runs out to the shed line (Katz & Plotkin
2001, sec. 13.12, here with the implicit nascent row).

The rings share their segments, so the matrix is assembled from the normal velocities
W[i, s] of the wing block's segments s (kernels/lattice.py: ring rows [0, nc+1), the wing
and its nascent row) with unit strength: each segment is evaluated once instead of once per
ring it bounds (115 evaluations a point instead of 180 for 4 x 10 panels, towards half as
many on fine meshes). With the block's numbering,
spanwise segment (L, j) = L*ns + j from V(L, j) to V(L, j+1) and chordwise segment (r, j) =
(nc+2)*ns + r*(ns+1) + j from V(r, j) to V(r+1, j), ring (r, j), traversed leading edge,
right side, aft edge, left side, is

    + sp(r, j) + ch(r, j+1) - sp(r+1, j) - ch(r, j),

and a trailing-edge ring with its nascent row is + sp(nc-1, j) + ch(nc-1, j+1) + ch(nc, j+1)
- sp(nc+1, j) - ch(nc, j) - ch(nc-1, j).

A row is computed ROW_BLOCK segments at a time into a local buffer, which is then stored.
Taichi 1.7's CPU code reloads every array argument's address from the argument list after
each store to an array (LLVM cannot tell that the store does not hit the list), so a loop
that stores W[i, s] at every segment is not vectorised. Measured here on one thread (840
points x 115 segments with their images): 8.7e7 evaluations/s storing each, 2.5e8 as a plain
sum (no stores), 1.35e8 through a buffer of 32 (1.05e8 with 16, 1.14e8 with 64). In a
tethered butterfly period the evaluation's parallel loop took 0.19 ms at its cheapest steps
instead of 0.25, with the same numbers to the bit (tools/same_loads.py, all shipped scenes).
"""
import taichi as ti

from . import settings

from .biot_savart import FOUR_PI_INV, mirrored_pair_velocity, segment_velocity

# segments a row computes into a local buffer before storing them (influence_row)
ROW_BLOCK = 32


@ti.func
def influence_row(i, seg_a: ti.template(), seg_b: ti.template(), seg_c2: ti.template(),
                  colloc: ti.template(), normal: ti.template(), n_block, symmetric,
                  W: ti.template()):
    """Row i of W (npan, >= n_block): the normal velocity at collocation point i of each
    wing-block segment (seg_a, seg_b (3, ...), cores seg_c2, from slot 0) with unit strength,
    1/m. colloc, normal: (3, >= npan); a collocation point has no core of its own. The body
    of a parallel task (kernels/fused.py)."""
    px = colloc[0, i]
    py = colloc[1, i]
    pz = colloc[2, i]
    nx = normal[0, i]
    ny = normal[1, i]
    nz = normal[2, i]
    # ROW_BLOCK segments at a time into a local buffer, which cannot alias the argument list
    # (module docstring: a store to W in the loop would keep it from vectorising)
    for q in range((n_block + ROW_BLOCK - 1) // ROW_BLOCK):
        s0 = q * ROW_BLOCK
        s1 = ti.min(s0 + ROW_BLOCK, n_block)
        buf = ti.Vector.zero(ti.f64, ROW_BLOCK)
        # the inner loops vectorise over segments (the symmetry test stays outside them)
        if symmetric != 0:
            for s in range(s0, s1):
                vx, vy, vz = mirrored_pair_velocity(px, py, pz, seg_a, seg_b, s, 1.0,
                                                    seg_c2[s])
                buf[s - s0] = nx * vx + ny * vy + nz * vz
        else:
            for s in range(s0, s1):
                vx, vy, vz = segment_velocity(px, py, pz, seg_a[0, s], seg_a[1, s],
                                              seg_a[2, s], seg_b[0, s], seg_b[1, s],
                                              seg_b[2, s], 1.0, seg_c2[s])
                buf[s - s0] = nx * vx + ny * vy + nz * vz
        for s in range(s0, s1):
            W[i, s] = FOUR_PI_INV * buf[s - s0]


@ti.func
def assemble_loop(nc, ns, W: ti.template(), A: ti.template()):
    """A (npan, npan) from W (module docstring). A loop to be called at a kernel's top
    level."""
    npan = nc * ns
    ch0 = (nc + 2) * ns
    ti.loop_config(serialize=settings.SERIAL_LIGHT)  # light (kernels/settings.py)
    for i, p in ti.ndrange(npan, npan):
        r = p // ns
        j = p % ns
        c = ch0 + r * (ns + 1) + j
        a = W[i, r * ns + j] + W[i, c + 1] - W[i, c]
        if r < nc - 1:
            a -= W[i, (r + 1) * ns + j]
        else:
            c2 = c + ns + 1   # chordwise segments of the nascent row
            a += W[i, c2 + 1] - W[i, c2] - W[i, (nc + 1) * ns + j]
        A[i, p] = a
