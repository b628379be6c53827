"""How long the body block's multipliers describe the flight (issue 27, item 3, begun): fly
+-delta along the body block's leading eigenvector, split the response into its odd
(linear) and even (second-order) parts, and compare the odd part with M^n delta.

    python tools/linear_window.py [--delta 1e-4] [--periods 4] [--workers 2]

Everything in double precision with the direct sum (the roll-up's mixed precision would put
its own 1e-5-deg noise into the differences). First the body block M of
scenes/periodic_flight.yaml (studies/stability.py: central differences with steps 1e-3 of
each state's scale, 8 flights); then three flights of --periods periods released at the
orbit's state s0 and at s0 +- delta Re(v) (v the leading eigenvector, in the states' units,
normalised in their scales). At the end of period n the states' departures from the
reference give odd_n = (p - m) / 2 and even_n = (p + m) / 2 - ref, in the states' scales;
the prediction is M^n delta Re(v). The three flights resume from the release, the warm-up
flown once (studies/stability.release_of). Printed per period: |odd|, |M^n delta Re(v)|, their
relative difference, |even| and the ratio even / odd.

With --whole, the prediction is the whole system's instead: the body's unit departures
carried along the flight by the whole state's tangent map (studies/full_state.tangent_along,
2 x 4 + 1 flights a period), Phi_n, against the same flights released at the section (just
after the first recorded step) at s0 +- delta d, d the real part of Phi_1's leading
eigenvector; Phi_1^n d, the section's body block, is printed beside it.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "scenes" / "periodic_flight.yaml"
DOUBLE = {"wake": {"rollup_precision": "double", "method": "direct"}}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--delta", type=float, default=1e-4,
                    help="the perturbation, a fraction of the states' scales")
    ap.add_argument("--periods", type=int, default=4)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--whole", action="store_true",
                    help="predict with the whole system's tangent along the flight")
    args = ap.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    if args.whole:
        return whole(args)
    from taichi_flap import scene
    from taichi_flap.studies import runner, stability

    sc = scene.load(SCENE, DOUBLE)
    ex = runner.executor_for(args.workers)
    block = stability.multipliers_of(sc, ex, 1e-3)
    M = np.array(block["jacobian"])
    scale = np.array(block["steps"]) / block["fd_step"]          # the states' scales
    lead = block["modes"][0]
    v = np.array([complex(*lead["vector"][k]) for k in block["states"]])
    d0 = args.delta * np.real(v) / np.linalg.norm(np.real(v) / scale)
    sc, template, s0 = stability.release_of(sc, ex)
    threads = getattr(ex, "threads", None)
    futures = [ex.submit(stability.resumed_states, (sc, template, s, args.periods, threads))
               for s in (s0, s0 + d0, s0 - d0)]
    for _ in ex.as_completed(futures):
        pass
    ref, plus, minus = (np.array(f.result()) for f in futures)
    ex.close()
    mus = ", ".join(f"{m['abs']:.4f}" for m in block["modes"])
    print(f"body block: |mu| {mus}; delta {args.delta:g} of the scales along Re(v) of "
          f"|mu| = {lead['abs']:.4f}")
    print(" n   |odd|        |M^n d|      odd vs M^n d   |even|       even / odd")
    pred = d0.copy()
    for n in range(len(ref)):
        pred = M @ pred
        odd = 0.5 * (plus[n] - minus[n]) / scale
        even = (0.5 * (plus[n] + minus[n]) - ref[n]) / scale
        p = pred / scale
        print(f"{n + 1:2d}  {np.linalg.norm(odd):11.4e}  {np.linalg.norm(p):11.4e}  "
              f"{np.linalg.norm(odd - p) / np.linalg.norm(p):12.3f}   "
              f"{np.linalg.norm(even):11.4e}  {np.linalg.norm(even) / np.linalg.norm(odd):10.3f}")
    return 0


def whole(args) -> int:
    """The flights against the whole system's tangent along the flight (--whole)."""
    from taichi_flap.studies import full_state as fs, runner

    ex = runner.executor_for(args.workers)
    tangent = fs.tangent_along(str(SCENE), ex, None, args.periods)
    phi = [np.array(t["body_response"]) for t in tangent["periods"]]
    lam, vec = np.linalg.eig(phi[0])
    lead = int(np.argmax(np.abs(lam)))
    d = np.real(vec[:, lead]) / np.linalg.norm(np.real(vec[:, lead]))
    sc, start, lay, s0 = fs.orbit_section(str(SCENE))
    e = np.zeros(lay.size)
    e[:lay.n_body] = args.delta * d
    threads = getattr(ex, "threads", None)
    futures = [ex.submit(fs.states_along, (str(SCENE), None, s, start, lay, threads,
                                           args.periods)) for s in (s0, s0 + e, s0 - e)]
    for _ in ex.as_completed(futures):
        pass
    ref, plus, minus = ([x[:lay.n_body] for x in f.result()] for f in futures)
    ex.close()
    print(f"whole system along the flight ({tangent['flights']} flights); delta "
          f"{args.delta:g} along Re(v) of Phi_1's |mu| = {abs(lam[lead]):.4f}")
    print(" n   |odd|/delta  |Phi_n d|    odd vs Phi_n d  |Phi_1^n d|   even / odd")
    block = d.copy()
    for n in range(args.periods):
        block = phi[0] @ block
        odd = 0.5 * (plus[n] - minus[n]) / args.delta
        even = (0.5 * (plus[n] + minus[n]) - ref[n]) / args.delta
        p = phi[n] @ d
        print(f"{n + 1:2d}  {np.linalg.norm(odd):11.4e}  {np.linalg.norm(p):11.4e}  "
              f"{np.linalg.norm(odd - p) / np.linalg.norm(p):12.4f}    "
              f"{np.linalg.norm(block):11.4e}  {np.linalg.norm(even) / np.linalg.norm(odd):8.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
