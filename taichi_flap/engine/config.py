"""The engine's frozen configurations, and the names and constants a scene chooses from.

Owns AeroConfig (one lattice's settings) and AeroLoads (one evaluation's result), VortexModel
(how either model's lattice is regularised, rolled up and loaded) and WingScene (a ``model:
wing`` scene: one rigid wing with a prescribed motion). SI units throughout. Imports no Taichi
(the scene loader builds these without starting it) and nothing above the engine: the kernels'
own codes for these names live in engine/lattice.py, and tests tie the two.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..files.output_options import OutputOptions
from . import kinematics, wing

# the roll-up's sums (engine/bindings.py): by the lattice's size, or forced
WAKE_METHODS = ("auto", "direct", "tree")
# the treecode's default opening angle (kernels/treecode.THETA; a test ties them)
TREE_THETA = 0.3
# the roll-up's direct sum in float32 with float64 sums over blocks (kernels/biot_savart.py:
# twice as fast, about 1e-6 of the largest velocity on the butterfly's wake), or in float64
ROLLUP_PRECISIONS = ("mixed", "double")
# the load models of kernels/loads.py, by the name a scene gives them (engine/lattice.LOAD_MODELS
# maps them to the kernels' codes)
LOAD_MODELS = ("kutta_joukowski", "normal", "suction_analogy")
# Squire's constant in the growth of a viscous vortex core, r^2 = r0^2 + 4 alpha delta nu t
# (Squire 1965; alpha from the Lamb-Oseen vortex, whose peak velocity is at 1.12091 sqrt(4 nu t))
SQUIRE_ALPHA = 1.25643


@dataclass(frozen=True)
class AeroConfig:
    """Settings of one lattice. Lengths m, speeds m/s, density kg/m^3, times s."""

    nc: int
    ns: int
    rho: float
    v_inf: tuple[float, float, float]
    dt: float
    core_radius: float            # core of a wake line at shedding, m
    wake_rows: int                # capacity: the oldest rows beyond it are dropped
    symmetric: bool = False
    shed_every: int = 1
    free_wake: bool = True
    span_fraction: tuple[float, ...] | None = None  # collocation point within each strip
    shed_offset: float = 0.25     # f in engine/lattice.py's docstring
    bound_core: float | None = None   # core of the wing's own segments, m (None: core_radius)
    core_growth: float = 0.0      # d(r^2)/d(age) of a wake core, m^2/s (Squire: 4 alpha delta nu)
    rollup_every: int | None = None   # steps between roll-up evaluations (None: shed_every)
    loads: str = "kutta_joukowski"    # the load model: LOAD_MODELS (kernels/loads.py)
    wake_method: str = "auto"     # the roll-up's sum: WAKE_METHODS (engine/lattice.py)
    tree_theta: float = TREE_THETA      # the treecode's opening angle
    far_every: int = 1            # steps between sums of the far wake at the wing (1: every step)
    near_rows: int = 8            # shed rows summed at the wing every step (engine/lattice.py)
    rollup_precision: str = "mixed"   # the roll-up's direct sum: ROLLUP_PRECISIONS


@dataclass(frozen=True)
class AeroLoads:
    """The result of one evaluation.

    gamma: (nc*ns,) ring circulations, m^2/s, panel p = i*ns + j.
    force_panel, moment_panel: (3, nc*ns) force on each modelled panel (N) and its moment
    about the aero-frame origin (N m). force, moment: totals over the whole wing, the mirror
    half included when symmetric (moment about the origin). ring: (3, nc+1, ns+1) the ring
    vertices of the evaluated geometry, shed_line: (3, ns+1) the end of its nascent row and
    line_c2: the cores squared of all its vertex lines (m^2) (needed to commit it).
    far_wake, far_wake_next: (3, npan + nmid) the far wake's velocity (m/s) at the
    collocation points and midpoints summed by this evaluation, and that of the far rows
    after the next shedding; None where the evaluation extrapolated it or did not split the
    wake (the multi-rate sum of engine/lattice.py's docstring; committed by ``advance``).
    vertex_velocity: (3, nc+1, ns+1) the flat grid's velocities Xd, m/s, from which
    ``advance`` gives the run's health its scales (engine/guard.py).
    """

    gamma: np.ndarray
    force_panel: np.ndarray
    moment_panel: np.ndarray
    force: np.ndarray
    moment: np.ndarray
    ring: np.ndarray
    shed_line: np.ndarray
    line_c2: np.ndarray
    far_wake: np.ndarray | None = None
    far_wake_next: np.ndarray | None = None
    vertex_velocity: np.ndarray | None = None

    def moment_about(self, point) -> np.ndarray:
        """Total moment (3,) about ``point`` (3,) in the aero frame, N m."""
        return self.moment - np.cross(np.asarray(point, float), self.force)


@dataclass(frozen=True)
class VortexModel:
    """How the vortex lattice is regularised, rolled up and loaded (both models; SI).

    core_growth: d(r^2)/d(age) of a wake core, m^2/s: 4 alpha delta nu for Squire's growth
    (SQUIRE_ALPHA), 0 for a fixed core; growth names it ("none" | "squire").
    bound_core: the core of the wing's own lattice, m. rollup_every: steps between the
    wake's roll-up evaluations; rollup_precision: its direct sum in "mixed" (float32 terms,
    float64 sums) or "double" precision. loads: "kutta_joukowski" | "normal" |
    "suction_analogy" (kernels/loads.py).
    far_every: steps between sums of the far wake's velocity at the wing, extrapolated in
    between (1: the whole wake summed every step); near_rows: the newest shed rows summed
    every step (engine/lattice.py's multi-rate wake sum).
    """

    growth: str
    core_growth: float
    squire_delta: float
    bound_core: float
    rollup_every: int
    loads: str
    method: str = "auto"          # the roll-up's sum: WAKE_METHODS
    tree_theta: float = TREE_THETA    # the treecode's opening angle
    far_every: int = 1            # 1: the whole wake every step (near_rows then unused)
    near_rows: int = 1
    rollup_precision: str = "mixed"   # ROLLUP_PRECISIONS

    def summary(self) -> dict:
        return {"core_growth": self.growth, "squire_delta": self.squire_delta,
                "core_growth_m2_per_s": self.core_growth, "bound_core": self.bound_core,
                "rollup_every": self.rollup_every, "loads": self.loads,
                "wake_method": self.method, "tree_theta": self.tree_theta,
                "far_every": self.far_every, "near_rows": self.near_rows,
                "rollup_precision": self.rollup_precision}

    def aero_options(self) -> dict:
        """The AeroConfig keywords of this model."""
        return dict(bound_core=self.bound_core, core_growth=self.core_growth,
                    rollup_every=self.rollup_every, loads=self.loads,
                    wake_method=self.method, tree_theta=self.tree_theta,
                    far_every=self.far_every, near_rows=self.near_rows,
                    rollup_precision=self.rollup_precision)


@dataclass(frozen=True)
class WingScene:
    """A ``model: wing`` scene: one rigid wing with a prescribed motion (SI units)."""

    name: str
    file: str
    density: float            # kg/m^3
    speed: float              # m/s, freestream along +x
    planform: wing.Planform
    nc: int
    ns: int                   # per half span when symmetric, else across the whole span
    spacing: str              # "uniform" | "cosine"
    symmetric: bool
    motion: kinematics.WingMotion
    dt: float                 # s
    duration: float           # s
    free_wake: bool
    shed_every: int
    wake_rows: int | None     # None: keep every row
    core_radius: float        # m, a wake line's core when shed
    shed_offset: float        # fraction of an interval's travel (AeroConfig)
    arch: str                 # "cpu" | "gpu"
    raw: dict                 # the scene as read, for the copy in the output folder
    vortex: "VortexModel"     # cores, roll-up schedule and load model
    output: OutputOptions = OutputOptions()   # snapshots, fields, video, ParaView files
    camber: object = None     # camber.Camber, or None: a flat plate

    @property
    def steps(self) -> int:
        return int(math.floor(self.duration / self.dt + 1e-9)) + 1
