"""Scene files: YAML -> validated, frozen dataclasses of the solvers (engine.config.WingScene,
butterfly.config.ButterflyScene), every error a SceneError that names the file, the key
(dotted path) and what was expected. Degrees exist only here: angles are converted to radians
on the way in. Knows nothing of Taichi.

The package: scene_file.py reads a file safely into plain data; reader.py checks values and
holds the limits; one module per model (wing_scene.py, butterfly_scene.py) and per block
(vortex, camber, torsion, output and the trim's search: *_block.py). The dataclasses a scene
becomes live with the solvers that run them, so that the solvers never import the loader.
"""
from __future__ import annotations

from ..core.errors import SceneError
from .butterfly_scene import parse_butterfly
from .reader import Reader, read_yaml
from .wing_scene import parse_wing

__all__ = ["load", "merge", "parse", "read_yaml"]


def load(path, overrides: dict | None = None):
    """Read and validate a scene file. ``overrides`` is merged into the mapping first
    (nested dicts merge), so tests and studies can shorten a shipped scene."""
    data = read_yaml(path)
    if overrides:
        data = merge(data, overrides)
    return parse(data, str(path))


def merge(base: dict, overrides: dict) -> dict:
    """``base`` with ``overrides`` merged in: nested mappings merge key by key, anything else
    replaces. Neither argument is modified. SceneError when ``overrides`` is not a mapping
    (the API and the command line take the same ones: a list of pairs is not one)."""
    if not isinstance(overrides, dict):
        raise SceneError("<overrides>", "", "expected a mapping of scene keys such as "
                         "{'time': {'dt': 0.01}}, got " + type(overrides).__name__)
    out = dict(base)
    for k, v in overrides.items():
        out[k] = (merge(base[k], v) if isinstance(v, dict) and isinstance(base.get(k), dict)
                  else v)
    return out


def parse(data: dict, file: str = "<scene>"):
    """Validate a scene mapping into an engine.config.WingScene or a
    butterfly.config.ButterflyScene; docs/scenes.md has every key and default."""
    r = Reader(file)
    model = r.choice(data, "model", ("wing", "butterfly"))
    try:
        if model == "butterfly":
            return parse_butterfly(data, r, _rigid_scene)
        return parse_wing(data, r)
    except (OverflowError, ZeroDivisionError) as exc:
        # a last resort for values each within its own limits whose combination overflows
        # (e.g. wake.periods with a motion frequency of 1e-307): a scene error, not a crash
        raise SceneError(file, "", "the values are too extreme to compute with "
                                   f"({str(exc)[:80]})") from None


def _rigid_scene(path):
    """(raw, scene) of the scene file of a rigid run a torsion scene takes its feedforward
    from (scene/torsion_block.py checks that it is a rigid butterfly run of the same flight)."""
    raw = read_yaml(path)
    return raw, parse(raw, str(path))
