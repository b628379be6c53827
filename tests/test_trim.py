"""The periodic-orbit search and the Floquet multipliers (taichi_flap/studies/trim.py and
floquet.py) on a problem with a closed form: a forced linear oscillator with negative
damping, x'' + 2 zeta w x' + w^2 x = F cos(W t), whose period-T map (T = 2 pi / W) is exact
through a matrix exponential. Its periodic orbit is the steady response, unstable for
zeta < 0, and its multipliers are exp(lambda T) with lambda = -zeta w +- i w sqrt(1 -
zeta^2) (e.g. Strogatz, Nonlinear Dynamics and Chaos, sec. 8.7: a limit cycle's
multipliers are the eigenvalues of the linearised period map)."""
import dataclasses
import math

import numpy as np
import pytest
from scipy.linalg import expm

from taichi_flap.studies import floquet, runner, trim

ZETA, OMEGA, FORCE, FREQ = -0.05, 2.0 * math.pi * 1.3, 3.0, 2.0 * math.pi
PERIOD = 2.0 * math.pi / FREQ


def orbit_start() -> np.ndarray:
    """(x, v) at t = 0 of the steady response A cos(W t - phi), in closed form."""
    a, b = OMEGA ** 2 - FREQ ** 2, 2.0 * ZETA * OMEGA * FREQ
    A = FORCE / math.hypot(a, b)
    phi = math.atan2(b, a)
    return np.array([A * math.cos(phi), A * FREQ * math.sin(phi)])


def period_map(s) -> np.ndarray:
    """The state one period after s (x, v) at t = 0: the oscillator with the forcing as
    two more states (c, d) = (cos W t, sin W t), one matrix exponential."""
    G = np.array([[0.0, 1.0, 0.0, 0.0],
                  [-OMEGA ** 2, -2.0 * ZETA * OMEGA, FORCE, 0.0],
                  [0.0, 0.0, 0.0, -FREQ],
                  [0.0, 0.0, FREQ, 0.0]])
    return (expm(G * PERIOD) @ np.array([s[0], s[1], 1.0, 0.0]))[:2]


def evaluate(job) -> dict:
    """A worker's evaluation: the start and the end of the period, or an error."""
    s = np.asarray(job, float)
    e = period_map(s)
    return {"error": None, "start.x": s[0], "start.v": s[1], "end.x": e[0], "end.v": e[1]}


def residuals(out) -> np.ndarray:
    return np.array([out["end.x"] - out["start.x"], out["end.v"] - out["start.v"]])


def problem(start, converged=None) -> trim.Problem:
    return trim.Problem(("x", "v"), np.array([-2.0, -20.0]), np.array([2.0, 20.0]),
                        np.asarray(start, float), lambda w: tuple(w), evaluate, residuals, 2,
                        ("start.x", "start.v", "end.x", "end.v"), 1e-4, converged)


def closed_form_multipliers() -> np.ndarray:
    lam = -ZETA * OMEGA + 1j * OMEGA * math.sqrt(1.0 - ZETA ** 2)
    return np.exp(np.array([lam, np.conj(lam)]) * PERIOD)


def test_the_orbit_is_unstable_and_the_map_is_exact():
    s = orbit_start()
    assert np.allclose(period_map(s), s, rtol=0, atol=1e-12)
    assert np.all(np.abs(closed_form_multipliers()) > 1.0)


def test_search_from_a_perturbed_orbit_returns_to_it(tmp_path):
    """Started 20 % and 0.5 m/s off the orbit, the search finds it to 1e-9."""
    s = orbit_start()
    p = problem(s * 1.2 + np.array([0.0, 0.5]))
    log = trim.Log(tmp_path / trim.LOG, p.names, p.outputs)
    res = trim.Search(p, runner.InProcess(), log).run(p.u(p.start), 60)
    assert np.allclose(res.w, s, rtol=0, atol=1e-9)
    assert res.J < 1e-18
    assert res.iterations >= 1 and res.evaluations >= 3


def test_multipliers_match_the_closed_form():
    s = orbit_start()
    M, _ = floquet.central_jacobian(runner.InProcess(), evaluate, lambda x: tuple(x),
                                    lambda out: np.array([out["end.x"], out["end.v"]]), s,
                                    np.array([1e-3, 1e-2]))
    modes = floquet.multipliers(M, ("x", "v"))
    got = sorted((complex(*m["mu"]) for m in modes), key=lambda z: z.imag)
    want = sorted(closed_form_multipliers(), key=lambda z: z.imag)
    assert np.allclose(got, want, rtol=1e-6, atol=0)
    assert all(m["unstable"] for m in modes)
    # each eigenvector is one: M v = mu v
    for m in modes:
        v = np.array([complex(*m["vector"][k]) for k in ("x", "v")])
        assert np.allclose(M @ v, complex(*m["mu"]) * v, atol=1e-9)


def test_an_interrupted_search_resumes_from_its_log(tmp_path):
    """A search stopped after a few evaluations, run again on the same log, replays them
    from the log (no evaluation run twice) and ends where an uninterrupted search ends."""
    start = orbit_start() * 1.3
    whole = trim.Search(problem(start), runner.InProcess(), trim.Log(None, ("x", "v"), ()))
    ref = whole.run(problem(start).u(start), 60)

    calls = []

    class Counting(runner.InProcess):
        def submit(self, fn, *args):
            calls.append(args)
            if len(calls) > 4:
                raise KeyboardInterrupt
            return super().submit(fn, *args)

    path = tmp_path / trim.LOG
    p = problem(start)
    with pytest.raises(KeyboardInterrupt):
        trim.Search(p, Counting(), trim.Log(path, p.names, p.outputs)).run(p.u(start), 60)
    logged = len(path.read_text().splitlines()) - 1
    assert logged == 4
    calls.clear()
    again = trim.Search(p, Counting.__bases__[0](), trim.Log(path, p.names, p.outputs))
    res = again.run(p.u(start), 60)
    assert res.resumed == logged
    assert np.array_equal(res.w, ref.w) and res.J == ref.J


def test_a_failed_evaluation_shrinks_the_step_instead_of_stopping():
    """An evaluation that errs (e.g. a wing through the symmetry plane) is a large residual:
    the search steps back and still finds the orbit."""
    s = orbit_start()

    def bad(job):
        return {"error": "boom"} if job[0] > s[0] + 0.3 else evaluate(job)

    p = trim.Problem(("x", "v"), np.array([-2.0, -20.0]), np.array([2.0, 20.0]),
                     s - np.array([0.2, 1.0]), lambda w: tuple(w), bad, residuals, 2, (), 1e-4)
    res = trim.Search(p, runner.InProcess(), trim.Log(None, p.names, ())).run(p.u(p.start), 80)
    assert np.allclose(res.w, s, atol=1e-8)


def test_the_log_of_another_search_is_refused(tmp_path):
    """Another problem's log (other columns, or another scene, bounds or step: its
    signature) is refused rather than replayed."""
    path = tmp_path / trim.LOG
    p = problem(orbit_start())
    log = trim.Log(path, p.names, p.outputs, signature="scene A")
    trim.Search(p, runner.InProcess(), log).run(p.u(p.start), 10)
    with pytest.raises(ValueError, match="another search"):
        trim.Log(path, p.names, p.outputs, signature="scene B")
    with pytest.raises(ValueError, match="another search"):
        trim.Log(path, ("x", "w"), p.outputs, signature="scene A")


def test_a_torn_last_row_is_cut_off_and_run_again(tmp_path):
    """A kill in the middle of a row's write: the resumed log keeps the complete rows,
    cuts the torn one, and the next row starts on a line of its own."""
    path = tmp_path / trim.LOG
    p = problem(orbit_start() * 1.2)
    trim.Search(p, runner.InProcess(), trim.Log(path, p.names, p.outputs)).run(p.u(p.start), 9)
    complete = path.read_text()
    n = len(complete.splitlines()) - 1
    with open(path, "a") as fh:
        fh.write("99,0,,point,0.5,0.")             # torn: no newline, too few cells
    log = trim.Log(path, p.names, p.outputs)
    assert len(log.known) == n and path.read_text() == complete
    res = trim.Search(p, runner.InProcess(), log).run(p.u(p.start), 60)
    assert res.resumed == n
    assert len(trim.Log(path, p.names, p.outputs).known) == res.evaluations


def test_dask_cluster_runs_the_same_search():
    """--scheduler: the same search on a Dask distributed cluster gives the same orbit
    (an in-process LocalCluster stands in for a real one)."""
    distributed = pytest.importorskip("distributed")
    s = orbit_start()
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster:
        ex = runner.DaskCluster(cluster)
        p = problem(s * 1.1)
        res = trim.Search(p, ex, trim.Log(None, p.names, ())).run(p.u(p.start), 60)
        ex.close()
    ref = trim.Search(p, runner.InProcess(), trim.Log(None, p.names, ())).run(p.u(p.start), 60)
    assert np.array_equal(res.w, ref.w)


def test_a_search_that_stalls_stops_and_says_so():
    """With ``stall``, a search whose iteration lowers J by less than that fraction stops
    there: a residual that no parameter moves (here a constant 1 beside the oscillator's)
    leaves J at 1 after the first steps, and the search ends after two iterations instead
    of running out its evaluations."""
    base = problem(orbit_start() * 1.2 + np.array([0.0, 0.5]))
    prob = dataclasses.replace(
        base, residuals=lambda out: np.append(base.residuals(out), 1.0),
        size=base.size + 1, stall=0.05)
    srch = trim.Search(prob, runner.InProcess(), trim.Log(None, prob.names, prob.outputs))
    res = srch.run(prob.u(prob.start), 200)
    assert res.status.startswith("stalled")
    assert res.J == pytest.approx(1.0, abs=1e-6)
    assert res.evaluations < 200
