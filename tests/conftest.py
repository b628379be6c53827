"""Shared helpers: the repository's scene folder and a one-call scene runner."""
from pathlib import Path

import pytest

from taichi_flap import scene
from taichi_flap.core import runtime
from taichi_flap.engine import simulate

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "scenes"

runtime.ensure()


def run_scene(path, overrides=None) -> simulate.WingRun:
    """Load a scene file (with optional key overrides) and run it."""
    return simulate.run_wing(scene.load(Path(path), overrides))


@pytest.fixture(scope="session")
def scenes_dir() -> Path:
    return SCENES
