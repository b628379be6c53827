"""Planforms and meshes (taichi_flap/engine/wing.py)."""
import numpy as np
import pytest

from taichi_flap.engine import wing


def test_rectangle_area_span_and_mean_chord():
    pf = wing.rectangle(8.0, 0.5)
    assert pf.semispan == pytest.approx(2.0)
    assert 2 * pf.half_area == pytest.approx(2.0)     # S = b c
    assert pf.mean_chord == pytest.approx(0.5)


def test_outline_area_is_exact_for_polylines():
    """A tapered, swept outline: area = trapezoid rule of the chord, exact for straight edges,
    and the mesh's panel areas add up to it."""
    pf = wing.outline([[0.0, 0.0], [0.5, 0.1], [1.0, 0.3]], [[0.0, 1.0], [1.0, 0.6]])
    # chord 1.0 -> 0.6 (TE linear), LE kinked: integrate exactly piece by piece
    c = lambda y: (1.0 - 0.4 * y) - np.interp(y, [0, 0.5, 1.0], [0, 0.1, 0.3])
    exact = 0.25 * (c(0) + c(0.5)) + 0.25 * (c(0.5) + c(1.0))
    assert pf.half_area == pytest.approx(exact, rel=1e-12)
    X, _ = wing.mesh(pf, 4, 2)      # stations at 0, 0.5, 1: on the kink
    d1 = X[:, 1:, 1:] - X[:, :-1, :-1]
    d2 = X[:, :-1, 1:] - X[:, 1:, :-1]
    area = 0.5 * np.linalg.norm(np.cross(d1, d2, axis=0), axis=0).sum()
    assert area == pytest.approx(exact, rel=1e-12)


@pytest.mark.parametrize("le,te,msg", [
    ([[0.0, 0.0]], [[0.0, 1.0]], "at least two"),
    ([[0.1, 0.0], [1.0, 0.0]], [[0.0, 1.0], [1.0, 1.0]], "start at y = 0"),
    ([[0.0, 0.0], [1.0, 0.0]], [[0.0, 1.0], [0.9, 1.0]], "same tip"),
    ([[0.0, 0.0], [1.0, 1.0]], [[0.0, 1.0], [1.0, 1.0]], "chord"),
])
def test_invalid_outlines_are_rejected_with_a_reason(le, te, msg):
    with pytest.raises(ValueError, match=msg):
        wing.outline(le, te)


def test_full_span_mesh_mirrors_the_half_mesh():
    pf = wing.rectangle(6.0, 1.0)
    for spacing in ("uniform", "cosine"):
        Xh, fh = wing.mesh(pf, 2, 5, spacing)
        Xf, ff = wing.mesh(pf, 2, 10, spacing, full_span=True)
        np.testing.assert_allclose(Xf[:, :, 5:], Xh, atol=1e-15)
        np.testing.assert_allclose(Xf[1, :, :6], -Xh[1, :, ::-1], atol=1e-15)
        np.testing.assert_allclose(ff[5:], fh)
