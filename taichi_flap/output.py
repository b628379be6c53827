"""Writers for a run's output folder; every file is written atomically (a temporary file in
the same folder, then a rename), so an interrupted run never leaves a torn file."""
from __future__ import annotations

import io
import json
import os
import tempfile
from pathlib import Path

import numpy as np
import yaml


def atomic_write(path, data: str | bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and os.replace."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    mode = "wb" if isinstance(data, bytes) else "w"
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    os.chmod(tmp, 0o666 & ~_umask())          # as an ordinary open() would create it
    try:
        with os.fdopen(fd, mode) as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_npz(path, arrays: dict) -> None:
    """An uncompressed .npz of ``arrays`` (name -> array-like), atomically."""
    buf = io.BytesIO()
    np.savez(buf, **{k: np.asarray(v) for k, v in arrays.items()})
    atomic_write(path, buf.getvalue())


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _json_safe(v):
    """JSON has no NaN or infinity: write them as null."""
    if isinstance(v, float) and not np.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _json_safe(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_json_safe(x) for x in v]
    return v


def write_run(outdir, summary: dict, columns, table: np.ndarray, scene_raw: dict) -> None:
    """timeseries.csv (one row per step), scene.yaml and, last, summary.json in ``outdir``,
    each file atomically."""
    outdir = Path(outdir)
    buf = io.StringIO()
    buf.write(",".join(columns) + "\n")
    np.savetxt(buf, table, delimiter=",", fmt="%.10g")
    atomic_write(outdir / "timeseries.csv", buf.getvalue())
    atomic_write(outdir / "scene.yaml", yaml.safe_dump(scene_raw, sort_keys=False))
    text = json.dumps(_json_safe(summary), indent=2, allow_nan=False) + "\n"
    atomic_write(outdir / "summary.json", text)


def read_run(outdir) -> tuple[dict, tuple, np.ndarray]:
    """(summary, columns, table) of an output folder written by write_run (its scene.yaml is
    left to the caller's safe loader); OSError or ValueError when a file is missing or not
    what write_run writes. A run with no rows gives a (0, len(columns)) table."""
    outdir = Path(outdir)
    summary = json.loads((outdir / "summary.json").read_text(encoding="utf-8"))
    if not isinstance(summary, dict):
        raise ValueError("summary.json is not a mapping")
    with open(outdir / "timeseries.csv", encoding="utf-8") as fh:
        columns = tuple(fh.readline().strip().split(","))
        rows = fh.read()
    table = (np.loadtxt(io.StringIO(rows), delimiter=",", ndmin=2) if rows.strip()
             else np.zeros((0, len(columns))))
    if table.shape[1] != len(columns):
        raise ValueError("timeseries.csv has rows of another width than its header")
    return summary, columns, table
