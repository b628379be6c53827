"""The scene's output block: what it schedules, and the one-line errors of a bad one."""
import pytest

from taichi_flap import scene
from taichi_flap.core.errors import SceneError

T = 0.096          # scenes/tethered.yaml: one recorded period


def _options(output, **extra):
    """The output options of scenes/tethered.yaml at the paper's resolution (T/1000, rows
    every T/20), with the given output block and other overrides."""
    base = {"time": {"steps_per_period": 1000}, "wake": {"shed_per_period": 20}}
    return scene.load("scenes/tethered.yaml", scene.merge(base, {"output": output, **extra})).output


def test_snapshot_times_gather_the_fields_and_the_videos():
    o = _options({"snapshots": {"times": [0.01]}, "field": {"times": [0.048]},
                  "video": {"every": 0.048}})
    dt = T / 1000                  # each time is taken at the nearest step
    assert o.snapshot_times == pytest.approx((0.0, 104 * dt, 500 * dt, 1000 * dt), abs=1e-15)
    assert o.field.plane == "xz" and o.field.times == (0.048,)
    assert o.video.size == (1280, 720) and o.video.fps == 30


def test_an_interval_below_the_step_is_every_step():
    o = _options({"snapshots": {"every": 1e-6}}, time={"steps_per_period": 20})
    assert len(o.snapshot_times) == 21 and o.snapshot_times[1] == pytest.approx(0.0048)


def test_a_field_without_its_own_times_takes_the_snapshots():
    o = _options({"snapshots": {"every": 0.048}, "field": {"plane": "yz", "x": [-0.1, 0.0],
                                                           "slices": 3}})
    assert o.field.times == pytest.approx((0.0, 0.048, 0.096), abs=1e-15)
    assert o.field.depth == (-0.1, 0.0) and o.field.axes == (1, 2, 0)


def test_a_wing_scene_takes_an_output_block_too():
    sc = scene.load("scenes/validation/impulsive_ar8.yaml",
                    {"time": {"duration": 0.5}, "output": {"snapshots": {"every": 0.25},
                                                           "vtk": True}})
    assert sc.output.snapshot_times == pytest.approx((0.0, 0.25, 0.5)) and sc.output.vtk


@pytest.mark.parametrize("output, key, words", [
    ({"snapshots": {"times": [0.5]}}, "output.snapshots.times[0]", "0 to 0.096 s"),
    ({"snapshots": {"every": 0.0}}, "output.snapshots.every", "> 0"),
    ({"snapshots": {"every": 0.01, "times": [0.0]}}, "output.snapshots", "one of every"),
    ({"field": {"slices": 3}}, "output.field", "expected times"),
    ({"field": {"times": [0.0], "y": [0.0, -0.1]}}, "output.field.y", "lo < hi"),
    ({"field": {"times": [0.0], "plane": "xx"}}, "output.field.plane", "one of"),
    ({"video": {"every": 0.01, "size": [641, 480]}}, "output.video.size", "even"),
    ({"vtk": True}, "output.vtk", "snapshots"),
    ({"snapshots": {"every": 0.01}, "movie": {}}, "output.movie", "unknown key"),
])
def test_bad_output_blocks_name_the_key(output, key, words):
    with pytest.raises(SceneError) as exc:
        _options(output)
    assert exc.value.key == key and words in str(exc.value), str(exc.value)


def test_in_vacuum_the_block_asks_for_nothing():
    """No air, no vortex system: the shipped free flight run in vacuum keeps its output block
    (checked) but takes no snapshots."""
    o = _options({"snapshots": {"every": 0.01}}, fluid={"density": 0.0})
    assert o.snapshot_times == () and o.field is None
    with pytest.raises(SceneError):
        _options({"snapshots": {"every": -1.0}}, fluid={"density": 0.0})


def test_copies_of_a_field_time_are_one_field_and_the_fields_are_bounded():
    """Ten thousand copies of one time (a 60 kB file) draw one field, not ten thousand; more
    than 100 distinct times, each a whole grid's velocities, are refused."""
    o = _options({"field": {"times": [0.048] * 9_990 + [0.0480000001, 0.0]}})
    assert o.field.times == (0.0, 0.048)
    with pytest.raises(SceneError, match=r"output\.field\.times: expected at most 100"):
        _options({"field": {"times": [k * 1e-4 for k in range(101)]}})
    with pytest.raises(SceneError, match=r"output\.field: expected at most 100 fields"):
        _options({"snapshots": {"every": 0.0005}, "field": {"plane": "xz"}})


def test_an_outline_of_too_many_points_is_refused():
    le = [[i * 1e-3, 0.0] for i in range(1001)]
    te = [[i * 1e-3, 0.1] for i in range(1001)]
    data = scene.read_yaml("scenes/validation/steady_ar4.yaml")
    data["wing"]["planform"] = {"kind": "outline", "leading_edge": le, "trailing_edge": te}
    with pytest.raises(SceneError, match=r"wing\.planform\.leading_edge: expected at most 1000"):
        scene.parse(data, "steady_ar4.yaml")
    data["wing"]["planform"]["leading_edge"] = le[::10]
    data["wing"]["planform"]["trailing_edge"] = te[::10]
    assert scene.parse(data, "steady_ar4.yaml").planform.semispan == pytest.approx(1.0)
