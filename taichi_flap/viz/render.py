"""3D pictures and video of a run's snapshots: offscreen Taichi GGUI (``ti.ui.Window(...,
show_window=False)``, on the software Vulkan driver where there is no GPU), or Matplotlib
(render_mpl.py) where no Vulkan device exists. Both draw taichi_flap.viz.view's picture: wings
shaded, the wake's panels coloured by circulation with a colour bar, the body as
ellipsoids, a camera that follows the thorax. Frames go to an MP4 (imageio with its ffmpeg)
and, on request, to PNG files; every file is written atomically.

Owns the GGUI drawing and the video files; the geometry is view.py's. Taichi fields here
are float32 vertex buffers for GGUI, sized once per video.
"""
from __future__ import annotations

import atexit
import contextlib
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

from ..core.output import _umask, atomic_write
from ..files import snapshots
from . import view



class Unavailable(RuntimeError):
    """No Vulkan device for GGUI (the one-line reason is the message)."""


def colourbar(vmax: float, height: int) -> np.ndarray:
    """An RGBA uint8 image (h, w, 4) of the wake's colour bar, -vmax..vmax m^2/s, about a
    third of ``height`` pixels tall."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    h_in = max(1.5, height / 3.0 / 100.0)
    fig = plt.figure(figsize=(1.15, h_in), dpi=100)
    ax = fig.add_axes([0.08, 0.06, 0.22, 0.82])
    sm = matplotlib.cm.ScalarMappable(matplotlib.colors.Normalize(-vmax, vmax), "coolwarm")
    cb = fig.colorbar(sm, cax=ax)
    cb.ax.tick_params(labelsize=7)
    fig.text(0.02, 0.92, "wake Γ, m²/s", fontsize=7)
    fig.patch.set_alpha(0.0)
    fig.canvas.draw()
    img = np.asarray(fig.canvas.buffer_rgba()).copy()
    plt.close(fig)
    return img


_GLYPHS: dict = {}
LABEL_CHARS = "0123456789.-+e ts="


def label(text: str, height: int = 18) -> np.ndarray:
    """An RGBA uint8 image of ``text`` (characters of LABEL_CHARS), pasted together from
    glyphs that Matplotlib renders once per process: a frame's time costs microseconds."""
    if not _GLYPHS:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        for ch in LABEL_CHARS:
            fig = plt.figure(figsize=(0.3, height / 100.0), dpi=100)
            fig.patch.set_alpha(0.0)
            fig.text(0.5, 0.25, ch, fontsize=0.62 * height, ha="center",
                     family="DejaVu Sans Mono")
            fig.canvas.draw()
            img = np.asarray(fig.canvas.buffer_rgba()).copy()
            plt.close(fig)
            _GLYPHS[ch] = img
    glyphs = [_GLYPHS[c] for c in text if c in _GLYPHS]
    widths = [g.shape[1] for g in glyphs]
    # a monospaced font: trim each cell to the font's advance (60 % of the height)
    advance = max(1, int(round(0.6 * height)))
    out = np.zeros((glyphs[0].shape[0], advance * len(glyphs), 4), np.uint8) if glyphs else \
        np.zeros((height, 1, 4), np.uint8)
    for k, (g, w) in enumerate(zip(glyphs, widths)):
        x0 = (w - advance) // 2
        out[:, k * advance:(k + 1) * advance] = g[:, x0:x0 + advance]
    return out


def paste(frame: np.ndarray, overlay: np.ndarray, x: int, y: int) -> None:
    """Alpha-blend an RGBA uint8 overlay into an RGB(A) uint8 frame at column x, row y."""
    if x < 0 or y < 0:                     # crop what lies left of or above the frame
        overlay = overlay[max(0, -y):, max(0, -x):]
        x, y = max(x, 0), max(y, 0)
    h = min(overlay.shape[0], frame.shape[0] - y)
    w = min(overlay.shape[1], frame.shape[1] - x)
    if h <= 0 or w <= 0:
        return
    o = overlay[:h, :w].astype(np.float32)
    a = o[..., 3:4] / 255.0
    region = frame[y:y + h, x:x + w, :3].astype(np.float32)
    frame[y:y + h, x:x + w, :3] = (a * o[..., :3] + (1.0 - a) * region).round().astype(np.uint8)


class GGUI:
    """An offscreen GGUI window and its vertex buffers, for frames of up to n_wing wing quads
    and n_wake wake quads."""

    def __init__(self, size, n_wing: int, n_wake: int):
        import taichi as ti

        from ..core import runtime

        runtime.ensure()
        self.size = tuple(int(x) for x in size)
        self.window, self.canvas, self.scene = _window(self.size)
        self.camera = ti.ui.Camera()
        n_wing, n_wake = max(n_wing, 1), max(n_wake, 1)
        self.unit, tri = view.ellipsoid_mesh()
        self.n_body_v = self.unit.shape[0]
        self.body_tri = tri
        f = lambda n, d=3, t=ti.f32: ti.Vector.field(d, t, n) if d else ti.field(t, n)
        # vertices, normals (given: GGUI's own would cost a kernel launch a mesh a frame)
        self.wing_v, self.wing_n, self.wing_i = f(4 * n_wing), f(4 * n_wing), f(6 * n_wing, 0,
                                                                                 ti.i32)
        self.wake_v, self.wake_n, self.wake_c = f(4 * n_wake), f(4 * n_wake), f(4 * n_wake)
        self.wake_i = f(6 * n_wake, 0, ti.i32)
        self.body_v, self.body_n = f(2 * self.n_body_v), f(2 * self.n_body_v)
        self.body_i = f(6 * len(tri), 0, ti.i32)
        w, h = self.size
        self._rgba = np.empty((w, h, 4), np.float32)  # scratch of the frame's conversion
        self._bytes = np.empty((w, h, 4), np.uint8)
        quad = np.array([0, 1, 2, 0, 2, 3], np.int32)
        self.wing_i.from_numpy((np.arange(n_wing, dtype=np.int32)[:, None] * 4 + quad).ravel())
        self.wake_i.from_numpy((np.arange(n_wake, dtype=np.int32)[:, None] * 4 + quad).ravel())
        two = np.concatenate([tri, tri + self.n_body_v]).astype(np.int32).ravel()
        self.body_i.from_numpy(two)
        self.caps = (n_wing, n_wake)

    def draw(self, f: view.Frame, cam: view.Camera, vmax: float, bar=None) -> np.ndarray:
        """The frame as opaque RGBA uint8 (height, width, 4); positions are drawn in units of a
        third of the camera distance (GGUI's near plane is fixed for a scene of metres)."""
        import taichi as ti

        # GGUI's own kernels, compiled at the first frame under our float64 default, warn
        # of the float32 buffers they fill: nothing to act on
        ti.set_logging_level(ti.ERROR)
        try:
            return self._draw(f, cam, vmax, bar)
        finally:
            ti.set_logging_level(os.environ.get("TI_LOG_LEVEL", "warn"))

    def _draw(self, f, cam, vmax, bar):
        scale = 3.0 / cam.distance
        o = cam.look_at(f)
        eye = (cam.eye(f) - o) * scale
        c = self.camera
        c.position(*eye)
        c.lookat(0.0, 0.0, 0.0)
        c.up(0.0, 0.0, 1.0)
        c.fov(view.FOV_DEG)
        c.z_near(0.01)
        c.z_far(100.0)
        sc = self.scene
        sc.set_camera(c)
        sc.ambient_light((0.45, 0.45, 0.45))
        sc.point_light(pos=tuple(eye + np.array([0.0, 0.0, 2.0])), color=(0.75, 0.75, 0.75))
        nw, nk = min(len(f.wing), self.caps[0]), min(len(f.wake), self.caps[1])
        if nw:
            self.wing_v.from_numpy(_padded((f.wing[:nw] - o).reshape(-1, 3) * scale,
                                           self.wing_v.shape[0]))
            self.wing_n.from_numpy(_padded(view.quad_normals(f.wing[:nw]), self.wing_n.shape[0]))
            sc.mesh(self.wing_v, self.wing_i, self.wing_n, color=view.WING_COLOUR, two_sided=True,
                    index_count=6 * nw)
        if nk:
            self.wake_v.from_numpy(_padded((f.wake[:nk] - o).reshape(-1, 3) * scale,
                                           self.wake_v.shape[0]))
            self.wake_n.from_numpy(_padded(view.quad_normals(f.wake[:nk]), self.wake_n.shape[0]))
            c = np.repeat(view.wake_colours(f.wake_gamma[:nk], vmax), 4, axis=0)
            self.wake_c.from_numpy(_padded(c, self.wake_c.shape[0]))
            sc.mesh(self.wake_v, self.wake_i, self.wake_n, per_vertex_color=self.wake_c,
                    two_sided=True, index_count=6 * nk)
        if f.bodies:
            bodies = f.bodies[:2]
            v = np.concatenate([view.place_ellipsoid(self.unit, b) for b in bodies])
            n = np.concatenate([view.ellipsoid_normals(self.unit, b) for b in bodies])
            self.body_v.from_numpy(_padded((v - o) * scale, self.body_v.shape[0]))
            self.body_n.from_numpy(_padded(n, self.body_n.shape[0]))
            sc.mesh(self.body_v, self.body_i, self.body_n, color=view.BODY_COLOUR,
                    index_count=3 * len(self.body_tri) * len(bodies))
        self.canvas.set_background_color(view.BACKGROUND)
        self.canvas.scene(sc)
        # (width, height, 4) floats in [0, 1] (the framebuffer is normalised), y up: scaled
        # in place, then flipped and transposed as one 32-bit word a pixel (four times
        # faster than byte by byte)
        img = self.window.get_image_buffer_as_numpy()
        np.multiply(img, 255.0, out=self._rgba)
        np.add(self._rgba, 0.5, out=self._rgba)
        np.copyto(self._bytes, self._rgba, casting="unsafe")
        words = self._bytes.view(np.uint32)[:, ::-1, 0]
        h, w = self.size[1], self.size[0]
        out = np.empty((h, w), np.uint32)
        np.bitwise_or(words.T, _OPAQUE, out=out)                # alpha 255, either byte order
        out = out.view(np.uint8).reshape(h, w, 4)
        if bar is not None:
            paste(out, bar, out.shape[1] - bar.shape[1] - 8, 8)
        paste(out, label(f"t = {f.t:.4f} s"), 10, 8)
        return out


_WINDOWS: dict = {}
_OPAQUE = np.array([0, 0, 0, 255], np.uint8).view(np.uint32)[0]   # an RGBA word's alpha


@contextlib.contextmanager
def _native_stderr_silenced():
    """File descriptor 2 to /dev/null for the block (a native library's own lines)."""
    sys.stderr.flush()
    saved = os.dup(2)
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(null)


def _window(size):
    """The offscreen window of a size. One at a time: a process that held two GGUI windows
    at once crashes at exit (Taichi 1.7), so a window of another size replaces the last."""
    if size not in _WINDOWS:
        import taichi as ti

        _close_windows()
        try:
            with _native_stderr_silenced():       # Taichi's C++ "RHI Error" line
                win = ti.ui.Window("taichi_flap", size, show_window=False)
        except Exception as exc:  # noqa: BLE001 - Taichi raises RuntimeError, or worse
            raise Unavailable(f"no Vulkan device for the GGUI renderer ({str(exc)[:80]})"
                              ) from None
        if not _REGISTERED:
            atexit.register(_close_windows)
            _REGISTERED.append(True)
        _WINDOWS[size] = (win, win.get_canvas(), win.get_scene())
    return _WINDOWS[size]


_REGISTERED: list = []


def ggui_unavailable() -> str | None:
    """Why this process cannot open an offscreen GGUI window (no Vulkan device), or None
    when it can."""
    try:
        _window((64, 48))
    except Unavailable as exc:
        return str(exc)
    return None


def _close_windows():
    """Close the window from a scratch folder: GGUI's Dear ImGui writes its imgui.ini into
    the working directory when a window closes, and a run must leave nothing but its
    outputs."""
    if not _WINDOWS:
        return
    cwd = os.getcwd()
    with tempfile.TemporaryDirectory() as scratch:
        os.chdir(scratch)
        try:
            for win, _, _ in _WINDOWS.values():
                win.destroy()
        finally:
            _WINDOWS.clear()
            os.chdir(cwd)


def _padded(a: np.ndarray, n: int) -> np.ndarray:
    """a (k, 3) as float32 (n, 3), zero rows after it."""
    out = np.zeros((n, a.shape[1]), np.float32)
    out[:a.shape[0]] = a
    return out


def png_bytes(image: np.ndarray) -> bytes:
    """An RGB(A) uint8 image as RGB PNG bytes."""
    import imageio.v3 as iio

    return iio.imwrite("<bytes>", np.ascontiguousarray(image[..., :3]), extension=".png")


def video(paths, out_path, fps: int = 30, size=(1280, 720), png_dir=None,
          backend: str = "ggui", progress=None) -> int:
    """Render the snapshots ``paths`` (in order) to an MP4 at out_path (None: no video) and,
    with png_dir, to png_dir/NNNN.png; returns the frame count. backend "ggui" raises
    Unavailable where there is no Vulkan device; "matplotlib" works everywhere, slower.
    A frame too small for the colour bar shows the part that fits."""
    import imageio.v2 as imageio

    w, h = (int(x) for x in size)
    if w % 2 or h % 2:
        raise ValueError(f"the video's width and height must be even, got {w} x {h}")
    frames = [view.frame(snapshots.read(p)) for p in paths]
    if not frames:
        raise ValueError("no snapshots to render")
    cam, vmax = view.camera(frames), view.gamma_limit(frames)
    if backend == "ggui":
        r = GGUI((w, h), max(len(f.wing) for f in frames), max(len(f.wake) for f in frames))
        bar = colourbar(vmax, h)
        draw = lambda f: r.draw(f, cam, vmax, bar)
    else:
        from . import render_mpl

        draw = lambda f: render_mpl.draw(f, cam, vmax, (w, h))
    writer = tmp = None
    try:
        if out_path is not None:
            out_path = Path(out_path)
            out_path.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(prefix=f".{out_path.name}.", suffix=".mp4",
                                       dir=out_path.parent)
            os.close(fd)
            os.chmod(tmp, 0o666 & ~_umask())   # as an ordinary open() would create it
            writer = imageio.get_writer(tmp, format="FFMPEG", fps=fps, codec="libx264",
                                        quality=7, macro_block_size=1, pixelformat="yuv420p",
                                        ffmpeg_params=["-preset", "veryfast"])
        for k, f in enumerate(frames):
            rgb = draw(f)
            if writer is not None:
                writer.append_data(rgb)
            if png_dir is not None:
                atomic_write(Path(png_dir) / f"{k:04d}.png", png_bytes(rgb))
            if progress is not None:
                progress(k + 1, len(frames))
        if writer is not None:
            writer.close()
            writer = None
            os.replace(tmp, out_path)
    finally:
        if writer is not None:
            writer.close()
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)
    return len(frames)
