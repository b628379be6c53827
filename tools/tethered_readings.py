"""The tethered experiment (Senda et al., secs. 2.5-2.6) under several readings of its
unpublished angle conventions: what each reading does to the wing's incidence and to the
sensor's L, D and M, under each of the three load models.

    python tools/tethered_readings.py [STEPS_PER_PERIOD] [--readings A,B,...]
                                      [--loads normal,kutta_joukowski,suction_analogy]
                                      [--no-glide] [--glide-all]

STEPS_PER_PERIOD: default 200 (a multiple of the scene's 20 wake rows a period; the shipped
scene runs 1000). Everything else is scenes/tethered.yaml's: 2 warm-up periods, 1 recorded
period, 4 x 10 panels, the reconstructed joint trajectories (beta, th_a, eta, th). Each
variant is the scene's mapping with a few keys changed (its `output` block dropped), parsed
by scene.parse and run by flight.run. Nothing is fitted to the paper's numbers.

The paper gives theta_t = 28.1 deg and a feathering angle theta from -10 to +20 deg, but not
what either is measured from, nor the sign of theta, nor the point the sensor's M is taken
about. The readings:

- A (the shipped scene): theta_t is the thorax body axis pitched 28.1 deg nose up from the
  horizontal; theta is the model's joint angle, from the body axis (th: mean 5, sin -15 deg,
  leading edge up positive: pronated, leading edge down, in the downstroke).
- B: the same pitch, but the chord angle itself is theta (feathering measured from the
  horizontal, as a camera in the lab frame would see it): th offset by -28.1 deg (mean -23.1;
  exact with the wing level, beta = eta = 0, approximate when it is rolled).
- C: pitch 0 (theta_t taken as something other than the body's pitch), feathering from the
  body axis (= from the horizontal here).
- D1: theta_t is the stroke-plane angle from the horizontal, the usual convention of insect
  flight (and Sunada et al.'s reading of a butterfly's thoracic angle as the inclination of
  its stroke plane). The model's stroke plane (beta turns about the body axis x_B) is normal
  to the body axis, so the body axis is pitched 90 - 28.1 = 61.9 deg (the same as reading
  theta_t as the body axis's angle from the vertical). Feathering from the body axis.
- D2: pitch 28.1 deg, but theta > 0 is the leading edge *down* (the paper gives no sign);
  keeping the physical pronation in the downstroke, the paper's +20 is the downstroke's and
  -10 the upstroke's extreme: th = -theta, mean -5, sin -15 (the chord 10 deg lower than A
  through the whole stroke).
- D3: D1's stroke plane with B's feathering: the chord angle itself is theta (th offset by
  -61.9 deg).
- A glide (the shipped reading without flapping): beta held at its mean (its cos and sin
  lists zeroed), every other joint as in A; "normal" loads only. --glide-all adds the same
  row for every reading.

The half model cannot let the wing cross its mirror plane y = 0 (butterfly/coupled.py stops there). With
the wing joint 4 mm beside the body axis (taichi_flap/butterfly/preset.py's choice, not the
paper's), readings B, D2 and D3 swing the root trailing edge through it near the top of the
stroke (a raised, pronated wing's trailing edge turns towards the other wing: the clap the
half model cannot represent). Before running, the clearance (the least y of the wing's mesh
over a period, 400 instants) is computed; a reading with less than 0.5 mm of it (the shipped
A has 0.85 mm) is run with the joint moved out along y_B to the nearest mm that gives 1 mm
(the planform, the masses and everything else unchanged, so the tip moves out as much), and
reading A is run again at that joint as its control: compare B with the "A" row of the same
jy, not with the shipped A. The moved geometry is no longer the preset's (y_tip = 49 mm).

Each row: the reading, its pitch and feathering reference, the joint's y (jy, mm), the load
model; the wing's incidence at mid-downstroke (below); the mean and the peak (max) over the
recorded period of L and D (mN) and M (uN m, head up, about the thorax centre of mass, as
coupled.sensor reports it), the phase t/T of the peak L (0 at the top of the stroke, the
reversal at about 0.573); M about the wing joint (Mj: the multibody model's joint_W; mean and
peak); inL%: the largest inertial part of L over the largest |L| (records.summarise's
inertial_peak_fraction_L; the paper: "up to 20 % of the maximum of L"); s: the run's wall
time.

Incidence. Frames of taichi_flap.butterfly.multibody: inertial I with x forward (the head's way), z
up; the mainstream blows along -x_I. The wing frame W: span along +y_W, the chord from the
leading edge aft along -x_W, z_W dorsal. At mid-downstroke (the instant t* at which beta
passes its mean, 20 deg, going down; found on the scene's beta series of reading A, the same
for every reading), the left wing's flat mesh (coupled.wing_mesh) is placed by the poses of
q(t*) (multibody.poses: x = P.p_W + P.R_W X_W); at mid-span (halfway along the mesh's
spanwise stations from the root) the chord c runs from the leading edge to the trailing edge,
s = y_W is the span direction and n = s x c / |c| the dorsal normal. A direction u of the
air relative to the wing is projected on the wing's chordwise plane (normal to s) and the
incidence is atan2(u . n, u . c): positive when the air meets the wing's ventral (lower)
face, i.e. leading edge up relative to the flow (for beta = eta = 0 it is pitch + th).
`inc` takes u = the mainstream's direction (-1, 0, 0) (the geometric incidence of the
chord to the stream); `inc_eff` takes u = mainstream minus the wing's own velocity at the
mid-span quarter chord (the joints' rates at t*; no induced velocity): with the flapping's.
The glide row's t* is the flapping beta's.

M about the wing joint: the sensor's force (F_x, F_z) = (-D, L) and its moment M about the
thorax centre p_B moved to the joint p_W: M_j = M + d_x L + d_z D with d = p_B - p_W in I
(head-up moment, the joint 1 mm ahead of and 3 mm above the thorax centre in B), sample by
sample over the recorded period.
"""
from __future__ import annotations

import argparse
import copy
import dataclasses
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

SCENE = ROOT / "scenes" / "tethered.yaml"
LOADS = ("normal", "kutta_joukowski", "suction_analogy")
PITCH = 28.1
# the wing's least clearance from the mirror plane y = 0 (m): below TRIGGER the joint is moved
# out to the nearest mm that gives MARGIN (the shipped A has 0.85 mm)
TRIGGER, MARGIN = 0.5e-3, 1.0e-3
# Senda et al., sec. 2.6: mean L, D (N) and M (N m) per flapping cycle
PAPER = {"experiment": (0.3e-3, 1.8e-3, 0.14e-3), "paper's model": (0.7e-3, 1.3e-3, 0.04e-3)}


@dataclass(frozen=True)
class Reading:
    key: str
    pitch_deg: float         # thorax.pitch_deg
    th_offset_deg: float     # added to the scene's th mean
    th_ref: str              # what theta is measured from, in words
    th_flip: bool = False    # theta > 0 leading edge down: th mean negated (pronation kept)


READINGS = (
    Reading("A", PITCH, 0.0, "body axis"),
    Reading("B", PITCH, -PITCH, "horizontal"),
    Reading("C", 0.0, 0.0, "body axis"),
    Reading("D1", 90.0 - PITCH, 0.0, "body axis"),
    Reading("D2", PITCH, 0.0, "body, LE-down +", th_flip=True),
    Reading("D3", 90.0 - PITCH, -(90.0 - PITCH), "horizontal"),
)


def variant(base: dict, r: Reading, loads: str, spp: int, glide: bool) -> dict:
    """The scene mapping of one reading and load model (base is not modified)."""
    d = copy.deepcopy(base)
    d.pop("output", None)
    d["name"] = f"tethered-{r.key}{'-glide' if glide else ''}-{loads}"
    d["loads"] = loads
    d.setdefault("time", {})["steps_per_period"] = spp
    d.setdefault("thorax", {})["pitch_deg"] = r.pitch_deg
    th = d["kinematics"]["joints"]["th"]
    mean = float(th.get("mean", 0.0))
    th["mean"] = (-mean if r.th_flip else mean) + r.th_offset_deg
    if glide:
        beta = d["kinematics"]["joints"]["beta"]
        for k in ("cos", "sin"):
            if k in beta:
                beta[k] = [0.0] * len(beta[k])
    return d


def mid_downstroke(beta) -> float:
    """t* in [0, T): beta passes its mean going down (bisection on the Fourier series)."""
    T = beta.period
    t = np.linspace(0.0, T, 2001)
    v = np.array([beta(x)[0] for x in t]) - beta.mean
    i = int(np.flatnonzero((v[:-1] > 0.0) & (v[1:] <= 0.0))[0])
    a, b = t[i], t[i + 1]
    for _ in range(60):
        m = 0.5 * (a + b)
        a, b = (m, b) if beta(m)[0] - beta.mean > 0.0 else (a, m)
    return 0.5 * (a + b)


def incidence(sc, t: float) -> tuple[float, float]:
    """(geometric, effective) incidence of the left wing's mid-span chord at t, deg (module
    docstring: frames, sign)."""
    from taichi_flap.butterfly import config, coupled
    from taichi_flap.butterfly import multibody as mb

    q, qd = np.zeros(mb.NQ), np.zeros(mb.NQ)
    q[:3] = sc.thorax                                      # held still: qd[:3] = 0
    for k, name in enumerate(config.JOINTS):
        q[3 + k], qd[3 + k], _ = sc.joints[name](t)
    P = mb.poses(sc.model, q)
    X_W, _ = coupled.wing_mesh(sc)                          # (3, nc+1, ns+1) in W
    y = X_W[1, 0, :]                                       # stations from the root
    y_mid = 0.5 * (y[0] + y[-1])
    at = lambda row: np.array([np.interp(y_mid, X_W[1, row, :], X_W[k, row, :])
                               for k in range(3)])         # noqa: E731
    le, te = (P.p_W + P.R_W @ at(0)), (P.p_W + P.R_W @ at(-1))
    c = te - le
    c /= np.linalg.norm(c)
    s = P.R_W[:, 1]                                        # y_W in I
    n = np.cross(s, c)                                     # dorsal (z_W for a flat wing)
    quarter = le + 0.25 * (te - le)
    v_wing = mb.point_jacobian(P, "W", quarter) @ qd
    stream = np.array([-sc.speed, 0.0, 0.0])
    # frame I (x forward, z up; the mainstream along -x). The air's direction u relative to
    # the wing, projected on the chordwise plane (normal to the span s), against the chord c
    # (leading edge to trailing edge) and the dorsal normal n: positive when the air meets the
    # ventral face (leading edge up into the flow); pitch + th for a level wing

    def angle(u):
        u = u - (u @ s) * s
        return math.degrees(math.atan2(u @ n, u @ c))
    return angle(stream / sc.speed), angle(stream - v_wing)


def clearance(sc, n: int = 400) -> float:
    """The least y (m) of the left wing's mesh over a period (n instants): < 0 crosses the
    half model's mirror plane."""
    from taichi_flap.butterfly import config, coupled
    from taichi_flap.butterfly import multibody as mb

    X_W = coupled.wing_mesh(sc)[0].reshape(3, -1)
    q = np.zeros(mb.NQ)
    q[:3] = sc.thorax
    low = math.inf
    for t in np.linspace(0.0, sc.period, n, endpoint=False):
        for k, name in enumerate(config.JOINTS):
            q[3 + k] = sc.joints[name](t)[0]
        P = mb.poses(sc.model, q)
        low = min(low, float((P.R_W[1] @ X_W).min() + P.p_W[1]))
    return low


def with_joint_y(sc, y: float):
    """sc with the wing joint at y (m) beside the body axis (planform, masses unchanged)."""
    j = np.array(sc.model.joint_W, dtype=float)
    j[1] = y
    return dataclasses.replace(sc, model=dataclasses.replace(sc.model, joint_W=j))


def joint_offset(sc) -> np.ndarray:
    """d = p_B - p_W (3,) in I, m, at the held thorax."""
    from taichi_flap.butterfly import multibody as mb

    q = np.zeros(mb.NQ)
    q[:3] = sc.thorax
    P = mb.poses(sc.model, q)
    return P.p_B - P.p_W


def fly(sc, t_star: float) -> dict:
    from taichi_flap.butterfly import flight

    t0 = time.perf_counter()
    run = flight.run(sc)
    wall = time.perf_counter() - t0
    inc, inc_eff = incidence(sc, t_star)
    out = {"wall": wall, "inc": inc, "inc_eff": inc_eff, "error": run.error}
    if run.error:
        return out
    s = run.summary
    ld = s["loads"]
    idx = {c: i for i, c in enumerate(run.columns)}
    m = sc.steps_per_period
    last = run.table[-m - 1:-1]                            # the period summarise uses
    d = joint_offset(sc)
    Mj = last[:, idx["M"]] + d[0] * last[:, idx["L"]] + d[2] * last[:, idx["D"]]
    out.update(L=(ld["L"]["mean"], ld["L"]["max"], ld["L"]["max_phase"]),
               D=(ld["D"]["mean"], ld["D"]["max"]), M=(ld["M"]["mean"], ld["M"]["max"]),
               Mj=(float(Mj.mean()), float(Mj.max())),
               inertial=s.get("inertial_peak_fraction_L"))
    return out


HEAD = (f"{'reading':<9}{'pitch':>6} {'theta from':<16}{'jy':>3} {'loads':<16}{'inc':>6}"
        f"{'inc_eff':>8}"
        f"{'L mean':>8}{'L max':>7}{'@t/T':>6}{'D mean':>8}{'D max':>7}"
        f"{'M mean':>8}{'M max':>7}{'Mj mean':>8}{'Mj max':>7}{'s':>6}")
UNITS = (f"{'':<9}{'deg':>6} {'':<16}{'mm':>3} {'':<16}{'deg':>6}{'deg':>8}"
         f"{'mN':>8}{'mN':>7}{'':>6}{'mN':>8}{'mN':>7}"
         f"{'uNm':>8}{'uNm':>7}{'uNm':>8}{'uNm':>7}{'':>5}{'':>6}")


def row(name, r: Reading, loads, res, sc) -> str:
    lead = (f"{name:<9}{r.pitch_deg:>6.1f} {r.th_ref:<16}{sc.model.joint_W[1] * 1e3:>3.0f} "
            f"{loads:<16}"
            f"{res['inc']:>6.1f}{res['inc_eff']:>8.1f}")
    if res["error"]:
        return lead + f"  error: {res['error']}"
    (Lm, Lx, Lp), (Dm, Dx), (Mm, Mx), (Jm, Jx) = res["L"], res["D"], res["M"], res["Mj"]
    inert = "-" if res["inertial"] is None else f"{100.0 * res['inertial']:.0f}"
    return lead + (f"{Lm * 1e3:>8.3f}{Lx * 1e3:>7.2f}{Lp:>6.3f}{Dm * 1e3:>8.3f}{Dx * 1e3:>7.2f}"
                   f"{Mm * 1e6:>8.1f}{Mx * 1e6:>7.1f}{Jm * 1e6:>8.1f}{Jx * 1e6:>7.1f}"
                   f"{inert:>5}{res['wall']:>6.1f}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("steps_per_period", nargs="?", type=int, default=200)
    ap.add_argument("--readings", default=",".join(r.key for r in READINGS))
    ap.add_argument("--loads", default=",".join(LOADS))
    ap.add_argument("--no-glide", action="store_true", help="skip the no-flapping row(s)")
    ap.add_argument("--glide-all", action="store_true",
                    help="a no-flapping row (normal loads) for every reading, not only A")
    a = ap.parse_args(argv)
    spp = a.steps_per_period
    keys = [k.strip() for k in a.readings.split(",") if k.strip()]
    loads = [k.strip() for k in a.loads.split(",") if k.strip()]
    readings = {r.key: r for r in READINGS}
    bad = [k for k in keys if k not in readings] + [k for k in loads if k not in LOADS]
    if bad:
        print(f"unknown reading or load model: {', '.join(bad)}", file=sys.stderr)
        return 2

    from taichi_flap.core import runtime
    runtime.ensure("cpu")
    from taichi_flap import scene

    base = scene.read_yaml(SCENE)
    shed = int(base.get("wake", {}).get("shed_per_period", 20))
    if spp < shed or spp % shed:
        print(f"steps per period must be a multiple of the {shed} wake rows a period, "
              f"got {spp}", file=sys.stderr)
        return 2
    sc_A = scene.parse(variant(base, readings["A"], "normal", spp, False), "tethered.yaml")
    t_star = mid_downstroke(sc_A.joints["beta"])
    d = joint_offset(sc_A)
    print(f"scenes/tethered.yaml at {spp} steps a period ({sc_A.warmup_periods} warm-up, "
          f"{sc_A.periods} recorded), {sc_A.nc} x {sc_A.ns} panels, wake rows "
          f"T/{sc_A.shed_per_period}")
    print(f"mid-downstroke t*/T = {t_star / sc_A.period:.4f} (beta = its mean "
          f"{math.degrees(sc_A.joints['beta'].mean):.1f} deg, falling); "
          f"inc: chord vs mainstream, inc_eff: vs mainstream minus wing velocity, at mid-span")
    print(f"M about the thorax centre (sensor); Mj about the wing joint "
          f"(reading A: p_B - p_W = ({d[0] * 1e3:.3f}, {d[2] * 1e3:.3f}) mm in x, z)")
    print()
    print(HEAD)
    print(UNITS)
    t_all = time.perf_counter()
    y0 = float(sc_A.model.joint_W[1])
    for k in keys:
        r = readings[k]
        build = lambda rd, ld, glide=False: scene.parse(                   # noqa: E731
            variant(base, rd, ld, spp, glide), "tethered.yaml")
        low = clearance(build(r, "normal"))
        jy = y0 if low >= TRIGGER else y0 + math.ceil((MARGIN - low) * 1e3 - 1e-9) * 1e-3
        if jy != y0:
            print(f"# {r.key}: the wing reaches y = {low * 1e3:.2f} mm at the joint's y = "
                  f"{y0 * 1e3:.0f} mm (mirror plane y = 0): {r.key} and A's control run "
                  f"with the joint at y = {jy * 1e3:.0f} mm", flush=True)
        place = lambda sc: sc if jy == y0 else with_joint_y(sc, jy)        # noqa: E731
        for ld in loads:
            sc = place(build(r, ld))
            print(row(r.key, r, ld, fly(sc, t_star), sc), flush=True)
        if not a.no_glide and (k == "A" or a.glide_all):
            sc = place(build(r, "normal", True))
            print(row(r.key + " glide", r, "normal", fly(sc, t_star), sc), flush=True)
        if jy != y0:
            for ld in loads:
                sc = place(build(readings["A"], ld))
                print(row("A", readings["A"], ld, fly(sc, t_star), sc), flush=True)
    print()
    for name, (L, D, M) in PAPER.items():
        print(f"paper, {name:<14} mean L {L * 1e3:.2f} mN, D {D * 1e3:.2f} mN, "
              f"M {M * 1e6:.0f} uN m (reference point not given)")
    print(f"total {time.perf_counter() - t_all:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
