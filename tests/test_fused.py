"""The one-launch evaluation's dense solve (kernels/fused.py, _solve_loop): Gaussian
elimination with partial pivoting in the kernel, against LAPACK, and its status for a
singular or non-finite system."""
import numpy as np
import taichi as ti

from taichi_flap.core import runtime

runtime.ensure()

from taichi_flap.kernels import F64_1, F64_2, fused  # noqa: E402


@ti.kernel
def _solve(A: F64_2, rhs: F64_1, lu: F64_2, x: F64_1, status: fused.I32_1):
    fused._solve_loop(A, rhs, lu, x, status)


def solve(A, b):
    A = np.ascontiguousarray(A, dtype=float)
    b = np.ascontiguousarray(b, dtype=float)
    lu, x, status = np.zeros_like(A), np.zeros_like(b), np.zeros(1, np.int32)
    A0, b0 = A.copy(), b.copy()
    _solve(A, b, lu, x, status)
    np.testing.assert_array_equal(A, A0)          # the system itself is left as it was
    np.testing.assert_array_equal(b, b0)
    return x, int(status[0])


def test_it_solves_systems_that_need_pivoting_as_lapack_does():
    """A zero leading entry and a small pivot further down: without the row exchanges the
    elimination divides by zero or loses every digit; with them it matches LAPACK to
    round-off on a well-conditioned system."""
    rng = np.random.default_rng(3)
    for n in (2, 7, 40):
        A = rng.standard_normal((n, n)) + n * np.eye(n)[::-1]   # dominant anti-diagonal
        A[0, 0] = 0.0
        b = rng.standard_normal(n)
        x, status = solve(A, b)
        assert status == 0
        np.testing.assert_allclose(x, np.linalg.solve(A, b), rtol=0,
                                   atol=1e-12 * np.abs(np.linalg.solve(A, b)).max())


def test_a_singular_or_non_finite_system_is_flagged():
    A = np.array([[1.0, 2.0], [2.0, 4.0]])           # rank 1: a zero pivot after one step
    assert solve(A, [1.0, 1.0])[1] == 2
    assert solve(np.zeros((3, 3)), np.ones(3))[1] == 2
    assert solve(np.eye(2), [np.nan, 1.0])[1] == 1
    A = np.eye(2)
    A[1, 0] = np.inf
    assert solve(A, [1.0, 1.0])[1] == 1
