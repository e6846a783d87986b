"""Gaussian basis functions (eq. 11, 16) and their exact cumulative integrals (eq. 17).

Every basis function is ``ψ_i(x) = exp(-h_i (x - c_i)²)`` with a centre ``c_i`` and an inverse width ``h_i``.
The thesis's width rule makes neighbouring Gaussians overlap at 0.65 of their spacing:
``h_i = 1 / (0.65 Δc_i)²`` (docs/reference-values.md §1).

The cumulative integrals ψ′ and ψ″ of eq. 17, and the Gram matrix ∫ψ_i ψ_j, are computed in closed form with
``scipy.special.erf``; they are exact to floating-point precision, not approximated by quadrature as in the
thesis's own code.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.special import erf

OVERLAP = 0.65
"""Width rule of the thesis's code: a Gaussian's width is 0.65 of the spacing to its neighbour."""

_SQRT_PI = np.sqrt(np.pi)


def _widths_from_centres(centres: np.ndarray, overlap: float) -> np.ndarray:
    """Inverse widths ``h_i = 1/(overlap Δc_i)²``; the last Gaussian reuses the previous spacing."""
    spacing = np.abs(np.diff(centres))
    spacing = np.append(spacing, spacing[-1])
    return 1.0 / (overlap * spacing) ** 2


@dataclass(frozen=True)
class GaussianBasis:
    """A set of N Gaussians ``ψ_i(x) = exp(-h_i (x - c_i)²)``.

    Parameters
    ----------
    centres : ndarray, shape (N,)
        Centres ``c_i`` in the unit of the input (phase z or time t [s]).
    widths : ndarray, shape (N,)
        Inverse widths ``h_i`` in 1/unit²; ``h = 1/(2σ²)`` in the σ notation of eq. 11.
    """

    centres: np.ndarray
    widths: np.ndarray

    def __post_init__(self) -> None:
        centres = np.asarray(self.centres, dtype=float)
        widths = np.asarray(self.widths, dtype=float)
        if centres.ndim != 1 or centres.shape != widths.shape or centres.size < 2:
            raise ValueError(
                f"GaussianBasis needs centres and widths of the same shape (N,), N >= 2; "
                f"got {centres.shape} and {widths.shape}"
            )
        if not np.all(widths > 0):
            raise ValueError("GaussianBasis widths must all be positive")
        object.__setattr__(self, "centres", centres)
        object.__setattr__(self, "widths", widths)

    @property
    def size(self) -> int:
        """Number of basis functions N."""
        return self.centres.size

    @classmethod
    def in_time(cls, n: int, t0: float, tf: float, overlap: float = OVERLAP) -> GaussianBasis:
        """QPMP basis (eq. 16): ``n`` Gaussians evenly spaced over ``[t0, tf]`` [s], constant width."""
        if n < 2:
            raise ValueError(f"a basis needs at least 2 functions, got n={n}")
        if not tf > t0:
            raise ValueError(f"the basis interval must have tf > t0, got t0={t0}, tf={tf}")
        centres = np.linspace(t0, tf, n)
        return cls(centres, _widths_from_centres(centres, overlap))

    @classmethod
    def in_phase(cls, n: int, alpha_z: float, overlap: float = OVERLAP) -> GaussianBasis:
        """DMP basis (eq. 11): centres ``exp(-α_z t_i)`` for ``t_i`` evenly spaced in normalised time [0, 1].

        The centres are then evenly spaced in time along the canonical system ``z(t) = exp(-α_z t/τ)``.
        """
        if n < 2:
            raise ValueError(f"a basis needs at least 2 functions, got n={n}")
        centres = np.exp(-alpha_z * np.linspace(0.0, 1.0, n))
        return cls(centres, _widths_from_centres(centres, overlap))

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """Evaluate every Gaussian, ψ(x), shape (len(x), N).

        The exponent is floored at -700 (``exp(-700) ≈ 1e-304``): subnormal results are ~15× slower to compute
        and no different in any sum. ``dmp.normalised_basis_sums`` evaluates the same Gaussians blockwise, over
        only the functions that reach each block, for the DMP's hot path (tested equal to this).
        """
        x = np.asarray(x, dtype=float)[:, None]
        return np.exp(np.maximum(-self.widths * (x - self.centres) ** 2, -700.0))

    def _scaled(self, x: np.ndarray) -> np.ndarray:
        """``u = √h (x - c)``, shape (len(x), N)."""
        return np.sqrt(self.widths) * (np.asarray(x, dtype=float)[:, None] - self.centres)

    def integral(self, x: np.ndarray, x0: float) -> np.ndarray:
        """ψ′_i(x) = ∫_{x0}^{x} ψ_i (eq. 17), exact; shape (len(x), N)."""
        scale = 0.5 * _SQRT_PI / np.sqrt(self.widths)
        return scale * (erf(self._scaled(x)) - erf(self._scaled([x0])))

    def double_integral(self, x: np.ndarray, x0: float) -> np.ndarray:
        """ψ″_i(x) = ∫_{x0}^{x} ψ′_i (eq. 17), exact; shape (len(x), N).

        Uses ``∫ erf(u) du = u erf(u) + exp(-u²)/√π`` with ``u = √h (x - c)``.
        """
        sqrt_h = np.sqrt(self.widths)

        def antiderivative(u: np.ndarray) -> np.ndarray:
            return u * erf(u) + np.exp(-(u**2)) / _SQRT_PI

        u, u0 = self._scaled(x), self._scaled([x0])
        x = np.asarray(x, dtype=float)[:, None]
        inner = (antiderivative(u) - antiderivative(u0)) / sqrt_h - (x - x0) * erf(u0)
        return 0.5 * _SQRT_PI / sqrt_h * inner

    def gram(self, a: float, b: float) -> np.ndarray:
        """Gram matrix ``∫_a^b ψ_i ψ_j dx`` (the Ψ of eq. 21), exact; shape (N, N).

        The product of two Gaussians is a Gaussian:
        ``ψ_i ψ_j = exp(-h_i h_j (c_i - c_j)²/(h_i + h_j)) exp(-(h_i + h_j)(x - m_ij)²)``.
        """
        hi, hj = self.widths[:, None], self.widths[None, :]
        ci, cj = self.centres[:, None], self.centres[None, :]
        hsum = hi + hj
        mean = (hi * ci + hj * cj) / hsum
        peak = np.exp(-hi * hj * (ci - cj) ** 2 / hsum)
        root = np.sqrt(hsum)
        return peak * 0.5 * _SQRT_PI / root * (erf(root * (b - mean)) - erf(root * (a - mean)))
