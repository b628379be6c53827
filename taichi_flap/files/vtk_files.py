"""ParaView files of a run's snapshots: one VTK XML PolyData file (.vtp) a snapshot and a
.pvd collection of them with their times, so that ParaView opens one file and plays the run.

Written here in a few lines of XML (the format: VTK's "VTK File Formats", XML PolyData and
Collection), ASCII with 17 significant digits so that the numbers read back exactly: the
alternatives are the vtk package (some 140 MB of wheel for what is a text file) or meshio
(which writes unstructured grids, not PolyData). The tests read the files back with vtk's
own reader. Knows nothing of Taichi; atomic writes.

A .vtp holds the solved half of the lattice (a symmetric run's other half is its mirror in
y = 0: ParaView's Reflect filter about Y draws it), the vortex rings as quads:

- points: the wing's ring lines (nc+1 lines of ns+1 vertices, from the leading edge), the
  shed line, the wake's material lines (newest first), m, in the snapshot's aero frame;
- cells: ring rows between consecutive lines, ns quads a row: nc wing rows, the nascent
  row, n wake rows;
- cell data ``gamma`` (the ring's circulation, m^2/s) and ``part`` (0 wing, 1 nascent row,
  2 wake);
- point data ``velocity`` (m/s): the wing vertices' motion and the velocity each wake
  vertex moved with over the step (freestream included); NaN on the shed line, which
  moves with the wing; ``core`` (m): the core radius of the vertex's line.
"""
from __future__ import annotations

import io

import numpy as np

from ..core.output import atomic_write


def _array(buf, values, name=None, components=1, kind="Float64", fmt="%.17g"):
    name_attr = f' Name="{name}"' if name else ""
    buf.write(f'<DataArray type="{kind}"{name_attr} NumberOfComponents="{components}" '
              'format="ascii">\n')
    v = np.asarray(values).reshape(-1, components)
    # one formatting operation for the whole array (np.savetxt formats row by row: 8x slower)
    row = " ".join([fmt] * components) + "\n"
    buf.write((row * v.shape[0]) % tuple(v.ravel().tolist()))
    buf.write("</DataArray>\n")


def polydata(snap: dict) -> tuple[np.ndarray, np.ndarray, dict, dict]:
    """(points (k, 3), quads (m, 4) point indices, point data, cell data) of a snapshot."""
    ring = snap["ring"]
    nc, m = ring.shape[1] - 1, ring.shape[2]
    ns = m - 1
    n = snap["wake_lines"].shape[1]
    lines = np.concatenate([ring, snap["shed_line"][:, None, :], snap["wake_lines"]], axis=1)
    n_lines = lines.shape[1]
    points = lines.reshape(3, -1).T
    idx = np.arange(n_lines * m).reshape(n_lines, m)
    quads = np.stack([idx[:-1, :-1], idx[:-1, 1:], idx[1:, 1:], idx[1:, :-1]], axis=-1)
    gamma = np.asarray(snap["gamma"]).reshape(nc, ns)
    g = np.concatenate([gamma, gamma[-1:], snap["wake_gamma"]], axis=0)
    part = np.repeat([0] * nc + [1] + [2] * n, ns)
    vel = np.concatenate([snap["ring_velocity"], np.full((3, 1, m), np.nan),
                          snap["wake_velocity"]], axis=1)
    core = np.repeat(np.sqrt(np.asarray(snap["line_c2"], float)), m)
    return (points, quads.reshape(-1, 4), {"velocity": vel.reshape(3, -1).T, "core": core},
            {"gamma": g.reshape(-1), "part": part})


def write_snapshot(path, snap: dict) -> None:
    """One snapshot as a .vtp file (module docstring), atomically."""
    points, quads, pdata, cdata = polydata(snap)
    b = io.StringIO()
    b.write('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="1.0" '
            'byte_order="LittleEndian" header_type="UInt64">\n<PolyData>\n')
    b.write(f'<Piece NumberOfPoints="{len(points)}" NumberOfVerts="0" NumberOfLines="0" '
            f'NumberOfStrips="0" NumberOfPolys="{len(quads)}">\n')
    b.write('<PointData Vectors="velocity" Scalars="core">\n')
    _array(b, pdata["velocity"], "velocity", 3)
    _array(b, pdata["core"], "core")
    b.write('</PointData>\n<CellData Scalars="gamma">\n')
    _array(b, cdata["gamma"], "gamma")
    _array(b, cdata["part"], "part", kind="Int32", fmt="%d")
    b.write("</CellData>\n<Points>\n")
    _array(b, points, None, 3)
    b.write("</Points>\n<Polys>\n")
    _array(b, quads.reshape(-1), "connectivity", kind="Int64", fmt="%d")
    _array(b, 4 * np.arange(1, len(quads) + 1), "offsets", kind="Int64", fmt="%d")
    b.write("</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n")
    atomic_write(path, b.getvalue())


def write_collection(path, entries) -> None:
    """A .pvd collection of (time s, file relative to the .pvd) entries, atomically."""
    b = io.StringIO()
    b.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" '
            'byte_order="LittleEndian">\n<Collection>\n')
    for t, file in entries:
        b.write(f'<DataSet timestep="{t:.17g}" group="" part="0" file="{file}"/>\n')
    b.write("</Collection>\n</VTKFile>\n")
    atomic_write(path, b.getvalue())
