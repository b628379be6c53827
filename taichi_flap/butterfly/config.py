"""The butterfly model's frozen configuration: ButterflyScene (a ``model: butterfly`` scene, SI
units, angles in rad) and the names of its prescribed joints. The scene loader builds it; the
coupled loop (butterfly/flight.py) and the studies read it. Imports nothing that runs.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..engine import wing
from . import multibody as mb

JOINTS = ("th_a", "beta", "eta", "th")


@dataclass(frozen=True)
class ButterflyScene:
    """A ``model: butterfly`` scene (SI units, angles in rad)."""

    name: str
    file: str
    mode: str                      # "tethered" | "free"
    model: mb.Model
    planform: wing.Planform
    nc: int
    ns: int
    spacing: str
    density: float
    speed: float                   # tunnel mainstream, m/s (free flight: 0)
    viscosity: float               # kinematic, m^2/s
    joints: dict                   # name -> trajectory.Fourier
    period: float
    steps_per_period: int
    periods: int                   # recorded periods
    warmup_periods: int
    shed_per_period: int
    wake_periods: float
    core_radius: float             # a wake line's core when shed, m
    shed_offset: float
    thorax: tuple                  # (x, z, th_t) at the start of the recording
    thorax_rates: tuple            # (xd, zd, th_t_d)
    arch: str
    raw: dict
    vortex: object                 # engine.config.VortexModel: cores, roll-up, load model
    torsion: object = None         # torsion.Torsion: a passive feathering joint, or rigid
    camber: object = None          # camber.Camber: a time-varying camber, or None (flat)
    output: object = None          # output_options.OutputOptions (None: none asked for)
    warmup_path: object = None     # trajectory.ThoraxPath of a free flight's warm-up, or None

    @property
    def dt(self) -> float:
        return self.period / self.steps_per_period

    @property
    def steps(self) -> int:
        """Steps in all, warm-up included."""
        return (self.warmup_periods + self.periods) * self.steps_per_period + 1
