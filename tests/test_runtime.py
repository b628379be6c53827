"""The one ti.init (taichi_flap/runtime.py): CPU and float64 by default; asking for a GPU
where there is none says so in one line and runs on the CPU."""
import subprocess
import sys

from conftest import ROOT
from taichi_flap import runtime


def test_default_backend_is_the_cpu_and_a_second_call_keeps_it():
    assert runtime.ensure() == "cpu"
    assert runtime.ensure("gpu") == "cpu"          # cannot re-initialise: first choice stays
    import taichi as ti
    assert ti.lang.impl.current_cfg().default_fp == ti.f64


def test_gpu_request_falls_back_to_the_cpu_with_one_line():
    code = "from taichi_flap import runtime; print(runtime.ensure('gpu'))"
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0
    backend = r.stdout.strip().splitlines()[-1]
    assert backend in ("cpu", "cuda", "vulkan")
    if backend == "cpu":
        lines = [ln for ln in r.stderr.splitlines() if "GPU" in ln]
        assert len(lines) == 1 and "running on the CPU" in lines[0]
