"""The cambered wing against thin-airfoil theory, measured (docs/validation.md, the camber
rows; the tests in tests/test_camber.py assert them):

    python tools/camber_validation.py

Prints, at AR 60 with 16 cosine-spaced spanwise panels per semispan: the parabolic arc's
zero-lift angle at 1, 2, 4 and 8 chordwise panels against -2 h / c (h = 0.02 c); NACA 2412's at
1, 5, 10, 20 and 40 against -2.077 deg, with the observed orders of its changes; the lift
slope with and without camber; and the quasi-steady limit of an oscillating camber (AR 6)
against Theodorsen's |1 - C(k)|.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main() -> int:
    from taichi_flap.studies import thin_airfoil as ta

    print("parabolic arc h = 0.02 c: alpha_L0 / (-2 h / c) - 1 at nc = 1, 2, 4, 8:")
    for nc in (1, 2, 4, 8):
        a = ta.zero_lift_angle(nc, {"kind": "parabolic", "height": 0.02})
        print(f"  nc {nc:2d}: {math.degrees(a):.4f} deg, {a / -0.04 - 1.0:+.4%}")
    cam = {"kind": "naca4", "max": 0.02, "position": 0.4}
    a = {nc: ta.zero_lift_angle(nc, cam) for nc in (1, 5, 10, 20, 40)}
    print("NACA 2412: alpha_L0 against -2.077 deg:")
    for nc, v in a.items():
        print(f"  nc {nc:2d}: {math.degrees(v):.4f} deg, {math.degrees(v) / -2.077 - 1.0:+.3%}")
    d = [a[5] - a[10], a[10] - a[20], a[20] - a[40]]
    print("  observed orders:", ", ".join(f"{math.log2(d[i] / d[i + 1]):.2f}" for i in range(2)))
    flat = ta.steady_cl(10, 2.0)
    cambered = ta.steady_cl(10, 2.0, cam) - ta.steady_cl(10, 0.0, cam)
    print(f"lift slope, nc 10, 0-2 deg: cambered / flat - 1 = {cambered / flat - 1.0:+.3%}")
    ks = (0.04, 0.01, 0.0025)
    for k, e in zip(ks, ta.quasi_steady_errors(ks)):
        print(f"quasi-steady, k = {k}: error {e:.3%} of the amplitude, 2D |1 - C(k)| "
              f"{ta.theodorsen_deficiency(k):.3%}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
