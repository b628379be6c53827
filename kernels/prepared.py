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

    kernel: a ``@ti.kernel`` function whose arguments are scalars (floating point or signed
    integer) and ndarrays of a scalar dtype; args: its arguments in order, each array a
    C-contiguous NumPy array or a Taichi ndarray. The arrays stay bound (the object keeps
    them alive): write them in place, never rebind them. ``prepared(name=value, ...)``
    launches with new values of scalar arguments, which then stay until changed again.
    """

    def __init__(self, kernel, *args):
        from taichi.lang._ndarray import Ndarray
        from taichi.lang.util import cook_dtype
        from taichi.types.utils import is_signed
        from taichi.types import ndarray_type, primitive_types

        self._kernel = kernel
        primal = kernel._primal
        name = primal.func.__name__
        if len(args) != len(primal.arguments):
            raise TypeError(f"{name} takes {len(primal.arguments)} arguments, got {len(args)}")
        self._args = []
        self._names = {}
        self._kinds = []        # per argument: "f" or "i" (a scalar), "array"
        for i, (arg, meta) in enumerate(zip(args, primal.arguments)):
            ann = meta.annotation
            self._names[meta.name] = i
            if id(ann) in primitive_types.real_type_ids:
                kind = "f"
            elif id(ann) in primitive_types.integer_type_ids and is_signed(cook_dtype(ann)):
                kind = "i"
            elif (isinstance(ann, ndarray_type.NdarrayType)
                  and (ann.dtype is None or id(ann.dtype) in primitive_types.type_ids)):
                kind = "array"
                if isinstance(arg, np.ndarray):
                    if not arg.flags.c_contiguous:
                        raise ValueError(f"argument {meta.name} is not C-contiguous")
                elif not isinstance(arg, Ndarray):
                    raise TypeError(f"argument {meta.name} needs an array, got "
                                    f"{type(arg).__name__}")
            else:
                raise TypeError(f"{name}: argument {meta.name} ({ann}) is not supported: "
                                f"scalars and ndarrays of a scalar dtype only")
            self._kinds.append(kind)
            self._args.append(arg if kind == "array" else self._scalar(meta.name, kind, arg))
        self._ctx = None
        if (tuple(ti.__version__[:2]) == _FAST_TAICHI
                and ti.lang.impl.current_cfg().arch in (ti.x64, ti.arm64)):
            self._bind(primal)

    @staticmethod
    def _scalar(name: str, kind: str, value):
        """value as the Python float or int the argument takes; TypeError otherwise."""
        if isinstance(value, np.generic):
            value = value.item()
        if kind == "f" and isinstance(value, (int, float)):
            return float(value)
        if kind == "i" and isinstance(value, int):
            return int(value)
        raise TypeError(f"{name} takes {'a number' if kind == 'f' else 'an integer'}, got "
                        f"{value!r}")

    @property
    def args(self) -> tuple:
        """The bound arguments, with the scalars' current values: kernel(*args) is the plain
        call of the next launch."""
        return tuple(self._args)

    @property
    def fast(self) -> bool:
        """Whether launches bypass Taichi's per-call argument handling (CPU, Taichi 1.7)."""
        return self._ctx is not None

    def _bind(self, primal) -> None:
        from taichi.lang import impl
        from taichi.lang._ndarray import Ndarray

        key = primal.ensure_compiled(*self._args)
        t_kernel = primal.compiled_kernels[key]
        prog = impl.get_runtime().prog
        ctx = t_kernel.make_launch_context()
        self._setters = {"f": ctx.set_arg_float, "i": ctx.set_arg_int}
        for i, (arg, kind) in enumerate(zip(self._args, self._kinds)):
            idx = (i,)          # no template arguments: Taichi's index is the position
            if kind != "array":
                self._setters[kind](idx, arg)
            elif isinstance(arg, Ndarray):
                # on the CPU an ndarray's memory is host memory: bound by its address like a
                # NumPy array, it needs no binding again (module docstring)
                nd = arg.arr
                ctx.set_arg_external_array_with_shape(
                    idx, int(prog.get_ndarray_data_ptr_as_int(nd)),
                    nd.nelement() * nd.element_size(), tuple(nd.total_shape()), 0)
            else:
                ctx.set_arg_external_array_with_shape(idx, int(arg.ctypes.data), arg.nbytes,
                                                      arg.shape, 0)
        self._compiled = prog.compile_kernel(prog.config(), prog.get_device_caps(), t_kernel)
        self._prog = prog
        self._ctx = ctx

    def __call__(self, **scalars) -> None:
        for name, value in scalars.items():
            i = self._names.get(name)
            if i is None:
                raise TypeError(f"{self._kernel.__name__} has no argument {name}")
            kind = self._kinds[i]
            if kind == "array":
                raise TypeError(f"{name} is an array argument: write it in place")
            value = self._args[i] = self._scalar(name, kind, value)
            if self._ctx is not None:
                self._setters[kind]((i,), value)
        if self._ctx is None:
            self._kernel(*self._args)
        else:
            self._prog.launch_kernel(self._compiled, self._ctx)
