"""The flow field (Fig. 6): the field kernel against an independent Biot-Savart sum, the
closed form on a vortex ring's axis, a closed lattice's dipole decay, the picture's arrows,
and bad requests."""
import math

import numpy as np
import pytest

from taichi_flap import api, cli
from taichi_flap.files import snapshots
from taichi_flap.files.output_options import FieldSpec
from taichi_flap.viz import field, pictures

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

COARSE = {"time": {"steps_per_period": 100, "warmup_periods": 1, "periods": 1},
          "output": {"snapshots": {"times": [0.0, 0.048]}}}


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("field_run")
    assert api.run("scenes/tethered.yaml", COARSE, outdir=out).error is None
    return out


@pytest.fixture(scope="module")
def snap(run_dir):
    return snapshots.read(snapshots.nearest(run_dir, 0.048)[1])


def _rm_segments(p, a, b, g, c2):
    """Rosenhead-Moore velocity (3, N) at p (3, N) of segments a, b (3, M), strengths g (M,),
    cores squared c2 (M,): v = g/(4 pi) (r1 x r2)(r0.r1/|r1|_d - r0.r2/|r2|_d) /
    (|r1 x r2|^2 + d2 |r0|^2), in chunks of points."""
    out = np.zeros_like(p)
    for s in range(0, p.shape[1], 64):
        q = p[:, s:s + 64, None]
        r1, r2, r0 = q - a[:, None, :], q - b[:, None, :], (b - a)[:, None, :]
        c = np.cross(r1, r2, axis=0)
        n1 = np.sqrt((r1 * r1).sum(0) + c2)
        n2 = np.sqrt((r2 * r2).sum(0) + c2)
        k = ((r0 * r1).sum(0) / n1 - (r0 * r2).sum(0) / n2) / (
            (c * c).sum(0) + c2 * (r0 * r0).sum(0) + 1e-300)
        out[:, s:s + 64] = (c * (g * k / (4 * math.pi))).sum(axis=2)
    return out


def _ring_segments(snap):
    """The snapshot's lattice as closed vortex rings, four segments each, with the solver's
    cores (kernels/lattice.py: a spanwise edge its line's core; a chordwise leg its leading
    line's on the wing, the mean of its two lines' behind it), and their images in y = 0
    (mirrored ends, opposite strength) when symmetric."""
    ring = snap["ring"]
    nc = ring.shape[1] - 1
    lines = np.concatenate([ring, snap["shed_line"][:, None], snap["wake_lines"]], axis=1)
    gam = np.concatenate([snap["gamma"], snap["gamma"][-1:], snap["wake_gamma"]])
    c2 = snap["line_c2"]
    A, B, G, C = [], [], [], []
    for r in range(gam.shape[0]):
        leg = c2[r] if r < nc else 0.5 * (c2[r] + c2[r + 1])
        for j in range(gam.shape[1]):
            v = [lines[:, r, j], lines[:, r, j + 1], lines[:, r + 1, j + 1], lines[:, r + 1, j]]
            for k, core in zip(range(4), (c2[r], leg, c2[r + 1], leg)):
                A.append(v[k]), B.append(v[(k + 1) % 4]), G.append(gam[r, j]), C.append(core)
    A, B, G, C = np.array(A).T, np.array(B).T, np.array(G), np.array(C)
    if snap["symmetric"]:
        M = np.array([[1.0], [-1.0], [1.0]])
        A, B, G, C = (np.concatenate([A, M * A], 1), np.concatenate([B, M * B], 1),
                      np.concatenate([G, -G]), np.concatenate([C, C]))
    return A, B, G, C


def test_field_kernel_against_an_independent_sum_on_a_real_snapshot(snap):
    rng = np.random.default_rng(7)
    pts = field.lattice_points(snap)
    lo, hi = pts.min(axis=1), pts.max(axis=1)
    p = lo[:, None] + (hi - lo)[:, None] * rng.random((3, 300))
    v = field.velocity(p, field.segments(snap), True)
    ref = _rm_segments(p, *_ring_segments(snap))
    scale = np.linalg.norm(ref, axis=0) + 1e-6 * np.max(np.linalg.norm(ref, axis=0))
    assert np.max(np.linalg.norm(v - ref, axis=0) / scale) < 1e-10


def _circle(R, n, gamma, core):
    s = 2 * math.pi * np.arange(n + 1) / n
    P = np.stack([R * np.cos(s), R * np.sin(s), np.zeros(n + 1)])
    return P[:, :-1].copy(), P[:, 1:].copy(), np.full(n, gamma), np.full(n, core ** 2)


def test_on_the_axis_of_a_vortex_ring_the_closed_form_at_second_order():
    """v_z = Gamma R^2 / (2 (R^2 + z^2)^(3/2)) on the axis of a circular ring, far from its
    core; the ring as an inscribed n-gon converges to it at second order in 1/n."""
    R, gamma = 0.02, 0.05
    z = np.array([0.5, 1.0, 2.0]) * R
    p = np.stack([np.zeros(3), np.zeros(3), z])
    exact = gamma * R ** 2 / (2 * (R ** 2 + z ** 2) ** 1.5)
    errs = []
    for n in (64, 128, 256):
        v = field.velocity(p, _circle(R, n, gamma, 1e-4 * R), False)
        assert np.max(np.abs(v[:2])) < 1e-12 * exact.max()
        errs.append(np.max(np.abs(v[2] - exact) / exact))
    assert errs[-1] < 1e-4
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.allclose(orders, 2.0, atol=0.05), orders


def test_far_away_a_closed_lattice_is_the_dipole_of_its_impulse(snap):
    """Wing, nascent row and wake are closed rings (with their images): far away the field is
    that of a point dipole of moment m = sum Gamma A (each ring's strength times its vector
    area; Saffman 1992, sec. 3.2), v = (3 (m.e) e - m) / (4 pi r^3), with a relative error
    of first order in size / r; the images make m_y vanish."""
    A, B, G, _ = _ring_segments(snap)
    centre = field.lattice_points(snap).mean(axis=1)
    m = 0.5 * (G * np.cross(A - centre[:, None], B - centre[:, None], axis=0)).sum(axis=1)
    assert abs(m[1]) < 1e-12 * np.linalg.norm(m)
    e = np.array([[1.0, 0.3, 0.2], [-0.2, 1.0, 0.5], [0.1, -0.4, 1.0], [-1.0, -1.0, -1.0]]).T
    e /= np.linalg.norm(e, axis=0)
    seg = field.segments(snap)
    errs = []
    for r in (4.0, 8.0, 16.0):
        v = field.velocity(centre[:, None] + r * e, seg, True)
        dipole = (3.0 * (m @ e) * e - m[:, None]) / (4.0 * math.pi * r ** 3)
        errs.append(np.linalg.norm(v - dipole, axis=0) / np.linalg.norm(dipole, axis=0))
    errs = np.array(errs)
    assert np.all(errs[-1] < 3e-3), errs
    orders = np.log2(errs[:-1] / errs[1:])
    assert np.all(np.abs(orders - 1.0) < 0.2), orders


def test_the_fig6_picture_and_numbers(run_dir, snap, tmp_path):
    from PIL import Image

    spec = FieldSpec(plane="xz", depth=(-0.12, 0.0), slices=3, spacing=0.01,
                     extent=((-0.10, 0.02), (-0.05, 0.05)))
    done = pictures.field_picture(run_dir, 0.048, spec, tmp_path / "f.png", tmp_path)
    n1, n2 = 13, 11                      # 0.12 / 0.01 + 1 and 0.10 / 0.01 + 1 points
    assert done["arrows"] == 3 * n1 * n2
    with Image.open(done["png"]) as im:
        assert im.text["arrows"] == str(3 * n1 * n2)
        assert im.size[0] > 500
    with np.load(done["npz"]) as z:
        assert z["points"].shape == (3, 3, n1, n2)
        assert np.allclose(z["depth"], [-0.12, -0.06, 0.0])
        again = field.velocity(z["points"].reshape(3, -1), field.segments(snap), True)
        assert np.array_equal(again, z["velocity"].reshape(3, -1))
    rows = done["csv"].read_text().splitlines()
    assert rows[0] == "slice,x,y,z,vx,vy,vz" and len(rows) == 1 + 3 * n1 * n2


def test_a_run_draws_its_fields(tmp_path):
    out = tmp_path / "r"
    over = {**COARSE, "output": {"field": {"times": [0.0096], "slices": 2, "spacing": 0.01}}}
    api.run("scenes/tethered.yaml", over, outdir=out)
    assert (out / "fields" / "field_0.009600.png").is_file()
    assert [round(t, 9) for t, _ in snapshots.listing(out)] == [0.0096]


def _one_error_line(capsys, argv):
    rc = cli.main(argv)
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and err.startswith("error:"), err
    return err


def test_bad_field_requests_exit_2_in_one_line(run_dir, tmp_path, capsys):
    assert "no snapshot at t = 5" in _one_error_line(capsys, ["field", str(run_dir),
                                                              "--time", "5"])
    assert "would have" in _one_error_line(capsys, ["field", str(run_dir), "--spacing", "1e-5"])
    empty = tmp_path / "empty"
    empty.mkdir()
    assert "no snapshots" in _one_error_line(capsys, ["field", str(empty)])
    assert "no snapshots" in _one_error_line(capsys, ["render", str(empty)])
    assert "no such run folder" in _one_error_line(capsys, ["field", str(tmp_path / "nope")])
    assert "would have" in _one_error_line(capsys, ["field", str(run_dir), "--spacing",
                                                    "1e-12"])     # counted, not allocated
    for bad in (["--x", "0.1:0.05"], ["--time", "nan"]):
        with pytest.raises(SystemExit) as exc:
            cli.main(["field", str(run_dir), *bad])
        assert exc.value.code == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and ("empty range" in err or "a number" in err), err
    torn = tmp_path / "torn"
    (torn / "snapshots").mkdir(parents=True)
    (torn / "snapshots" / "0000.npz").write_bytes(b"PK\x03\x04 a torn file")
    assert "not a snapshot" in _one_error_line(capsys, ["field", str(torn)])
    assert "not a snapshot" in _one_error_line(capsys, ["render", str(torn)])


def test_the_field_command_takes_the_papers_depth(run_dir, tmp_path, capsys):
    rc = cli.main(["field", str(run_dir), "--time", "0.048", "--y", "-0.12:0", "--slices", "7",
                   "--spacing", "0.004", "-o", str(tmp_path / "fig6.png")])
    assert rc == 0
    with np.load(tmp_path / "field_0.048000.npz") as z:
        assert np.allclose(z["depth"], np.linspace(-0.12, 0.0, 7))
        assert np.allclose(np.diff(z["u"]), 0.004)
    assert "fig6.png" in capsys.readouterr().out


def test_the_default_frame_is_the_butterflys_surroundings_not_its_wake(snap):
    """Fig. 6 frames the butterfly: by default the plane spans the box of the wing and body
    (both halves) and PAD times its size around it; the wake, 0.15 m of it behind a
    tethered butterfly at 1.54 m/s after a period and a half, reaches beyond."""
    g = field.grid(FieldSpec(plane="xz"), snap)
    near, every = field.body_points(snap), field.lattice_points(snap)
    size = float(np.ptp(near, axis=1).max())
    for axis, coords in ((0, g.u), (2, g.v)):
        spacing = coords[1] - coords[0]
        assert coords[0] == pytest.approx(near[axis].min() - field.PAD * size)
        assert coords[-1] > near[axis].max() + field.PAD * size - spacing
    assert every[0].min() < g.u[0] - 0.05                  # the wake's far end is left out
    # the depth: the image side of the butterfly, from its largest |y| to the mirror plane
    assert g.depth[0] == pytest.approx(-np.abs(near[1]).max()) and g.depth[-1] == 0.0


def test_the_picture_has_a_panel_a_slice_and_caps_only_the_fastest_arrows(run_dir, snap,
                                                                           tmp_path):
    from PIL import Image

    from taichi_flap.viz import field_figure

    spec = FieldSpec(plane="xz", depth=(-0.12, 0.0), slices=3, spacing=0.005)
    values = field.evaluate(snap, spec)
    n = field_figure.draw(values, snap, tmp_path / "f.png")
    with Image.open(tmp_path / "f.png") as im:
        assert im.text["panels"] == "3" and im.text["arrows"] == str(n)
        capped = int(im.text["capped"])
    # the key is a round speed at or below the 90th percentile: at most a tenth of the
    # arrows are over it, and the capped ones, over CAP times it, fewer; near the wake's
    # lines some are
    assert 0 < capped < 0.1 * n


def test_many_slices_are_shown_as_at_most_max_panels_evenly_through_the_depth(snap, tmp_path):
    from PIL import Image

    from taichi_flap.viz import field_figure

    values = field.evaluate(snap, FieldSpec(plane="xz", depth=(-0.12, 0.0), slices=20,
                                            spacing=0.01))
    n = field_figure.draw(values, snap, tmp_path / "many.png")
    with Image.open(tmp_path / "many.png") as im:
        assert im.text["panels"] == str(field_figure.MAX_PANELS)
        assert im.text["arrows"] == str(n) == str(values["points"][0].size)   # all 20 counted


def test_the_title_names_the_mainstream():
    from taichi_flap.viz.field_figure import _mainstream

    assert _mainstream([-1.0, 0.0, 0.0]) == "mainstream 1 m/s along -x"
    assert _mainstream([0.0, 0.0, 2.5]) == "mainstream 2.5 m/s along +z"
    assert _mainstream([0.0, 0.0, 0.0]).startswith("still air (no mainstream)")


def test_the_field_command_draws_the_slice_the_user_picks(run_dir, tmp_path, capsys):
    from PIL import Image

    rc = cli.main(["field", str(run_dir), "--time", "0.048", "--slice", "-0.03",
                   "--spacing", "0.005", "-o", str(tmp_path / "one.png")])
    assert rc == 0
    with np.load(tmp_path / "field_0.048000.npz") as z:
        assert np.array_equal(z["depth"], [-0.03])
    with Image.open(tmp_path / "one.png") as im:
        assert im.text["panels"] == "1"


def test_an_arrow_points_from_its_lattice_point_to_its_tip():
    from taichi_flap.viz.field_figure import arrows

    p = arrows(np.array([1.0]), np.array([2.0]), np.array([0.3]), np.array([-0.4]))
    v = p.vertices
    assert np.allclose(v[0], [1.0, 2.0]) and np.allclose(v[1], [1.3, 1.6])
    barbs = v[[2, 4]] - v[1]                       # each head stroke: 0.3 of the length
    assert np.allclose(np.linalg.norm(barbs, axis=1), 0.3 * 0.5)
    assert np.allclose(barbs.sum(axis=0) / np.linalg.norm(barbs.sum(axis=0)), [-0.6, 0.8])
