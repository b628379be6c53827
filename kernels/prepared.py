"""A kernel launch whose arguments are bound once: the hot launches of the solver's loop.

Calling a Taichi kernel from Python costs far more than a butterfly's kernel work: Taichi
1.7 re-derives the instance from every argument's type and fills a fresh launch context
argument by argument in Python (measured on the 2-core machine of issue 10: 2.5 ms of a
4.6 ms evaluation with the 40-row wake, 1.4 ms of it before the kernel starts). A
``Prepared`` launch does that work once. Its arrays are bound for its whole life, so the
caller writes its inputs into them in place and reads its outputs from them; only scalar
arguments change between launches (``__call__(**scalars)``). The arithmetic is that of the
plain call, bit for bit (tests/test_prepared.py).

The fast path uses Taichi's launch context directly, which Taichi 1.7 documents nowhere. It
is taken only on the CPU backend and on Taichi 1.7, where its behaviour was read and is
tested; anywhere else (a GPU, another Taichi) the launch is the plain call with the bound
arguments, with the same results. Every array is bound by its host address, a Taichi
ndarray too (on the CPU its memory is host memory): Taichi's CPU launcher turns an ndarray
bound as such into its host pointer inside the context on the first launch and marks it
done, so that a reused context then writes through a stale pointer (it did, here: heap
corruption from the second launch on), and binding it again before every launch cost
3-7 us an ndarray.

Owns no arrays and knows nothing of the solver: it binds what it is given.
"""
from __future__ import annotations

import numpy as np
import taichi as ti

_FAST_TAICHI = (1, 7)


class Prepared:
    """``kernel(*args)`` ready to launch again and again.

    kernel: a ``@ti.kernel`` function without template arguments; args: its arguments in
    order, every array C-contiguous. The arrays stay bound (the object keeps them alive):
    write them in place, never rebind them. ``prepared(name=value, ...)`` launches with
    new values of scalar arguments, which then stay until changed again.
    """

    def __init__(self, kernel, *args):
        self._kernel = kernel
        self._args = list(args)
        self._names = {}
        primal = kernel._primal
        if len(args) != len(primal.arguments):
            raise TypeError(f"{primal.func.__name__} takes {len(primal.arguments)} arguments, "
                            f"got {len(args)}")
        for i, (arg, meta) in enumerate(zip(args, primal.arguments)):
            self._names[meta.name] = i
            if isinstance(arg, np.ndarray) and not arg.flags.c_contiguous:
                raise ValueError(f"argument {meta.name} is not C-contiguous")
            if isinstance(arg, (bool, np.generic)):
                self._args[i] = arg.item() if isinstance(arg, np.generic) else int(arg)
        self._ctx = None
        if (tuple(ti.__version__[:2]) == _FAST_TAICHI
                and ti.lang.impl.current_cfg().arch in (ti.x64, ti.arm64)):
            self._bind(primal)

    @property
    def fast(self) -> bool:
        """Whether launches bypass Taichi's per-call argument handling (CPU, Taichi 1.7)."""
        return self._ctx is not None

    def _bind(self, primal) -> None:
        from taichi.lang import impl
        from taichi.lang._ndarray import Ndarray
        from taichi.lang.kernel_impl import template
        from taichi.types import primitive_types

        key = primal.ensure_compiled(*self._args)
        t_kernel = primal.compiled_kernels[key]
        prog = impl.get_runtime().prog
        ctx = t_kernel.make_launch_context()
        self._scalar_setters = {}
        for i, (arg, meta) in enumerate(zip(self._args, primal.arguments)):
            ann = meta.annotation
            if isinstance(ann, template):
                raise TypeError(f"{meta.name}: template arguments are not supported")
            idx = (i,)
            if id(ann) in primitive_types.real_type_ids:
                self._scalar_setters[i] = (ctx.set_arg_float, float)
            elif id(ann) in primitive_types.integer_type_ids:
                self._scalar_setters[i] = (ctx.set_arg_int, int)
            elif isinstance(arg, Ndarray):
                # on the CPU an ndarray's memory is host memory: bound by its address like a
                # NumPy array, it needs no binding again (module docstring)
                nd = arg.arr
                ctx.set_arg_external_array_with_shape(
                    idx, int(prog.get_ndarray_data_ptr_as_int(nd)),
                    nd.nelement() * nd.element_size(), tuple(nd.total_shape()), 0)
                continue
            elif isinstance(arg, np.ndarray):
                ctx.set_arg_external_array_with_shape(idx, int(arg.ctypes.data), arg.nbytes,
                                                      arg.shape, 0)
                continue
            else:
                raise TypeError(f"{meta.name}: unsupported argument {type(arg).__name__}")
            setter, cast = self._scalar_setters[i]
            setter(idx, cast(arg))
        self._compiled = prog.compile_kernel(prog.config(), prog.get_device_caps(), t_kernel)
        self._prog = prog
        self._ctx = ctx

    def __call__(self, **scalars) -> None:
        for name, value in scalars.items():
            i = self._names[name]
            if not isinstance(self._args[i], (int, float)):
                raise TypeError(f"{name} is an array argument: write it in place")
            self._args[i] = value
            if self._ctx is not None:
                setter, cast = self._scalar_setters[i]
                setter((i,), cast(value))
        if self._ctx is None:
            self._kernel(*self._args)
            return
        self._prog.launch_kernel(self._compiled, self._ctx)
