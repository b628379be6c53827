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
