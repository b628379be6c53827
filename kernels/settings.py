"""Compile-time settings of the kernels, read when a kernel is first compiled.

SERIAL_LIGHT: run the light top-level loops (geometry, segment building, assembly, loads) in
one thread. On the CPU a parallel dispatch costs more than such a loop's work (measured here:
about 60 us, against 4 us serialised; even an empty parallel loop costs 95 us), so they are
serialised; on a GPU one thread would be slow, so ``taichi_flap.core.runtime`` clears this before
the first launch when it starts a GPU backend. Kernels read it as ``settings.SERIAL_LIGHT``
(a module attribute, so that the value at compile time counts).
"""
SERIAL_LIGHT = True
