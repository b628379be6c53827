"""Taichi kernels of the vortex-lattice engine, installed as ``taichi_flap.kernels``.

These modules hold Taichi kernels and functions only: no YAML, no files, no plotting, no
``ti.init`` (that is ``taichi_flap.core.runtime``). Arrays are ndarray arguments, NumPy arrays
or Taichi-owned ndarrays alike (the solver keeps its scratch in the latter), laid out
component-major: a set of n points is a (3, n) float64 array, so that each component is
contiguous and the inner loops vectorise.

The bottom of the house: imports Taichi and its own modules, nothing else of taichi_flap.
"""
import taichi as ti

# the ndarray argument types of the kernels: float64, by number of dimensions
F64_1 = ti.types.ndarray(dtype=ti.f64, ndim=1)
F64_2 = ti.types.ndarray(dtype=ti.f64, ndim=2)
F64_3 = ti.types.ndarray(dtype=ti.f64, ndim=3)
# float32: the mixed-precision copies of a roll-up's segments and targets (biot_savart.py)
F32_2 = ti.types.ndarray(dtype=ti.f32, ndim=2)
