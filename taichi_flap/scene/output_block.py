"""A scene's ``output:`` block (both models) -> files.output_options.OutputOptions:
snapshot times, Fig. 6 fields, the video and ParaView files (docs/scenes.md, "output").
"""
from __future__ import annotations

from ..files.output_options import PLANES, FieldSpec, OutputOptions, VideoSpec
from .reader import MAX_SNAPSHOTS, Reader, short

# fields drawn at most: each computes the lattice's velocity on the whole grid (up to
# viz/field.MAX_POINTS points) and draws a figure, seconds to minutes apiece
MAX_FIELD_TIMES = 100


def read_times(r: Reader, d: dict, key: str, t_end: float, dt: float) -> tuple[float, ...]:
    """A list of times (s) within the recording [0, t_end]."""
    v = d.get(key.rsplit(".", 1)[-1])
    if not isinstance(v, list) or not v or len(v) > MAX_SNAPSHOTS:
        r.fail(key, f"expected a list of 1 to {MAX_SNAPSHOTS} times in s, got {short(v)}")
    out = []
    for i, x in enumerate(v):
        t = r.num({f"{key.rsplit('.', 1)[-1]}[{i}]": x}, f"{key}[{i}]")
        if not -0.5 * dt <= t <= t_end + 0.5 * dt:
            r.fail(f"{key}[{i}]", f"expected a time within the recording, 0 to {t_end:.6g} s, "
                                  f"got {t:.6g}")
        out.append(min(max(t, 0.0), t_end))
    return tuple(out)


def read_interval(r: Reader, d: dict, key: str, t_end: float, dt: float) -> float:
    """An interval in s; one below the step dt is the step (a coarser run of the same scene,
    e.g. a convergence study's, keeps working)."""
    every = max(r.num(d, key, lo=0.0, lo_open=True), dt)
    if t_end / every + 1 > MAX_SNAPSHOTS:
        r.fail(key, f"expected at most {MAX_SNAPSHOTS} snapshots over the {t_end:.6g} s "
                    f"recorded, got one every {every:.6g} s")
    return every


def read_range(r: Reader, d: dict, key: str):
    """[lo, hi] in m, lo < hi, or None when absent."""
    name = key.rsplit(".", 1)[-1]
    if name not in d:
        return None
    v = d[name]
    if not isinstance(v, list) or len(v) != 2:
        r.fail(key, f"expected [lo, hi] in m, got {short(v)}")
    lo = r.num({f"{name}[0]": v[0]}, f"{key}[0]", lo=-1e3, hi=1e3)
    hi = r.num({f"{name}[1]": v[1]}, f"{key}[1]", lo=-1e3, hi=1e3)
    if not lo < hi:
        r.fail(key, f"expected lo < hi, got [{lo:.6g}, {hi:.6g}]")
    return (lo, hi)


def output_block(r: Reader, data: dict, t_end: float, dt: float) -> OutputOptions:
    """The optional ``output:`` block (both models): snapshots, field, video, vtk."""
    from ..files.snapshots import times_every

    out = r.section(data, "output", {"snapshots", "field", "video", "vtk"}, required=False)
    if not out:
        return OutputOptions()
    times = []
    if "snapshots" in out:
        sn = r.section(out, "output.snapshots", {"every", "times"})
        if ("every" in sn) == ("times" in sn):
            r.fail("output.snapshots", "expected one of every (s) or times (a list of s)")
        times += (times_every(read_interval(r, sn, "output.snapshots.every", t_end, dt), t_end)
                  if "every" in sn else list(read_times(r, sn, "output.snapshots.times", t_end, dt)))
    field = None
    if "field" in out:
        f = r.section(out, "output.field", {"plane", "x", "y", "z", "slices", "spacing",
                                            "times"})
        plane = r.choice(f, "output.field.plane", PLANES, default="xz")
        a, b = ("xyz".index(c) for c in plane)
        normal = "xyz"[3 - a - b]
        ranges = {c: read_range(r, f, f"output.field.{c}") for c in "xyz"}
        slices = r.num(f, "output.field.slices", default=7, lo=1, hi=1000, integer=True)
        spacing = (r.num(f, "output.field.spacing", lo=0.0, lo_open=True, hi=1e3)
                   if "spacing" in f else None)
        ftimes = read_times(r, f, "output.field.times", t_end, dt) if "times" in f else ()
        # times on the same step are one field (each recomputes the whole grid)
        first = {}
        for t in ftimes:
            first.setdefault(int(round(t / dt)), t)
        ftimes = tuple(first[n] for n in sorted(first))
        if len(ftimes) > MAX_FIELD_TIMES:
            r.fail("output.field.times", f"expected at most {MAX_FIELD_TIMES} distinct times "
                                         f"(each draws the whole field), got {len(ftimes)}")
        if not ftimes and len({int(round(t / dt)) for t in times}) > MAX_FIELD_TIMES:
            r.fail("output.field", f"expected at most {MAX_FIELD_TIMES} fields: without times "
                                   "the field is drawn at every snapshot; give output.field."
                                   "times")
        if not ftimes and not times:
            r.fail("output.field", "expected times (a list of s), or output.snapshots to draw "
                                   "the field at")
        field = FieldSpec(plane=plane, depth=ranges[normal], slices=slices, spacing=spacing,
                          extent=(ranges[plane[0]], ranges[plane[1]]),
                          times=ftimes or tuple(times))
        times += list(field.times)
    video = None
    if "video" in out:
        v = r.section(out, "output.video", {"fps", "every", "size"})
        size = v.get("size", [1280, 720])
        if (not isinstance(size, list) or len(size) != 2
                or any(isinstance(x, bool) or not isinstance(x, int) for x in size)
                or not all(16 <= x <= 7680 and x % 2 == 0 for x in size)):
            r.fail("output.video.size", f"expected [width, height] in pixels, each an even "
                                        f"integer from 16 to 7680, got {short(size)}")
        every = read_interval(r, v, "output.video.every", t_end, dt) if "every" in v else None
        if every is None and not times:
            r.fail("output.video", "expected every (s), or output.snapshots to make the frames of")
        video = VideoSpec(fps=r.num(v, "output.video.fps", default=30, lo=1, hi=240,
                                    integer=True), every=every, size=(size[0], size[1]))
        if every is not None:
            times += times_every(every, t_end)
    vtk = r.boolean(out, "output.vtk", False)
    if vtk and not times:
        r.fail("output.vtk", "expected snapshot times (output.snapshots, or a field's or a "
                             "video's): the ParaView files are the snapshots")
    # times that fall on the same step are one snapshot
    steps = sorted({int(round(t / dt)) for t in times})
    if len(steps) > MAX_SNAPSHOTS:
        r.fail("output", f"expected at most {MAX_SNAPSHOTS} snapshots in all")
    return OutputOptions(snapshot_times=tuple(n * dt for n in steps), field=field,
                         video=video, vtk=vtk)
