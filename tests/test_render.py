"""3D render and video: offscreen GGUI on the software Vulkan driver (installed by .ci/run),
the Matplotlib fallback, the MP4 read back, and the line a machine without Vulkan gets. The
GGUI tests skip, saying why, where no Vulkan device can be opened."""
import os
import subprocess
import sys

import numpy as np
import pytest

from taichi_flap import api
from taichi_flap.files import snapshots
from taichi_flap.viz import render, view

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

COARSE = {"time": {"steps_per_period": 100, "warmup_periods": 1, "periods": 1},
          "output": {"snapshots": {"times": [0.0, 0.0096, 0.0192, 0.0288]},
                     "video": {"fps": 10, "size": [320, 240]}}}


@pytest.fixture(scope="module")
def ggui():
    """Skips a test that needs GGUI where this machine opens no Vulkan device."""
    why = render.ggui_unavailable()
    if why is not None:
        pytest.skip(f"{why}: install mesa-vulkan-drivers and libvulkan1 (.ci/run does)")


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("render_run")
    assert api.run("scenes/tethered.yaml", COARSE, outdir=out).error is None
    return out


def test_a_run_with_a_video_block_writes_its_mp4(run_dir):
    import imageio.v3 as iio

    frames = iio.imread(run_dir / "wake.mp4", index=None)
    assert frames.shape == (4, 240, 320, 3)
    assert not list(run_dir.glob(".wake.mp4.*"))       # no temporary file left


def test_render_png_frames_and_video_read_back(ggui, run_dir, tmp_path):
    import imageio.v3 as iio

    paths = [p for _, p in snapshots.listing(run_dir)]
    n = render.video(paths[:3], tmp_path / "v.mp4", fps=5, size=(160, 96),
                     png_dir=tmp_path / "frames")
    assert n == 3
    assert iio.imread(tmp_path / "v.mp4", index=None).shape == (3, 96, 160, 3)
    png = iio.imread(tmp_path / "frames" / "0002.png")
    assert png.shape == (96, 160, 3)
    assert (png != 255).any(axis=2).mean() > 0.02     # something is drawn


def _plate_snapshot():
    """A known scene: one flat square plate 0.1 m a side, centred at the origin, facing the
    camera's direction, without body or wake."""
    d = view.VIEW_DIRECTION
    u = np.cross(d, [0.0, 0.0, 1.0])
    u /= np.linalg.norm(u)
    w = np.cross(u, d)
    s = np.linspace(-0.05, 0.05, 3)
    grid = s[None, :, None] * u[:, None, None] + s[None, None, :] * w[:, None, None]
    return {"t": 0.0, "wing": grid, "ring": grid, "gamma": np.zeros((2, 2)),
            "shed_line": grid[:, -1], "wake_lines": np.zeros((3, 0, 3)),
            "wake_gamma": np.zeros((0, 2)), "symmetric": False,
            "body_centre": np.zeros((0, 3)), "body_rotation": np.zeros((0, 3, 3)),
            "body_axes": np.zeros((0, 3))}


@pytest.mark.parametrize("backend", ["ggui", "matplotlib"])
def test_the_wing_is_drawn_where_it_is(backend, request):
    """The camera looks at the plate's centre from four times its half-diagonal: the plate
    fills the middle of the picture, in the wing's colour, and the edges stay background."""
    if backend == "ggui":
        request.getfixturevalue("ggui")
    f = view.frame(_plate_snapshot())
    cam = view.camera([f])
    size = (200, 150)
    if backend == "ggui":
        rgb = render.GGUI(size, len(f.wing), 1).draw(f, cam, 1.0)
    else:
        from taichi_flap.viz import render_mpl

        rgb = render_mpl.draw(f, cam, 1.0, size)
    assert rgb.shape[:2] == (150, 200)
    rgb = rgb[..., :3]
    centre = rgb[70:80, 95:105].reshape(-1, 3).astype(int)
    # orange: red well above blue, not the white background
    assert np.all(centre[:, 0] - centre[:, 2] > 40), centre[:3]
    for corner in (rgb[-8:, :8], rgb[-8:, -8:], rgb[70:80, :8]):   # (labels sit on top)
        assert np.all(corner >= 250)


def test_without_vulkan_render_says_so_and_exits_2(run_dir):
    env = dict(os.environ, VK_ICD_FILENAMES="/nonexistent/icd.json")
    p = subprocess.run([sys.executable, "-m", "taichi_flap", "render", str(run_dir), "-o",
                        str(run_dir / "x.mp4"), "--quiet"], capture_output=True, text=True,
                       env=env, timeout=300)
    assert p.returncode == 2
    lines = [x for x in p.stderr.splitlines() if x.strip()]
    assert len(lines) == 1 and "Vulkan" in lines[0] and "--matplotlib" in lines[0], p.stderr
    assert not (run_dir / "x.mp4").exists()


def test_without_vulkan_a_runs_video_is_drawn_with_matplotlib(tmp_path):
    """A run whose scene asks for a video, on a machine without a Vulkan device (the ICD
    file hidden), still writes wake.mp4, drawn by the Matplotlib renderer, and says so in one
    line."""
    import imageio.v3 as iio

    import yaml

    from taichi_flap import scene

    raw = scene.merge(scene.read_yaml("scenes/tethered.yaml"), scene.merge(COARSE, {
        "output": {"snapshots": {"times": [0.0, 0.0096]}, "video": {"size": [160, 120]}}}))
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(raw))
    env = dict(os.environ, VK_ICD_FILENAMES="/nonexistent/icd.json")
    p = subprocess.run([sys.executable, "-m", "taichi_flap", "run", str(tmp_path / "s.yaml"),
                        "-o", str(tmp_path / "run"), "--quiet"],
                       capture_output=True, text=True, env=env, timeout=600)
    assert p.returncode == 0, p.stderr
    notes = [x for x in p.stderr.splitlines() if "Vulkan" in x]
    assert len(notes) == 1 and "Matplotlib" in notes[0], p.stderr
    assert iio.imread(tmp_path / "run" / "wake.mp4", index=None).shape == (2, 120, 160, 3)


def test_a_frame_smaller_than_the_colour_bar_shows_what_fits(ggui, run_dir, tmp_path):
    import imageio.v3 as iio

    paths = [p for _, p in snapshots.listing(run_dir)]
    assert render.video(paths[:1], tmp_path / "tiny.mp4", size=(32, 16)) == 1
    assert iio.imread(tmp_path / "tiny.mp4", index=None).shape == (1, 16, 32, 3)


def test_colour_bar_and_paste():
    bar = render.colourbar(0.05, 300)
    assert bar.ndim == 3 and bar.shape[2] == 4 and bar[..., 3].max() == 255
    frame = np.full((300, 400, 3), 255, np.uint8)
    render.paste(frame, bar, 400 - bar.shape[1], 0)
    assert (frame != 255).any()
    assert np.all(frame[:, :400 - bar.shape[1]] == 255)
    small = np.full((20, 30, 3), 255, np.uint8)
    render.paste(small, bar, -bar.shape[1] + 10, -5)     # only its bottom-right corner lands
    assert np.all(small[:, 10:] == 255)


def test_video_frames_are_the_snapshots_nearest_to_every_interval(tmp_path):
    from taichi_flap.viz import pictures

    (tmp_path / "snapshots").mkdir()
    times = [0.0, 0.01, 0.02, 0.035, 0.04]
    for k, t in enumerate(times):
        np.savez(tmp_path / "snapshots" / f"{k:04d}.npz", t=t)
    got = [int(p.stem) for p in pictures.video_frames(tmp_path, 0.02)]
    assert got == [0, 2, 4]                  # 0, 0.02, 0.04: each its own nearest
    got = [int(p.stem) for p in pictures.video_frames(tmp_path, 0.016)]
    assert got == [0, 2, 3]                  # 0, 0.016 -> 0.02, 0.032 -> 0.035
    assert len(pictures.video_frames(tmp_path, None)) == 5
