"""Why the nascent wake row ends at a quarter of an interval's travel: a 2D study.

A two-dimensional version of the engine's scheme, in plain NumPy: a flat plate of nc lumped
vortices at the panels' quarter chords, collocation at three-quarter chord, the nascent wake
vortex at the shed offset f times one step's travel behind the trailing edge carrying the
current circulation change (implicit Kutta condition), older wake vortices convected with the
freestream (a planar, prescribed wake), and the lift from unsteady Bernoulli with the
panel-mean potential jump, as the 3D kernels do it. (With the offset 1, the root strip of an
AR 100 wing in the 3D engine gave the same Wagner numbers as this code to four digits.)

It prints the error against the exact 2D solutions, Wagner's indicial lift (R. T. Jones's
table of the exact function) and Theodorsen's plunge response, for several offsets f and
meshes. The Wagner error falls about as the square root of the mesh size whatever f, but
with f = 1 (the vorticity shed over a step put where the fluid carries the trailing-edge
line) it is twice that at f = 0.25, and for the plunge at k = 0.5 five times (32 % against
6 % at 4 panels). Katz & Plotkin (2001, sec. 13.10) recommend 0.2 to 0.3.

    python tools/shed_offset_2d.py
"""
from __future__ import annotations

import math

import numpy as np
from scipy.special import hankel2

# Wagner function, exact (from the Theodorsen-function integral), at Ut/c; source:
# shared/reference/uvlm.md, table 3.
WAGNER = {0.5: 0.6006, 1.0: 0.6693, 2.0: 0.7580, 5.0: 0.8750}


def plate_2d(nc: int, dt: float, steps: int, normal_wash, offset: float) -> np.ndarray:
    """CL at each step for a unit-chord plate at U = 1; normal_wash(t) is the velocity the bound
    vortices must induce at the collocation points (m/s, +z)."""
    dc = 1.0 / nc
    xb = (np.arange(nc) + 0.25) * dc
    xc = (np.arange(nc) + 0.75) * dc

    def w(xt, xs):          # +z velocity at xt of a unit clockwise vortex at xs (both on z = 0)
        return -1.0 / (2.0 * np.pi * (xt - xs))

    wx, wg = np.zeros(0), np.zeros(0)
    w_last, phi_prev = 0.0, np.zeros(nc)
    cl = np.zeros(steps)
    for n in range(steps):
        xs = 1.0 + offset * dt
        A = w(xc[:, None], xb[None, :]) - w(xc, xs)[:, None]
        rhs = normal_wash(n * dt) - w_last * w(xc, xs) - w(xc[:, None], wx[None, :]) @ wg
        b = np.linalg.solve(A, rhs)
        g = b.sum()
        phi = np.concatenate([[0.0], np.cumsum(b)[:-1]]) + 0.5 * b
        cl[n] = 2.0 * (g + np.sum(phi - phi_prev) * dc / dt)
        phi_prev = phi
        wx, wg = np.append(wx, xs), np.append(wg, w_last - g)
        w_last = g
        wx = wx + dt
    return cl


def wagner_errors(nc: int, per_chord: int, offset: float) -> dict:
    alpha = math.radians(1.0)
    dt = 1.0 / per_chord
    cl = plate_2d(nc, dt, int(6 * per_chord) + 1, lambda t: -alpha, offset)
    steady = 2 * math.pi * alpha
    return {s: cl[int(round(s * per_chord))] / steady / v - 1 for s, v in WAGNER.items()}


def theodorsen_errors(nc: int, k: float, per_period: int, offset: float) -> tuple[float, float]:
    h0, om = 0.02, 2.0 * k
    T = 2 * math.pi / om
    dt = T / per_period
    cl = plate_2d(nc, dt, 3 * per_period + 1, lambda t: h0 * om * math.cos(om * t), offset)
    t = np.arange(cl.size) * dt
    sel = t > t[-1] - T + 0.5 * dt
    M = np.stack([np.ones(sel.sum()), np.cos(om * t[sel]), np.sin(om * t[sel])], 1)
    _, a, b = np.linalg.lstsq(M, cl[sel], rcond=None)[0]
    phase = math.degrees(math.atan2(-b, a)) + 90.0       # relative to h = h0 sin(om t)
    C = hankel2(1, k) / (hankel2(1, k) + 1j * hankel2(0, k))
    ref = (math.pi * k * k - 2j * math.pi * k * C) * h0 / 0.5
    dph = (phase - math.degrees(np.angle(ref)) + 180.0) % 360.0 - 180.0
    return math.hypot(a, b) / abs(ref) - 1.0, dph


def main():
    offsets = (1.0, 0.5, 0.3, 0.25, 0.2)
    print("Wagner: CL(t)/CL_steady error, U dt = panel chord / 4")
    print(f"{'f':>5} {'nc':>3} " + " ".join(f"Ut/c={s:<4}" for s in WAGNER))
    for f in offsets:
        for nc in (4, 16):
            e = wagner_errors(nc, 4 * nc, f)
            print(f"{f:5.2f} {nc:3d} " + " ".join(f"{100 * v:+8.2f}%" for v in e.values()))
    print("\nTheodorsen plunge: amplitude error, phase error (deg), U dt = panel chord")
    for f in offsets:
        for nc in (4, 16):
            row = []
            for k in (0.1, 0.5):
                per = max(8, int(round(2 * math.pi / (2 * k) * nc)))
                ea, ep = theodorsen_errors(nc, k, per, f)
                row.append(f"k={k}: {100 * ea:+6.2f}% {ep:+6.2f}")
            print(f"{f:5.2f} {nc:3d}  " + "   ".join(row))


if __name__ == "__main__":
    main()
