"""The unsteady vortex-lattice solver: one lifting surface's state and its two operations.

Owns the flat arrays of one lifting surface (a wing, or the half of a symmetric wing), its
nascent wake row and its free wake, all sized once at construction, and drives the kernels
of ``taichi_flap.kernels`` through its parts: engine/evaluation.py (solve and loads),
engine/wake.py (shedding, roll-up, convection), engine/guard.py (the run's health),
engine/bindings.py (the Taichi arrays and launches). Knows nothing of scenes, files or
plotting. This docstring is the method's description that those modules refer to.

Frames: everything is in the aero frame, the frame of the wind tunnel, in which the air far
away moves with the freestream ``v_inf`` (m/s). Vertex grids are (3, nc+1, ns+1) arrays in m,
i chordwise from the leading edge, j spanwise; with ``symmetric`` the plane y = 0 is a mirror
and the grid is the half with y >= 0.

Three time scales. ``evaluate`` is called every dynamics step dt and solves the bound
circulation for a trial geometry without changing any state; ``advance`` commits an
evaluated step. A wake row is shed every ``shed_every`` steps (T_shed = shed_every dt; the
paper's T/20 with dt = T/1000, Senda et al. sec. 2.6), and the wake's induced velocity is
evaluated every ``rollup_every`` steps (a divisor of shed_every: always at a shedding). The
wake behind the trailing edge (TE) is, in order:

- the nascent row, from the TE to the shed line E = TE + (f dt + tau / 2) (v_inf + u_TE -
  v_TE), tau the time since the step after the last shedding and u_TE the induced velocity at
  the TE; E moves with the wing, and the row carries the current TE circulation (implicit
  Kutta condition). Where the air moves onto the wing (the TE moving edge-first, as in the
  tumble of scenes/tumble.yaml at 3 m/s), the part of that travel along the last ring's
  chord that points upstream is dropped (kernels/geometry.py, shed_line_loop): E would
  otherwise land over the wing (2.4 last-ring chords upstream in the tumble), the nascent
  ring would overlap the wing's rings (at T/200: cond(A) from 11 to 870, a step's
  max|Gamma| 8 times its neighbours', 0.4 % of the energy lost over two periods);
  with the guard the row stands off the TE along the rest of the travel (normal and
  spanwise). Of the literature's remedies this one keeps the wake's topology (a Kutta edge
  that switches to the leading edge would change it, and with it the state of a Floquet
  map) and the paper's two time scales (shedding every step, as PteraSoftware does, costs
  a wake 50 times longer at T/1000: 14 times the tumble's run time at T/200); what it drops
  is at most (f dt + tau / 2) |v_inf + u_TE - v_TE|, which vanishes with the shedding
  interval and the step, so it converges to every-step shedding (tools/shed_reversal.py:
  the tumble's pitch after its first period 112.0 / 105.5 / 102.4 deg with rows shed at
  T/20 / T/40 / T/100 against 99.3 shedding every step, at T/200: first order). Where the
  flow does not reverse nothing changes;
- the newest shed row, from E to the last shed line, carrying the TE circulation at the last
  shedding: between sheddings it stretches as the wing moves;
- older shed rows between material wake lines.

At a shedding the line E becomes a material wake line and a new row with the current TE
circulation starts in front of it. f, the shed offset, places the vorticity shed over an
interval at that fraction of the interval's travel (Katz & Plotkin 2001, sec. 13.10,
recommend 0.2 to 0.3): it is a calibration of the first row's position, whose effect
vanishes as dt -> 0 (tests/test_validation.py shows the heave lift converging in dt to the
same value whatever f). With shed_every > 1 the vorticity shed since the last shedding is
lumped on E, which sits at its centroid: what left the TE over the time tau has travelled
tau (v_inf + u_TE - v_TE) relative to it, half that on average. Both terms matter at the
butterfly's scale (tools/ and scenes/convergence/ measure it): without u_TE (a downwash of
the order of the mainstream) the shed line leans off the sheet by an error of first order in
T_shed (mean lift 5 % apart between rows shed at T/20 and T/100, against 0.5 % with it, at
200 steps a period), and the tau^2 / (2 T_shed) of an
earlier version, which met the centroid only at the release, held the fresh vorticity too
close to the TE over the interval (a saw-tooth in the loads, 0.8 mN steps at each release
against 0.35 mN). What lumping leaves is a step in the loads at each release, when the
newest vorticity goes from the centroid back to the TE: first order in T_shed
(tests/test_wake.py measures it).

Free-wake roll-up: every material vertex moves at every commit with the freestream plus the
induced velocity of the whole lattice (wing, nascent row, wake, images), which is evaluated
at the committed state every ``rollup_every`` steps (times t_r, interval D = rollup_every dt)
and extrapolated linearly in between from the last two evaluations, u(t) = u_r + (t - t_r)
(u_r - u_(r-1)) / D: second order (the two-step Adams-Bashforth rule over each roll-up
interval; with rollup_every = 1 exactly AB2), a velocity continuous to O(D^2) from one
interval to the next, so that the wake never jumps. A line released at a shedding starts with
one Euler interval. Nothing clamps a vertex to the mirror plane: with the images the induced
velocity normal to y = 0 vanishes there to round-off, and the integration keeps the half
wake in y >= 0 by itself (tests/test_wake.py).

The roll-up's sum costs wake points x segments, quadratic in the wake's size. From
TREE_MIN_SEGMENTS segments on (``wake_method`` "auto"; "direct" and "tree" force one) it is
done by the Barnes-Hut treecode of kernels/treecode.py, to a relative error of about 4e-5 at
its opening angle 0.3 (tests/test_treecode.py); the wake's velocity at the wing's own points
(a few hundred of them, linear in the wake) and the induced_velocity query are always the
direct sum. With "auto" a growing wake changes method when it crosses the size, a change of
the roll-up's velocity of the order of the tree's error. The direct sum is by default in
mixed precision (``rollup_precision`` "mixed": float32 terms, float64 sums,
kernels/biot_savart.py), twice as fast as in double at about 1e-6 of the largest velocity
on the butterfly's wake (more on a wake long against its cores: 3e-5 on the AR 8 start's
400 rows); everything else here, the treecode included, is float64.

The wake's velocity at the wing's own points (collocation points and midpoints) is most of an
evaluation's work. With ``far_every`` k > 1 it is a multi-rate sum: the newest ``near_rows``
shed rows and the nascent row (which move with the wing or pass close to it) are summed every
step; the older, far rows at the evaluations of steps 1, 1 + k, 1 + 2k, ... (k divides
shed_every, so a shedding always closes an interval), and in between extrapolated linearly in
the step from the last two sums, u(e) = u_r + ((e - e_r) / k) (u_r - u_(r-1)): second order
in k (tests/test_aero.py). At a shedding the newest near row becomes far and the oldest row
may go, so the last sum before a shedding also sums the rows that will be far after it, at
their positions then, as the earlier point of the next interval's line. A summing
evaluation returns its sums in its AeroLoads and ``advance`` commits them, so ``evaluate``
still changes no state. k = 1 sums the whole wake every step, bit for bit as without the
split.

Cores (kernels/biot_savart.py, Rosenhead-Moore): the wing's own segments (the bound lattice)
have the core ``bound_core``, a numerical parameter to keep well below the panels (the
regularisation changes an influence at distance rho by about (r / rho)^2); a shed line has
the core ``core_radius`` when it leaves the trailing edge, growing with its age a as
r^2 = r0^2 + core_growth a (Squire's viscous-turbulent growth 4 alpha delta nu, alpha =
1.25643, when the scene asks for it; zero: a fixed core). The vertices of a line carry its
core as their own, so that what a wake vertex feels from any segment is regularised by at
least its own core. The vorticity lumped on E since the last shedding is on average half the
time since then old.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from ..core import health, runtime
from ..kernels import biot_savart, lattice, loads, treecode
from . import bindings, evaluation, guard, wake
from .config import ROLLUP_PRECISIONS, WAKE_METHODS, AeroConfig, AeroLoads

# the load models of kernels/loads.py: a scene's name -> the kernels' code
LOAD_MODELS = {"kutta_joukowski": loads.KUTTA_JOUKOWSKI, "normal": loads.NORMAL,
               "suction_analogy": loads.SUCTION_ANALOGY}


class VortexLattice:
    """One lifting surface with its wake; see the module docstring.

    Size: the constructor sizes every array of the state once (its comments are the state's
    definition); the operations are in engine/evaluation.py, engine/wake.py and
    engine/guard.py, and what stays here is what the loops call: evaluate, advance, the
    checkpoint's state and restore, and the read-only queries.
    """

    def __init__(self, cfg: AeroConfig):
        runtime.ensure()
        if cfg.nc < 1 or cfg.ns < 1:
            raise ValueError("need at least one panel in each direction")
        rollup = cfg.shed_every if cfg.rollup_every is None else int(cfg.rollup_every)
        if rollup < 1 or cfg.shed_every % rollup:
            raise ValueError(f"rollup_every ({rollup}) must divide shed_every ({cfg.shed_every})")
        if cfg.wake_method not in WAKE_METHODS:
            raise ValueError(f"wake_method must be one of {WAKE_METHODS}, got {cfg.wake_method!r}")
        if not 0.0 <= cfg.tree_theta < 1.0:
            raise ValueError(f"tree_theta must be in [0, 1), got {cfg.tree_theta!r}")
        if cfg.far_every < 1 or cfg.shed_every % cfg.far_every:
            raise ValueError(f"far_every ({cfg.far_every}) must divide shed_every "
                             f"({cfg.shed_every})")
        if cfg.near_rows < 1:
            raise ValueError(f"near_rows must be at least 1, got {cfg.near_rows!r}")
        if cfg.rollup_precision not in ROLLUP_PRECISIONS:
            raise ValueError(f"rollup_precision must be one of {ROLLUP_PRECISIONS}, got "
                             f"{cfg.rollup_precision!r}")
        self.cfg = cfg
        self.rollup_every = rollup
        self.tree: treecode.SegmentTree | None = None     # made on the first tree sum
        nc, ns, cap = cfg.nc, cfg.ns, max(int(cfg.wake_rows), 1)
        self.nc, self.ns, self.cap = nc, ns, cap
        npan = nc * ns
        f = np.float64
        self.v_inf = np.asarray(cfg.v_inf, f).reshape(3).copy()
        self.v_inf_dt = self.v_inf * cfg.dt
        self.r0_2 = float(cfg.core_radius) ** 2
        rb = cfg.core_radius if cfg.bound_core is None else cfg.bound_core
        self.sym = 1 if cfg.symmetric else 0
        if cfg.loads not in LOAD_MODELS:
            raise ValueError(f"loads must be one of {tuple(LOAD_MODELS)}, got {cfg.loads!r}")
        self.load_model = LOAD_MODELS[cfg.loads]
        sfrac = np.full(ns, 0.5) if cfg.span_fraction is None else np.asarray(cfg.span_fraction, f)
        if sfrac.shape != (ns,):
            raise ValueError(f"span_fraction needs {ns} entries")
        # scratch of an evaluation (kernels/fused.py), Taichi-owned: the kernels alone touch it,
        # and a Taichi ndarray costs half as much as a NumPy array to pass to a launch. The
        # points are the collocation points, then the bound segments' midpoints; the segment
        # table holds the wing block, then the wake.
        nmid = nc * ns + nc * (ns + 1)
        self.n_block = lattice.wing_block_count(nc, ns)
        # the wing block, then the wake's near and far rows (one line twice) and the next far
        # rows (kernels/fused.py)
        nseg = self.n_block + 2 * lattice.segment_count(cap, ns) + ns
        self.s_frac = bindings.taichi_array(np.ascontiguousarray(sfrac))
        self.v_inf_k = bindings.taichi_array(self.v_inf)
        self.ring_d = bindings.taichi_array((3, nc + 1, ns + 1))
        self.pts = bindings.taichi_array((3, npan + nmid))
        self.pts_d = bindings.taichi_array((3, npan + nmid))
        self.pts_c2 = bindings.taichi_array((npan + nmid,))      # the wing's points have no core of their own
        self.u = bindings.taichi_array((3, npan + nmid))
        self.normal = bindings.taichi_array((3, npan))
        self.area = bindings.taichi_array((npan,))
        self.lift = bindings.taichi_array((3, npan))
        # a flat wing's camber (kernels/geometry.py): zeros
        self.flat = (bindings.taichi_array((2, nc + 1, ns + 1)), bindings.taichi_array((5, npan)))
        self.W = bindings.taichi_array((npan, self.n_block))
        self.parallel_self_sum = (runtime.backend() != "cpu" or nmid * self.n_block *
                                  (1 + self.sym) > bindings.PARALLEL_SELF_SUM)
        self.seg_a = bindings.taichi_array((3, nseg))
        self.seg_b = bindings.taichi_array((3, nseg))
        self.seg_g = bindings.taichi_array((nseg,))
        self.seg_c2 = bindings.taichi_array((nseg,))
        # the chunk sums of up to three sums at once (the wake's near, far and next rows)
        self.partial = bindings.taichi_array((3, 3 * biot_savart.SCRATCH_SHAPE[1]))
        # exchanged with NumPy: the linear system, and the wake (shifted at each shedding)
        self.A = np.zeros((npan, npan))
        self.rhs = np.zeros(npan)
        self.one_launch = npan <= bindings.SMALL_SOLVE and runtime.backend() == "cpu"
        # the one-launch solve's factors (npan^2: only for a small wing)
        self.lu = bindings.taichi_array((npan, npan) if self.one_launch else (1, 1))
        self.status = np.zeros(1, dtype=np.int32)
        self._small = None      # the one-launch evaluation, bound on its first use
        self._roll = None       # the roll-up's direct sum, bound on its first use
        self.wake_lines = np.zeros((3, cap, ns + 1))
        self.wake_gamma = np.zeros((cap, ns))
        self.wake_age = np.zeros(cap)           # s since each line's vorticity was shed
        self.n_rows = 0
        # the cores squared of all vertex lines: the wing's (fixed; the trailing edge's is
        # that of newly shed vorticity, kernels/lattice.py), the shed line, the wake
        self.line_c2 = np.full(nc + 2 + cap, float(rb) ** 2)
        self.line_c2[nc] = self.r0_2
        # roll-up velocity at the material vertices, then the trailing edge's (which moves
        # the shed line), at the last two roll-up evaluations; the points they are taken at
        self.u_wake = np.zeros((3, (cap + 1) * (ns + 1)))
        self.u_wake_prev = np.zeros((3, (cap + 1) * (ns + 1)))
        self.rollup_pts = np.zeros((3, (cap + 1) * (ns + 1)))
        self.rollup_c2 = np.zeros((cap + 1) * (ns + 1))
        # the induced velocity each material vertex moved with at the last commit (rows of
        # the wake after that commit's shedding; moved_shed: whether it shed)
        self.u_moved = np.zeros((3, cap * (ns + 1)))
        self.moved_rows, self.moved_shed = 0, False
        self.fresh_rows = 0     # lines released since the last roll-up (no velocity history)
        self.last_rollup = 0    # the committed step of the last roll-up evaluation
        self.gamma_prev = np.zeros(npan)
        # the far wake's velocity at the wing's points at the last two sums, and that of the
        # far rows after the next shedding
        self.far_cur = np.zeros((3, npan + nmid))
        self.far_prev = np.zeros((3, npan + nmid))
        self.far_next = np.zeros((3, npan + nmid))
        self.steps = 0          # committed steps
        self.last: AeroLoads | None = None
        # the run's health (taichi_flap/core/health.py): the largest |Gamma| of the evaluations
        # since the last commit, the wing's area (both halves) and mean chord (from the first
        # grid: the flat plate's), the committed vertex velocities
        self.health = health.Health()
        self.g_step = 0.0
        self.g_scale = 0.0      # the motion's V c at the last check, m^2/s
        self.wing_size: tuple[float, float] | None = None
        self.xd_prev: np.ndarray | None = None

    def evaluate(self, X, Xd, camber=None) -> AeroLoads:
        """Circulation and loads for panel vertices X (3, nc+1, ns+1), m, moving with Xd, m/s,
        one step dt after the last committed one (engine/evaluation.py). Changes no state of
        the solution. X, Xd are the flat plate's grid; camber, when given, is the pair
        (cz_ring (2, nc+1, ns+1), cz_pan (5, nc*ns)) of kernels/geometry.py (engine/camber.py
        samples it). Raises NumericalError (step = the step being evaluated) on a non-finite
        result."""
        return evaluation.evaluate(self, X, Xd, camber)

    def advance(self, result: AeroLoads) -> None:
        """Commit an evaluated step: circulation history, the far wake's sums, shedding,
        roll-up, convection. The run's health sees the step first (engine/guard.py): past a
        hard limit it raises NumericalError and nothing is committed."""
        n_step = self.steps
        guard.check(self, result, n_step)
        np.copyto(self.gamma_prev, result.gamma)
        tau = wake.shed_time(self)
        self.steps += 1
        self.last = result
        evaluation.commit_far(self, result, n_step)
        wake.step(self, result, n_step, tau)

    # ------------------------------------------------------------------ checkpoints
    _STATE_ARRAYS = ("wake_lines", "wake_gamma", "wake_age", "u_wake", "u_wake_prev",
                     "u_moved", "gamma_prev", "far_cur", "far_prev", "far_next")
    _STATE_INTS = ("n_rows", "moved_rows", "moved_shed", "fresh_rows", "last_rollup", "steps")

    def state(self) -> dict:
        """Everything a committed step leaves for the next (wake, its velocity history, the
        circulation history, counters, the last committed evaluation), as a flat dict of
        NumPy arrays (copies) that ``restore`` takes back: with it a lattice continues
        bitwise as the one it came from. The rest of the object is scratch that every
        evaluation writes before it reads."""
        out = {k: getattr(self, k).copy() for k in self._STATE_ARRAYS}
        out.update({k: np.array(int(getattr(self, k))) for k in self._STATE_INTS})
        out.update(self.health.state())
        out["g_step"] = np.array([self.g_step, self.g_scale])
        if self.xd_prev is not None:
            out["xd_prev"] = self.xd_prev.copy()
        if self.wing_size is not None:
            out["wing_size"] = np.array(self.wing_size)
        if self.last is not None:
            out.update({f"last.{f.name}": np.array(getattr(self.last, f.name))
                        for f in dataclasses.fields(AeroLoads)
                        if getattr(self.last, f.name) is not None})
        return out

    def restore(self, state: dict) -> None:
        """Take back a ``state()`` of a lattice of the same configuration; ValueError when an
        array has another shape (another scene's lattice)."""
        for k in self._STATE_ARRAYS:
            a = np.asarray(state[k])
            if a.shape != getattr(self, k).shape:
                raise ValueError(f"the checkpoint's {k} is {a.shape}, this lattice's "
                                 f"{getattr(self, k).shape}")
            np.copyto(getattr(self, k), a)
        for k in self._STATE_INTS:
            v = int(state[k])
            setattr(self, k, bool(v) if k == "moved_shed" else v)
        self.health.restore(state)
        self.g_step, self.g_scale = (float(v) for v in state["g_step"])
        self.xd_prev = np.array(state["xd_prev"]) if "xd_prev" in state else None
        self.wing_size = tuple(float(v) for v in state["wing_size"]) \
            if "wing_size" in state else None
        self.last = (AeroLoads(**{f.name: np.array(state[f"last.{f.name}"])
                                  for f in dataclasses.fields(AeroLoads)
                                  if f"last.{f.name}" in state})
                     if "last.gamma" in state else None)

    # ------------------------------------------------------------------ queries
    def panels(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(colloc, colloc_d, normal), each (3, npan), of the last evaluation: collocation
        points m, their velocities m/s and unit normals (aero frame). Copies."""
        npan = self.nc * self.ns
        return (self.pts.to_numpy()[:, :npan], self.pts_d.to_numpy()[:, :npan],
                self.normal.to_numpy())

    def induced_velocity(self, points, result: AeroLoads | None = None,
                         core_radius=0.0) -> np.ndarray:
        """Velocity (3, n) induced by wing, nascent row, wake and images at points (3, n), m,
        for the wing state of ``result`` (default: the last committed one) and the current
        wake, seen by points of their own core core_radius (m, scalar or (n,); 0: points
        without one, like the wing's collocation points). The freestream is not included."""
        result = result or self.last
        pts = np.ascontiguousarray(points, dtype=np.float64).reshape(3, -1)
        out = np.zeros_like(pts)
        if result is None:
            return out
        pt_c2 = np.ascontiguousarray(np.broadcast_to(np.square(core_radius), pts.shape[1]),
                                     dtype=np.float64)
        bindings.lattice_velocity(self, result, wake.current_line_c2(self, result), pts, pt_c2, pts.shape[1],
                               out)
        return out

    def strip_circulation(self, result: AeroLoads | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(bound, free): per strip (ns,), the summed strengths of the spanwise segments on
        the wing (bound, lines 0..nc-1) and in the nascent row and wake (free), m^2/s.
        Kelvin's theorem for a start from rest: bound + free = 0."""
        result = result or self.last
        nc, ns = self.nc, self.ns
        lattice.build_segments(result.ring, result.gamma, result.shed_line, self.wake_lines,
                               self.wake_gamma, wake.current_line_c2(self, result), 0,
                               nc + 1 + self.n_rows,
                               self.seg_a, self.seg_b, self.seg_g, self.seg_c2)
        sp = self.seg_g.to_numpy()[: (nc + 1 + self.n_rows + 1) * ns].reshape(-1, ns)
        return sp[:nc].sum(axis=0), sp[nc:].sum(axis=0)

    def wake_geometry(self) -> tuple[np.ndarray, np.ndarray]:
        """(lines (3, n_rows+1, ns+1) m: the last committed shed line, then the material lines,
        newest first; strengths (n_rows, ns) m^2/s, row k between lines k and k+1)."""
        first = (self.last.shed_line if self.last is not None else self.wake_lines[:, 0])[:, None]
        lines = np.concatenate([first, self.wake_lines[:, : self.n_rows]], axis=1)
        return lines, self.wake_gamma[: self.n_rows].copy()

    def lattice_state(self, result: AeroLoads) -> dict:
        """The whole vortex system of the evaluation ``result`` of the step about to be
        committed (call it before ``advance``): what that evaluation's solve and loads saw,
        the arrays of taichi_flap/files/snapshots.py (its module docstring lists them). Copies."""
        n = self.n_rows
        return {"ring": result.ring.copy(), "ring_velocity": self.ring_d.to_numpy(),
                "gamma": result.gamma.reshape(self.nc, self.ns).copy(),
                "shed_line": result.shed_line.copy(),
                "wake_lines": self.wake_lines[:, :n].copy(),
                "wake_gamma": self.wake_gamma[:n].copy(), "wake_age": self.wake_age[:n].copy(),
                "line_c2": result.line_c2[:self.nc + 2 + n].copy(),
                "v_inf": self.v_inf.copy(), "symmetric": bool(self.sym)}

    def moved_velocity(self, n_before: int) -> np.ndarray:
        """The velocity (3, n_before, ns+1), m/s, freestream included, that each of the
        n_before material lines held before the last ``advance`` moved with over that step:
        its displacement over dt (to rounding). A line dropped at the wake's capacity did not
        move: NaN."""
        m = self.ns + 1
        first = 1 if self.moved_shed else 0      # a shedding put the shed line first
        out = np.full((3, n_before, m), np.nan)
        keep = min(n_before, self.moved_rows - first)
        out[:, :keep] = self.u_moved[:, first * m:(first + keep) * m].reshape(3, keep, m)
        return out + self.v_inf[:, None, None]

    def wake_state(self) -> dict:
        """The material wake, newest line first: ``lines`` (3, n, ns+1) m, ``gamma`` (n, ns)
        m^2/s (row k between lines k-1 and k, line -1 the shed line), ``age`` (n,) s,
        ``core`` (n,) m, and ``velocity`` (3, n, ns+1) m/s: the induced velocity of the last
        roll-up evaluation (without the freestream). Copies."""
        n, m = self.n_rows, self.ns + 1
        age = self.wake_age[:n].copy()
        return {"lines": self.wake_lines[:, :n].copy(), "gamma": self.wake_gamma[:n].copy(),
                "age": age, "core": np.sqrt(wake.core2(self, age)),
                "velocity": self.u_wake[:, :n * m].reshape(3, n, m).copy()}
