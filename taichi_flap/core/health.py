"""A run's health: the quantities that say when its numbers are broken, and their limits.

Owns the limits and the running record of a run; the lattice (engine/guard.py) feeds it
every committed step, and the butterfly's loop (butterfly/flight.py) each period's energy
balance. Knows nothing of kernels, scenes or files.

A finite blow-up (a wake passing through the wing, a step far too long for the motion, a
nascent row folded over the wing) gives finite numbers that pass every non-finite check, so
four quantities are watched, each dimensionless:

- ``load`` (at every shedding): the resultant aerodynamic force of the wing over its
  quasi-steady scale
  rho S (pi V^2 + (pi / 4) c a), V the largest speed of a wing vertex relative to the air far
  away, a its largest acceleration since the committed step (a start from rest: V / dt), S
  the wing's area and c its mean chord: the lift of the whole wing at 90 deg on thin-airfoil
  theory's slope 2 pi, plus a 2D plate's added mass rho pi c^2 / 4 per span times a. The
  shipped and validation scenes stay below 0.4 of it (measured 0.003-0.37, the largest in
  the untrimmed free flight's somersault, most at 0.1-0.2);
- ``circulation_jump``: a committed step's largest |Gamma| (over all its evaluations, the
  corrector's too) over the larger of its two neighbours' (and of 1e-3 of the run's largest
  or of the motion's V c: a circulation through zero, or a round-off circulation, is no
  jump). The shipped scenes reach 1.12 (the untrimmed free
  flight at T/200; 1.01 elsewhere);
- ``condition``: the 1-norm condition number of the influence matrix (LAPACK's estimate on
  its LU factors) over its value at the run's first check, computed at every shedding
  (about 140 us a check inside a butterfly run): rings that overlap (a nascent
  row folded over the wing) make it grow by orders of magnitude (77 times in the tumble of
  scenes/tumble.yaml before the shed line was kept off the wing), a moving wing by at most
  1.3 times in the shipped scenes;
- ``energy``: a butterfly period's energy-balance residual over its gross work
  (records.energy_balance: the change of the mechanical energy against the work of the joints'
  torques and of the air), |delta_E - W| / sum |W|, where it closes: not for a free flight
  held on its warm-up path (flight.run's hold), whose holding force works. The integration
  leaves a little of it: 2e-5 to 4e-4 a period on the free flights at their T/1000 (the
  largest in the untrimmed flight's somersault), 6e-4 at T/200 (a prescribed tethered
  run's is round-off).

Each has a soft limit (the run finishes, and says so on one line and in summary.json's
``health``) and a hard one (the run stops there with a NumericalError naming the step and the
quantity; what was computed is written, and the command exits 1). The hard limits sit 30 to
100 times above what the shipped scenes reach, the soft ones 3 to 10 times (the energy's,
0.1 % of the gross work, 2.5 times above the worst shipped period); docs/method.md ("Run
health") has the table.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import NumericalError


@dataclass(frozen=True)
class Limit:
    """The soft and hard limits of one health quantity, and what it is (for the messages)."""

    soft: float
    hard: float
    what: str


LIMITS = {
    "load": Limit(2.0, 20.0, "the aerodynamic force over its quasi-steady scale"),
    "circulation_jump": Limit(3.0, 30.0, "the largest |Gamma| over its neighbouring steps'"),
    "condition": Limit(10.0, 100.0, "the influence matrix's condition number over its first"),
    "energy": Limit(1e-3, 0.1, "the period's energy-balance residual over its gross work"),
}
# a step's largest |Gamma| counts as a jump only against neighbours above this fraction of
# the run's largest
JUMP_FLOOR = 1e-3
# a checkpoint's "no step" (steps may be negative: a butterfly's warm-up)
NO_STEP = -2 ** 62


class HealthError(NumericalError):
    """A hard health limit passed: step and t are the health's (counted from its origin)."""


class Health:
    """The running record of a run's health quantities (module docstring): their largest
    values with the step of each, and the first step past each soft limit."""

    def __init__(self, origin: int = 0, origin_t: float = 0.0):
        # the step reported as 0 and its time (a butterfly's release)
        self.origin, self.origin_t = origin, origin_t
        self.largest = {k: 0.0 for k in LIMITS}
        self.largest_step = {k: None for k in LIMITS}
        self.soft_step = {k: None for k in LIMITS}
        self.soft_value = {k: 0.0 for k in LIMITS}
        self.cond0 = 0.0               # the condition number at the first check
        self.g_run = 0.0               # the run's largest |Gamma|
        self.g_last = (0.0, 0.0)       # the last two committed steps' largest |Gamma|
        self.steps = 0                 # committed steps seen

    def check(self, name: str, value: float, step: int, t: float) -> None:
        """Record ``value`` of quantity ``name`` at the lattice's ``step`` (time t, s);
        NumericalError past its hard limit. Steps are kept counted from ``origin``."""
        lim = LIMITS[name]
        step -= self.origin
        if not value <= lim.hard:         # NaN too
            raise HealthError(step, t - self.origin_t, f"health: {lim.what} is {value:.3g}, "
                              f"past its hard limit {lim.hard:g} ({name}; docs/method.md)")
        if value > self.largest[name]:
            self.largest[name], self.largest_step[name] = float(value), int(step)
        if value > lim.soft and self.soft_step[name] is None:
            self.soft_step[name], self.soft_value[name] = int(step), float(value)

    def step(self, step: int, t: float, g_max: float, load_ratio: float | None,
             cond: float | None, g_scale: float = 0.0) -> None:
        """A committed step at time t (s): its largest |Gamma| over its evaluations (m^2/s),
        its load over the quasi-steady scale and the influence matrix's condition number
        where they were computed (None where not), and the motion's circulation scale V c
        (m^2/s), of which JUMP_FLOOR is the least circulation a jump is judged against. The
        jump is judged one step late, when both neighbours are known: that of step - 1."""
        if load_ratio is not None:
            self.check("load", load_ratio, step, t)
        if cond is not None:
            if self.cond0 == 0.0:
                self.cond0 = float(cond)
            self.check("condition", cond / self.cond0, step, t)
        self.g_run = max(self.g_run, g_max)
        if self.steps >= 2:
            prev, mid = self.g_last
            around = max(prev, g_max, JUMP_FLOOR * max(self.g_run, g_scale))
            if around > 0.0:
                self.check("circulation_jump", mid / around, step - 1, t)
        self.g_last = (self.g_last[1], g_max)
        self.steps += 1

    def summary(self) -> dict:
        """summary.json's ``health``: ok (no soft limit passed), and for each quantity its
        largest value and step, its limits and the first step past the soft one (or None);
        steps counted from ``origin`` (a butterfly's release: its warm-up's are negative)."""
        return {"ok": all(s is None for s in self.soft_step.values()),
                **{k: {"largest": self.largest[k], "step": self.largest_step[k],
                       "soft_limit": LIMITS[k].soft, "hard_limit": LIMITS[k].hard,
                       "first_past_soft": self.soft_step[k]} for k in LIMITS}}

    # a checkpoint's entries: the record as arrays, in the order of LIMITS
    def state(self) -> dict:
        keys = list(LIMITS)
        none = lambda v: NO_STEP if v is None else v
        return {"health.largest": np.array([self.largest[k] for k in keys]),
                "health.largest_step": np.array([none(self.largest_step[k]) for k in keys]),
                "health.soft_step": np.array([none(self.soft_step[k]) for k in keys]),
                "health.soft_value": np.array([self.soft_value[k] for k in keys]),
                "health.scalars": np.array([self.cond0, self.g_run, *self.g_last,
                                            self.steps], float)}

    def restore(self, state: dict) -> None:
        keys = list(LIMITS)
        for name in ("largest", "largest_step", "soft_step", "soft_value"):
            values = np.asarray(state[f"health.{name}"])
            cast = (lambda v: None if v == NO_STEP else int(v)) if name.endswith("step") \
                else float
            setattr(self, name, {k: cast(v) for k, v in zip(keys, values)})
        s = np.asarray(state["health.scalars"])
        self.cond0, self.g_run = float(s[0]), float(s[1])
        self.g_last = (float(s[2]), float(s[3]))
        self.steps = int(s[4])
