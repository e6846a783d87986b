import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid, trapezoid

from rskills.primitives.basis import OVERLAP, GaussianBasis


def test_time_basis_follows_the_overlap_rule():
    basis = GaussianBasis.in_time(30, 0.0, 1.0)
    spacing = 1.0 / 29
    np.testing.assert_allclose(basis.centres, np.linspace(0, 1, 30))
    np.testing.assert_allclose(basis.widths, 1.0 / (OVERLAP * spacing) ** 2)


def test_phase_basis_centres_are_evenly_spaced_in_time():
    basis = GaussianBasis.in_phase(100, alpha_z=4.0)
    np.testing.assert_allclose(-np.log(basis.centres) / 4.0, np.linspace(0, 1, 100), atol=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("basis", [GaussianBasis.in_time(20, 0.2, 0.9), GaussianBasis.in_phase(15, 4.0)])
def test_closed_form_integrals_match_fine_quadrature(basis):
    x = np.linspace(0.0, 1.0, 200_001)
    values = basis(x)
    first = cumulative_trapezoid(values, x, axis=0, initial=0)
    second = cumulative_trapezoid(first, x, axis=0, initial=0)
    np.testing.assert_allclose(basis.integral(x, 0.0), first, atol=1e-9)
    np.testing.assert_allclose(basis.double_integral(x, 0.0), second, atol=1e-9)
    gram = trapezoid(values[:, :, None] * values[:, None, :], x, axis=0)
    np.testing.assert_allclose(basis.gram(0.0, 1.0), gram, atol=1e-9)


def test_bad_basis_arguments_are_named():
    with pytest.raises(ValueError, match="tf > t0"):
        GaussianBasis.in_time(10, 1.0, 1.0)
    with pytest.raises(ValueError, match="at least 2"):
        GaussianBasis.in_time(1, 0.0, 1.0)
