"""taichi_flap: flapping flight by an unsteady vortex-ring panel method with a free wake.

``taichi_flap.run(scene_or_path, overrides=None, outdir=None)`` runs a scene and returns a
``taichi_flap.Result`` (see taichi_flap/api.py); both are loaded on first use, so that
``import taichi_flap`` does not start Taichi.

The packages, bottom to top (docs/architecture.md; tests/test_architecture.py keeps every
import running down them): kernels (Taichi), core, files, engine, butterfly, scene, viz, the
api, studies, cli. No module inside imports this one.
"""
import os as _os

from .core.version import __version__  # noqa: E402,F401

# Taichi quiet by default (no banner on import, warnings only; a user's own setting wins), set
# here so that it holds whichever module imports Taichi first (runtime.py states the same)
_os.environ.setdefault("ENABLE_TAICHI_HEADER_PRINT", "False")
_os.environ.setdefault("TI_LOG_LEVEL", "warn")

_LAZY = {"run": "api", "Result": "api"}


def __getattr__(name):
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + list(_LAZY))
