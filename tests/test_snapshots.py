"""Snapshots hold the solver's own state: the lattice each step's evaluation solved, bit for
bit, and the velocities its commit moved the wake with; ParaView files that read back to
the same numbers with vtk's own reader."""
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from taichi_flap import api
from taichi_flap.engine.lattice import VortexLattice
from taichi_flap.files import snapshots, vtk_files
from taichi_flap.viz import field

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

SCENE = "scenes/tethered.yaml"
# a coarse tethered butterfly: 100 steps a period, one warm-up period, one recorded; a
# snapshot every 10 steps, ParaView files, a Fig. 6 field at mid-downstroke; the roll-up in
# double precision, so that its velocity is the field kernel's to rounding (below)
COARSE = {"time": {"steps_per_period": 100, "warmup_periods": 1, "periods": 1},
          "wake": {"rollup_precision": "double"},
          "output": {"snapshots": {"every": 0.0096}, "vtk": True,
                     "field": {"plane": "xz", "y": [-0.12, 0.0], "slices": 3,
                               "spacing": 0.008, "times": [0.048]}}}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """The coarse run, with a spy on VortexLattice.advance that keeps, for every commit, the
    arrays the solver held just before it (the evaluated lattice) and just after it (the
    moved wake, and the roll-up velocity)."""
    out = tmp_path_factory.mktemp("tethered")
    seen = []
    original = VortexLattice.advance

    def spy(self, result):
        before = {"ring": result.ring.copy(), "gamma": result.gamma.copy(),
                  "shed_line": result.shed_line.copy(),
                  "wake_lines": self.wake_lines[:, :self.n_rows].copy(),
                  "wake_gamma": self.wake_gamma[:self.n_rows].copy(),
                  "line_c2": result.line_c2[:self.nc + 2 + self.n_rows].copy(),
                  "rolled": self.steps % self.rollup_every == 0,
                  "shed": self.steps % self.cfg.shed_every == 0}
        original(self, result)
        m = self.ns + 1
        before["after"] = self.wake_lines[:, :self.n_rows].copy()
        before["u_wake"] = self.u_wake[:, :self.n_rows * m].reshape(3, self.n_rows, m).copy()
        seen.append(before)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(VortexLattice, "advance", spy)
        res = api.run(SCENE, COARSE, outdir=out)
    assert res.error is None
    return out, res, seen


def test_a_snapshot_is_taken_at_each_requested_time(run):
    out, res, _ = run
    got = [t for t, _ in snapshots.listing(out)]
    dt = 0.096 / 100
    # every 0.0096 s from 0 to the period's end: steps 0, 10, ..., 100 (the field's 0.048
    # is one of them)
    assert np.allclose(got, dt * np.arange(0, 101, 10), rtol=0, atol=1e-15)
    snap = snapshots.read(snapshots.listing(out)[3][1])
    assert snap["step"] == 30 and snap["model"] == "butterfly" and snap["name"] == "tethered"


def test_a_snapshot_holds_the_solvers_lattice_bit_for_bit(run):
    out, _, seen = run
    n_warm = 100
    for t, path in snapshots.listing(out)[:-1]:
        snap = snapshots.read(path)
        solver = seen[n_warm + snap["step"]]        # commits count the warm-up too
        for key in ("ring", "shed_line", "wake_lines", "wake_gamma", "line_c2"):
            assert np.array_equal(snap[key], solver[key]), key
        assert np.array_equal(snap["gamma"].reshape(-1), solver["gamma"])
        assert snap["wake_lines"].shape[1] > 0


def test_the_wake_moves_with_the_snapshots_velocity(run):
    """Each material vertex's displacement over the committed step, over dt, is the
    snapshot's wake_velocity (to rounding); after a shedding, line k is line k + 1."""
    out, _, seen = run
    dt = 0.096 / 100
    checked = 0
    for _, path in snapshots.listing(out)[:-1]:
        snap = snapshots.read(path)
        solver = seen[100 + snap["step"]]
        before, after = snap["wake_lines"], solver["after"]
        n = before.shape[1]
        moved = after[:, 1:n + 1] if solver["shed"] else after[:, :n]
        keep = moved.shape[1]
        vel = snap["wake_velocity"][:, :keep]
        disp = (moved - before[:, :keep]) / dt
        assert np.allclose(disp, vel, rtol=1e-9, atol=1e-9 * np.max(np.abs(vel)))
        checked += keep
    assert checked > 100


def test_the_field_kernel_gives_the_solvers_roll_up_velocity(run):
    """At a roll-up step the solver's induced velocity at each wake vertex (its own core
    included) is the field kernel's on the snapshot's lattice: the field and the roll-up
    see the same vortex system with the same cores (the run's roll-up in double precision,
    as the field's)."""
    out, _, seen = run
    done = 0
    for _, path in snapshots.listing(out)[:-1]:
        snap = snapshots.read(path)
        solver = seen[100 + snap["step"]]
        if not solver["rolled"]:
            continue
        lines = snap["wake_lines"]
        n, m = lines.shape[1], lines.shape[2]
        c2 = np.repeat(snap["line_c2"][-n:], m)
        u = field.velocity(lines.reshape(3, -1), field.segments(snap), True, c2)
        u_solver = solver["u_wake"][:, 1:] if solver["shed"] else solver["u_wake"]
        u_solver = u_solver[:, :n].reshape(3, -1)
        assert np.max(np.abs(u - u_solver)) <= 1e-12 * np.max(np.abs(u_solver))
        done += 1
    assert done >= 5


def test_vtp_and_pvd_read_back_with_vtk(run):
    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import vtk_to_numpy

    out, _, _ = run
    pvd = ET.parse(out / "snapshots.pvd").getroot()
    sets = pvd.find("Collection").findall("DataSet")
    listing = snapshots.listing(out)
    assert [float(d.get("timestep")) for d in sets] == [t for t, _ in listing]
    for d, (_, path) in zip(sets[::5], listing[::5]):
        snap = snapshots.read(path)
        reader = vtk.vtkXMLPolyDataReader()
        reader.SetFileName(str(out / d.get("file")))
        reader.Update()
        poly = reader.GetOutput()
        pts = vtk_to_numpy(poly.GetPoints().GetData())
        ring, ns = snap["ring"], snap["ring"].shape[2] - 1
        expect = np.concatenate([ring, snap["shed_line"][:, None], snap["wake_lines"]], axis=1)
        assert np.array_equal(pts, expect.reshape(3, -1).T)
        gamma = vtk_to_numpy(poly.GetCellData().GetArray("gamma"))
        g = np.concatenate([snap["gamma"], snap["gamma"][-1:], snap["wake_gamma"]])
        assert np.array_equal(gamma, g.reshape(-1))
        assert poly.GetNumberOfPolys() == g.size
        vel = vtk_to_numpy(poly.GetPointData().GetArray("velocity"))
        n_ring = ring[0].size
        assert np.array_equal(vel[-snap["wake_lines"][0].size:],
                              snap["wake_velocity"].reshape(3, -1).T, equal_nan=True)
        assert np.array_equal(vel[:n_ring], snap["ring_velocity"].reshape(3, -1).T)
        # each quad is a ring: its four corners are the lattice's, in order
        cells = vtk_to_numpy(poly.GetPolys().GetConnectivityArray()).reshape(-1, 4)
        assert np.array_equal(cells[0], [0, 1, ns + 2, ns + 1])


def test_snapshot_schedule():
    assert snapshots.schedule([0.0, 0.0101, 0.5], 0.01, 10) == {0: 0.0, 1: 0.01}
    assert snapshots.times_every(0.25, 1.0) == [0.0, 0.25, 0.5, 0.75, 1.0]


def test_vtk_polydata_of_a_lattice_without_wake():
    snap = {"ring": np.zeros((3, 3, 4)), "gamma": np.arange(6.0).reshape(2, 3),
            "shed_line": np.ones((3, 4)), "wake_lines": np.zeros((3, 0, 4)),
            "wake_gamma": np.zeros((0, 3)), "ring_velocity": np.zeros((3, 3, 4)),
            "wake_velocity": np.zeros((3, 0, 4)), "line_c2": np.ones(4)}
    points, quads, pdata, cdata = vtk_files.polydata(snap)
    assert points.shape == (16, 3) and quads.shape == (9, 4)
    assert list(cdata["gamma"]) == [0, 1, 2, 3, 4, 5, 3, 4, 5]
    assert list(cdata["part"]) == [0] * 6 + [1] * 3
    assert np.isnan(pdata["velocity"][12:]).all()
