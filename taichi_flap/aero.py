"""The unsteady vortex-lattice solver state and its two operations.

Owns the flat arrays of one lifting surface (a wing, or the half of a symmetric wing), its
nascent wake row and its free wake, all sized once at construction, and drives the kernels
of ``taichi_flap.kernels``. Knows nothing of scenes, files or plotting.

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
import math
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np
import taichi as ti

from . import health, runtime
from .errors import NumericalError
from .kernels import biot_savart, fused, lattice, loads, prepared, treecode

_MIRROR = np.array([1.0, -1.0, 1.0])
# Biot-Savart evaluations above which the wing's sum at its own midpoints (after the solve)
# runs as a parallel loop: at one core's 3.4e8 evaluations/s, 2e5 take about 0.6 ms, ten
# times a parallel dispatch on the CPU (kernels/fused.py); a butterfly wing asks 2e4
PARALLEL_SELF_SUM = 200_000
# panels up to which an evaluation is one launch with the dense solve inside it
# (fused.evaluate_small, in one thread: 40 unknowns about 25 us, 64 about 0.1 ms) rather than
# two launches around a LAPACK call (each array argument of a plain launch costs Taichi about
# a dozen microseconds, and the call from Python about 40); CPU only. That launch and the
# roll-up's direct sum are bound once (kernels/prepared.py): an evaluation copies its inputs
# into the bound arrays and its results out of them, and Taichi's per-call handling of the
# arguments (2.5 ms of a butterfly evaluation's 4.6, issue 10) is gone
SMALL_SOLVE = 64
# segments of the whole lattice from which method "auto" rolls the wake up with the treecode:
# tools/bench_tree.py measured the direct sum 0.94 x the tree's time at 1e4 segments and
# 1.52 x at 2e4 (a rolled-up sheet, targets at its vertices, theta 0.3; 5.53 x at 1e5;
# 2026-12-16, a Xeon), and on an EPYC (2026-12-17) the mixed-precision direct sum (the
# default) 0.61 x at 1e4 and 1.01 x at 2e4, the double one 1.13 x and 1.93 x
TREE_MIN_SEGMENTS = 20_000
WAKE_METHODS = ("auto", "direct", "tree")
# the roll-up's direct sum in float32 with float64 sums over blocks (kernels/biot_savart.py:
# twice as fast, about 1e-6 of the largest velocity on the butterfly's wake), or in float64
ROLLUP_PRECISIONS = ("mixed", "double")
# the load models of kernels/loads.py, by the name a scene gives them
LOAD_MODELS = {"kutta_joukowski": loads.KUTTA_JOUKOWSKI, "normal": loads.NORMAL,
               "suction_analogy": loads.SUCTION_ANALOGY}
# Squire's constant in the growth of a viscous vortex core, r^2 = r0^2 + 4 alpha delta nu t
# (Squire 1965; alpha from the Lamb-Oseen vortex, whose peak velocity is at 1.12091 sqrt(4 nu t))
SQUIRE_ALPHA = 1.25643


def _taichi(shape_or_values):
    """A float64 Taichi ndarray: zeros of a shape, or a copy of a NumPy array."""
    if isinstance(shape_or_values, tuple):
        a = ti.ndarray(dtype=ti.f64, shape=shape_or_values)
        a.fill(0.0)
    else:
        a = ti.ndarray(dtype=ti.f64, shape=shape_or_values.shape)
        a.from_numpy(np.ascontiguousarray(shape_or_values, dtype=np.float64))
    return a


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
    shed_offset: float = 0.25     # f in the module docstring
    bound_core: float | None = None   # core of the wing's own segments, m (None: core_radius)
    core_growth: float = 0.0      # d(r^2)/d(age) of a wake core, m^2/s (Squire: 4 alpha delta nu)
    rollup_every: int | None = None   # steps between roll-up evaluations (None: shed_every)
    loads: str = "kutta_joukowski"    # the load model: LOAD_MODELS (kernels/loads.py)
    wake_method: str = "auto"     # the roll-up's sum: WAKE_METHODS (module docstring)
    tree_theta: float = treecode.THETA   # the treecode's opening angle
    far_every: int = 1            # steps between sums of the far wake at the wing (1: every step)
    near_rows: int = 8            # shed rows summed at the wing every step (module docstring)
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
    wake (the multi-rate sum of the module docstring; committed by ``advance``).
    vertex_velocity: (3, nc+1, ns+1) the flat grid's velocities Xd, m/s, from which
    ``advance`` gives the run's health its scales (taichi_flap/health.py).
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


class VortexLattice:
    """One lifting surface with its wake; see the module docstring."""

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
        self.s_frac = _taichi(np.ascontiguousarray(sfrac))
        self.v_inf_k = _taichi(self.v_inf)
        self.ring_d = _taichi((3, nc + 1, ns + 1))
        self.pts = _taichi((3, npan + nmid))
        self.pts_d = _taichi((3, npan + nmid))
        self.pts_c2 = _taichi((npan + nmid,))      # the wing's points have no core of their own
        self.u = _taichi((3, npan + nmid))
        self.normal = _taichi((3, npan))
        self.area = _taichi((npan,))
        self.lift = _taichi((3, npan))
        # a flat wing's camber (kernels/geometry.py): zeros
        self.flat = (_taichi((2, nc + 1, ns + 1)), _taichi((5, npan)))
        self.W = _taichi((npan, self.n_block))
        self.parallel_self_sum = (runtime.backend() != "cpu" or
                                  nmid * self.n_block * (1 + self.sym) > PARALLEL_SELF_SUM)
        self.seg_a = _taichi((3, nseg))
        self.seg_b = _taichi((3, nseg))
        self.seg_g = _taichi((nseg,))
        self.seg_c2 = _taichi((nseg,))
        # the chunk sums of up to three sums at once (the wake's near, far and next rows)
        self.partial = _taichi((3, 3 * biot_savart.SCRATCH_SHAPE[1]))
        # exchanged with NumPy: the linear system, and the wake (shifted at each shedding)
        self.A = np.zeros((npan, npan))
        self.rhs = np.zeros(npan)
        self.one_launch = npan <= SMALL_SOLVE and runtime.backend() == "cpu"
        # the one-launch solve's factors (npan^2: only for a small wing)
        self.lu = _taichi((npan, npan) if self.one_launch else (1, 1))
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
        # the run's health (taichi_flap/health.py): the largest |Gamma| of the evaluations
        # since the last commit, the wing's area (both halves) and mean chord (from the first
        # grid: the flat plate's), the committed vertex velocities
        self.health = health.Health()
        self.g_step = 0.0
        self.g_scale = 0.0      # the motion's V c at the last check, m^2/s
        self.wing_size: tuple[float, float] | None = None
        self.xd_prev: np.ndarray | None = None

    # ------------------------------------------------------------------ helpers
    def _check_grid(self, X) -> np.ndarray:
        X = np.ascontiguousarray(X, dtype=np.float64)
        if X.shape != (3, self.nc + 1, self.ns + 1):
            raise ValueError(f"vertex grid must be (3, {self.nc + 1}, {self.ns + 1}), "
                             f"got {X.shape}")
        return X

    def _check_camber(self, camber):
        """The (cz_ring, cz_pan) pair as contiguous float64 arrays of the lattice's shapes."""
        cz_ring, cz_pan = (np.ascontiguousarray(a, dtype=np.float64) for a in camber)
        want = ((2, self.nc + 1, self.ns + 1), (5, self.nc * self.ns))
        if (cz_ring.shape, cz_pan.shape) != want:
            raise ValueError(f"camber arrays must be {want}, got {cz_ring.shape, cz_pan.shape}")
        return cz_ring, cz_pan

    def _core2(self, age):
        """Core squared (m^2) of wake vorticity of the given age (s)."""
        return self.r0_2 + self.cfg.core_growth * age

    def _shed_time(self) -> float:
        """tau of the module docstring: time since the step after the last shedding, s."""
        n, k = self.steps, self.cfg.shed_every
        return 0.0 if n == 0 else (n - 1 - ((n - 1) // k) * k) * self.cfg.dt

    def _lattice_velocity(self, res: AeroLoads, line_c2, pts, pt_c2, n_pts: int, out,
                          method: str = "direct") -> None:
        """Velocity at pts[:, :n_pts] (own cores squared pt_c2) of the whole lattice of the
        wing state ``res`` and the current wake (lines' cores squared line_c2), with images:
        one launch (the segments built into the segment table on the way), or by the
        treecode (method "tree", or "auto" for a lattice of TREE_MIN_SEGMENTS segments or more:
        module docstring)."""
        r1 = self.nc + 1 + self.n_rows
        n_seg = lattice.segment_count(r1, self.ns)
        if self._direct(n_seg, method):
            fused.lattice_velocity(res.ring, res.gamma, res.shed_line, self.wake_lines,
                                   self.wake_gamma, line_c2, 0, r1, pts, pt_c2, n_pts, self.sym,
                                   self.seg_a, self.seg_b, self.seg_g, self.seg_c2, out,
                                   self.partial)
            return
        lattice.build_segments(res.ring, res.gamma, res.shed_line, self.wake_lines,
                               self.wake_gamma, line_c2, 0, r1, self.seg_a, self.seg_b,
                               self.seg_g, self.seg_c2)
        if self.tree is None:
            self.tree = treecode.SegmentTree(theta=self.cfg.tree_theta)
        self.tree.velocity(pts, pt_c2, n_pts, self.seg_a, self.seg_b, self.seg_g, self.seg_c2,
                           n_seg, self.sym, out)

    @staticmethod
    def _direct(n_seg: int, method: str) -> bool:
        """Whether a sum over n_seg segments is the direct one under ``method``."""
        return method == "direct" or (method == "auto" and n_seg < TREE_MIN_SEGMENTS)

    def _bind_rollup(self) -> SimpleNamespace:
        """The roll-up's direct sum (fused.lattice_velocity at the material vertices and the
        trailing edge, or its mixed-precision twin) bound to arrays of its own for the wing
        state (copied in) and the velocities (read out), beside the lattice's targets, wake
        and scratch (kernels/prepared.py)."""
        nc, ns = self.nc, self.ns
        grid = (3, nc + 1, ns + 1)
        b = SimpleNamespace(ring=np.zeros(grid), gamma=np.zeros(nc * ns),
                            shed_line=np.zeros((3, ns + 1)),
                            line_c2=np.zeros_like(self.line_c2),
                            out=np.zeros_like(self.rollup_pts))
        args = [b.ring, b.gamma, b.shed_line, self.wake_lines, self.wake_gamma, b.line_c2, 0,
                nc + 1, self.rollup_pts, self.rollup_c2, 0, self.sym, self.seg_a, self.seg_b,
                self.seg_g, self.seg_c2, b.out, self.partial]
        kernel = fused.lattice_velocity
        if self.cfg.rollup_precision == "mixed":
            # the float32 tables of the targets and of the whole lattice's segments
            n_seg = lattice.segment_count(nc + 1 + self.cap, ns)
            args += biot_savart.mixed_scratch(self.rollup_pts.shape[1], n_seg)
            kernel = fused.lattice_velocity_mixed
        b.launch = prepared.Prepared(kernel, *args)
        self._roll = b
        return b

    # ------------------------------------------------------------------ the two operations
    def evaluate(self, X, Xd, camber=None) -> AeroLoads:
        """Circulation and loads for panel vertices X (3, nc+1, ns+1), m, moving with Xd, m/s,
        one step dt after the last committed one. Changes no state of the solution (it
        records the largest |Gamma| for the run's health, taichi_flap/health.py).

        X, Xd are the flat plate's grid; camber, when given, is the pair (cz_ring (2, nc+1,
        ns+1), cz_pan (5, nc*ns)) of kernels/geometry.py: the camber surface's height along
        the flat panels' normals, its rate and slopes (taichi_flap.camber samples it).

        Raises NumericalError (step = the step being evaluated) on a non-finite result.
        """
        X, Xd = self._check_grid(X), self._check_grid(Xd)
        cz_ring, cz_pan = self.flat if camber is None else self._check_camber(camber)
        if self.wing_size is None:
            self.wing_size = self._wing_size(X)
        nc, ns = self.nc, self.ns
        npan = nc * ns
        # the end of the nascent row (module docstring): f dt of the fluid's travel past the
        # TE, plus half the time since the last shedding (the centroid of what was shed since)
        cfg = self.cfg
        tau = self._shed_time()
        travel = cfg.shed_offset * cfg.dt + 0.5 * tau
        line_c2 = self._line_c2(self._core2(0.5 * tau))
        # geometry, segment table, the wake's velocity at the collocation points and the
        # midpoints, influence matrix and right-hand side: one launch (with the solve and the
        # loads for a small wing)
        t = self.steps * self.cfg.dt
        mode, w, n_near, next0, next1 = self._far_plan()
        if self.one_launch:
            small = self._small or self._bind_small()
            np.copyto(small.X, X)
            np.copyto(small.Xd, Xd)
            if camber is not None:
                np.copyto(small.cz_ring, cz_ring)
                np.copyto(small.cz_pan, cz_pan)
            elif small.cambered:
                small.cz_ring.fill(0.0)
                small.cz_pan.fill(0.0)
            small.cambered = camber is not None
            np.copyto(small.u_te, self._te_velocity())
            np.copyto(small.line_c2, line_c2)
            small.launch(travel=travel, n_rows=self.n_rows, far_mode=mode, far_w=w,
                         n_near=n_near, next0=next0, next1=next1)
            status = int(self.status[0])
            if status == 1:
                raise NumericalError(self.steps, t,
                                     "non-finite influence matrix or right-hand side")
            if status == 2:
                raise NumericalError(self.steps, t, "singular influence matrix (a zero pivot)")
            return self._totals(small.gamma.copy(), small.force.copy(), small.moment.copy(),
                                small.ring.copy(), small.shed_line.copy(), line_c2, t, Xd,
                                *self._far_result(mode, small.far_out, small.far_next))
        ring = np.empty((3, nc + 1, ns + 1))
        shed_line = np.empty((3, ns + 1))
        fp = np.empty((3, npan))
        mp = np.empty((3, npan))
        far_out = np.empty_like(self.far_cur)
        far_next = np.empty_like(self.far_cur)
        fused.before_solve(X, Xd, self.s_frac, cz_ring, cz_pan, self.lift, self.v_inf_k,
                           self._te_velocity(), travel, self.sym, ring,
                           self.ring_d, shed_line, self.pts, self.pts_d, self.pts_c2,
                           self.normal, self.area, self.gamma_prev, self.wake_lines,
                           self.wake_gamma, line_c2, self.n_rows, self.seg_a, self.seg_b,
                           self.seg_g, self.seg_c2, self.W, self.u, self.partial, self.A,
                           self.rhs, mode, w, n_near, next0, next1, self.far_cur,
                           self.far_prev, far_out, far_next)
        if not (np.isfinite(self.A).all() and np.isfinite(self.rhs).all()):
            raise NumericalError(self.steps, t, "non-finite influence matrix or right-hand side")
        try:
            gamma = np.linalg.solve(self.A, self.rhs)
        except np.linalg.LinAlgError as exc:
            raise NumericalError(self.steps, t, f"singular influence matrix ({exc})") from None
        # loads: the wing's own velocity at the midpoints, Kutta-Joukowski and dphi/dt
        fused.after_solve(X, self.lift, ring, gamma, self.gamma_prev, self.v_inf_k, self.sym,
                          self.cfg.rho, self.cfg.dt, self.load_model, self.pts, self.pts_d, self.normal,
                          self.area, self.seg_a, self.seg_b, self.seg_g, self.seg_c2, self.u,
                          fp, mp, self.parallel_self_sum)
        return self._totals(gamma, fp, mp, ring, shed_line, line_c2, t, Xd,
                            *self._far_result(mode, far_out, far_next))

    def _far_plan(self) -> tuple[int, float, int, int, int]:
        """How the evaluation of the step after the last committed one sums the far wake
        (module docstring): (far_mode, far_w, n_near, next0, next1) of
        kernels/fused.before_solve. A sum at the evaluations of step 1 and every far_every
        steps after it (the steps before a shedding close each interval), extrapolated
        in between; with far_every 1 the whole wake summed every step."""
        k, n = self.cfg.far_every, self.n_rows
        if k == 1:
            return 1, 0.0, n, 0, 0
        e, shed, m = self.steps, self.cfg.shed_every, self.cfg.near_rows
        phase = (e - 1) % k
        if phase:
            return 0, phase / k, min(m, n), 0, 0
        # the last sum before a shedding also takes the rows that will be far after it: the
        # newest near row moves to the far ones, the oldest row goes at the capacity
        last = (e - 1) % shed == shed - k
        return (2 if last else 1), 0.0, min(m, n), m - 1, max(min(n, self.cap - 1), m - 1)

    def _far_result(self, mode: int, far_out, far_next) -> tuple:
        """(far_wake, far_wake_next) of an AeroLoads: copies of what the evaluation summed."""
        if mode == 0 or self.cfg.far_every == 1:
            return None, None
        return far_out.copy(), (far_next.copy() if mode == 2 else None)

    def _bind_small(self) -> SimpleNamespace:
        """The one-launch evaluation (fused.evaluate_small) bound to arrays of its own: the
        inputs an evaluation copies in (flat grid and its velocities, camber, the trailing
        edge's induced velocity, the lines' cores) and the outputs it copies out, beside the
        lattice's own scratch and wake (kernels/prepared.py)."""
        nc, ns = self.nc, self.ns
        npan = nc * ns
        grid = (3, nc + 1, ns + 1)
        b = SimpleNamespace(X=np.zeros(grid), Xd=np.zeros(grid),
                            cz_ring=np.zeros((2, nc + 1, ns + 1)), cz_pan=np.zeros((5, npan)),
                            cambered=False, u_te=np.zeros((3, ns + 1)),
                            line_c2=np.zeros_like(self.line_c2), ring=np.zeros(grid),
                            shed_line=np.zeros((3, ns + 1)), gamma=np.zeros(npan),
                            force=np.zeros((3, npan)), moment=np.zeros((3, npan)),
                            far_out=np.zeros_like(self.far_cur),
                            far_next=np.zeros_like(self.far_cur))
        b.launch = prepared.Prepared(
            fused.evaluate_small, b.X, b.Xd, self.s_frac, b.cz_ring, b.cz_pan, self.lift,
            self.v_inf_k, b.u_te, 0.0, self.sym, b.ring, self.ring_d, b.shed_line, self.pts,
            self.pts_d, self.pts_c2, self.normal, self.area, self.gamma_prev, self.wake_lines,
            self.wake_gamma, b.line_c2, 0, self.seg_a, self.seg_b, self.seg_g, self.seg_c2,
            self.W, self.u, self.partial, self.A, self.rhs, self.lu, b.gamma, self.status,
            self.cfg.rho, self.cfg.dt, self.load_model, b.force, b.moment, 0, 0.0, 0, 0, 0,
            self.far_cur, self.far_prev, b.far_out, b.far_next)
        self._small = b
        return b

    def _wing_size(self, X) -> tuple[float, float]:
        """(S, c): the wing's area (both halves when symmetric), m^2, and its mean chord, m,
        of the flat grid X (the first one: checkpointed, so that a resumed run keeps them to
        the bit)."""
        d1 = X[:, 1:, 1:] - X[:, :-1, :-1]
        d2 = X[:, :-1, 1:] - X[:, 1:, :-1]
        area = 0.5 * np.linalg.norm(np.cross(d1, d2, axis=0), axis=0).sum()
        span = np.linalg.norm(X[:, 0, -1] - X[:, 0, 0])
        return (area * (1 + self.sym), area / span if span > 0 else 0.0)

    def _scales(self, xd) -> tuple[float, float]:
        """The health's scales of the committed step whose vertices move with xd (3, nc+1,
        ns+1), m/s (taichi_flap/health.py): the quasi-steady force rho S (pi V^2 + (pi / 4) c
        a), N, and the circulation V c, m^2/s; V the largest vertex speed relative to the air
        far away, a the largest vertex acceleration since the step before (before the first,
        the start's: from rest in the air to xd in one step)."""
        area, chord = self.wing_size
        d = xd.reshape(3, -1)
        rel = self.v_inf[:, None] - d
        # before the first commit the wing was at rest in the air: a start is impulsive
        acc = d - (self.v_inf[:, None] if self.xd_prev is None else self.xd_prev.reshape(3, -1))
        v = math.sqrt(np.einsum("ij,ij->j", rel, rel).max())
        a = math.sqrt(np.einsum("ij,ij->j", acc, acc).max()) / self.cfg.dt
        return (self.cfg.rho * area * (math.pi * v * v + 0.25 * math.pi * chord * a),
                v * chord)

    def _totals(self, gamma, fp, mp, ring, shed_line, line_c2, t, xd, far_wake,
                far_wake_next) -> AeroLoads:
        """The evaluation's AeroLoads from its circulation and per-panel loads (the mirror
        half added when symmetric) and the grid's velocities xd; NumericalError on a
        non-finite result."""
        force = fp.sum(axis=1)
        moment = mp.sum(axis=1)
        if self.sym:
            # the mirror half: F' = M F, and the moment (a pseudovector) M' = -M (r x F)
            force = force + _MIRROR * force
            moment = moment - _MIRROR * moment
        if not (np.isfinite(gamma).all() and np.isfinite(force).all()
                and np.isfinite(moment).all()):
            raise NumericalError(self.steps, t, "non-finite circulation or load")
        # the health's record of this step's evaluations: the one state an evaluation
        # changes, which nothing reads back into the solution
        self.g_step = max(self.g_step, float(np.abs(gamma).max()))
        return AeroLoads(gamma, fp, mp, force, moment, ring, shed_line, line_c2, far_wake,
                         far_wake_next, xd.copy())

    def advance(self, result: AeroLoads) -> None:
        """Commit an evaluated step: circulation history, shedding, roll-up, convection.
        The run's health sees the step first (taichi_flap/health.py): past a hard limit it
        raises NumericalError and nothing is committed."""
        ns, cfg = self.ns, self.cfg
        n_step = self.steps
        self._check_health(result, n_step)
        np.copyto(self.gamma_prev, result.gamma)
        tau = self._shed_time()
        self.steps += 1
        self.last = result
        flat = self.wake_lines.reshape(3, -1)
        if result.far_wake is not None:
            # the far wake's sums (module docstring): the first after a shedding (steps
            # 1, 1 + shed_every, ...) takes as the previous one that of the rows now far
            after_shed = (n_step - 1) % cfg.shed_every == 0
            np.copyto(self.far_prev, self.far_next if after_shed else self.far_cur)
            np.copyto(self.far_cur, result.far_wake)
            if result.far_wake_next is not None:
                np.copyto(self.far_next, result.far_wake_next)
        if n_step % cfg.shed_every == 0:
            self._shed(result, tau)
        npts = self.n_rows * (ns + 1)
        if cfg.free_wake and n_step % self.rollup_every == 0:
            self._rollup(result, flat, npts, n_step)
        # every step each material vertex moves with the freestream plus the induced velocity
        # extrapolated from the last two roll-up evaluations to the middle of the step (module
        # docstring; zero for a prescribed wake): a NumPy axpy on the wake's few hundred
        # vertices, where a kernel launch would cost more
        moved = self.u_moved[:, :npts]
        if cfg.free_wake:
            w = (n_step - self.last_rollup + 0.5) / self.rollup_every
            u, up = self.u_wake[:, :npts], self.u_wake_prev[:, :npts]
            np.subtract((1.0 + w) * u, w * up, out=moved)
            flat[:, :npts] += cfg.dt * moved + self.v_inf_dt[:, None]
        else:
            moved[:] = 0.0
            flat[:, :npts] += self.v_inf_dt[:, None]
        self.moved_rows, self.moved_shed = self.n_rows, n_step % cfg.shed_every == 0
        self.wake_age[:self.n_rows] += cfg.dt

    def _check_health(self, result: AeroLoads, n_step: int) -> None:
        """Give the health the step about to be committed: its evaluations' largest
        |Gamma| every step, and at every shedding its load over the quasi-steady scale and
        the influence matrix's 1-norm condition number (the matrix of the last evaluation:
        the committed one, which the loops commit before a corrector evaluates). The two
        costlier checks (60 and 140 us inside a butterfly run) ride on the shedding's rate: a
        folded nascent row or a wake through the wing stays for more than a shedding
        interval, and a one-step spike shows in the circulation."""
        ratio = cond = None
        if n_step % self.cfg.shed_every == 0:
            scale, self.g_scale = self._scales(result.vertex_velocity)
            ratio = float(np.linalg.norm(result.force)) / scale if scale > 0.0 else 0.0
            cond = self._condition()
        g = self.g_step
        self.g_step = 0.0
        self.health.step(n_step, n_step * self.cfg.dt, g, ratio, cond, self.g_scale)
        self.xd_prev = result.vertex_velocity

    def _condition(self) -> float | None:
        """The 1-norm condition number of the last evaluation's influence matrix, estimated by
        LAPACK's dgecon on its LU factors (a solve's cost, O(n^2) past the factorisation);
        None for a matrix not yet filled."""
        from scipy.linalg import lapack

        if not self.A.any():
            return None
        lu, _, info = lapack.dgetrf(self.A)
        if info != 0:
            return math.inf
        rcond, _ = lapack.dgecon(lu, np.abs(self.A).sum(axis=0).max(), norm="1")
        return 1.0 / rcond if rcond > 0.0 else math.inf

    def _te_velocity(self) -> np.ndarray:
        """The induced velocity (3, ns+1) at the trailing-edge vertices of the last roll-up
        evaluation (zero before the first and for a prescribed wake). Not extrapolated: it
        only tilts the nascent row, whose length is half a shedding interval's travel, and
        an extrapolation of the velocity at a point that may pass near young vortices
        amplifies their noise into the shed line (a small-core outline wing rolled up every
        other step diverged with it)."""
        m = self.ns + 1
        return np.ascontiguousarray(self.u_wake[:, self.cap * m:(self.cap + 1) * m])

    def _rollup(self, result: AeroLoads, flat, npts: int, n_step: int) -> None:
        """The induced velocity at every material vertex and at the trailing edge for the
        committed state, as the newest of the two roll-up evaluations (lines released since
        the previous one take it as their history too: one Euler interval). The trailing
        edge's vertices carry the core of newly shed vorticity."""
        m = self.ns + 1
        nl = self.n_rows
        line_c2 = self._current_line_c2(result)
        # targets: the material vertices, then the trailing edge
        pts, c2 = self.rollup_pts, self.rollup_c2
        pts[:, :npts] = flat[:, :npts]
        pts[:, npts:npts + m] = result.ring[:, self.nc, :]
        c2[:npts] = np.repeat(line_c2[self.nc + 2:self.nc + 2 + nl], m)
        c2[npts:npts + m] = self.r0_2
        r1 = self.nc + 1 + nl
        if self._direct(lattice.segment_count(r1, self.ns), self.cfg.wake_method):
            roll = self._roll or self._bind_rollup()
            np.copyto(roll.ring, result.ring)
            np.copyto(roll.gamma, result.gamma)
            np.copyto(roll.shed_line, result.shed_line)
            np.copyto(roll.line_c2, line_c2)
            roll.launch(r1=r1, n_pts=npts + m)
            out = roll.out[:, :npts + m]
        else:
            out = np.empty((3, npts + m))
            self._lattice_velocity(result, line_c2, pts, c2, npts + m, out, self.cfg.wake_method)
        if not np.all(np.isfinite(out)):
            raise NumericalError(n_step, n_step * self.cfg.dt, "non-finite wake velocity")
        te = slice(self.cap * m, None)
        np.copyto(self.u_wake_prev, self.u_wake)
        self.u_wake[:, :npts] = out[:, :npts]
        self.u_wake[:, te] = out[:, npts:]
        fresh = min(self.fresh_rows, nl) * m
        self.u_wake_prev[:, :fresh] = self.u_wake[:, :fresh]
        self.fresh_rows = 0
        self.last_rollup = n_step

    def _shed(self, result: AeroLoads, tau: float) -> None:
        """The shed line becomes material wake line 0 and a new row, carrying the current TE
        circulation, starts in front of it; the oldest row goes at the capacity. tau: that of
        the evaluation of ``result``."""
        nc, ns = self.nc, self.ns
        keep = min(self.n_rows, self.cap - 1)
        self.wake_lines[:, 1:keep + 1] = self.wake_lines[:, 0:keep]  # numpy copes with the overlap
        self.wake_gamma[1:keep + 1] = self.wake_gamma[0:keep]
        self.wake_age[1:keep + 1] = self.wake_age[0:keep]
        m = ns + 1
        for u in (self.u_wake, self.u_wake_prev):     # the material lines' part
            u[:, m:(keep + 1) * m] = u[:, 0:keep * m].copy()
        self.wake_lines[:, 0, :] = result.shed_line
        self.wake_gamma[0] = result.gamma[(nc - 1) * ns:]
        self.wake_age[0] = 0.5 * tau
        self.n_rows = keep + 1
        self.fresh_rows += 1

    def _line_c2(self, shed_c2: float) -> np.ndarray:
        """Cores squared of every vertex line (m^2): the wing's and the trailing edge's
        (fixed), the shed line's shed_c2, the wake lines' by their current ages."""
        line_c2 = self.line_c2.copy()
        nl, nc = self.n_rows, self.nc
        line_c2[nc + 1] = shed_c2
        line_c2[nc + 2:nc + 2 + nl] = self._core2(self.wake_age[:nl])
        return line_c2

    def _current_line_c2(self, result: AeroLoads) -> np.ndarray:
        """Cores squared of the lines of the wing state ``result`` and the current wake."""
        return self._line_c2(result.line_c2[self.nc + 1])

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
        self._lattice_velocity(result, self._current_line_c2(result), pts, pt_c2, pts.shape[1],
                               out)
        return out

    def strip_circulation(self, result: AeroLoads | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(bound, free): per strip (ns,), the summed strengths of the spanwise segments on
        the wing (bound, lines 0..nc-1) and in the nascent row and wake (free), m^2/s.
        Kelvin's theorem for a start from rest: bound + free = 0."""
        result = result or self.last
        nc, ns = self.nc, self.ns
        lattice.build_segments(result.ring, result.gamma, result.shed_line, self.wake_lines,
                               self.wake_gamma, self._current_line_c2(result), 0,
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
        the arrays of taichi_flap/snapshots.py (its module docstring lists them). Copies."""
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
                "age": age, "core": np.sqrt(self._core2(age)),
                "velocity": self.u_wake[:, :n * m].reshape(3, n, m).copy()}
