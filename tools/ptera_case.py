"""The same flapping wing in taichi_flap and in PteraSoftware (an independent UVLM solver):
the wall time of each, start-up included, and the mean lift each computes.

    python tools/ptera_case.py [--ptera PYTHON] [--repeat N]

The case: a flat rectangular wing of aspect ratio 8 (chord 1 m, span 8 m), 4 x 13 uniform
panels a half span, at 5 deg incidence, each half flapping beta(t) = 30 deg sin(2 pi f t)
about the root chord (tips up for beta > 0) at k = pi f c / U = 0.5, in a freestream of
1 m/s along +x of density 1 kg/m^3; 120 steps of T / 40 (3 periods, the first at t = 0)
with a free wake shed every step. Units are SI, angles in degrees.

Every run is a fresh process; its wall time is measured here around the whole subprocess,
so it includes the interpreter's start-up, the imports, building the case (for
taichi_flap, reading the scene; for PteraSoftware, meshing every step's geometry), the
solve and writing or printing the results. This project runs `python -m taichi_flap run`
on a scene written to a temporary file ($TAICHI_FLAP_THREADS=2), PteraSoftware a script
of its UnsteadyRingVortexLatticeMethodSolver ($NUMBA_NUM_THREADS=2). The runs alternate
(ours, theirs, ours, ...) after one unmeasured run of each, ours whole (to fill Taichi's
offline cache), theirs of 3 steps (to fill Numba's on-disk cache), so neither pays for
compiling in a measured run.

The loads compared are the mean CL and CD over the last period, the plain mean of its 40
steps in both programs (summary.json's last_period_mean here; there each step's forces_W,
lift and drag being -z and -x of its wind axes, over q times the fixed area span x chord).
PteraSoftware's own coefficients are not used: its movement rebuilds the airplane at every
step without the s_ref given, so each step's s_ref is the flapped wing's projected area,
8 cos^2 beta m^2 (6 m^2 at 30 deg), and its forceCoefficients_W are the forces over that:
a mean CL 16 % above the forces' over 8 m^2 in this case (found and measured in issue 29:
0.6578 against 0.5838). Its finalMeanForceCoefficients_W is also a trapezoidal mean over
39 intervals (39/40 of a period). How the case maps onto PteraSoftware:

- the wing is one Wing without symmetry from the left tip (its root section, Ler at
  y = -4 m) through the centre section to the right tip, so that both halves share the
  centre line as our symmetric wing's halves do. PteraSoftware cannot flap a wing with a
  coincident symmetry plane (the motion would change its symmetry type), and its type 5
  symmetry needs the two halves apart, which sheds a pair of opposite trailing lines a
  gap apart from the root;
- the flap: the Wing's axes turn by -beta about x around the centre's leading edge
  (rotationPointOffset_Gs_Ler), the centre section by +2 beta about x relative to them,
  so the left half takes -beta and the right half +beta, each a rotation about the root
  chord; both sine motions have period T (PteraSoftware's sine is amp sin(2 pi t / period
  + phase), and steps are at t = n dt from n = 0 in both programs);
- the incidence is the OperatingPoint's alpha (the freestream turned; our wing is turned
  instead, which is the same flow seen from axes turned by alpha);
- the flat plate is a NACA 0012 section (PteraSoftware meshes the mean camber line, here
  straight); s_ref = 8 m^2, c_ref = 1 m, b_ref = 8 m are set, as its default takes them
  from the wing.

PteraSoftware takes the panels' velocities from the motion as backward differences of
their positions (zero at the first step), where this project uses the exact velocities,
and its wake cores and load formula are its own, so the two need not agree to the digit.
Nothing here passes or fails.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
THREADS = "2"
AGREE = 0.05                 # "within a few per cent": relative difference of the mean CL
CASE = {"aspect_ratio": 8.0, "chord": 1.0, "chordwise": 4, "spanwise": 13,
        "alpha_deg": 5.0, "amplitude_deg": 30.0, "k": 0.5, "speed": 1.0, "density": 1.0,
        "steps_per_period": 40, "periods": 3}

# PteraSoftware's side: run as `PYTHON -c PTERA_SCRIPT CASE_JSON STEPS`; its last line of
# stdout is JSON. Its package logger has only a null handler, so it stays silent unless
# asked, and the progress bar is turned off.
PTERA_SCRIPT = r'''
import json, math, sys, time
from importlib.metadata import version
import numpy as np
import pterasoftware as ps

p, steps = json.loads(sys.argv[1]), int(sys.argv[2])
G, M = ps.geometry, ps.movements
c, span = p["chord"], p["aspect_ratio"] * p["chord"]
half, amp = span / 2, p["amplitude_deg"]
period = math.pi * c / (p["k"] * p["speed"])
dt = period / p["steps_per_period"]


def section(y, n):
    return G.wing_cross_section.WingCrossSection(
        airfoil=G.airfoil.Airfoil(name="naca0012"), num_spanwise_panels=n, chord=c,
        Lp_Wcsp_Lpp=(0.0, y, 0.0), spanwise_spacing="uniform" if n else None)


wing = G.wing.Wing(
    wing_cross_sections=[section(0.0, p["spanwise"]), section(half, p["spanwise"]),
                         section(half, None)],
    Ler_Gs_Cgs=(0.0, -half, 0.0), num_chordwise_panels=p["chordwise"],
    chordwise_spacing="uniform")
airplane = G.airplane.Airplane(wings=[wing], s_ref=span * c, c_ref=c, b_ref=span)
w = airplane.wings[0]
move = M.wing_cross_section_movement.WingCrossSectionMovement
sections = [move(base_wing_cross_section=w.wing_cross_sections[0]),
            move(base_wing_cross_section=w.wing_cross_sections[1],
                 ampAngles_Wcsp_to_Wcs_ixyz=(2 * amp, 0.0, 0.0),
                 periodAngles_Wcsp_to_Wcs_ixyz=(period, 0.0, 0.0)),
            move(base_wing_cross_section=w.wing_cross_sections[2])]
wing_movement = M.wing_movement.WingMovement(
    base_wing=w, wing_cross_section_movements=sections,
    ampAngles_Gs_to_Wn_ixyz=(amp, 0.0, 0.0), periodAngles_Gs_to_Wn_ixyz=(period, 0.0, 0.0),
    phaseAngles_Gs_to_Wn_ixyz=(180.0, 0.0, 0.0), rotationPointOffset_Gs_Ler=(0.0, half, 0.0))
point = ps.operating_point.OperatingPoint(rho=p["density"], vCg__E=p["speed"],
                                          alpha=p["alpha_deg"], beta=0.0)
movement = M.movement.Movement(
    airplane_movements=[M.airplane_movement.AirplaneMovement(
        base_airplane=airplane, wing_movements=[wing_movement])],
    operating_point_movement=M.operating_point_movement.OperatingPointMovement(
        base_operating_point=point),
    delta_time=dt, num_steps=steps)
problem = ps.problems.UnsteadyProblem(movement=movement)
solver = ps.unsteady_ring_vortex_lattice_method.UnsteadyRingVortexLatticeMethodSolver(
    unsteady_problem=problem)
t0 = time.perf_counter()
solver.run(prescribed_wake=False, calculate_streamlines=False, show_progress=False)
solve_s = time.perf_counter() - t0
# the forces over q times the fixed area span * c: PteraSoftware 5.1's own coefficients
# divide by each step's s_ref, which its movement rebuilds as the flapped wing's projected
# area (8 cos^2 beta m^2 here), not the s_ref given (module docstring)
forces = np.array([sp.airplanes[0].forces_W for sp in problem.steady_problems])
coef = forces / (0.5 * p["density"] * p["speed"] ** 2 * span * c)
last = coef[-p["steps_per_period"]:]
print(json.dumps({"CL": float(-last[:, 2].mean()), "CD": float(-last[:, 0].mean()),
                  "steps": len(coef), "solve_s": solve_s,
                  "version": version("pterasoftware")}))
'''


def period() -> float:
    """The flapping period T = pi c / (k U), s."""
    return math.pi * CASE["chord"] / (CASE["k"] * CASE["speed"])


def steps() -> int:
    return CASE["steps_per_period"] * CASE["periods"]


def scene_text() -> str:
    """Our scene of the case (docs/scenes.md): the run covers t = 0, dt, ..., (steps - 1) dt."""
    dt = period() / CASE["steps_per_period"]
    return "\n".join([
        "name: ptera-case",
        "model: wing",
        f"fluid: {{density: {CASE['density']!r}, speed: {CASE['speed']!r}}}",
        "wing:",
        f"  planform: {{kind: rectangle, aspect_ratio: {CASE['aspect_ratio']!r}, "
        f"chord: {CASE['chord']!r}}}",
        f"  panels: {{chordwise: {CASE['chordwise']}, spanwise: {CASE['spanwise']}}}",
        "  symmetric: true",
        f"motion: {{kind: flap, alpha_deg: {CASE['alpha_deg']!r}, "
        f"amplitude_deg: {CASE['amplitude_deg']!r}, frequency: {1.0 / period()!r}}}",
        f"time: {{dt: {dt!r}, duration: {(steps() - 1) * dt!r}}}",
        "wake: {free: true, shed_every: 1}", ""])


def timed(name: str, cmd: list, env: dict, cwd: Path) -> tuple[float, str]:
    """Wall seconds of the whole subprocess, and its stdout; a failure raises with its
    stderr's tail."""
    t0 = time.perf_counter()
    done = subprocess.run(cmd, env={**os.environ, **env}, cwd=cwd, capture_output=True,
                          text=True)
    wall = time.perf_counter() - t0
    if done.returncode != 0:
        raise RuntimeError(f"{name} ({cmd[0]}) exited {done.returncode}: "
                           f"{done.stderr.strip()[-2000:]}")
    return wall, done.stdout


def ours(scene: Path, work: Path, n: int) -> tuple[float, dict]:
    """Run n of taichi_flap (a folder of its own): wall seconds and summary.json."""
    out = work / f"ours_{n}"
    cmd = [sys.executable, "-m", "taichi_flap", "run", str(scene), "-o", str(out), "--quiet"]
    wall, _ = timed("taichi_flap", cmd, {"TAICHI_FLAP_THREADS": THREADS}, ROOT)
    summary = json.loads((out / "summary.json").read_text())
    if summary.get("error") or summary["steps"] != steps():
        raise RuntimeError(f"taichi_flap: {summary['steps']} steps, error {summary['error']}")
    return wall, summary


def theirs(python: str, work: Path, n_steps: int) -> tuple[float, dict]:
    """One run of PteraSoftware: wall seconds and its JSON line."""
    cmd = [python, "-c", PTERA_SCRIPT, json.dumps(CASE), str(n_steps)]
    wall, out = timed("PteraSoftware", cmd, {"NUMBA_NUM_THREADS": THREADS}, work)
    return wall, json.loads(out.strip().splitlines()[-1])


def compare(ptera_python: str, repeat: int = 3) -> str:
    """Both programs `repeat` times, alternating, each a fresh process; one markdown
    paragraph of their wall times and mean lift."""
    with tempfile.TemporaryDirectory(prefix="ptera_case_") as tmp:
        work = Path(tmp)
        scene = work / "ptera_case.yaml"
        scene.write_text(scene_text())
        ours(scene, work, 0)
        theirs(ptera_python, work, 3)
        t_ours, t_theirs = [], []
        for n in range(1, repeat + 1):
            wall, summary = ours(scene, work, n)
            t_ours.append(wall)
            wall, result = theirs(ptera_python, work, steps())
            t_theirs.append(wall)
    if result["steps"] != steps():
        raise RuntimeError(f"PteraSoftware ran {result['steps']} steps, not {steps()}")
    m_ours, m_theirs = statistics.median(t_ours), statistics.median(t_theirs)
    cl_ours, cd_ours = summary["last_period_mean"]["CL"], summary["last_period_mean"]["CD"]
    cl_theirs, cd_theirs = result["CL"], result["CD"]
    rel = (cl_theirs - cl_ours) / abs(cl_ours)
    verdict = ("they agree within a few per cent" if abs(rel) <= AGREE else
               f"they do not agree within a few per cent (the difference is "
               f"{abs(cl_theirs - cl_ours) / summary['CL_amplitude']:.1%} of the amplitude "
               f"of our CL's first harmonic, {summary['CL_amplitude']:.2f})")
    return (
        f"**The same flapping wing in PteraSoftware {result['version']}.** A flat "
        f"rectangular wing of aspect ratio {CASE['aspect_ratio']:g} ({CASE['chordwise']} x "
        f"{CASE['spanwise']} uniform panels a half span) flapping +-{CASE['amplitude_deg']:g} "
        f"deg about its root chord at k = {CASE['k']:g} and {CASE['alpha_deg']:g} deg "
        f"incidence, {steps()} steps of T/{CASE['steps_per_period']} with a free wake shed "
        f"every step, in each program a fresh process on {THREADS} threads, timed whole "
        f"(start-up, meshing and output included), {repeat} runs of each alternating: "
        f"taichi_flap {min(t_ours):.2f} s min, {m_ours:.2f} s median; PteraSoftware "
        f"{min(t_theirs):.1f} s min, {m_theirs:.1f} s median (of which its solver "
        f"{result['solve_s']:.1f} s in the last run), so this project is "
        f"{m_theirs / m_ours:.1f} times faster (ratio of the medians). PteraSoftware meshes "
        f"the whole span ({2 * CASE['chordwise'] * CASE['spanwise']} panels: it cannot flap a "
        f"wing whose mirror plane is its root), this project one half and its image, part "
        f"of the difference. The mean CL over the "
        f"last period is {cl_ours:.4f} here and {cl_theirs:.4f} in PteraSoftware (its "
        f"forces over the fixed area: its own coefficients divide by the flapped wing's "
        f"projected area), a difference of {rel:+.1%}: {verdict}; the mean CD "
        f"{cd_ours:.4f} and {cd_theirs:.4f}. What is left is of the size of the vortex "
        f"cores' choices: PteraSoftware's are 0.03 chords on the wing and the wake, growing "
        f"with age, this project's 1e-4 and 0.01 chords, fixed; with both at 0.03 chords "
        f"this project's mean CL was 0.5830 against PteraSoftware's 0.5838 (issue 29's "
        f"measurement; tools/ptera_case.py).")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ptera", metavar="PYTHON", default=sys.executable,
                    help="an interpreter that imports pterasoftware (default: this one)")
    ap.add_argument("--repeat", type=int, default=3, help="measured runs of each")
    args = ap.parse_args(argv)
    print(compare(args.ptera, repeat=args.repeat))
    return 0


if __name__ == "__main__":
    sys.exit(main())
