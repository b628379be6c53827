"""The studies' commands: ``converge`` (a convergence study of a scene), ``trim`` (the
periodic-orbit search of section 3.1) and ``floquet`` (the multipliers of a periodic flight),
each a thin shell around taichi_flap.studies.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from .args import path_arg, positive_float, positive_int

CONVERGE_HELP = """\
A convergence study: run SCENE at several levels of one refinement, in parallel, and
report how each metric converges.

Each --vary KEY=V1,V2,... names a dotted scene key (wing.panels.spanwise,
time.steps_per_period, wake.shed_per_period, wake.core_radius, ...) and its values, read
as YAML scalars (4 stays an integer). Several --vary flags refine together, level by
level, and must give the same number of values. Every level is loaded before anything
runs: a bad key or value stops the study with one line (exit 2).

The refinement h of a level comes from the first --vary key:
  counts (integers: panels, steps per period, rows shed per period): h = N_finest / N;
  the wake length kept (wake.periods, wake.rows): h = L_finest / L, a truncation whose
    error need not follow a power law of h;
  a step or an interval (time.dt, wake.shed_every): h = value / finest value;
  any other number (e.g. wake.core_radius): h = value / smallest value, a sensitivity
    study: the value is a physical parameter and its limit is not the answer, so the
    spread (max - min) is reported instead of an extrapolated value.
h = 1 at the finest level; levels run from coarsest to finest whatever the order given.

For each metric, from the three finest levels: R = (phi1 - phi2) / (phi2 - phi3) and the
class (monotone 0 < R < 1, oscillatory R < 0, divergent R > 1, or converged to
round-off), the observed order p (Celik et al. 2008, fixed-point iteration for a
non-constant ratio), the Richardson-extrapolated value, Roache's GCI (Fs = 1.25) and the
asymptotic check GCI_23 / (r^p GCI_12), accepted within 10 % of 1. Two levels: the
difference only. A sign change of the differences anywhere in the sequence is flagged
non-monotone.

Metrics (--metric, repeatable) are dotted summary.json paths, a number indexing a list:
final.CL, steady.CL_alpha_per_rad, last_period_mean.CL, mean_L, period_states.1.z.
Defaults: wing final.CL, final.CD (+ steady.CL_alpha_per_rad for steady motion,
CL_amplitude for periodic motion); tethered butterfly mean_L, mean_D, mean_M, peak_L;
free flight period_states.1.th_t, period_states.1.z, period_states.1.xd (the thorax
after the first recorded period). A default metric missing from the summaries is skipped
with a note.

Writes OUTDIR/level_NN_KEY=VALUE/ (each level's run, with level.json),
OUTDIR/convergence.csv, convergence.json and convergence.png. A level already run with
the same overrides and scene, without error, is not run again. Exit status: 0 done;
1 a level failed (the others are still reported); 2 bad input. See docs/converge.md.
"""


TRIM_HELP = """\
The trajectory search of section 3.1: from a free-flight scene as the starting guess, find
the joints' Fourier coefficients and the initial thorax state that the scene's search
block frees so that the flight repeats its state after one period, by minimising eq. (6),

  J = sum_i Q_i (s_f,i - s_s,i)^2 + R (E_f - E_s + sum_j int tau_j dtheta_j),

i over z, pitch, xd, zd, pitch rate (x and z are cyclic; z's residual stays in J). SciPy's
bounded least squares (trust region), its Jacobian by forward differences evaluated in
parallel. A search runs in rounds: each later round warms up on the path the previous
round's best flight flew, so that the wake at the release is the flight's own.

Writes OUTDIR/search.csv (one row per evaluation; the same command resumes from it),
OUTDIR/round_K/ (each round's best flight), periodic.yaml (a runnable scene of the orbit,
10 periods), summary.json (J, its terms, the residuals in SI, the energy, the evaluations,
the Floquet multipliers) and search.png. Exit status: 0 found (periodic within the
tolerances: 1 mm, 1 deg, 0.02 m/s, 0.02 m/s, 30 deg/s); 1 not found (the best is still
written); 2 bad input; 130 interrupted. See docs/periodic.md.

  search:
    joints: {th_a.mean: [-30, 30], th.mean: [-10, 20], beta.cos1: [60, 85]}   # deg
    thorax: {pitch_deg: [-30, 60], xd: [0.3, 3.0], zd: [-1, 1], pitch_rate_deg: [-2000, 2000]}
    weights: {z: 1, th_t: 1, xd: 1, zd: 1, th_t_d: 1, energy: 1.0e-6}         # optional
    fd_step: 1.0e-3        # a fraction of each range;  evaluations: 120;  rounds: 3
"""


FLOQUET_HELP = """\
The Floquet multipliers of a periodic free flight: the period map P from the state at the
release (pitch, xd, zd, pitch rate; with a torsion wing also the twist and its rate) to the
state one period later, its Jacobian by central differences (2 x states flights, in
parallel), and the eigenvalues with their eigenvectors. The scene must warm up on its own
orbit (thorax.warmup_path, as trim writes it): each perturbed flight starts from the same
wake, so the map perturbs the body alone: the body block of the whole system's map.

With --whole, also the whole system's dominant multipliers, body and wake: the state at the
release holds the wake's lines relative to the thorax, their circulations, the roll-up's and
the far sums' history (studies/full_state.py); its period map is differenced along a block
of directions at a time (2 x --block flights an iteration, in parallel) and subspace
iteration finds the leading modes, each classed as a flight or a wake mode by its body
part. body_dominant_abs in the JSON is the largest |mu| among the flight modes. The
orbit's old wake is not periodic, so those modes describe one period; along_flight carries
the body's unit departures along the flight itself for --along periods (the whole state's
tangent map, 2 x states + 1 flights a period) and gives the body's response after each. These
flights sum the roll-up in double precision by the direct sum. Exit status: 0 done; 1 a
flight failed; 2 bad input.
"""


def add_converge(sub) -> None:
    """The ``converge`` command's arguments."""
    c = sub.add_parser("converge", help="a convergence study of a scene",
                       description=CONVERGE_HELP,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    c.add_argument("scene", help="scene YAML file, or a study file (scenes/convergence/)")
    c.add_argument("--vary", action="append", metavar="KEY=V1,V2,...",
                   help="a dotted scene key and its values, one per level (repeatable: "
                        "the keys refine together); a study file gives its own")
    c.add_argument("--metric", action="append", metavar="NAME",
                   help="a dotted summary.json path to study (repeatable; default by model)")
    c.add_argument("--workers", type=positive_int, metavar="N",
                   help="levels run at once, each in its own process (default: the CPU "
                        "count; 1 runs them in this process)")
    c.add_argument("--scheduler", metavar="ADDRESS",
                   help="run the levels on an existing Dask distributed cluster (e.g. "
                        "tcp://host:8786) instead of local processes")
    c.add_argument("-o", "--out", type=path_arg, metavar="OUTDIR",
                   help="output folder (default runs/<scene name>-converge/)")
    c.add_argument("--quiet", action="store_true",
                   help="no progress lines (warnings are still written)")


def converge(args) -> int:
    from ..core.errors import SceneError
    from ..studies import study, study_plan

    try:
        if study_plan.is_study_file(args.scene):
            if args.vary:
                raise study_plan.StudyError(f"{args.scene} is a study file: it gives its own "
                                            "--vary")
            plan = study_plan.plan_file(args.scene, args.metric, args.out)
        else:
            plan = study_plan.plan(args.scene, args.vary, args.metric, args.out)
    except (SceneError, study_plan.StudyError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    try:
        plan.outdir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        print(f"error: cannot create the output folder {plan.outdir}: {exc.strerror or exc}",
              file=sys.stderr)
        return 2
    try:
        executor = None
        if args.scheduler:
            from ..studies import runner

            executor = runner.DaskCluster(args.scheduler)
    except (RuntimeError, OSError, ValueError) as exc:
        print(f"error: cannot reach the scheduler {args.scheduler}: {str(exc)[:200]}",
              file=sys.stderr)
        return 2
    try:
        return study.execute(plan, workers=args.workers, quiet=args.quiet, executor=executor)
    except study_plan.StudyError as exc:            # an asked-for metric that is not there
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"error: cannot write the study to {plan.outdir}: {exc.strerror or exc}",
              file=sys.stderr)
        return 2
    finally:
        if executor is not None:
            executor.close()


def add_trim(sub) -> None:
    """The ``trim`` command's arguments."""
    t = sub.add_parser("trim", help="search a periodic free flight (section 3, eq. 6)",
                       description=TRIM_HELP,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    t.add_argument("scene", help="a free-flight scene with a search block")
    t.add_argument("-o", "--out", type=path_arg, metavar="OUTDIR",
                   help="output folder (default runs/<scene name>-trim/); a folder with a "
                        "search.csv resumes that search")
    t.add_argument("--workers", type=positive_int, metavar="N",
                   help="evaluations at once, each in its own process (default: the CPU "
                        "count; 1 runs them in this process)")
    t.add_argument("--scheduler", metavar="ADDRESS",
                   help="evaluate on an existing Dask distributed cluster instead")
    t.add_argument("--no-floquet", action="store_true",
                   help="skip the Floquet multipliers of the found orbit")
    t.add_argument("--quiet", action="store_true", help="no progress lines")


def trim(args) -> int:
    from .. import scene as scene_mod
    from ..core.errors import SceneError
    from ..scene import search_block
    from ..studies import periodic, runner, stability

    try:
        raw = scene_mod.read_yaml(args.scene)
        sc = scene_mod.parse(raw, args.scene)
        spec = search_block.parse_search(raw, args.scene)
        search_block.start_values(raw, spec, args.scene)
    except SceneError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    outdir = Path(args.out) if args.out else Path("runs") / f"{sc.name}-trim"
    try:
        outdir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        print(f"error: cannot create the output folder {outdir}: {exc.strerror or exc}",
              file=sys.stderr)
        return 2
    say = (lambda s: None) if args.quiet else (lambda s: print(s, file=sys.stderr, flush=True))
    try:
        executor = runner.Metered(runner.executor_for(args.workers, args.scheduler,
                                                      len(spec.names)))
    except (RuntimeError, OSError, ValueError) as exc:
        print(f"error: {str(exc)[:300]}", file=sys.stderr)
        return 2
    try:
        summary = periodic.search(args.scene, outdir, executor, progress=say)
        if not args.no_floquet:
            found = scene_mod.load(outdir / "periodic.yaml")
            say("the Floquet multipliers of the found orbit ...")
            summary["floquet"] = stability.multipliers_of(found, executor)
        summary["schedule"] = executor.report()
        periodic.write_summary(outdir, summary)
    except KeyboardInterrupt:
        executor.close(cancel=True)
        print(f"interrupted: {outdir / 'search.csv'} keeps the evaluations done; the same "
              "command resumes", file=sys.stderr)
        return 130
    except (ValueError, SceneError) as exc:      # another search's log; a bad found scene
        executor.close(cancel=True)
        print(f"error: {str(exc)[:300]}", file=sys.stderr)
        return 2
    except RuntimeError as exc:        # a flight of the search that failed when flown again
        executor.close(cancel=True)
        print(f"error: {str(exc)[:300]}", file=sys.stderr)
        return 1
    except OSError as exc:
        executor.close(cancel=True)
        print(f"error: cannot write the search to {outdir}: {exc.strerror or exc}",
              file=sys.stderr)
        return 2
    executor.close()
    busy = runner.busy_line(summary["schedule"])
    if busy:
        say(f"{busy} (the flights' own run times; the rest is the workers' start-up, idle "
            "workers at the end of a batch and the search's own steps)")
    res = summary["residuals"]
    print(f"{sc.name}: J = {summary['J']:.4e} after {summary['evaluations']} evaluations "
          f"({summary['evaluations_run']} run, {summary['wall_s']:.0f} s); residuals dz = "
          f"{res['z'] * 1e3:.3f} mm, d pitch = {math.degrees(res['th_t']):.3f} deg, d xd = "
          f"{res['xd']:.4f} m/s, d zd = {res['zd']:.4f} m/s, d pitch rate = "
          f"{math.degrees(res['th_t_d']):.2f} deg/s; mean forward speed "
          f"{summary['mean_forward_speed']:.3f} m/s")
    for line in stability.describe(summary["floquet"]) if "floquet" in summary else []:
        print("  " + line)
    print(f"wrote {outdir}/periodic.yaml, summary.json, search.csv, search.png")
    return 0 if summary["periodic"] else 1


def add_floquet(sub) -> None:
    """The ``floquet`` command's arguments."""
    fq = sub.add_parser("floquet", help="Floquet multipliers of a periodic flight",
                        description=FLOQUET_HELP,
                        formatter_class=argparse.RawDescriptionHelpFormatter)
    fq.add_argument("scene", help="a free-flight scene with thorax.warmup_path (trim's "
                                  "periodic.yaml)")
    fq.add_argument("--fd-step", type=positive_float, default=1e-3, metavar="F",
                    help="central-difference step, a fraction of each state's scale "
                         "(default 1e-3)")
    fq.add_argument("--set", action="append", metavar="KEY=VALUE", default=[],
                    help="override a dotted scene key (repeatable), e.g. "
                         "time.steps_per_period=2000")
    fq.add_argument("--workers", type=positive_int, metavar="N",
                    help="evaluations at once (default: the CPU count)")
    fq.add_argument("--scheduler", metavar="ADDRESS",
                    help="evaluate on an existing Dask distributed cluster instead")
    fq.add_argument("-o", "--out", type=path_arg, metavar="FILE.json",
                    help="write the multipliers there (default: print only)")
    fq.add_argument("--whole", action="store_true",
                    help="also the whole system's (body and wake) dominant multipliers")
    fq.add_argument("--block", type=positive_int, default=6, metavar="K",
                    help="--whole: directions differenced at once (default 6)")
    fq.add_argument("--iterations", type=positive_int, default=12, metavar="N",
                    help="--whole: subspace iterations at most (default 12)")
    fq.add_argument("--along", type=positive_int, default=3, metavar="N",
                    help="--whole: periods to carry the body's departures along the flight "
                         "(default 3)")
    fq.add_argument("--whole-step", type=positive_float, default=1e-6, metavar="H",
                    help="--whole: the subspace iteration's difference step in the state's "
                         "scales (default 1e-6)")


def floquet(args) -> int:
    from .. import scene as scene_mod
    from ..core.errors import SceneError
    from ..core.output import atomic_write, json_text
    from ..studies import runner, stability, study_plan

    try:
        over = {}
        for text in args.set:
            key, sep, value = text.partition("=")
            if not sep or not key:
                raise study_plan.StudyError(f"--set: expected KEY=VALUE, got {text[:60]!r}")
            over = scene_mod.merge(over, study_plan.nested(key, study_plan._scalar(value, key)))
        sc = scene_mod.load(args.scene, over or None)
        if getattr(sc, "mode", None) != "free" or sc.warmup_path is None:
            raise study_plan.StudyError(f"{args.scene}: expected a free flight that warms up on "
                                   "its own orbit (thorax.warmup_path: trim's periodic.yaml)")
    except (SceneError, study_plan.StudyError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    try:
        executor = runner.Metered(runner.executor_for(args.workers, args.scheduler, 2 * len(
            stability.map_states(sc))))
    except (RuntimeError, OSError, ValueError) as exc:
        print(f"error: {str(exc)[:300]}", file=sys.stderr)
        return 2
    try:
        block = stability.multipliers_of(sc, executor, args.fd_step)
        block["map"] = "body block: the body's state from the orbit's wake (the wake unperturbed)"
        block["body_dominant_abs"] = max(m["abs"] for m in block["modes"])
        if args.whole:
            from ..studies import full_state

            def shown(it, mu, res):
                lead = ", ".join(f"{abs(m):.4g}" for m in mu[:4])
                print(f"  whole system, iteration {it}: |mu| {lead}", file=sys.stderr)

            block["whole_system"] = full_state.multipliers(
                args.scene, executor, over or None, args.block, args.whole_step,
                args.iterations, progress=shown)
            block["body_dominant_abs"] = block["whole_system"]["body_dominant_abs"]
            block["along_flight"] = full_state.tangent_along(
                args.scene, executor, over or None, args.along)
    except KeyboardInterrupt:
        executor.close(cancel=True)
        return 130
    except RuntimeError as exc:
        executor.close(cancel=True)
        print(f"error: {str(exc)[:300]}", file=sys.stderr)
        return 1
    executor.close()
    block["scene"], block["overrides"] = str(args.scene), over
    block["schedule"] = executor.report()
    busy = runner.busy_line(block["schedule"])
    if busy:
        print(f"{busy} (the flights' own run times; the rest is the workers' start-up, idle "
              "workers at the end of a batch and the solves between batches)", file=sys.stderr)
    if args.out:
        try:
            atomic_write(args.out, json_text(block))
        except OSError as exc:
            print(f"error: cannot write {args.out}: {exc.strerror or exc}", file=sys.stderr)
            return 2
    print(f"{sc.name}: the period map's multipliers ({block['evaluations']} flights, "
          f"{block['wall_s']:.0f} s):")
    for line in stability.describe(block):
        print("  " + line)
    if args.whole:
        w = block["whole_system"]
        print(f"the whole system's ({w['state_size']} states) dominant multipliers "
              f"({w['flights']} flights, {w['iterations']} iterations, {w['wall_s']:.0f} s):")
        for m in w["modes"]:
            re_, im = m["mu"]
            print(f"  mu = {re_:+.4f}{im:+.4f}j  |mu| = {m['abs']:.4f} ({m['kind']} mode, "
                  f"body part {m['body_part']:.3f}, residual {m['residual']:.2g})")
        flight = block["body_dominant_abs"]
        print(f"  largest |mu| of a flight mode: {flight:.4f}" if flight is not None else
              f"  no flight mode among the {len(w['modes'])} leading ones: the body sheds "
              "a wake that dominates every mode it takes part in (docs/periodic.md)")
        a = block["along_flight"]
        print(f"the body's departures carried along the flight ({a['flights']} flights, "
              f"{a['wall_s']:.0f} s): after n periods, |eigenvalues of the body's response| "
              "and their growth a period")
        for t in a["periods"]:
            lam = ", ".join(f"{abs(complex(*z)):.4g}" for z in t["eigenvalues"])
            grow = ", ".join(f"{g:.3f}" for g in t["growth_per_period"])
            print(f"  n = {t['period']}: {lam}  (a period: {grow})")
        if a["error"] is not None:
            print(f"  stopped: {a['error'][:300]}")
            return 1
    return 0
