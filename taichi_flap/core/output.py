"""Writers for a run's output folder; every file is written atomically (a temporary file in
the same folder, ``.NAME.XXXX.tmp``, then a rename), so an interrupted run never leaves a
torn file; ``read_run`` reads a run folder back (run_folder.py owns the folder itself)."""
from __future__ import annotations

import io
import json
import os
import tempfile
from pathlib import Path

import numpy as np

TMP_SUFFIX = ".tmp"           # of atomic_write's temporary files: run_folder removes strays


def atomic_write(path, data: str | bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and os.replace."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    mode = "wb" if isinstance(data, bytes) else "w"
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=TMP_SUFFIX, dir=path.parent)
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


def write_csv(path, rows: list[dict], fields: list[str] | None = None) -> None:
    """rows (dicts) as a CSV with a header at ``path``, atomically: ``fields`` its columns
    (default: the first row's keys; keys of a row not among them are left out)."""
    import csv

    buf = io.StringIO()
    wr = csv.DictWriter(buf, fieldnames=fields or list(rows[0]), extrasaction="ignore",
                        lineterminator="\n")
    wr.writeheader()
    wr.writerows(rows)
    atomic_write(path, buf.getvalue())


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


def json_text(obj) -> str:
    """obj as indented JSON text (non-finite numbers as null, anything else JSON cannot hold
    as its str), newline-terminated."""
    return json.dumps(_json_safe(obj), indent=2, allow_nan=False, default=str) + "\n"


def read_run(outdir) -> tuple[dict, tuple, np.ndarray]:
    """(summary, columns, table) of a run's output folder (its scene files are left to the
    caller's safe loader); OSError or ValueError when a file is missing or not what a run
    writes. A run with no rows gives a (0, len(columns)) table. An unfinished run's table
    (summary "complete": false) holds the rows its summary counts: a torn last line, or
    rows flushed after the summary, are dropped."""
    outdir = Path(outdir)
    summary = json.loads((outdir / "summary.json").read_text(encoding="utf-8"))
    if not isinstance(summary, dict):
        raise ValueError("summary.json is not a mapping")
    with open(outdir / "timeseries.csv", encoding="utf-8") as fh:
        columns = tuple(fh.readline().strip().split(","))
        rows = fh.read()
    if rows and not rows.endswith("\n"):
        rows = rows[:rows.rfind("\n") + 1]            # a line torn by a kill
    table = (np.loadtxt(io.StringIO(rows), delimiter=",", ndmin=2) if rows.strip()
             else np.zeros((0, len(columns))))
    if table.shape[1] != len(columns):
        raise ValueError("timeseries.csv has rows of another width than its header")
    steps = summary.get("steps")
    if isinstance(steps, int) and 0 <= steps < table.shape[0]:
        table = table[:steps]
    return summary, columns, table
