"""A run's estimate before it starts (taichi_flap/scene/budget.py): it counts the arrays the
solvers allocate, no accepted scene allocates more than twice what it reports, and a run
that would not fit the machine is refused with one line before anything is written."""
import tracemalloc

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, assume, given, settings, strategies as st

from taichi_flap import api, cli
from taichi_flap.core.errors import SceneError
from taichi_flap.engine import bindings
from taichi_flap.engine.config import AeroConfig
from taichi_flap.engine.lattice import VortexLattice
from taichi_flap.kernels import treecode
from taichi_flap.scene import budget

WING = {
    "name": "budget-test", "model": "wing", "fluid": {"density": 1.0, "speed": 1.0},
    "wing": {"planform": {"kind": "rectangle", "aspect_ratio": 4.0, "chord": 1.0},
             "panels": {"chordwise": 2, "spanwise": 4}, "symmetric": True},
    "motion": {"kind": "heave", "amplitude": 0.1, "reduced_frequency": 0.5},
    "time": {"dt": 0.1, "duration": 2.0}, "wake": {"free": True, "shed_every": 1},
}


def _nbytes(a) -> int:
    if isinstance(a, np.ndarray):
        return a.nbytes
    if type(a).__name__ == "ScalarNdarray":                  # a Taichi ndarray
        return int(np.prod(a.shape)) * 8
    return 0


def _arrays(*objects) -> int:
    """Bytes of the distinct arrays among the attributes of objects (tuples opened)."""
    seen, total = set(), 0
    for obj in objects:
        for v in vars(obj).values():
            for a in (v if isinstance(v, (tuple, list)) else (v,)):
                n = _nbytes(a)
                if n and id(a) not in seen:
                    seen.add(id(a))
                    total += n
    return total


@pytest.mark.parametrize("nc, ns, cap, sym, precision", [
    (4, 10, 40, True, "mixed"), (4, 10, 200, True, "double"), (2, 4, 3, False, "mixed"),
    (8, 32, 100, True, "mixed"), (1, 1, 1, False, "double")])
def test_the_estimate_counts_the_lattice_arrays(nc, ns, cap, sym, precision):
    """A VortexLattice and its bound launches (the one-launch evaluation only for a small
    wing), made as a run makes them: the arrays they hold add up to the estimate's lattice
    terms within 10 % (it counts each one)."""
    cfg = AeroConfig(nc=nc, ns=ns, rho=1.0, v_inf=(1.0, 0.0, 0.0), dt=0.01,
                     core_radius=0.01, wake_rows=cap, symmetric=sym,
                     rollup_precision=precision)
    vl = VortexLattice(cfg)
    roll = bindings.bind_rollup(vl)
    bound = [roll] + ([bindings.bind_small(vl)] if vl.one_launch else [])
    measured = _arrays(vl, *bound) + sum(a.nbytes for a in roll.launch.args[-3:]
                                         if precision == "mixed")
    est = sum(budget.lattice_arrays(nc, ns, cap, precision == "mixed", False).values())
    assert measured == pytest.approx(est, rel=0.10)


def test_the_treecode_allowance_covers_the_tree():
    for n in (20_000, 100_000):
        tree = treecode.SegmentTree()
        tree.reserve(n_seg=n, n_pts=n)
        got = sum(getattr(tree, k).nbytes for k in ("seg", "node", "mom", "cmom", "seg_keys",
                                                     "pt_keys", "_counts"))
        assert got <= budget.TREE_BYTES_PER_SEGMENT * n


def _measured_bytes(sc, monkeypatch) -> int:
    """What three steps of the scene allocate: the peak of the NumPy and Python heap
    (tracemalloc) and the Taichi ndarrays made (bindings.taichi_array, counted)."""
    made = []
    real = bindings.taichi_array

    def counted(arg):
        a = real(arg)
        made.append(_nbytes(a))
        return a

    monkeypatch.setattr(bindings, "taichi_array", counted)
    calls = [0]

    def stop():
        calls[0] += 1
        return calls[0] >= 3

    tracemalloc.start()
    try:
        api.run(sc, stop=stop)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
        monkeypatch.setattr(bindings, "taichi_array", real)
    return peak + sum(made)


@pytest.fixture(scope="module")
def warm():
    """One run of each model first, unmeasured: a process's first run also imports the
    solvers and compiles kernels, which is the process's cost (budget.PROCESS_BYTES), not
    the scene's."""
    from conftest import ROOT

    api.run(WING, stop=lambda: True)
    api.run(str(ROOT / "scenes" / "tethered.yaml"),
            {"time": {"steps_per_period": 40, "periods": 1, "warmup_periods": 1},
             "wake": {"shed_per_period": 20}}, stop=lambda: True)


wing_scenes = st.fixed_dictionaries({
    "nc": st.integers(1, 8), "ns": st.integers(1, 24), "steps": st.integers(4, 3000),
    "shed_every": st.sampled_from([1, 2, 5]), "wake_rows": st.one_of(st.none(),
                                                                        st.integers(1, 400)),
    "symmetric": st.booleans(), "precision": st.sampled_from(["mixed", "double"]),
    "snapshots": st.booleans()})
butterfly_scenes = st.fixed_dictionaries({
    "spp": st.sampled_from([20, 40, 100, 200, 1000]), "shed": st.sampled_from([10, 20, 50]),
    "wake_periods": st.sampled_from([1, 2, 4]), "periods": st.integers(1, 40),
    "scene": st.sampled_from(["tethered", "free_flight", "tethered_torsion"])})


SLOW = [HealthCheck.too_slow, HealthCheck.function_scoped_fixture]


@settings(max_examples=12, deadline=None, suppress_health_check=SLOW)
@given(w=wing_scenes)
def test_no_accepted_wing_scene_allocates_more_than_twice_its_estimate(w, monkeypatch, warm):
    scene = yaml.safe_load(yaml.safe_dump(WING))
    scene["wing"]["panels"] = {"chordwise": w["nc"], "spanwise": w["ns"]}
    scene["wing"]["symmetric"] = w["symmetric"]
    scene["time"]["duration"] = round(w["steps"] * 0.1, 6)
    scene["wake"] = {"free": True, "shed_every": w["shed_every"], "rollup_precision":
                     w["precision"], **({"rows": w["wake_rows"]} if w["wake_rows"] else {})}
    if w["snapshots"]:
        scene["output"] = {"snapshots": {"every": 0.5}}
    try:
        sc = api.load(scene)
    except SceneError:
        assume(False)
    est = budget.estimate(sc).memory_bytes
    assert _measured_bytes(sc, monkeypatch) <= 2 * est


@settings(max_examples=6, deadline=None, suppress_health_check=SLOW)
@given(b=butterfly_scenes)
def test_no_accepted_butterfly_scene_allocates_more_than_twice_its_estimate(b, monkeypatch,
                                                                          warm):
    from conftest import ROOT

    over = {"time": {"steps_per_period": b["spp"], "periods": b["periods"],
                     "warmup_periods": 1},
            "wake": {"shed_per_period": b["shed"], "periods": b["wake_periods"]}}
    try:
        sc = api.load(str(ROOT / "scenes" / f"{b['scene']}.yaml"), over)
    except SceneError:
        assume(False)
    est = budget.estimate(sc).memory_bytes
    assert _measured_bytes(sc, monkeypatch) <= 2 * est


def test_a_run_that_would_not_fit_is_refused_with_one_line(tmp_path, capsys, monkeypatch):
    """On a machine of 100 MiB the smallest run does not fit (the process alone is
    budget.PROCESS_BYTES): exit 2, one line with the estimate and the way round it, and no
    folder made; --no-memory-check runs it, and every summary holds the estimate."""
    monkeypatch.setattr(budget, "machine_memory", lambda: 100 * 2**20)
    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump(WING))
    out = tmp_path / "out"
    capsys.readouterr()
    assert cli.main(["run", str(p), "-o", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "more than 80% of this machine's 100 MiB" in err
    assert "--no-memory-check" in err and not out.exists()
    assert cli.main(["run", str(p), "-o", str(out), "--quiet", "--no-memory-check"]) == 0
    summary = api.run(WING, memory_check=False).summary
    assert summary["estimate"]["memory_bytes"] == budget.estimate(api.load(WING)).memory_bytes


def test_the_estimate_grows_with_what_multiplies_the_work():
    """Twice the steps, twice the time series; twice the wake rows, about twice the wake's
    arrays and, with the wake at full length, about twice the roll-up's evaluations."""
    a = budget.estimate(api.load(WING))
    b = budget.estimate(api.load(WING, {"time": {"duration": 4.0}}))
    assert b.arrays["time series"] == pytest.approx(2 * a.arrays["time series"], rel=0.06)
    assert b.arrays["wake"] > 1.9 * a.arrays["wake"]
    assert b.biot_savart > 3.5 * a.biot_savart         # steps x wake: quadratic in time


def test_the_phase_allowance_covers_a_tethered_phase():
    """A tethered run with rigid wings caches every phase's body and wing geometry
    (butterfly/coupled.Coupled._phase): what one phase holds is within the estimate's
    allowance for it."""
    from conftest import ROOT
    from taichi_flap.butterfly import multibody as mb
    from taichi_flap.butterfly.coupled import Coupled

    sc = api.load(str(ROOT / "scenes" / "tethered.yaml"),
                  {"time": {"steps_per_period": 40}, "wake": {"shed_per_period": 20}})
    cp = Coupled(sc)
    q, qd = np.zeros(mb.NQ), np.zeros(mb.NQ)
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        for p in range(40):
            cp._phase(p * sc.dt, q, qd)
        per_phase = (tracemalloc.get_traced_memory()[0] - before) / 40
    finally:
        tracemalloc.stop()
    allowance = budget.PHASE_BYTES + 8 * 6 * (sc.nc + 1) * (sc.ns + 1)
    assert len(cp.phases) == 40 and per_phase <= allowance


def test_the_restated_sizes_are_the_solvers_own():
    """budget.py restates a few of the solvers' sizes so that the loader never imports
    Taichi: each is the solver's."""
    from taichi_flap.kernels import biot_savart, lattice
    from taichi_flap.viz import field

    assert budget.TREE_MIN_SEGMENTS == bindings.TREE_MIN_SEGMENTS
    assert budget.SMALL_SOLVE == bindings.SMALL_SOLVE
    assert budget.SCRATCH_COLUMNS == biot_savart.SCRATCH_SHAPE[1]
    assert budget.FIELD_MAX_POINTS == field.MAX_POINTS
    for n, ns in ((1, 1), (5, 10), (41, 13)):
        assert budget.segments(n, ns) == lattice.segment_count(n, ns)
