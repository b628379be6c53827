"""Reading scene files (taichi_flap/scene/scene_file.py, behind scene.read_yaml): whatever a file
holds, loading it ends within a second in a scene or in a SceneError, never in a hang, a
traceback or a giant message; at the command line that is exit 2 and one short line naming the
file (and the key where there is one)."""
import copy
import os
import random
import time

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import SCENES
from taichi_flap import cli, scene
from taichi_flap.core.errors import SceneError
from taichi_flap.scene import scene_file
from taichi_flap.scene.reader import short

GOOD = {
    "name": "loader-test", "model": "wing", "fluid": {"density": 1.0, "speed": 1.0},
    "wing": {"planform": {"kind": "rectangle", "aspect_ratio": 4.0, "chord": 1.0},
             "panels": {"chordwise": 2, "spanwise": 4}, "symmetric": True},
    "motion": {"kind": "heave", "amplitude": 0.05, "reduced_frequency": 0.5},
    "time": {"dt": 0.2, "duration": 7.0},
    "wake": {"free": True, "shed_every": 1},
}
GOOD_TEXT = yaml.safe_dump(GOOD, sort_keys=False)
LOADERS = [scene_file.PythonSceneLoader] + (
    [scene_file.CSceneLoader] if hasattr(scene_file, "CSceneLoader") else [])


def with_value(key: str, text: str) -> str:
    """GOOD as YAML with the value at dotted ``key`` replaced by the YAML ``text``."""
    d = yaml.safe_load(GOOD_TEXT)
    node, parts = d, key.split(".")
    for k in parts[:-1]:
        node = node[k]
    node[parts[-1]] = "VALUE_PLACEHOLDER"
    return yaml.safe_dump(d, sort_keys=False).replace("VALUE_PLACEHOLDER", text)


def run_cli(capsys, path, tmp_path):
    """(exit status, stderr stripped, seconds) of `python -m taichi_flap run path`."""
    capsys.readouterr()
    t0 = time.perf_counter()
    rc = cli.main(["run", str(path), "-o", str(tmp_path / "out"), "--quiet"])
    return rc, capsys.readouterr().err.strip(), time.perf_counter() - t0


def assert_one_short_line(rc, err, seconds, path, *needles):
    assert rc == 2
    assert len(err.splitlines()) == 1 and len(err) < 400, err[:500]
    assert str(path) in err
    rest = err.replace(str(path), "")                # the file's name is no evidence
    for n in needles:
        assert n in rest, err
    assert seconds < 1.0


def billion_laughs(levels: int = 9, width: int = 10) -> str:
    """A flow list whose last item expands to width**levels 'lol's through nested aliases."""
    parts = ["&l0 [" + ", ".join(["lol"] * width) + "]"]
    parts += [f"&l{i} [" + ", ".join([f"*l{i - 1}"] * width) + "]" for i in range(1, levels)]
    return "[" + ", ".join(parts + [f"*l{levels - 1}"]) + "]"


@pytest.mark.parametrize("key", ["model", "wing.symmetric", "fluid.speed"])
def test_billion_laughs_is_rejected_at_once(tmp_path, capsys, key):
    p = tmp_path / "bomb.yaml"
    p.write_text(with_value(key, billion_laughs()))
    rc, err, s = run_cli(capsys, p, tmp_path)
    assert_one_short_line(rc, err, s, p, key, "anchors and aliases (& and *) are not allowed",
                          "line")


def line_of(text, s):
    return text[:text.index(s)].count("\n") + 1


def _deep_list(n):
    return "name: x\nmodel: " + "[" * n + "]" * n + "\n"


def _deep_map(n):
    return "name: x\nmodel: " + "{a: " * n + "1" + "}" * n + "\n"


def _deep_block(n):
    return "name: x\nmodel:\n" + "".join(" " * (i + 1) + "a:\n" for i in range(n))


BAD_FILES = {
    # name: (content (bytes or text), what the message must contain)
    "garbage": (random.Random(1).randbytes(4096), ["UTF-8"]),
    "utf16": (GOOD_TEXT.encode("utf-16"), ["UTF-16", "UTF-8"]),
    "nul": (GOOD_TEXT.replace("loader-test", "loader\0test").encode(), ["NUL", "byte offset"]),
    "oversize": ("# padding\n" * ((2 << 20) // 10) + GOOD_TEXT, ["2 MiB", "at most 1 MiB"]),
    "deep_list": (_deep_list(5000), ["deeper than 32"]),
    "deep_map": (_deep_map(5000), ["deeper than 32"]),
    "deep_block": (_deep_block(1000), ["deeper than 32"]),      # 0.5 MB of indentation
    "dup_top": (GOOD_TEXT + "name: again\n",
                ["name: duplicate key (first at line 1, again at line "
                 f"{line_of(GOOD_TEXT + 'name: again', 'name: again')})"]),
    "dup_nested": (GOOD_TEXT.replace("chordwise: 2", "chordwise: 2\n    chordwise: 3"),
                   ["wing.panels.chordwise: duplicate key (first at line "
                    f"{line_of(GOOD_TEXT, 'chordwise')}, again at line "
                    f"{line_of(GOOD_TEXT, 'chordwise') + 1})"]),
    "quoted_number": (GOOD_TEXT.replace("speed: 1.0", 'speed: "1.0"'),
                      ["fluid.speed", "expected a number, got a string '1.0'"]),
    "quoted_integer": (GOOD_TEXT.replace("chordwise: 2", "chordwise: '2'"),
                       ["wing.panels.chordwise", "expected an integer, got a string"]),
    "anchor": (GOOD_TEXT.replace("fluid:", "fluid: &f").replace("wake:", "wake: *f\nx:"),
               ["fluid", "anchors and aliases"]),
    "python_tag": (GOOD_TEXT.replace("name: loader-test", "name: !!python/object/apply:os.system"
                                     " [echo hi]"), ["name", "YAML tag"]),
    "control_char": (GOOD_TEXT.replace("loader-test", "loader\x1btest"),
                     ["U+001B", "line 1, column"]),
    "huge_integer": (GOOD_TEXT.replace("chordwise: 2", "chordwise: 0x" + "f" * 3000),
                     ["wing.panels.chordwise", "sensible size", "<an integer of about"]),
    "giant_string": (with_value("wing.symmetric", "x" * 500_000),
                     ["wing.symmetric", "true or false, got 'xxxx"]),
    "empty": ("# nothing here\n", ["the file is empty"]),
    "two_documents": (GOOD_TEXT + "---\n" + GOOD_TEXT, ["a single YAML document"]),
    "list_at_top": ("- 1\n- 2\n", ["expected a mapping at the top level, got list"]),
}


@pytest.mark.parametrize("name", sorted(BAD_FILES))
def test_bad_files_exit_2_with_one_short_line(tmp_path, capsys, name):
    content, needles = BAD_FILES[name]
    p = tmp_path / f"{name}.yaml"
    if isinstance(content, bytes):
        p.write_bytes(content)
    else:
        p.write_text(content, encoding="utf-8")
    rc, err, s = run_cli(capsys, p, tmp_path)
    assert_one_short_line(rc, err, s, p, *needles)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("scene_name,old,new,needles", [
    # found by the fuzzing below: an integer too large for a float in an outline ...
    ("outline_flap.yaml", "[[0.0, 0.0], [0.015", "[[0.0, 0x" + "f" * 300 + "], [0.015",
     ["wing.planform", "invalid outline", "numbers"]),
    ("outline_flap.yaml", "[[0.0, 0.0], [0.015", "[[0.0, '" + "x" * 5000 + "'], [0.015",
     ["wing.planform", "invalid outline", "numbers"]),
    # ... and values each within its limits whose combination overflows
    ("outline_flap.yaml", "frequency: 10.4", "frequency: 1e-307", ["too extreme"]),
    ("validation/heave_k0.1.yaml", "free: false", "free: false, periods: 1",
     ["too extreme"]),
    # ... and a long harmonic list, which made the load take 14 s (each harmonic adds to the
    # checks over the period as well as to every step)
    ("tethered_camber.yaml", "cos: [-2.84, 0.21,", "cos: [" + "0.1, " * 1700 + "-2.84, 0.21,",
     ["front_deg.cos", "1705 harmonics", "at most 64"]),
    ("tethered.yaml", "cos: [-30.0]", "cos: [" + "0.0, " * 64 + "-30.0]",
     ["th_a.cos", "65 harmonics", "at most 64"]),
])
def test_extreme_values_in_shipped_scenes(tmp_path, capsys, scene_name, old, new, needles):
    text = (SCENES / scene_name).read_text()
    assert old in text
    text = text.replace(old, new)
    if "heave" in scene_name:           # omega = 2 k U / c underflows to 0
        text = text.replace("reduced_frequency: 0.1", "reduced_frequency: 1e-300")
        text = text.replace("speed: 1.0", "speed: 1e-100")
    p = tmp_path / "extreme.yaml"
    p.write_text(text)
    rc, err, s = run_cli(capsys, p, tmp_path)
    assert_one_short_line(rc, err, s, p, *needles)


def test_a_directory_is_not_a_scene(tmp_path, capsys):
    d = tmp_path / "scenes.yaml"
    d.mkdir()
    rc, err, s = run_cli(capsys, d, tmp_path)
    assert_one_short_line(rc, err, s, d, "is a directory, not a file")


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="needs /dev/zero")
def test_endless_and_special_files_are_not_read_forever(tmp_path):
    t0 = time.perf_counter()
    with pytest.raises(SceneError, match="larger than 1 MiB"):
        scene_file.read("/dev/zero")
    if hasattr(os, "mkfifo"):                   # a named pipe with no writer: empty, no wait
        fifo = tmp_path / "pipe.yaml"
        os.mkfifo(fifo)
        with pytest.raises(SceneError, match="empty"):
            scene.load(fifo)
    assert time.perf_counter() - t0 < 1.0


def test_a_1_mib_scene_is_still_read(tmp_path):
    p = tmp_path / "big.yaml"
    text = GOOD_TEXT + "# " + "x" * ((1 << 20) - len(GOOD_TEXT) - 3) + "\n"
    p.write_text(text)
    assert p.stat().st_size == 1 << 20
    assert scene.load(p).name == "loader-test"


@pytest.mark.parametrize("loader", LOADERS, ids=lambda c: c.__name__)
@pytest.mark.parametrize("text,expected", [
    ("1e-3", 0.001), ("1E5", 1e5), ("+1.5e+3", 1500.0), (".5", 0.5), ("-.5", -0.5),
    ("2e-1", 0.2), ("1.0e5", 1e5), ("1.", 1.0), ("1.5e-5", 1.5e-5), ("-2.5E-2", -0.025),
    ("7", 7), ("-3", -3), ("0x1f", 31), ("1_000", 1000), ("'1e-3'", "1e-3"), ('"7"', "7"),
    ("e5", "e5"), ("1e", "1e"), ("1.2.3", "1.2.3"), ("2001-12-14", "2001-12-14"),
    ("<<", "<<"), ("=", "="), ("~", None), ("!!str 1e-3", "1e-3"),
    # booleans as YAML 1.2 reads them: yes/no/on/off are text (YAML 1.1 made them booleans)
    ("true", True), ("True", True), ("FALSE", False), ("yes", "yes"), ("No", "No"),
    ("on", "on"), ("OFF", "OFF"), ("y", "y"),
])
def test_yaml_1_2_floats_are_numbers_and_ints_stay_ints(loader, text, expected):
    v = scene_file.loads(f"v: {text}\n", loader=loader)["v"]
    assert v == expected and type(v) is type(expected)


@pytest.mark.parametrize("text", ["yes", "on", "Off"])
def test_a_yaml_1_1_boolean_is_refused_with_a_line_that_says_why(tmp_path, text):
    p = tmp_path / "s.yaml"
    p.write_text(with_value("wing.symmetric", text))
    with pytest.raises(SceneError, match=r"wing\.symmetric: expected true or false, got "
                                         r"'.*' \(scene files are YAML 1\.2"):
        scene.load(p)
    p.write_text(with_value("wing.symmetric", "false"))
    assert scene.load(p).symmetric is False


def test_exponent_numbers_load_and_quoted_numbers_do_not(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text(GOOD_TEXT.replace("dt: 0.2", "dt: 1e-3").replace("speed: 1.0", "speed: 1E0"))
    sc = scene.load(p)
    assert sc.dt == 1e-3 and sc.speed == 1.0
    p.write_text(GOOD_TEXT.replace("dt: 0.2", "dt: '1e-3'"))
    with pytest.raises(SceneError, match=r"time\.dt: expected a number, got a string '1e-3'"):
        scene.load(p)


@pytest.mark.parametrize("loader", LOADERS, ids=lambda c: c.__name__)
@pytest.mark.parametrize("text,key,what", [
    ("a: {b: [1, {c: 1, c: 2}]}", "a.b[1].c", "duplicate key (first at line 1, again at line 1)"),
    ("a: 1\nb: 2\na: 3\n", "a", "duplicate key (first at line 1, again at line 3)"),
    ("{1: x, 1.0: y}", "1.0", "duplicate key"),
    ("a: [x, &y z]", "a[1]", "anchors and aliases"),
    ("a: *y", "a", "anchors and aliases"),
    ("a: !!binary aGk=", "a", "YAML tag tag:yaml.org,2002:binary is not allowed"),
    ("a: !!set {x}", "a", "YAML tag tag:yaml.org,2002:set is not allowed"),
    ("a: !!omap [b: 1]", "a", "is not allowed"),
    ("a: !local x", "a", "YAML tag !local is not allowed"),
    ("a: !!int abc", "a", "cannot read 'abc' as int"),
    ("a: " + "9" * 5000, "a", "as int"),
    ("a: 0x" + "f" * 4000, "a", "more than 4300 digits"),
    ("? [1]\n: 2\n", "", "a mapping key must be a plain value"),
    ("a: 1\n---\nb: 2\n", "", "a single YAML document"),
    ("a: [1, 2\n", "", "YAML syntax error at line 2, column 1"),
    ("a: " + "[" * 40 + "]" * 40, "a[0][0]", "collections nest deeper than 32 levels"),
    ("a: " + "[" * 5000, "", "collections nest deeper than 32 levels"),
    ("a: " + "{b: " * 5000, "a.b.b.b", "collections nest deeper than 32 levels"),
])
def test_loader_rules(loader, text, key, what):
    with pytest.raises(SceneError) as e:
        scene_file.loads(text, "f.yaml", loader=loader)
    assert e.value.file == "f.yaml" and e.value.key.startswith(key) and what in e.value.expected
    assert "\n" not in str(e.value) and len(str(e.value)) < 300


@pytest.mark.parametrize("loader", LOADERS, ids=lambda c: c.__name__)
def test_nesting_at_the_limit_is_fine(loader):
    v = scene_file.loads("a: " + "[" * 31 + "1" + "]" * 31, loader=loader)
    for _ in range(32):                         # the top mapping and 31 lists
        v = v["a"] if isinstance(v, dict) else v[0]
    assert v == 1


def test_node_count_limit():
    text = "a: [" + "1, " * 150_000 + "1]"
    t0 = time.perf_counter()
    with pytest.raises(SceneError, match="more than 100000 values"):
        scene_file.loads(text)
    assert time.perf_counter() - t0 < 2.0
    with pytest.raises(SceneError, match="more than 1000 values"):   # the slow loader too
        scene_file.loads(text, loader=scene_file.PythonSceneLoader, max_nodes=1000)


def test_short_quotes_are_cheap_whatever_the_value():
    """scene.reader.short (every quoted value in an error message) on values that repr() would
    take minutes, gigabytes or an exception to print."""
    shared = ["lol"] * 10
    for _ in range(9):
        shared = [shared] * 10                      # 10**10 'lol's when printed in full
    deep = []
    for _ in range(100_000):
        deep = [deep]
    values = [shared, deep, 10 ** 10_000, "x" * 10_000_000, {i: i for i in range(100_000)},
              {"k" * 1000: ["v" * 1000]}, "a\nb\r\x00"]
    for v in values:
        t0 = time.perf_counter()
        s = short(v)
        assert len(s) <= 40 and s.isprintable() and time.perf_counter() - t0 < 0.1


# --- fuzzing ---------------------------------------------------------------------------

SHIPPED = sorted(SCENES.glob("*.yaml")) + sorted((SCENES / "validation").glob("*.yaml"))
TEXTS = [p.read_bytes() for p in SHIPPED]
DATA = [yaml.safe_load(t) for t in TEXTS]
DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)

# bits of YAML syntax and troublesome bytes to splice into a scene
TOKENS = [b"&a ", b"*a", b"&a [lol, lol]", b"[", b"]", b"{", b"}", b": ", b":", b"- ", b",",
          b"\n", b"\t", b"   ", b'"', b"'", b"!!", b"!", b"!!python/object:os.system ",
          b"!!binary ", b"#", b"---\n", b"...\n", b"%YAML 1.1\n", b"%TAG ! x\n", b"? ", b"|\n",
          b">-\n", b"<<: ", b"\x00", b"\xff", b"\xef\xbb\xbf", b"\xfe\xff", b"\xc3", b"\r",
          b"\r\n", b"\x1b", b"\x85", "\u2028".encode(), "é".encode(), "💥".encode(),
          b"1e999", b"-1e-999", b"-.inf", b".nan", b"0x" + b"f" * 100, b"9" * 5000, b"~",
          b"yes", b"null", b"1e-3", b'"1.0"', b"1:30", b"0o17", b"\\", b"@", b"`",
          b"[" * 40, b"{a: " * 40, b"2001-12-14", b"=", b"!!set ", b"!!int ", b"!!float ",
          b"- - - - - - - -", b"\"\\u0000\"", b"\"\\x85\""]

positions = st.integers(0, 1 << 20)
text_edit = st.one_of(
    st.tuples(st.just("flip"), positions, st.integers(0, 7)),
    st.tuples(st.just("insert"), positions,
              st.one_of(st.sampled_from(TOKENS), st.binary(min_size=1, max_size=6),
                        st.text(min_size=1, max_size=6).map(lambda s: s.encode("utf-8",
                                                                                 "replace")))),
    st.tuples(st.just("delete"), positions, st.integers(1, 40)),
    st.tuples(st.just("drop_line"), positions),
    st.tuples(st.just("copy_line"), positions, positions),
    st.tuples(st.just("swap_lines"), positions, positions),
)


def apply_text_edits(text: bytes, edits) -> bytes:
    b = bytearray(text)
    for e in edits:
        op, i = e[0], e[1]
        if op in ("flip", "insert", "delete"):
            i %= len(b) + 1
            if op == "flip" and i < len(b):
                b[i] ^= 1 << e[2]
            elif op == "insert":
                b[i:i] = e[2]
            elif op == "delete":
                del b[i:i + e[2]]
        else:
            lines = bytes(b).split(b"\n")
            i %= len(lines)
            if op == "drop_line":
                del lines[i]
            elif op == "copy_line":
                lines.insert(e[2] % (len(lines) + 1), lines[i])
            else:
                j = e[2] % len(lines)
                lines[i], lines[j] = lines[j], lines[i]
            b = bytearray(b"\n".join(lines))
    return bytes(b)


def _timed_load(path, expect_ok):
    t0 = time.perf_counter()
    try:
        scene.load(path)
    except SceneError as exc:
        msg = str(exc)
        assert not expect_ok, msg
        assert msg.isprintable() and len(msg) < 1500 and msg.startswith(str(path)), msg[:2000]
    return time.perf_counter() - t0


def load_quickly(path, expect_ok=False):
    """scene.load(path): a scene or a one-line SceneError naming the file, well under 1 s
    (a slow call is timed once more, so that a busy machine alone does not fail it)."""
    dt = _timed_load(path, expect_ok)
    if dt >= 1.0:
        dt = min(dt, _timed_load(path, expect_ok))
    assert dt < 1.0, f"scene.load took {dt:.2f} s"


FUZZ = settings(deadline=None, database=None, print_blob=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


class Scratch:
    """Writes each fuzzed scene to a new file (rewriting one file in place can cost
    milliseconds: some file systems flush a file truncated and rewritten on close)."""

    def __init__(self, folder):
        self.folder, self.n, self.path = folder, 0, None

    def write(self, data: bytes):
        if self.path is not None:
            self.path.unlink()
        self.n += 1
        self.path = self.folder / f"scene_{self.n}.yaml"
        self.path.write_bytes(data)
        return self.path


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    """A Scratch folder; while the fuzzing runs, launching a Taichi kernel is an error
    (loading a scene validates it and must never start a computation)."""
    from taichi.lang import kernel_impl

    def launched(*args, **kwargs):
        raise AssertionError("scene.load launched a Taichi kernel")

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(kernel_impl.Kernel, "__call__", launched)
        yield Scratch(tmp_path_factory.mktemp("fuzz"))


def test_every_shipped_scene_loads_with_the_new_loader(scratch):
    for text in TEXTS:
        load_quickly(scratch.write(text), expect_ok=True)


@settings(FUZZ, max_examples=2500)
@given(st.integers(0, len(TEXTS)), st.lists(text_edit, min_size=1, max_size=8),
       st.binary(max_size=400))
def test_mutated_scene_text_never_crashes_or_hangs(scratch, which, edits, noise):
    base = TEXTS[which] if which < len(TEXTS) else noise        # now and then pure noise
    load_quickly(scratch.write(apply_text_edits(base, edits)))


# raw YAML for a value, spliced into the dumped text
RAW = ["9" * 5000, "0x" + "f" * 4000, "0x" + "f" * 200, "1e99999", "-1e-99999", ".inf",
       "-.inf", ".nan", "1:30", "0b101", "0o17", "017", "~", "yes", "off", "=", "<<", "2001-12-14",
       "!!float x", "!!int 1.5", "!!binary aGk=", "&a 1", "*a", "!!str 1.0", '"1.0"', "'1e-3'",
       "1e-3", "1E5", "+1.5e+3", ".5", "[]", "{}", "[" * 40 + "]" * 40, "!foo x", "[1, [2, [3]]]",
       '"\\u0000"', '"\\x85\\u2028"', "{a: 1, a: 2}", "[&x 1, *x]", "- 1", "? a", "|\n  text",
       "'" + "x" * 100_000 + "'", "[" + "0.1, " * 5000 + "0.1]", "[[0, 0], [1, 0]]",
       "[[0.0, 1.0], [1, 0.5]]", "[[0, 0], [0x" + "f" * 300 + ", 1]]", "[[0, 'a'], [1, 0]]"]
numbers = st.one_of(st.integers(), st.integers(-10 ** 400, 10 ** 400), st.floats(),
                    st.floats(-1e6, 1e6), st.sampled_from([0, 1, -1, 1e-300, 1e300, 2.5]))
scalars = st.one_of(st.none(), st.booleans(), numbers, st.text(max_size=30),
                    numbers.map(repr), st.sampled_from(["wing", "butterfly", "free", "tethered",
                                                        "flap", "rectangle", "outline", "cpu"]))
values = st.recursive(scalars, lambda kids: st.lists(kids, max_size=5)
                      | st.dictionaries(st.text(max_size=12) | scalars, kids, max_size=4),
                      max_leaves=12)
extremes = st.sampled_from([0, -0.0, 5e-324, -5e-324, 1e-308, 1e-300, 1e-100, 1e-9, 0.5, 1, -1,
                            3, 1e6, 1e12, 9.99e99, 1e100, 1e300, 1.7e308, -1.7e308, 2 ** 63,
                            10 ** 400, -10 ** 400, float("inf"), float("nan"), True, None])
set_number = st.tuples(st.just("number"), positions, st.one_of(extremes, numbers))
tree_edit = st.one_of(
    st.tuples(st.just("set"), positions, values),
    st.tuples(st.just("raw"), positions, st.sampled_from(RAW)),
    st.tuples(st.just("delete"), positions),
    st.tuples(st.just("add"), positions, values, st.text(max_size=12)),
    st.tuples(st.just("quote"), positions),
    set_number, set_number, set_number,
)


def paths(d, prefix=()):
    """Every (container, key) path in a plain tree, as tuples of keys and indices."""
    out = []
    items = d.items() if isinstance(d, dict) else enumerate(d) if isinstance(d, list) else ()
    for k, v in items:
        out.append(prefix + (k,))
        out += paths(v, prefix + (k,))
    return out


def _get(d, path):
    for k in path:
        d = d[k]
    return d


def _is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def apply_tree_edits(d, edits):
    raws = {}
    for op, i, *args in edits:
        value = args[0] if args else None
        ps = paths(d)
        if op == "number":                          # a numeric leaf, set to an extreme
            ps = [p for p in ps if _is_number(_get(d, p))]
        if not ps:                                  # everything deleted
            d = {"name": value}
            continue
        p = ps[i % len(ps)]
        node = d
        for k in p[:-1]:
            node = node[k]
        if op in ("set", "number"):
            node[p[-1]] = value
        elif op == "raw":
            marker = f"RAW_VALUE_{len(raws)}"
            raws[marker] = value
            node[p[-1]] = marker
        elif op == "delete":
            del node[p[-1]]
        elif op == "add" and isinstance(node, dict):
            node[args[1]] = value
        elif op == "quote" and isinstance(node[p[-1]], (int, float)):
            node[p[-1]] = repr(node[p[-1]])
    return d, raws


@settings(FUZZ, max_examples=1500)
@given(st.integers(0, len(DATA) - 1), st.lists(tree_edit, min_size=1, max_size=4),
       st.booleans(), st.booleans())
def test_mutated_scene_values_never_crash_or_hang(scratch, which, edits, flow, uni):
    d, raws = apply_tree_edits(copy.deepcopy(DATA[which]), edits)
    text = yaml.dump(d, Dumper=DUMPER, default_flow_style=flow, allow_unicode=uni,
                     sort_keys=False, width=10 ** 9)
    for marker, raw in raws.items():
        text = text.replace(marker, raw)
    load_quickly(scratch.write(text.encode("utf-8")))

