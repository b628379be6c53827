"""The scene loader's common ground: typed, checked access to a scene mapping (Reader), the
limits every scene obeys, and the small readers more than one block uses (a name, a Fourier
series in degrees).

Every error is a SceneError naming the file, the dotted key and what was expected. Owns no
block of its own; imports nothing of the solvers but the trajectory type a series becomes.
"""
from __future__ import annotations

import math
import re
from typing import Any

import numpy as np

from ..core.errors import SceneError
from . import scene_file


class Reader:
    """Typed access to a nested mapping that reports errors with file and dotted key."""

    def __init__(self, file: str):
        self.file = file

    def fail(self, key: str, expected: str):
        raise SceneError(self.file, key, expected)

    def section(self, d: dict, key: str, allowed: set[str], required: bool = True) -> dict:
        v = d.get(key.rsplit(".", 1)[-1]) if d is not None else None
        if v is None:
            if required:
                self.fail(key, "missing section (expected a mapping)")
            return {}
        if not isinstance(v, dict):
            self.fail(key, f"expected a mapping, got {type(v).__name__}")
        self.only(v, key, allowed)
        return v

    def only(self, d: dict, key: str, allowed: set[str]):
        for k in d:
            if k not in allowed:
                where = f"{key}.{scene_file.key_text(k)}" if key else scene_file.key_text(k)
                self.fail(where, f"unknown key (expected one of: {', '.join(sorted(allowed))})")

    def num(self, d: dict, key: str, default=None, lo=None, lo_open=False, hi=None,
            integer=False) -> Any:
        name = key.rsplit(".", 1)[-1]
        if name not in d or d[name] is None:
            if default is None:
                self.fail(key, f"missing (expected {'an integer' if integer else 'a number'})")
            return default
        v = d[name]
        if isinstance(v, np.generic):
            v = v.item()        # a NumPy scalar from the API: its Python value, ints as ints
        kind = "an integer" if integer else "a number"
        if isinstance(v, str):
            # scene_file reads unquoted 1e-3 as a float (YAML 1.2), so text here was quoted
            self.fail(key, f"expected {kind}, got a string {short(v)} (write numbers without "
                           "quotes)")
        if (isinstance(v, bool) or not isinstance(v, (int, float))
                or (integer and not isinstance(v, int))):
            self.fail(key, f"expected {kind}, got {short(v)}")
        try:
            finite = math.isfinite(v) and abs(v) < 1e100
        except OverflowError:
            finite = False
        if not finite:
            self.fail(key, f"expected {kind} of sensible size, got {short(v)}")
        if lo is not None and (v <= lo if lo_open else v < lo):
            self.fail(key, f"expected a value {'>' if lo_open else '>='} {lo}, got {short(v)}")
        if hi is not None and v > hi:
            self.fail(key, f"expected a value <= {hi}, got {short(v)}")
        return int(v) if integer else float(v)

    def boolean(self, d: dict, key: str, default: bool) -> bool:
        name = key.rsplit(".", 1)[-1]
        v = d.get(name, default)
        if not isinstance(v, bool):
            hint = (" (scene files are YAML 1.2: yes, no, on and off are text)"
                    if isinstance(v, str) and v.lower() in ("yes", "no", "on", "off", "y", "n")
                    else "")
            self.fail(key, f"expected true or false, got {short(v)}{hint}")
        return v

    def choice(self, d: dict, key: str, options, default=None) -> str:
        name = key.rsplit(".", 1)[-1]
        v = d.get(name, default)
        if v is None:
            self.fail(key, f"missing (expected one of: {', '.join(options)})")
        if v not in options:
            self.fail(key, f"expected one of: {', '.join(options)}, got {short(v)}")
        return v

    def text(self, d: dict, key: str) -> str:
        v = d.get(key)
        if v is None:
            self.fail(key, "missing (expected a non-empty string)")
        if not isinstance(v, str) or not v.strip():
            self.fail(key, f"expected a non-empty string, got {short(v)}")
        return v


def short(v) -> str:
    """repr(v) in at most 40 characters, cheap whatever the size or depth of v."""
    return scene_file.short_repr(v, 40)


# Sizes beyond these would not fit this machine's memory or time; they are scene errors.
MAX_STEPS = 10_000_000


MAX_PANELS = 4_000                 # matrix and its segment scratch: ~3 panels^2 doubles


MAX_WAKE_VERTICES = 2_000_000      # wake rows x (spanwise panels + 1)


MAX_SNAPSHOTS = 10_000             # snapshots/NNNN.npz


_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9._-]*")


def scene_name(data: dict, r: Reader) -> str:
    name = r.text(data, "name")
    if not _NAME.fullmatch(name):
        r.fail("name", "expected letters, digits, '.', '_' or '-' (it names the output folder), "
                       f"got {short(name)}")
    return name


# harmonics of a series at most: each is evaluated at every step, and the loader checks a
# series over its period at a number of points that grows with them (docs/scenes.md)
HARMONICS_MAX = 64


def harmonics(r: Reader, d: dict, key: str, unit: str, scale: float):
    """(mean, cos, sin) of a {mean, cos, sin} mapping given in ``unit``, times ``scale``."""
    r.only(d, key, {"mean", "cos", "sin"})
    mean = r.num(d, f"{key}.mean", default=0.0) * scale
    parts = []
    for part in ("cos", "sin"):
        v = d.get(part, [])
        if not isinstance(v, list):
            r.fail(f"{key}.{part}", f"expected a list of amplitudes in {unit} (harmonics 1, 2, "
                                    "...)")
        if len(v) > HARMONICS_MAX:
            r.fail(f"{key}.{part}", f"{len(v)} harmonics: at most {HARMONICS_MAX} (each adds "
                                    "to the work of every step)")
        parts.append(tuple(scale * r.num({f"{part}[{i}]": x}, f"{key}.{part}[{i}]")
                           for i, x in enumerate(v)))
    return mean, parts[0], parts[1]


def fourier(r: Reader, d, key: str, period: float):
    from ..engine.trajectory import Fourier

    if not isinstance(d, dict):
        r.fail(key, "expected a mapping with mean, cos and sin (degrees)")
    return Fourier(*harmonics(r, d, key, "degrees", math.pi / 180.0), period)


def read_yaml(path) -> dict:
    """The mapping in a scene file, read by scene_file.read (size, encoding, depth and
    duplicate-key limits; no anchors); SceneError for anything else."""
    data = scene_file.read(path)
    if data is None:
        raise SceneError(str(path), "", "the file is empty (expected a mapping at the top level)")
    if not isinstance(data, dict):
        raise SceneError(str(path), "", "expected a mapping at the top level, got "
                                        f"{type(data).__name__}")
    return data
