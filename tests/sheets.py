"""A test lattice shared by the Biot-Savart and treecode checks: a rolled-up vortex sheet."""
import numpy as np


def rolled_up_sheet(nr, ns, chord=0.25, semispan=1.0, rows_per_chord=12, r0=0.0025, r1=0.012):
    """A wake lattice behind a semispan (y in [0, semispan], x downstream): (nr+1) x (ns+1)
    vertices on cosine-spaced strips, the outboard part wound round a tip vortex (more turns
    with age and towards its centre), a wavy downwash; elliptic ring strengths modulated
    along x; segments as the lattice emits them (kernels/lattice.py: each interior edge once
    with the difference of its rings), cores growing with age from r0 to r1. Returns the
    segments (seg_a, seg_b, seg_g, seg_c2), the vertices (3, nv) and their cores squared."""
    dx = chord / rows_per_chord
    x = dx * np.arange(nr + 1)
    eta = 0.5 * (1.0 - np.cos(np.pi * np.arange(ns + 1) / ns))
    X, Y = np.meshgrid(x, semispan * eta, indexing="ij")
    yc = 0.9 * semispan
    rho = Y - yc
    th = 3.0 * np.pi * (1.0 - np.exp(-X / (4.0 * chord))) * np.exp(-np.abs(rho) / (0.08 * semispan))
    Z = (rho * np.sin(th) - 0.05 * X
         + 0.05 * np.sin(2.0 * np.pi * X / (3.0 * chord)) * (0.3 + eta[None, :]))
    V = np.stack([X + 0.02 * np.sin(th), yc + rho * np.cos(th), Z])
    xm = 0.5 * (x[1:] + x[:-1])
    em = 0.5 * (eta[1:] + eta[:-1])
    G = (np.sqrt(1.0 - em ** 2)[None, :]
         * (1.0 + 0.4 * np.sin(2.0 * np.pi * xm / (3.0 * chord)))[:, None])
    Gp = np.zeros((nr + 2, ns + 2))
    Gp[1:-1, 1:-1] = G
    core2 = r0 ** 2 + (r1 ** 2 - r0 ** 2) * x / x[-1]
    sa = np.hstack([V[:, :, :-1].reshape(3, -1), V[:, :-1, :].reshape(3, -1)])
    sb = np.hstack([V[:, :, 1:].reshape(3, -1), V[:, 1:, :].reshape(3, -1)])
    sg = np.concatenate([(Gp[1:, 1:-1] - Gp[:-1, 1:-1]).ravel(),
                         (Gp[1:-1, :-1] - Gp[1:-1, 1:]).ravel()])
    sc = np.concatenate([np.repeat(core2, ns), np.repeat(0.5 * (core2[:-1] + core2[1:]), ns + 1)])
    keep = sg != 0.0
    seg = tuple(np.ascontiguousarray(a[..., keep]) for a in (sa, sb, sg, sc))
    return seg, np.ascontiguousarray(V.reshape(3, -1)), np.repeat(core2, ns + 1)
