"""The camber lines of taichi_flap/engine/camber.py drawn (docs/images/camber_lines.png): the
parabolic arc, NACA 2412 and the paper's two-plane airfoil (Fig. 11) at three sharpnesses, with
its two planes, and flat when the planes coincide.

    python tools/camber_lines.py [-o docs/images/camber_lines.png]
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("-o", "--out", default=str(ROOT / "docs" / "images" / "camber_lines.png"))
    args = ap.parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from taichi_flap.engine import camber, wing

    C = camber.constant
    pf = wing.rectangle(6.0, 1.0)
    X, frac = wing.mesh(pf, 4, 3)
    xi = np.linspace(0.0, 1.0, 401)

    def z(cam):
        s = camber.Sampler(cam, X, frac)
        return np.real(s.height(xi, np.full_like(xi, 0.5), cam.values(0.0)[0]))

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7.0, 5.6), gridspec_kw={"height_ratios": [1, 2]})
    a1.plot(xi, z(camber.Camber("parabolic", {"height": C(0.05)})), label="parabolic, h = 0.05 c")
    a1.plot(xi, z(camber.Camber("naca4", {"max": C(0.02), "position": C(0.4)})),
            label="NACA 2412 (m = 0.02, p = 0.4)")
    a1.axhline(0.0, color="0.6", lw=0.6)
    a1.set_ylabel("z / c")
    a1.set_ylim(-0.01, 0.07)
    a1.legend(fontsize=8, loc="upper right")
    fold, front, rear = 0.45, math.radians(15.0), math.radians(20.0)
    for w, style in ((1.0, "C0-"), (3.0, "C1-"), (20.0, "C2-")):
        cam = camber.Camber("two_plane", {"front": C(front), "rear": C(rear), "fold_root": C(fold),
                                          "fold_tip": C(fold), "sharpness": C(w)})
        a2.plot(xi, z(cam), style, label=f"two_plane, sharpness {w:g}")
    a2.plot([0.0, fold, 1.0], [-math.tan(front) * fold, 0.0, -math.tan(rear) * (1 - fold)],
            "k:", lw=1, label="front and rear planes (15, 20 deg)")
    flat = camber.Camber("two_plane", {"front": C(0.2), "rear": C(-0.2), "fold_root": C(fold),
                                       "fold_tip": C(fold), "sharpness": C(3.0)})
    a2.plot(xi, z(flat) - 0.25, "0.4", lw=1, label="planes coincide (front 11.5, rear -11.5 "
                                                   "deg): flat (shifted down)")
    a2.axhline(0.0, color="0.6", lw=0.6)
    a2.plot([fold], [0.0], "ko", ms=3)
    a2.annotate("fold", (fold, 0.0), (fold + 0.03, 0.01), fontsize=8)
    a2.set_aspect("equal")
    a2.set_xlabel("x / c (chord fraction from the leading edge)")
    a2.set_ylabel("z / c")
    a2.legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    out = Path(args.out)
    tmp = out.with_name(out.stem + ".tmp.png")
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    tmp.replace(out)
    print(out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
