"""Rung 1: the Ritz functions are the exact non-rotating clamped-free modes.

Source: Blevins, Formulas for Natural Frequency and Mode Shape (1979), Table 8-1:
clamped-free beam (beta_n L)^2 = 3.5160, 22.0345, 61.6972; torsion of a clamped-free
shaft (2n - 1) pi / 2.
"""

import numpy as np
import pytest

from symrotor.quadrature import cumulative_matrix, gauss_legendre
from symrotor.shapes import bending_shape, clamped_free_root, torsion_shape

BLEVINS = [3.5160, 22.0345, 61.6972]  # (beta_n L)^2, Table 8-1


@pytest.mark.parametrize("n, value", list(enumerate(BLEVINS, 1)))
def test_clamped_free_roots(n, value):
    assert clamped_free_root(n) ** 2 == pytest.approx(value, abs=5e-5)


@pytest.mark.parametrize("n", [1, 2, 3, 6, 10])
def test_bending_shape_solves_the_beam_equation(n):
    # phi'''' = beta^4 phi; clamped at 0 (phi = phi' = 0), free at 1 (phi'' = phi''' = 0).
    b = clamped_free_root(n)
    xi = np.linspace(0, 1, 41)
    scale = b**4
    assert np.allclose(bending_shape(n, xi, 4), scale * bending_shape(n, xi), atol=1e-9 * scale)
    assert bending_shape(n, np.array([0.0]))[0] == pytest.approx(0, abs=1e-12)
    assert bending_shape(n, np.array([0.0]), 1)[0] == pytest.approx(0, abs=1e-11 * b)
    assert bending_shape(n, np.array([1.0]), 2)[0] == pytest.approx(0, abs=1e-10 * b**2)
    assert bending_shape(n, np.array([1.0]), 3)[0] == pytest.approx(0, abs=1e-10 * b**3)
    assert bending_shape(n, np.array([1.0]))[0] == pytest.approx(1.0, abs=1e-12)


def test_bending_shapes_orthogonal():
    # Tip-normalised cantilever modes: int phi_i phi_j = delta_ij / 4 (tip value 2 for
    # the unit-mean-square shape), int phi_i'' phi_j'' = beta^4 delta_ij / 4.
    x, w = gauss_legendre(40, 0, 1)
    shapes = np.array([bending_shape(n, x) for n in range(1, 6)])
    curv = np.array([bending_shape(n, x, 2) for n in range(1, 6)])
    beta4 = np.array([clamped_free_root(n) ** 4 for n in range(1, 6)])
    assert np.allclose(shapes * w @ shapes.T, np.eye(5) / 4, atol=1e-12)
    assert np.allclose(curv * w @ curv.T, np.diag(beta4) / 4, rtol=1e-10, atol=1e-8)


def test_torsion_shapes():
    x, w = gauss_legendre(40, 0, 1)
    for n in range(1, 4):
        k = (2 * n - 1) * np.pi / 2
        s = torsion_shape(n, x)
        assert np.allclose(torsion_shape(n, x, 2), -k**2 * s)
        assert torsion_shape(n, np.array([1.0]))[0] == pytest.approx(1.0)
        assert torsion_shape(n, np.array([1.0]), 1)[0] == pytest.approx(0.0, abs=1e-12)
        assert np.sum(w * s * s) == pytest.approx(0.5)


def test_cumulative_matrix_is_exact_for_polynomials():
    x, _ = gauss_legendre(12, 0.2, 1.3)
    s = cumulative_matrix(12, 0.2, 1.3)
    f = 3 * x**11 - x**4 + 2
    exact = (3 * x**12 / 12 - x**5 / 5 + 2 * x) - (3 * 0.2**12 / 12 - 0.2**5 / 5 + 0.4)
    assert np.allclose(s @ f, exact, rtol=1e-13, atol=1e-13)
