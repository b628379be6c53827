"""The one ti.init (taichi_flap/core/runtime.py): CPU and float64 by default; asking for a GPU
where there is none says so in one line and runs on the CPU."""
import subprocess
import sys

from conftest import ROOT
from taichi_flap.core import runtime


def test_default_backend_is_the_cpu_and_a_second_call_keeps_it():
    assert runtime.ensure() == "cpu"
    assert runtime.ensure("gpu") == "cpu"          # cannot re-initialise: first choice stays
    import taichi as ti
    assert ti.lang.impl.current_cfg().default_fp == ti.f64


def test_gpu_request_falls_back_to_the_cpu_with_one_line():
    code = "from taichi_flap.core import runtime; print(runtime.ensure('gpu'))"
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0
    backend = r.stdout.strip().splitlines()[-1]
    assert backend in ("cpu", "cuda")
    if backend == "cpu":
        # our one line, and no Taichi warning of the probe before it
        assert r.stderr.strip().splitlines() == [
            "taichi_flap: no CUDA GPU available; running on the CPU"], r.stderr


def test_a_run_asked_for_a_gpu_runs_on_what_there_is(tmp_path):
    """`run --arch gpu` finishes (on the CPU where there is no CUDA: no Vulkan device, not
    even Mesa's software one, is taken for a GPU) and summary.json records the backend used;
    quiet, it says nothing (runtime.ensure's one line is the test above)."""
    import json

    out = tmp_path / "o"
    r = subprocess.run([sys.executable, "-m", "taichi_flap", "run",
                        "scenes/validation/steady_ar1.yaml", "--arch", "gpu", "--quiet", "-o",
                        str(out)], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    used = json.loads((out / "summary.json").read_text())["backend"]
    assert used["requested"] == "gpu" and used["used"] in ("cpu", "cuda")
    assert r.stderr == ""               # --quiet: not a word, Taichi's warnings included


def test_a_process_that_started_taichi_exits_cleanly():
    """Ten processes, one after another, that start Taichi through runtime.ensure all exit
    with status 0. With the BLAS limited after ti.init (threadpoolctl scanning the libraries
    Taichi had loaded) about one in four crashed at exit (SIGSEGV or SIGBUS after their last
    line; measured 3 in 8; this test failed 2 runs in 2 with that order)."""
    code = "from taichi_flap.core import runtime; runtime.ensure('cpu')"
    status = [subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                             timeout=120).returncode for _ in range(10)]
    assert status == [0] * 10


def test_a_kernels_compile_error_still_names_its_file_and_line(tmp_path):
    """runtime._lighter_frontend keeps the file, line and function in Taichi's debug
    information (not the caret excerpt), which is what a compile error is found by."""
    import importlib.util
    import os

    import numpy as np
    import pytest
    import taichi as ti

    runtime.ensure()
    source = tmp_path / "broken_kernel.py"
    source.write_text("import taichi as ti\n"
                      "\n"
                      "@ti.func\n"
                      "def helper(x):\n"
                      "    return x + undefined_name\n"          # line 5: the error
                      "\n"
                      "@ti.kernel\n"
                      "def broken(a: ti.types.ndarray(dtype=ti.f64, ndim=1)):\n"
                      "    for i in range(a.shape[0]):\n"
                      "        a[i] = helper(a[i])\n")
    spec = importlib.util.spec_from_file_location("broken_kernel", source)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    with pytest.raises(Exception) as exc:
        module.broken(np.zeros(3))
    text = str(exc.value)
    assert "undefined_name" in text and "broken_kernel.py" in text, text
    assert "line 5" in text, text
    if tuple(ti.__version__[:2]) == (1, 7) and not os.environ.get(runtime.FULL_DEBUG_ENV):
        assert "^" not in text, text           # the lighter frontend's: no caret excerpt


def test_a_ti_func_called_from_many_sites_compiles_as_before():
    """The source lines of a ti.func are read once and reused at every call site: a kernel
    calling one function at three sites, with different arguments, gives the same numbers
    as the formula."""
    import numpy as np
    import taichi as ti

    runtime.ensure()

    @ti.func
    def square_plus(x, c):
        return x * x + c

    @ti.kernel
    def three(a: ti.types.ndarray(dtype=ti.f64, ndim=1)):
        for i in range(a.shape[0]):
            a[i] = square_plus(a[i], 1.0) + square_plus(2.0, a[i]) - square_plus(a[i], -3.0)

    x = np.array([0.5, -1.25, 3.0])
    a = x.copy()
    three(a)
    assert np.array_equal(a, (x * x + 1.0) + (4.0 + x) - (x * x - 3.0))
