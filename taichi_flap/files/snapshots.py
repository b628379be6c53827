"""Snapshots of the whole vortex system at chosen times, as ``snapshots/NNNN.npz`` files.

Owns what a snapshot holds, when a run takes one, and the files (written atomically as they
are taken, so an interrupted run keeps the snapshots it took). Knows nothing of Taichi: the
lattice's arrays come from ``engine.lattice.VortexLattice.lattice_state``.

A snapshot of step n is the lattice that step's evaluation solved and loaded (wing rings,
nascent row, wake), taken just before the step is committed, and the velocity with which
that commit moved each wake vertex. Frame: the aero frame (taichi_flap/engine/lattice.py): for a
butterfly the inertial frame I of taichi_flap.butterfly.multibody (x forward, z up, y left, the
solved left wing in y >= 0 with its image in y = 0), for a wing scene the tunnel's (the
freestream along +x). Keys, SI units (nc, ns the wing's panels, n the wake's material
lines, newest first):

==================  =====================  ================================================
key                 shape                  what
==================  =====================  ================================================
t, step, dt         ()                     time from the recording's start (s), the step, dt
name, model         ()                     the scene's name, "wing" or "butterfly"
wing                (3, nc+1, ns+1)        the wing's panel vertices, m (its outline)
ring                (3, nc+1, ns+1)        vortex-ring vertices (a quarter panel aft), m
ring_velocity       (3, nc+1, ns+1)        their velocity, m/s (the wing's motion)
gamma               (nc, ns)               ring circulations, m^2/s (row i from the LE)
shed_line           (3, ns+1)              end of the nascent row (carries gamma[-1]), m
wake_lines          (3, n, ns+1)           material wake lines, m
wake_gamma          (n, ns)                wake rings (row k between lines k-1 and k,
                                           line -1 the shed line), m^2/s
wake_age            (n,)                   s since each line's vorticity was shed
line_c2             (nc+2+n,)              core squared of every vertex line (wing lines,
                                           shed line, wake lines: kernels/lattice.py), m^2
wake_velocity       (3, n, ns+1)           velocity each wake vertex moved with over the
                                           step, freestream included, m/s (NaN: dropped)
v_inf               (3,)                   the freestream, m/s
symmetric           ()                     True: y = 0 is a mirror plane (images)
body_centre         (k, 3)                 ellipsoid centres (butterfly: thorax, abdomen), m
body_rotation       (k, 3, 3)              their axes (columns) in the aero frame
body_axes           (k, 3)                 their semi-axes, m
q                   (7,) or (0,)           the butterfly's coordinates (multibody), m, rad
==================  =====================  ================================================
"""
from __future__ import annotations

import math
import zipfile
from pathlib import Path

import numpy as np

from ..core.output import write_npz

FOLDER = "snapshots"
SCALARS = ("t", "step", "dt", "name", "model", "symmetric")


def schedule(times, dt: float, n_steps: int) -> dict[int, float]:
    """{step: t}: the recorded steps nearest to the requested times (s, from the start of
    the recording), for a run of n_steps recorded steps of dt."""
    out = {}
    for t in sorted(times):
        n = int(round(t / dt))
        if 0 <= n < n_steps:
            out[n] = n * dt
    return out


def times_every(every: float, t_end: float) -> list[float]:
    """0, every, 2 every, ... up to t_end (s)."""
    n = int(math.floor(t_end / every + 1e-9))
    return [k * every for k in range(n + 1)]


class Recorder:
    """Takes the snapshots of one run into ``outdir/snapshots/`` (and ``.vtp`` files when
    ``vtk``, with the ``snapshots.pvd`` collection that ``finish`` writes).

    The time loop commits every step through ``commit``, which takes the snapshot of a
    wanted step around the lattice's ``advance``. taken: the times of the snapshots a
    resumed run took before its checkpoint (``state()``'s)."""

    def __init__(self, outdir, steps: dict[int, float], dt: float, meta: dict, vtk: bool,
                 taken=()):
        self.folder = Path(outdir) / FOLDER
        self.steps, self.dt, self.meta, self.vtk = dict(steps), dt, dict(meta), vtk
        self.taken: list[tuple[float, str]] = [(float(t), f"{k:04d}")
                                               for k, t in enumerate(taken)]
        self.error: OSError | None = None

    def state(self) -> dict:
        """The checkpoint entries that ``Recorder(..., taken=...)`` takes back."""
        return {"recorder.taken": np.array([t for t, _ in self.taken], float)}

    def wants(self, step: int) -> bool:
        return step in self.steps

    def commit(self, step: int, lattice, result, wing: np.ndarray, body) -> None:
        """lattice.advance(result) for the recorded step ``step``; when it is wanted, the
        snapshot of the lattice just before (with the wing's panel vertices ``wing`` and the
        body keys that ``body()`` gives) and of the velocities the advance moved the wake
        with. A file that cannot be written stops the snapshots, not the run: ``error``
        keeps the OSError for the caller to report after the run's own outputs."""
        if step not in self.steps:
            lattice.advance(result)
            return
        snap = lattice.lattice_state(result)
        snap.update(t=self.steps[step], step=step, dt=self.dt, wing=np.array(wing, float),
                    **self.meta, **body())
        n_before = snap["wake_lines"].shape[1]
        lattice.advance(result)
        snap["wake_velocity"] = lattice.moved_velocity(n_before)
        stem = f"{len(self.taken):04d}"
        try:
            write(self.folder / f"{stem}.npz", snap)
            if self.vtk:
                from . import vtk_files

                vtk_files.write_snapshot(self.folder / f"{stem}.vtp", snap)
            self.taken.append((float(snap["t"]), stem))
        except OSError as exc:
            self.error, self.steps = exc, {}

    def finish(self) -> None:
        """The ParaView collection of the snapshots taken (with ``vtk``): written once, at
        the end of the run (a run stopped by a numerical failure included)."""
        if self.vtk and self.taken and self.error is None:
            from . import vtk_files

            try:
                vtk_files.write_collection(self.folder.parent / "snapshots.pvd",
                                           [(t, f"{FOLDER}/{s}.vtp") for t, s in self.taken])
            except OSError as exc:
                self.error = exc


def no_body() -> dict:
    """The body keys of a snapshot without a body (a wing scene)."""
    return {"body_centre": np.zeros((0, 3)), "body_rotation": np.zeros((0, 3, 3)),
            "body_axes": np.zeros((0, 3)), "q": np.zeros(0)}


def write(path, snap: dict) -> None:
    """One snapshot as an uncompressed .npz, atomically."""
    write_npz(path, snap)


KEYS = ("t", "step", "dt", "name", "model", "wing", "ring", "ring_velocity", "gamma",
        "shed_line", "wake_lines", "wake_gamma", "wake_age", "line_c2", "wake_velocity",
        "v_inf", "symmetric", "body_centre", "body_rotation", "body_axes", "q")


def read(path) -> dict:
    """A snapshot file as a dict of arrays (scalars as Python numbers and strings);
    ValueError naming the file when it is not a whole snapshot (truncated, foreign, or
    missing a key)."""
    try:
        with np.load(path, allow_pickle=False) as z:
            snap = {k: z[k] for k in z.files}
        missing = [k for k in KEYS if k not in snap]
        if missing:
            raise ValueError(f"no {', '.join(missing[:3])}")
        for k in SCALARS:
            snap[k] = snap[k].item()
    except (OSError, EOFError, ValueError, zipfile.BadZipFile) as exc:
        raise ValueError(f"{path}: not a snapshot ({str(exc)[:80]})") from None
    return snap


def listing(run_dir) -> list[tuple[float, Path]]:
    """(t, path) of every snapshot of a run's output folder, in time order (empty when it
    has none); ValueError naming a file that cannot be read."""
    folder = Path(run_dir) / FOLDER
    out = []
    for p in sorted(folder.glob("[0-9][0-9][0-9][0-9].npz")):
        try:
            with np.load(p, allow_pickle=False) as z:
                t = float(z["t"])
        except (OSError, EOFError, ValueError, KeyError, zipfile.BadZipFile) as exc:
            raise ValueError(f"{p}: not a snapshot ({str(exc)[:80]})") from None
        out.append((t, p))
    return sorted(out, key=lambda x: x[0])


def nearest(run_dir, t: float | None) -> tuple[float, Path]:
    """The snapshot of a run at time t (s; None: the last one), within half a step; ValueError
    (with a one-line reason) when the run has no snapshots or none at that time."""
    snaps = listing(run_dir)
    if not snaps:
        raise ValueError(f"{run_dir} has no snapshots (a run writes them with an "
                         "output.snapshots key in its scene)")
    if t is None:
        return snaps[-1]
    if not math.isfinite(t):
        raise ValueError(f"expected a finite time in s, got {t}")
    ts = np.array([s[0] for s in snaps])
    k = int(np.argmin(np.abs(ts - t)))
    with np.load(snaps[k][1], allow_pickle=False) as z:
        half = 0.5 * float(z["dt"])
    if abs(ts[k] - t) > half + 1e-12:
        shown = ", ".join(f"{v:.6g}" for v in ts[:8]) + (" ..." if len(ts) > 8 else "")
        raise ValueError(f"no snapshot at t = {t:.6g} s in {run_dir} (it has {len(ts)} from "
                         f"{ts[0]:.6g} to {ts[-1]:.6g} s: {shown})")
    return snaps[k]
