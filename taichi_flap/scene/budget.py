"""What a run will cost, from its validated scene alone, before anything is allocated: the
bytes of the arrays it allocates and the Biot-Savart evaluations its steps ask for.

Owns the estimate (``estimate``) and the refusal of a run that would not fit the machine
(``check_memory``). Counts what the solvers allocate, array by array, with the sizes they
use (engine/lattice.py's VortexLattice and its bound launches, engine/bindings.py; the
treecode, kernels/treecode.py; the run's table, butterfly/flight.py and engine/simulate.py;
a tethered run's per-phase cache, butterfly/coupled.py; a snapshot's copy of the wake; the
field's grid, viz/field.py). tests/test_budget.py measures what a run allocates against it.
Imports no solver and no Taichi: the formulas are the solvers' own, restated, and the
tests tie the two.
"""
from __future__ import annotations

import os
from dataclasses import dataclass

from ..engine.config import WingScene

# the process itself, measured here before any scene's arrays: Python, NumPy, Matplotlib
# and Taichi initialised with its compiled kernels loaded (resident set of a run of a
# 2 x 4 panel wing: 0.45-0.5 GB), added to the arrays when the estimate is held against the
# machine's memory
PROCESS_BYTES = 600 * 2**20
# the share of the machine's memory a run may plan to use (the rest: the system, other work)
MEMORY_SHARE = 0.8
# the treecode's arrays a segment (kernels/treecode.py: measured 230-270 bytes a segment)
TREE_BYTES_PER_SEGMENT = 320
TREE_MIN_SEGMENTS = 20_000          # engine/bindings.TREE_MIN_SEGMENTS
SCRATCH_COLUMNS = 2 * 4096          # kernels/biot_savart.SCRATCH_SHAPE[1]
SMALL_SOLVE = 64                    # engine/bindings.SMALL_SOLVE
FIELD_MAX_POINTS = 2_000_000        # viz/field.MAX_POINTS
# a tethered run's cache of one phase (butterfly/coupled.Coupled._phase): the poses, M,
# h and the prescribed state as small arrays and their Python objects, beside the wing's
# two vertex grids (measured: 7.4 kB a phase in all with 10 x 4 panels)
PHASE_BYTES = 8_000


@dataclass(frozen=True)
class Budget:
    """A run's estimate: ``arrays`` (name -> bytes), ``biot_savart`` (evaluations of the
    whole run, about: the wake at its full length throughout), ``steps``."""

    arrays: dict
    biot_savart: float
    steps: int

    @property
    def memory_bytes(self) -> int:
        return int(sum(self.arrays.values()))

    def summary(self) -> dict:
        return {"memory_bytes": self.memory_bytes, "process_bytes": PROCESS_BYTES,
                "biot_savart_evaluations": float(self.biot_savart), "steps": self.steps,
                "arrays": {k: int(v) for k, v in self.arrays.items()}}

    def line(self) -> str:
        """The estimate in words, for the progress line."""
        return (f"estimate: {size(self.memory_bytes + PROCESS_BYTES)} of memory "
                f"({size(self.memory_bytes)} of arrays), {self.biot_savart:.2g} "
                f"Biot-Savart evaluations in {self.steps} steps")


def size(n: float) -> str:
    """Bytes in MiB or GiB."""
    return f"{n / 2**30:.3g} GiB" if n >= 2**30 else f"{n / 2**20:.3g} MiB"


def segments(n_rows: int, ns: int) -> int:
    """Segments of a lattice of n_rows ring rows and ns strips (kernels/lattice.py)."""
    return (n_rows + 1) * ns + n_rows * (ns + 1)


def lattice_arrays(nc: int, ns: int, cap: int, mixed: bool, tree: bool) -> dict:
    """Bytes of one VortexLattice's arrays (engine/lattice.py) and of its two bound launches
    (engine/bindings.py), by what they hold, for nc x ns panels and a wake of cap rows."""
    npan, grid = nc * ns, (nc + 1) * (ns + 1)
    npts = npan + nc * ns + nc * (ns + 1)          # collocation points, then midpoints
    n_block = segments(nc + 1, ns)
    nseg = n_block + 2 * segments(cap, ns) + ns
    nv = (cap + 1) * (ns + 1)                      # the roll-up's targets
    lines = nc + 2 + cap
    d = 8                                          # float64
    small = npan <= SMALL_SOLVE                    # one launch an evaluation, its own LU
    out = {
        "wing points and geometry": d * (10 * npts + 12 * npan + 5 * grid + ns + 3),
        "influence matrix and solve": d * (npan * n_block + (2 if small else 1) * npan * npan
                                           + 2 * npan),
        "segment table": d * 8 * nseg,
        "sum scratch": d * 9 * SCRATCH_COLUMNS,
        "wake": d * (3 * cap * (ns + 1) + cap * ns + cap + lines),
        "roll-up velocities": d * (13 * nv + 3 * cap * (ns + 1)),
        "far wake at the wing": d * 9 * npts,
        # the roll-up's (its velocities counted above), and the one-launch evaluation's
        "bound launches": d * (3 * grid + npan + 3 * (ns + 1) + lines
                               + (11 * grid + 12 * npan + 6 * (ns + 1) + lines + 6 * npts
                                  if small else 0)),
    }
    if mixed:
        out["mixed-precision tables"] = 4 * (4 * nv + 8 * segments(nc + 1 + cap, ns))
    if tree:
        out["treecode"] = TREE_BYTES_PER_SEGMENT * segments(nc + 1 + cap, ns)
    return out


def estimate(sc) -> Budget:
    """The Budget of a validated scene (either model)."""
    vx = sc.vortex
    if isinstance(sc, WingScene):
        steps = sc.steps
        n_shed = steps // sc.shed_every + 1
        cap = max(1, min(sc.wake_rows or n_shed, n_shed))
        rows, cols = steps, 13                     # engine/simulate.COLUMNS
        ns, nc, sym = sc.ns, sc.nc, sc.symmetric
        evals_per_step, phases = 1.0, 0
        lattices = 1
    else:
        from ..butterfly.records import columns

        spp = sc.steps_per_period
        steps = (sc.periods + sc.warmup_periods) * spp
        cap = max(1, int(round(sc.wake_periods * sc.shed_per_period)))
        rows, cols = sc.periods * spp + 1, len(columns(sc))
        ns, nc, sym = sc.ns, sc.nc, True
        # modified Euler's two evaluations a free step, one tethered; a strongly coupled
        # torsion step about three (docs/performance.md)
        evals_per_step = 3.0 if sc.torsion is not None else (1.0 if sc.mode == "tethered"
                                                              else 2.0)
        phases = spp if (sc.mode == "tethered" and sc.torsion is None) else 0
        lattices = 1 if sc.density > 0.0 else 0
    total_seg = segments(nc + 1 + cap, ns)
    tree = vx.method == "tree" or (vx.method == "auto" and total_seg >= TREE_MIN_SEGMENTS)
    arrays = {}
    if lattices:
        arrays.update(lattice_arrays(nc, ns, cap, vx.rollup_precision == "mixed", tree))
        # a snapshot's copy of the wake and an evaluation's and a roll-up's temporaries
        arrays["temporaries"] = 8 * (12 * (cap + 1) * (ns + 1) + 6 * total_seg)
    arrays["time series"] = 8 * rows * cols
    if phases:
        arrays["prescribed phases"] = phases * (PHASE_BYTES + 8 * 6 * (nc + 1) * (ns + 1))
    if sc.output.field is not None:
        # its grid and velocities, at most viz/field.MAX_POINTS points
        arrays["field"] = 8 * 12 * FIELD_MAX_POINTS
    if sc.output.video is not None:
        w, h = sc.output.video.size
        arrays["video frame"] = 4 * 4 * w * h
    # work: the wake's sum at the wing's points and the influence rows every evaluation,
    # the roll-up's at every roll-up (the wake at full length: an upper bound)
    npts = 2 * nc * ns + nc * (ns + 1)
    images = 2 if sym else 1
    wing = images * (npts * total_seg + nc * ns * segments(nc + 1, ns))
    n_rollups = steps / max(1, vx.rollup_every)
    rollup = images * (cap + 1) * (ns + 1) * total_seg
    work = lattices * (steps * evals_per_step * wing + n_rollups * rollup)
    return Budget(arrays, work, steps)


def machine_memory() -> int | None:
    """The machine's physical memory, bytes (None where the system does not say)."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):
        return None


def check_memory(budget: Budget, available: int | None = None) -> str | None:
    """Why a run of this budget would not fit the machine (None: it fits, or the machine's
    memory is unknown): its arrays and the process over MEMORY_SHARE of the memory."""
    total = machine_memory() if available is None else available
    if total is None:
        return None
    need = budget.memory_bytes + PROCESS_BYTES
    if need <= MEMORY_SHARE * total:
        return None
    big = max(budget.arrays, key=budget.arrays.get)
    return (f"the run would need about {size(need)} ({big}: {size(budget.arrays[big])}), "
            f"more than {MEMORY_SHARE:.0%} of this machine's {size(total)}; make the scene "
            "smaller, or run it anyway with --no-memory-check")
