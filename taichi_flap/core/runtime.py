"""The one place that calls ``ti.init``.

Owns the choice of backend (CPU by default, GPU on request), the floating-point precision
(float64), the number of CPU threads (every core, or $TAICHI_FLAP_THREADS) and the one
thread of the BLAS behind NumPy's dense solves. Every other module calls :func:`ensure`
before launching a kernel; nothing else may call ``ti.init``.
"""
from __future__ import annotations

import contextlib
import io
import os
import sys

# quiet by default: no banner on import, warnings only (a user's own setting wins)
os.environ.setdefault("ENABLE_TAICHI_HEADER_PRINT", "False")
os.environ.setdefault("TI_LOG_LEVEL", "warn")

import taichi as ti  # noqa: E402

_ARCH: str | None = None
_THREADS: int | None = None     # Taichi's CPU threads, as initialised


def ensure(arch: str = "cpu", quiet: bool = False) -> str:
    """Initialise Taichi once and return the backend in use ("cpu" or "cuda").

    arch: "cpu" or "gpu". "gpu" means CUDA; where there is none it says so in one line on
    stderr (Taichi's own warnings of the probe held back) and runs on the CPU. Not Vulkan:
    Taichi 1.7 does not compile the solver's kernels for it (measured with Mesa's Vulkan
    driver: "offload.cpp Begin fails" at the first kernel). A second call is a no-op that
    returns the backend chosen first (Taichi cannot be re-initialised without losing every
    kernel).
    """
    global _ARCH
    if _ARCH is not None:
        return _ARCH
    if arch not in ("cpu", "gpu"):
        raise ValueError(f"arch must be 'cpu' or 'gpu', got {arch!r}")
    common = dict(default_fp=ti.f64, default_ip=ti.i32)
    if arch == "gpu":
        if _has_cuda():
            try:
                _init(arch=ti.cuda, **common)
            except Exception:  # noqa: BLE001 - any failure means "no CUDA here"
                pass
            else:
                if ti.lang.impl.current_cfg().arch == ti.cuda:
                    _ARCH = "cuda"
                    # one GPU thread would crawl through the loops serialised for the CPU
                    from ..kernels import settings
                    settings.SERIAL_LIGHT = False
                    return _ARCH
        if not quiet:
            print("taichi_flap: no CUDA GPU available; running on the CPU", file=sys.stderr)
    global _THREADS
    _THREADS = cpu_threads(quiet)
    _init(arch=ti.cpu, cpu_max_num_threads=_THREADS, **common)
    _ARCH = "cpu"
    return _ARCH


def _has_cuda() -> bool:
    """Whether Taichi finds a CUDA driver, without its warnings when it does not."""
    from taichi.lang import misc

    ti.set_logging_level(ti.ERROR)
    try:
        return bool(misc.is_arch_supported(ti.cuda))
    finally:
        ti.set_logging_level(os.environ.get("TI_LOG_LEVEL", "warn"))


THREADS_ENV = "TAICHI_FLAP_THREADS"


def cpu_threads(quiet: bool = False) -> int:
    """Taichi's CPU threads: every core, or the positive integer in $TAICHI_FLAP_THREADS
    (the study runner sets it in its worker processes, total cores // workers, so that
    parallel runs do not oversubscribe the machine). Anything else there is ignored, with
    one line on stderr."""
    cores = os.cpu_count() or 1
    text = os.environ.get(THREADS_ENV, "").strip()
    if not text:
        return cores
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        if not quiet:
            print(f"taichi_flap: ignoring {THREADS_ENV}={text!r} (expected a positive "
                  f"integer); using {cores} threads", file=sys.stderr)
        return cores
    return n


FULL_DEBUG_ENV = "TAICHI_FLAP_FULL_DEBUG_INFO"
_LIGHTER: list = []              # [True] once the frontend is made lighter (once a process)


def _lighter_frontend() -> None:
    """Make Taichi 1.7's Python frontend cheaper where its work is pure overhead, once (only
    on Taichi 1.7, whose code this was read from: elsewhere nothing changes).

    A fresh process runs Taichi's frontend (the kernel's Python AST to its IR) for every
    kernel it instantiates, even when the offline cache then supplies the compiled code:
    about 2 s before a butterfly's first step (issue 29). Two of its parts cost without
    computing anything: (1) every AST node's debug information, a source excerpt with a
    caret under the node, wrapped by textwrap (36 % of the frontend's time, measured under
    the profiler: 24 178 excerpts for the wing model's first run); it now holds the file,
    line and function, which is what a compile error needs to be found; (2) every ti.func's
    source lines, read and tokenised again at each of its call sites (288 times for the
    butterfly's kernels); they are read once a function. The IR, and so the compiled code
    and the results, are the same (tools/same_loads.py against the version before: bitwise;
    docs/performance.md), and a compile error still names its file and line
    (tests/test_runtime.py). $TAICHI_FLAP_FULL_DEBUG_INFO=1
    keeps Taichi's own frontend, carets and all (for work on the kernels, and for
    tools/bench_startup.py's baseline)."""
    if (_LIGHTER or tuple(ti.__version__[:2]) != (1, 7)
            or os.environ.get(FULL_DEBUG_ENV) == "1"):
        return
    from taichi.lang import kernel_impl
    from taichi.lang.ast import ast_transformer_utils as utils

    def pos_info(self, node):
        return (f'File "{self.file}", line {node.lineno + self.lineno_offset}, in '
                f"{self.func.func.__name__}\n")

    lines = {}
    read = kernel_impl.getsourcelines

    def source_lines(func):
        key = getattr(func, "__code__", func)
        if key not in lines:
            lines[key] = read(func)
        src, start = lines[key]
        return list(src), start

    utils.ASTTransformerContext.get_pos_info = pos_info
    kernel_impl.getsourcelines = source_lines
    _LIGHTER.append(True)


def _init(**kw):
    """ti.init without its "Starting on arch" line on stdout (a run's stdout is its report),
    and the BLAS behind NumPy held to one thread: the solver's dense systems are small (tens
    to a few thousand unknowns, one LU a step), and BLAS's own thread pool fights Taichi's
    for the same cores (measured here under load: a 128 x 128 solve took 110 ms on two
    OpenBLAS threads, 0.28 ms on one). The BLAS is limited before ti.init: threadpoolctl's
    scan of the loaded libraries after it made about one process in four crash at exit
    (SIGSEGV or SIGBUS after its last line; none in 12 with this order)."""
    from threadpoolctl import threadpool_limits

    threadpool_limits(limits=1, user_api="blas")
    _lighter_frontend()
    with contextlib.redirect_stdout(io.StringIO()):
        ti.init(**kw)


def backend() -> str | None:
    """The backend chosen by :func:`ensure`, or None before it was called."""
    return _ARCH


def threads() -> int | None:
    """Taichi's CPU threads as :func:`ensure` set them (None on a GPU or before it)."""
    return _THREADS if _ARCH == "cpu" else None
