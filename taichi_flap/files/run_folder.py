"""A run's output folder: who owns it, and the files that grow while the run computes.

Owns:
- the claim on a folder (``claim``): made and checked writable before anything is computed;
  a folder that holds anything is refused unless it holds a previous run of taichi_flap
  and ``overwrite`` is given, in which case that run's files are removed first: only files
  of the names a run writes, whatever the manifest says (anything else is left where it
  is and never listed); a folder whose manifest.json is not one of ours is refused;
- ``manifest.json``: the files this run wrote (relative paths, of the names in RUN_FILES),
  written at the claim and at every flush;
- the streamed results (``Stream``): ``timeseries.csv`` appended as rows are computed (one
  write per flush, then fsync; a write that fails, on a full disk, is undone, so the rows
  on disk are whole), ``summary.json`` rewritten at each flush with ``"complete": false``
  (and ``"interrupted"``) until the end, its ``steps`` the rows on disk, ``scene.yaml`` (the user's
  file as written, comments included) and ``scene.resolved.yaml`` (the mapping that ran,
  overrides merged in: what readers of a run folder parse);
- the checkpoint (``checkpoint.npz``): a flat dict of arrays written atomically, removed
  when the run ends (complete or failed); ``resume`` reads it back.

Knows nothing of the models or of Taichi: rows, summaries and states arrive as arrays and
dicts. Every file is written atomically except the time series, which only grows: a kill
(not a full disk) can leave a torn last line there, which ``output.read_run`` drops, and
``summary.json``'s ``steps`` says how many rows are whole.
"""
from __future__ import annotations

import fnmatch
import hashlib
import io
import json
import os
import re
import tempfile
import zipfile
from pathlib import Path

import numpy as np
import yaml

from ..core.output import TMP_SUFFIX, atomic_write, json_text, write_npz

MANIFEST = "manifest.json"
CHECKPOINT = "checkpoint.npz"
TIMESERIES = "timeseries.csv"
SUMMARY = "summary.json"
SCENE_AS_WRITTEN = "scene.yaml"
SCENE_RESOLVED = "scene.resolved.yaml"
CHECKPOINT_FORMAT = 1
ROW_FORMAT = "%.10g"


class OutputError(OSError):
    """The output folder cannot be created, claimed or written."""


def scene_file(run_dir) -> Path:
    """The scene a run folder ran: its scene.resolved.yaml (scene.yaml in folders written
    before there was one)."""
    resolved = Path(run_dir) / SCENE_RESOLVED
    return resolved if resolved.is_file() else Path(run_dir) / SCENE_AS_WRITTEN


# the names a run (and its field and render commands) writes, relative to its folder: only
# these are ever listed in a manifest or removed by an --overwrite
RUN_FILES = (MANIFEST, CHECKPOINT, TIMESERIES, SUMMARY, SCENE_AS_WRITTEN, SCENE_RESOLVED,
             "tethered.png", "free_flight.png", "snapshots.pvd", "wake.mp4",
             "snapshots/[0-9][0-9][0-9][0-9].npz", "snapshots/[0-9][0-9][0-9][0-9].vtp",
             "fields/field_*.png", "fields/field_*.npz", "fields/field_*.csv",
             "frames/[0-9][0-9][0-9][0-9].png")
_TEMPORARY = re.compile(r"\..+\.[A-Za-z0-9_]{8}" + re.escape(TMP_SUFFIX))   # mkstemp's


def _ours(rel: str) -> bool:
    return any(fnmatch.fnmatchcase(rel, pattern) for pattern in RUN_FILES)


def _files(folder: Path) -> list[str]:
    """Every file under folder (relative, '/'-separated, sorted), our temporary files aside."""
    return sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*")
                  if p.is_file() and not _TEMPORARY.fullmatch(p.name))


def _remove_temporaries(folder: Path) -> None:
    """The temporary files a killed run left (``output.atomic_write``'s, beside the names a
    run writes) in a folder that is a run's."""
    for sub in (folder, folder / "snapshots", folder / "fields", folder / "frames"):
        for p in sub.glob(f".*{TMP_SUFFIX}") if sub.is_dir() else ():
            if p.is_file() and _TEMPORARY.fullmatch(p.name):
                p.unlink()


def read_manifest(folder) -> dict | None:
    """The manifest of a run folder, or None when it has none (or not one of ours)."""
    try:
        m = json.loads((Path(folder) / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, ValueError, UnicodeDecodeError):
        return None
    if not (isinstance(m, dict) and m.get("program") == "taichi_flap"
            and isinstance(m.get("files"), list)):
        return None
    return m


def adopt(run_dir, paths) -> None:
    """List files written into a run's folder after the run (the ``field`` and ``render``
    commands') in its manifest, so that an --overwrite removes them with the run; paths
    outside the folder, and folders without a manifest, are left alone."""
    run_dir = Path(run_dir).resolve()
    m = read_manifest(run_dir)
    if m is None:
        return
    new = []
    for p in paths:
        try:
            new.append(Path(p).resolve().relative_to(run_dir).as_posix())
        except ValueError:
            continue
    files = sorted(set(m["files"]) | {f for f in new if _ours(f)})
    if files != m["files"]:
        atomic_write(run_dir / MANIFEST, json_text(dict(m, files=files)))


def _fail(folder, what: str, exc: OSError):
    raise OutputError(f"cannot {what} {folder}: {exc.strerror or exc}") from None


class Folder:
    """A claimed output folder: ``path``, the files of others in it (``foreign``, never
    listed or removed) and the checkpoint it was claimed to resume (None)."""

    def __init__(self, path: Path, foreign: set, checkpoint: dict | None):
        self.path, self.foreign, self.checkpoint = path, foreign, checkpoint
        self._written = None        # the manifest's text as last written

    def write_manifest(self, complete: bool, name: str) -> list[str]:
        """The manifest: the run's files (the names a run writes, RUN_FILES) now in the
        folder, the files of others aside; returns that list. Not written again when its
        text is what this object last wrote."""
        files = [f for f in _files(self.path)
                 if _ours(f) and f not in self.foreign and f != MANIFEST]
        from ..core.version import __version__

        text = json_text({"program": "taichi_flap", "version": __version__, "name": name,
                          "complete": complete, "files": files})
        if text != self._written:
            atomic_write(self.path / MANIFEST, text)
            self._written = text
        return files


def claim(outdir, name: str, overwrite: bool = False, resume: bool = False) -> Folder:
    """Make ``outdir`` the folder of the run of scene ``name`` (module docstring), its
    manifest written at once; OutputError, before anything is computed, when it cannot be
    made, is not writable, is occupied (without ``overwrite``), or has nothing to resume
    (with ``resume``).

    Occupied: it holds any file. With ``overwrite`` a folder that holds a run (its
    manifest, or, from before there were manifests, its summary.json and timeseries.csv)
    loses that run's files, those of the names a run writes (RUN_FILES), whatever its
    manifest lists; the others stay. A folder of other files is never taken, nor one whose
    manifest.json is not a taichi_flap manifest."""
    out = Path(outdir)
    if resume and not out.is_dir():
        raise OutputError(f"{out}: no such run folder to resume")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        _fail(out, "create the output folder", exc)
    if not out.is_dir():
        raise OutputError(f"cannot create the output folder {out}: not a folder")
    try:
        # a writable folder, found now rather than after the run
        fd, probe = tempfile.mkstemp(prefix=".probe.", suffix=TMP_SUFFIX, dir=out)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        _fail(out, "write to the output folder", exc)
    present = _files(out)
    manifest = read_manifest(out)
    if manifest is None and MANIFEST in present:
        # a manifest that is not ours (torn, edited, another program's) says nothing about
        # whose the folder is: refused, not guessed at
        raise OutputError(f"{out}: its {MANIFEST} is not a taichi_flap manifest (corrupt or "
                          "another program's): remove it, or choose a new or empty folder")
    listed = set(manifest["files"]) if manifest is not None else set()
    if resume:
        if manifest is None or CHECKPOINT not in present:
            raise OutputError(f"{out}: nothing to resume (no {CHECKPOINT}: the run there "
                              "finished, failed, or never wrote one)")
        _remove_temporaries(out)
        return Folder(out, {f for f in present if f not in listed and not _ours(f)},
                      read_checkpoint(out / CHECKPOINT))
    if present:
        old_run = manifest is not None or {SUMMARY, TIMESERIES} <= set(present)
        if not old_run:
            shown = ", ".join(present[:3]) + (" ..." if len(present) > 3 else "")
            raise OutputError(f"{out} is not empty ({shown}) and holds no run of taichi_flap "
                              f"(no {MANIFEST}): choose a new or empty folder")
        if not overwrite:
            how = " or --resume to continue it" if CHECKPOINT in present else ""
            state = ("a complete run" if manifest is not None and manifest.get("complete")
                     else "an unfinished run" if manifest is not None else "a run")
            raise OutputError(f"{out} holds {state}: add --overwrite to replace it{how}, or "
                              "keep it and write elsewhere with -o DIR")
        # only the names a run writes, whatever the manifest lists: an edited manifest
        # cannot get a user's file removed
        gone = sorted(f for f in present if _ours(f) and f != MANIFEST)
        try:
            for rel in gone + ([MANIFEST] if MANIFEST in present else []):   # manifest last
                (out / rel).unlink()
            for d in sorted({(out / rel).parent for rel in gone}, reverse=True):
                if d != out and d.is_dir() and not any(d.iterdir()):
                    d.rmdir()
        except OSError as exc:
            _fail(out, "remove the previous run's files from", exc)
    _remove_temporaries(out)
    folder = Folder(out, set(_files(out)), None)
    try:
        folder.write_manifest(False, name)     # from here on the folder is known as this run's
    except OSError as exc:
        _fail(out, "write to the output folder", exc)
    return folder


class Stream:
    """The results of one run as they are computed (module docstring). ``columns``: the
    time series' header; ``scene_text``: the user's scene file as written (None: the scene
    came from a mapping, and scene.yaml is the resolved one); ``resolved``: the scene
    mapping that ran; ``extra``: keys added to every summary (e.g. the backend)."""

    def __init__(self, folder: Folder, name: str, columns, scene_text: str | None,
                 resolved: dict, extra: dict):
        self.folder, self.name, self.columns, self.extra = folder, name, tuple(columns), extra
        self.rows = 0                  # rows in timeseries.csv
        self.summary = None            # summary.json as last written
        self.scene_text, self.resolved = scene_text, resolved

    @property
    def path(self) -> Path:
        return self.folder.path

    def start(self, table: np.ndarray | None = None) -> None:
        """The scene files, the time series' header and a first summary; for a resumed run
        (``table``: its rows up to the checkpoint) the time series rewritten with those rows
        alone (rows the stopped run flushed after its checkpoint are dropped)."""
        if table is None:              # a resumed run keeps the scene files it wrote
            resolved_text = yaml.safe_dump(self.resolved, sort_keys=False)
            atomic_write(self.path / SCENE_AS_WRITTEN, self.scene_text if self.scene_text
                         is not None else resolved_text)
            atomic_write(self.path / SCENE_RESOLVED,
                         "# the scene as it ran: scene.yaml with any overrides merged in\n"
                         + resolved_text)
        rows = table if table is not None else np.zeros((0, len(self.columns)))
        atomic_write(self.path / TIMESERIES, ",".join(self.columns) + "\n" + _rows(rows))
        self.rows = rows.shape[0]
        self.flush(rows, self.rows, {"name": self.name, "steps": self.rows})

    def flush(self, table: np.ndarray, rows: int, summary: dict, complete: bool = False,
              interrupted: bool = False) -> None:
        """Append rows self.rows..rows of ``table`` to the time series, then rewrite
        summary.json (``complete``, ``interrupted``) and the manifest.

        All or nothing: a write that fails (a full disk) takes the time series back to its
        length before, so that the rows on disk are whole and summary.json's ``steps``
        (the last one written) still counts them; the OSError is then raised."""
        path = self.path / TIMESERIES
        size = path.stat().st_size if rows > self.rows else None
        try:
            if rows > self.rows:
                data = _rows(table[self.rows:rows]).encode("utf-8")
                fd = os.open(path, os.O_WRONLY | os.O_APPEND)
                try:
                    view = memoryview(data)
                    while view:                       # os.write may write a part
                        view = view[os.write(fd, view):]
                    os.fsync(fd)
                finally:
                    os.close(fd)
            s = dict(summary, **self.extra, steps=rows, complete=complete,
                     interrupted=interrupted)
            atomic_write(self.path / SUMMARY, json_text(s))
        except OSError:
            if size is not None:
                _truncate(path, size)
            raise
        self.rows = rows
        self.summary = s
        self.folder.write_manifest(complete, self.name)

    def mark_interrupted(self) -> None:
        """summary.json of a run stopped at once, between two flushes (a second signal, a
        KeyboardInterrupt in start-up): the last summary written, ``interrupted`` and not
        complete, its ``steps`` the rows on disk."""
        s = dict(self.summary or {"name": self.name}, **self.extra, steps=self.rows,
                 complete=False, interrupted=True)
        atomic_write(self.path / SUMMARY, json_text(s))
        self.folder.write_manifest(False, self.name)

    def checkpoint(self, state: dict) -> None:
        """state (a flat dict of arrays and numbers) as checkpoint.npz, atomically."""
        write_npz(self.path / CHECKPOINT, dict(state, format=CHECKPOINT_FORMAT))

    def drop_checkpoint(self) -> None:
        try:
            (self.path / CHECKPOINT).unlink()
        except FileNotFoundError:
            pass


def _truncate(path: Path, size: int) -> None:
    """The file back to ``size`` bytes (a torn append undone); best effort on a disk that
    refuses even that."""
    try:
        os.truncate(path, size)
    except OSError:
        pass


def interrupted_before_start(folder: Folder, name: str) -> None:
    """summary.json of a run stopped before its results were started (in Taichi's start-up):
    no steps, interrupted."""
    atomic_write(folder.path / SUMMARY, json_text({"name": name, "steps": 0,
                                                    "complete": False, "interrupted": True}))
    folder.write_manifest(False, name)


def _rows(table) -> str:
    buf = io.StringIO()
    if len(table):
        np.savetxt(buf, table, delimiter=",", fmt=ROW_FORMAT)
    return buf.getvalue()


def read_checkpoint(path) -> dict:
    """A checkpoint.npz as a dict of arrays; OutputError when it is torn or foreign."""
    try:
        with np.load(path, allow_pickle=False) as z:
            state = {k: z[k] for k in z.files}
    except (OSError, EOFError, ValueError, zipfile.BadZipFile) as exc:
        raise OutputError(f"{path}: not a checkpoint ({str(exc)[:80]})") from None
    if int(state.get("format", -1)) != CHECKPOINT_FORMAT:
        raise OutputError(f"{path}: a checkpoint of another format (expected "
                          f"{CHECKPOINT_FORMAT})")
    return state


def scene_digest(raw: dict) -> str:
    """sha256 of a scene mapping (keys sorted), to tell whether a folder holds this scene."""
    text = json.dumps(raw, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()
