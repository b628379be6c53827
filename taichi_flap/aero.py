"""The unsteady vortex-lattice solver state and its two operations.

Owns the flat arrays of one lifting surface (a wing, or the half of a symmetric wing), its
nascent wake row and its frozen wake, all sized once at construction, and drives the kernels
of ``taichi_flap.kernels``. Knows nothing of scenes, files or plotting.

Frames: everything is in the aero frame, the frame of the wind tunnel, in which the air far
away moves with the freestream ``v_inf`` (m/s). Vertex grids are (3, nc+1, ns+1) arrays in m,
i chordwise from the leading edge, j spanwise; with ``symmetric`` the plane y = 0 is a mirror
and the grid is the half with y >= 0.

Two time scales (Senda et al., sec. 2.6): ``evaluate`` is called every dynamics step dt and
solves the bound circulation for a trial geometry without changing any state; ``advance``
commits an evaluated step. The wake behind the trailing edge (TE) is, in order:

- the nascent row, from the TE to the shed line E = TE + (f dt + tau^2 / (2 T_shed))
  (v_inf - v_TE), tau the time since the step after the last shedding; E moves with the wing,
  and the row carries the current TE circulation (implicit Kutta condition);
- the newest shed row, from E to the last shed line, carrying the TE circulation at the last
  shedding: between sheddings it stretches as the wing moves;
- older shed rows between material wake lines.

Every ``shed_every`` commits (T_shed = shed_every dt) the line E becomes a material wake line and
a new row with the current TE circulation starts in front of it; with a free wake the induced
velocity of every material vertex is then evaluated. At every commit all material vertices
move over dt with the freestream plus that induced velocity (held over the interval, forward
Euler): one roll-up evaluation per interval, but a wake that moves smoothly, so that the bound
circulation (and its time derivative in the loads) does not jump when dt << T_shed. With shed_every = 1 this is the
UVLM of Katz & Plotkin (2001, sec. 13.12). f, the shed offset, places the vorticity shed over
an interval at that fraction of the interval's travel: 1 puts it where the fluid carries the
TE line, K&P recommend 0.2 to 0.3 (sec. 13.10). With shed_every > 1 the tau^2 term carries
E away from the TE over the interval, reaching half an interval's travel (the centroid of the
vorticity shed in it) at the fluid's speed just as it is released, so that the released line
moves on without a jump in position or velocity; with a fixed offset the loads showed a
saw-tooth at the shedding frequency (8 % of the lift amplitude at 10 steps per interval). tools/shed_offset_2d.py prints the lift
error against Wagner's and Theodorsen's 2D solutions: at f = 1 it is about twice (Wagner) to
five times (plunge at k = 0.5) that at f = 0.25, the default.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import taichi as ti

from . import runtime
from .errors import NumericalError
from .kernels import biot_savart, fused, lattice

_MIRROR = np.array([1.0, -1.0, 1.0])
# Biot-Savart evaluations above which the wing's sum at its own midpoints (after the solve)
# runs as a parallel loop: at one core's 3.4e8 evaluations/s, 2e5 take about 0.6 ms, ten
# times a parallel dispatch on the CPU (kernels/fused.py); a butterfly wing asks 2e4
PARALLEL_SELF_SUM = 200_000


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
    core_radius: float
    wake_rows: int                # capacity: the oldest rows beyond it are dropped
    symmetric: bool = False
    shed_every: int = 1
    free_wake: bool = True
    span_fraction: tuple[float, ...] | None = None  # collocation point within each strip
    shed_offset: float = 0.25     # f in the module docstring


@dataclass(frozen=True)
class AeroLoads:
    """The result of one evaluation.

    gamma: (nc*ns,) ring circulations, m^2/s, panel p = i*ns + j.
    force_panel, moment_panel: (3, nc*ns) force on each modelled panel (N) and its moment
    about the aero-frame origin (N m). force, moment: totals over the whole wing, the mirror
    half included when symmetric (moment about the origin). ring: (3, nc+1, ns+1) the ring
    vertices of the evaluated geometry and shed_line: (3, ns+1) the end of its nascent row (both
    needed to commit it).
    """

    gamma: np.ndarray
    force_panel: np.ndarray
    moment_panel: np.ndarray
    force: np.ndarray
    moment: np.ndarray
    ring: np.ndarray
    shed_line: np.ndarray

    def moment_about(self, point) -> np.ndarray:
        """Total moment (3,) about ``point`` (3,) in the aero frame, N m."""
        return self.moment - np.cross(np.asarray(point, float), self.force)


class VortexLattice:
    """One lifting surface with its wake; see the module docstring."""

    def __init__(self, cfg: AeroConfig):
        runtime.ensure()
        if cfg.nc < 1 or cfg.ns < 1:
            raise ValueError("need at least one panel in each direction")
        self.cfg = cfg
        nc, ns, cap = cfg.nc, cfg.ns, max(int(cfg.wake_rows), 1)
        self.nc, self.ns, self.cap = nc, ns, cap
        npan = nc * ns
        f = np.float64
        self.v_inf = np.asarray(cfg.v_inf, f).reshape(3).copy()
        self.v_inf_dt = self.v_inf * cfg.dt
        self.rc4 = float(cfg.core_radius) ** 4
        self.sym = 1 if cfg.symmetric else 0
        sfrac = np.full(ns, 0.5) if cfg.span_fraction is None else np.asarray(cfg.span_fraction, f)
        if sfrac.shape != (ns,):
            raise ValueError(f"span_fraction needs {ns} entries")
        # scratch of an evaluation (kernels/fused.py), Taichi-owned: the kernels alone touch it,
        # and a Taichi ndarray costs half as much as a NumPy array to pass to a launch. The
        # points are the collocation points, then the bound segments' midpoints; the segment
        # table holds the wing block, then the wake.
        nmid = nc * ns + nc * (ns + 1)
        self.n_block = lattice.wing_block_count(nc, ns)
        nseg = self.n_block + lattice.segment_count(cap, ns)
        self.s_frac = _taichi(np.ascontiguousarray(sfrac))
        self.v_inf_k = _taichi(self.v_inf)
        self.ring_d = _taichi((3, nc + 1, ns + 1))
        self.pts = _taichi((3, npan + nmid))
        self.pts_d = _taichi((3, npan + nmid))
        self.u = _taichi((3, npan + nmid))
        self.normal = _taichi((3, npan))
        self.area = _taichi((npan,))
        self.W = _taichi((npan, self.n_block))
        self.parallel_self_sum = (runtime.backend() != "cpu" or
                                  nmid * self.n_block * (1 + self.sym) > PARALLEL_SELF_SUM)
        self.seg_a = _taichi((3, nseg))
        self.seg_b = _taichi((3, nseg))
        self.seg_g = _taichi((nseg,))
        self.partial = _taichi((biot_savart.MAX_CHUNKS, 3, biot_savart.FEW_POINTS))
        # exchanged with NumPy: the linear system, and the wake (shifted at each shedding)
        self.A = np.zeros((npan, npan))
        self.rhs = np.zeros(npan)
        self.wake_lines = np.zeros((3, cap, ns + 1))
        self.wake_gamma = np.zeros((cap, ns))
        self.n_rows = 0
        self.u_wake = np.zeros((3, cap * (ns + 1)))
        self.gamma_prev = np.zeros(npan)
        self.steps = 0          # committed steps
        self.last: AeroLoads | None = None

    # ------------------------------------------------------------------ helpers
    def _check_grid(self, X) -> np.ndarray:
        X = np.ascontiguousarray(X, dtype=np.float64)
        if X.shape != (3, self.nc + 1, self.ns + 1):
            raise ValueError(f"vertex grid must be (3, {self.nc + 1}, {self.ns + 1}), "
                             f"got {X.shape}")
        return X

    def _lattice_velocity(self, ring, gamma, shed_line, r0: int, pts, n_pts: int, out) -> None:
        """Velocity at pts[:, :n_pts] of ring rows [r0, nc+1+n_rows) and their images, one
        launch (segments built into the segment arrays on the way)."""
        fused.lattice_velocity(ring, gamma, shed_line, self.wake_lines, self.wake_gamma, r0,
                               self.nc + 1 + self.n_rows, pts, n_pts, self.rc4, self.sym,
                               self.seg_a, self.seg_b, self.seg_g, out, self.partial)

    # ------------------------------------------------------------------ the two operations
    def evaluate(self, X, Xd) -> AeroLoads:
        """Circulation and loads for panel vertices X (3, nc+1, ns+1), m, moving with Xd, m/s,
        one step dt after the last committed one. Changes no state.

        Raises NumericalError (step = the step being evaluated) on a non-finite result.
        """
        X, Xd = self._check_grid(X), self._check_grid(Xd)
        nc, ns = self.nc, self.ns
        npan = nc * ns
        # the end of the nascent row (module docstring): f dt of the fluid's travel past the
        # TE, plus tau^2 / (2 T_shed) once tau = t - (last shedding + dt) has grown
        cfg = self.cfg
        n = self.steps
        tau = 0.0 if n == 0 else (n - 1 - ((n - 1) // cfg.shed_every) * cfg.shed_every) * cfg.dt
        travel = cfg.shed_offset * cfg.dt + tau * tau / (2.0 * cfg.shed_every * cfg.dt)
        # geometry, segment table, the wake's velocity at the collocation points and the
        # midpoints, influence matrix and right-hand side: one launch
        ring = np.empty((3, nc + 1, ns + 1))
        shed_line = np.empty((3, ns + 1))
        fused.before_solve(X, Xd, self.s_frac, self.v_inf_k, travel, self.rc4, self.sym, ring,
                           self.ring_d, shed_line, self.pts, self.pts_d, self.normal, self.area,
                           self.gamma_prev, self.wake_lines, self.wake_gamma, self.n_rows,
                           self.seg_a, self.seg_b, self.seg_g, self.W, self.u, self.partial,
                           self.A, self.rhs)
        t = self.steps * self.cfg.dt
        if not (np.isfinite(self.A).all() and np.isfinite(self.rhs).all()):
            raise NumericalError(self.steps, t, "non-finite influence matrix or right-hand side")
        try:
            gamma = np.linalg.solve(self.A, self.rhs)
        except np.linalg.LinAlgError as exc:
            raise NumericalError(self.steps, t, f"singular influence matrix ({exc})") from None
        # loads: the wing's own velocity at the midpoints, Kutta-Joukowski and dphi/dt
        fp = np.empty((3, npan))
        mp = np.empty((3, npan))
        fused.after_solve(X, ring, gamma, self.gamma_prev, self.v_inf_k, self.rc4, self.sym,
                          self.cfg.rho, self.cfg.dt, self.pts, self.pts_d, self.normal, self.area,
                          self.seg_a, self.seg_b, self.seg_g, self.u, fp, mp,
                          self.parallel_self_sum)
        force = fp.sum(axis=1)
        moment = mp.sum(axis=1)
        if self.sym:
            # the mirror half: F' = M F, and the moment (a pseudovector) M' = -M (r x F)
            force = force + _MIRROR * force
            moment = moment - _MIRROR * moment
        if not (np.isfinite(gamma).all() and np.isfinite(force).all()
                and np.isfinite(moment).all()):
            raise NumericalError(self.steps, t, "non-finite circulation or load")
        return AeroLoads(gamma, fp, mp, force, moment, ring, shed_line)

    def advance(self, result: AeroLoads) -> None:
        """Commit an evaluated step: circulation history, shedding, roll-up, convection."""
        ns, cfg = self.ns, self.cfg
        np.copyto(self.gamma_prev, result.gamma)
        n_step = self.steps
        self.steps += 1
        self.last = result
        flat = self.wake_lines.reshape(3, -1)
        if n_step % cfg.shed_every == 0:
            self._shed(result)
            if cfg.free_wake:
                npts = self.n_rows * (ns + 1)
                self._lattice_velocity(result.ring, result.gamma, result.shed_line, 0, flat, npts,
                                       self.u_wake)
                if not np.all(np.isfinite(self.u_wake[:, :npts])):
                    raise NumericalError(n_step, n_step * cfg.dt, "non-finite wake velocity")
        # every step, each material vertex moves with the freestream plus the induced velocity
        # found at the last shedding (zero for a prescribed wake): the roll-up is evaluated
        # once per shedding interval but applied smoothly, so that the wake never jumps
        # (a NumPy axpy on the wake's few hundred vertices: a kernel launch costs more)
        npts = self.n_rows * (ns + 1)
        flat[:, :npts] += cfg.dt * self.u_wake[:, :npts] + self.v_inf_dt[:, None]

    def _shed(self, result: AeroLoads) -> None:
        """The shed line becomes material wake line 0 and a new row, carrying the current TE
        circulation, starts in front of it; the oldest row goes at the capacity."""
        nc, ns = self.nc, self.ns
        keep = min(self.n_rows, self.cap - 1)
        self.wake_lines[:, 1:keep + 1] = self.wake_lines[:, 0:keep]  # numpy copes with the overlap
        self.wake_gamma[1:keep + 1] = self.wake_gamma[0:keep]
        self.wake_lines[:, 0, :] = result.shed_line
        self.wake_gamma[0] = result.gamma[(nc - 1) * ns:]
        self.n_rows = keep + 1

    # ------------------------------------------------------------------ queries
    def panels(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(colloc, colloc_d, normal), each (3, npan), of the last evaluation: collocation
        points m, their velocities m/s and unit normals (aero frame). Copies."""
        npan = self.nc * self.ns
        return (self.pts.to_numpy()[:, :npan], self.pts_d.to_numpy()[:, :npan],
                self.normal.to_numpy())

    def induced_velocity(self, points, result: AeroLoads | None = None) -> np.ndarray:
        """Velocity (3, n) induced by wing, nascent row, wake and images at points (3, n), m,
        for the wing state of ``result`` (default: the last committed one) and the current
        wake. The freestream is not included."""
        result = result or self.last
        pts = np.ascontiguousarray(points, dtype=np.float64).reshape(3, -1)
        out = np.zeros_like(pts)
        if result is None:
            return out
        self._lattice_velocity(result.ring, result.gamma, result.shed_line, 0, pts, pts.shape[1],
                               out)
        return out

    def strip_circulation(self, result: AeroLoads | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(bound, free): per strip (ns,), the summed strengths of the spanwise segments on
        the wing (bound, lines 0..nc-1) and in the nascent row and wake (free), m^2/s.
        Kelvin's theorem for a start from rest: bound + free = 0."""
        result = result or self.last
        nc, ns = self.nc, self.ns
        lattice.build_segments(result.ring, result.gamma, result.shed_line, self.wake_lines,
                               self.wake_gamma, 0, nc + 1 + self.n_rows, self.seg_a, self.seg_b,
                               self.seg_g)
        sp = self.seg_g.to_numpy()[: (nc + 1 + self.n_rows + 1) * ns].reshape(-1, ns)
        return sp[:nc].sum(axis=0), sp[nc:].sum(axis=0)

    def wake_geometry(self) -> tuple[np.ndarray, np.ndarray]:
        """(lines (3, n_rows+1, ns+1) m: the last committed shed line, then the material lines,
        newest first; strengths (n_rows, ns) m^2/s, row k between lines k and k+1)."""
        first = (self.last.shed_line if self.last is not None else self.wake_lines[:, 0])[:, None]
        lines = np.concatenate([first, self.wake_lines[:, : self.n_rows]], axis=1)
        return lines, self.wake_gamma[: self.n_rows].copy()
