"""Squared-exponential covariance functions: SE (eq. 4) and SE-ARD (eq. 5), in the thesis's convention.

Both are ``k(x, x') = σ_f² exp(-½ Σ_d (x_d - x'_d)² / l_d²)``; SE ties every length-scale to one ``l``.
Hyper-parameters are exposed in log space, ``theta = [log σ_f², log l_1, ...]``, the parameterisation the
marginal-likelihood optimisation (eq. 6–7) works in.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np
from scipy.spatial.distance import cdist

from rskills.learning._validation import finite_rows, positive


def _inputs(name: str, values, dim: int | None) -> np.ndarray:
    """Kernel inputs as a finite (n, d) float array; ``dim`` (if given) is the required d."""
    return finite_rows(name, values, ndim=2, cols=dim)


class Kernel(ABC):
    """A stationary covariance function ``k(x, x')`` with log-space hyper-parameters ``theta``."""

    @property
    @abstractmethod
    def theta(self) -> np.ndarray:
        """Log hyper-parameters, shape (p,)."""

    @abstractmethod
    def with_theta(self, theta: np.ndarray) -> Kernel:
        """A new kernel of the same kind with log hyper-parameters ``theta`` (p,)."""

    @abstractmethod
    def __call__(self, A: np.ndarray, B: np.ndarray) -> np.ndarray:
        """Covariance matrix ``K[i, j] = k(A[i], B[j])``, shape (n, m), for A (n, d) and B (m, d)."""

    @abstractmethod
    def diag(self, A: np.ndarray) -> np.ndarray:
        """``k(A[i], A[i])``, shape (n,)."""

    @abstractmethod
    def value_and_gradient(self, A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``K = k(A, A)`` (n, n) and ``∂K/∂theta`` (p, n, n)."""

    @property
    def input_dim(self) -> int | None:
        """Input dimension D the kernel is defined for, or None if it takes inputs of any dimension."""
        return None

    def scaled(self, A: np.ndarray) -> np.ndarray:
        """Finite inputs A (n, d), *not checked*, in the form :meth:`cross` takes (here A itself).

        A learner that keeps its samples keeps them in this form, so that each prediction scales only the query.
        """
        return A

    def cross(self, A_scaled: np.ndarray, B_scaled: np.ndarray) -> np.ndarray:
        """``k(A, B)`` (n, m) from :meth:`scaled` inputs, not checked; equal bit for bit to ``self(A, B)``."""
        return self(A_scaled, B_scaled)

    @property
    def n_params(self) -> int:
        """Number p of hyper-parameters."""
        return int(self.theta.size)

    def gradient(self, A: np.ndarray) -> np.ndarray:
        """Derivatives of ``k(A, A)`` with respect to the log hyper-parameters ``theta``.

        Parameters
        ----------
        A : array_like, shape (n, d)
            Inputs.

        Returns
        -------
        ndarray, shape (p, n, n)
            ``∂K/∂theta_j`` for ``j = 0 … p-1``, in the order of ``theta``.
        """
        return self.value_and_gradient(A)[1]


class SEARD(Kernel):
    """Squared exponential kernel with one length-scale per input dimension, SE-ARD (eq. 5).

    ``k(x, x') = σ_f² exp(-½ Σ_{d=1}^{D} (x_d - x'_d)² / l_d²)``.

    Parameters
    ----------
    variance : float
        Signal variance σ_f² > 0 (output units squared).
    lengthscales : array_like, shape (D,)
        Length-scales l_d > 0 (input units); D is the input dimension.
    """

    def __init__(self, variance: float, lengthscales) -> None:
        self.variance = positive("SEARD variance", variance)
        scales = np.array(lengthscales, dtype=float)
        if scales.ndim != 1 or scales.size == 0:
            raise ValueError(f"SEARD lengthscales must have shape (D,) with D >= 1, got {scales.shape}")
        if not (np.isfinite(scales).all() and (scales > 0).all()):
            raise ValueError(f"SEARD lengthscales must be finite and > 0, got {scales}")
        scales.flags.writeable = False
        self.lengthscales = scales

    @classmethod
    def from_code_convention(cls, v: float, L) -> SEARD:
        """The thesis code's ``k = v exp(-½ Σ_d (s_d - s'_d)² / L_d)``: σ_f² = v, l_d = √L_d.

        Parameters
        ----------
        v : float
            Signal variance of the code's kernel.
        L : array_like, shape (D,)
            The code's *squared* length-scales [input units²].
        """
        L = np.asarray(L, dtype=float)
        if not (np.isfinite(L).all() and (L > 0).all()):
            raise ValueError(f"squared length-scales L must be finite and > 0, got {L}")
        return cls(v, np.sqrt(L))

    @property
    def input_dim(self) -> int:
        """Input dimension D."""
        return int(self.lengthscales.size)

    @property
    def theta(self) -> np.ndarray:
        return np.concatenate([[np.log(self.variance)], np.log(self.lengthscales)])

    def with_theta(self, theta) -> SEARD:
        theta = np.asarray(theta, dtype=float)
        if theta.shape != (1 + self.input_dim,):
            raise ValueError(f"SEARD theta must have shape ({1 + self.input_dim},), got {theta.shape}")
        return SEARD(np.exp(theta[0]), np.exp(theta[1:]))

    def __call__(self, A, B) -> np.ndarray:
        A = _inputs("kernel input A", A, self.input_dim)
        B = _inputs("kernel input B", B, self.input_dim)
        return self.cross(self.scaled(A), self.scaled(B))

    def scaled(self, A: np.ndarray) -> np.ndarray:
        """``A / l`` (n, D): the inputs in length-scale units (A not checked)."""
        return A / self.lengthscales

    def cross(self, A_scaled: np.ndarray, B_scaled: np.ndarray) -> np.ndarray:
        """``σ_f² exp(-½ ‖a - b‖²)`` (n, m) for rows of ``A / l`` (n, D) and ``B / l`` (m, D), not checked."""
        return self.variance * np.exp(-0.5 * cdist(A_scaled, B_scaled, "sqeuclidean"))

    def diag(self, A) -> np.ndarray:
        A = _inputs("kernel input A", A, self.input_dim)
        return np.full(A.shape[0], self.variance)

    def value_and_gradient(self, A) -> tuple[np.ndarray, np.ndarray]:
        """``K`` (n, n) and ``∂K/∂theta`` (1 + D, n, n).

        ``∂K/∂log σ_f² = K`` and ``∂K/∂log l_d = K ⊙ (x_d - x'_d)² / l_d²``.
        """
        A = _inputs("kernel input A", A, self.input_dim)
        scaled = A / self.lengthscales
        K = self.variance * np.exp(-0.5 * cdist(scaled, scaled, "sqeuclidean"))
        grad = np.empty((1 + self.input_dim, A.shape[0], A.shape[0]))
        grad[0] = K
        for d in range(self.input_dim):
            column = scaled[:, d]
            np.multiply(K, np.subtract.outer(column, column) ** 2, out=grad[1 + d])
        return K, grad

    def __repr__(self) -> str:
        scales = np.array2string(self.lengthscales, precision=6, separator=", ")
        return f"SEARD(variance={self.variance:.6g}, lengthscales={scales})"


class SE(Kernel):
    """Squared exponential kernel with one length-scale shared by every input dimension (eq. 4).

    ``k(x, x') = σ² exp(-‖x - x'‖² / (2 l²))``; for scalar inputs this is eq. 4 as written.

    Parameters
    ----------
    variance : float
        Signal variance σ² > 0 (output units squared).
    lengthscale : float
        Length-scale l > 0 (input units).
    """

    def __init__(self, variance: float, lengthscale: float) -> None:
        self.variance = positive("SE variance", variance)
        self.lengthscale = positive("SE lengthscale", lengthscale)

    @property
    def theta(self) -> np.ndarray:
        return np.log([self.variance, self.lengthscale])

    def with_theta(self, theta) -> SE:
        theta = np.asarray(theta, dtype=float)
        if theta.shape != (2,):
            raise ValueError(f"SE theta must have shape (2,), got {theta.shape}")
        return SE(np.exp(theta[0]), np.exp(theta[1]))

    def __call__(self, A, B) -> np.ndarray:
        A = _inputs("kernel input A", A, None)
        B = _inputs("kernel input B", B, A.shape[1])
        return self.cross(A, B)

    def cross(self, A_scaled: np.ndarray, B_scaled: np.ndarray) -> np.ndarray:
        """``k(A, B)`` (n, m) for A (n, d) and B (m, d) (:meth:`scaled` is the identity), not checked."""
        return self.variance * np.exp(-0.5 * cdist(A_scaled, B_scaled, "sqeuclidean") / self.lengthscale**2)

    def diag(self, A) -> np.ndarray:
        A = _inputs("kernel input A", A, None)
        return np.full(A.shape[0], self.variance)

    def value_and_gradient(self, A) -> tuple[np.ndarray, np.ndarray]:
        """``K`` (n, n) and ``∂K/∂theta`` (2, n, n): ``∂K/∂log σ² = K``, ``∂K/∂log l = K ⊙ ‖x - x'‖² / l²``."""
        A = _inputs("kernel input A", A, None)
        r2 = cdist(A, A, "sqeuclidean") / self.lengthscale**2
        K = self.variance * np.exp(-0.5 * r2)
        return K, np.stack([K, K * r2])

    def __repr__(self) -> str:
        return f"SE(variance={self.variance:.6g}, lengthscale={self.lengthscale:.6g})"


THESIS_TABLE_TENNIS = np.array([
    # v, L_x, L_y, L_z, L_ẋ, L_ẏ, L_ż in the thesis code's convention (v variance, L squared length-scale)
    [8.905, 6.858, 9.025, 7.069, 7.461, 9.287, 9.984],
    [2.127, 1.269, 9.025, 7.699, 2.493, 15.26, 2.434],
    [1.619, 1.749, 9.025, 4.403, 3.287, 16.08, 2.311],
    [2.804, 2.454, 9.025, 2.496, 2.428, 4.927, 1.699],
    [2.379, 0.9398, 9.025, 3.353, 2.023, 5.737, 1.817],
    [0.4579, 1.267, 9.025, 1.656, 0.5183, 0.9754, 0.567],
    [0.3506, 0.6661, 9.025, 1.183, 1.049, 1.452, 1.094],
    [1.219, 0.9375, 9.025, 0.4983, 0.8269, 1.293, 0.3462],
    [4.502, 1.363, 9.025, 1.13, 1.082, 4.221, 0.911],
    [7.134, 1.251, 9.025, 1.063, 0.995, 2.851, 3.933],
    [8.836, 11.94, 9.025, 1.75, 2.131, 3.132, 7.709],
    [10.44, 6.163, 9.025, 2.79, 3.212, 4.91, 11.83],
    [4.554, 12.07, 9.025, 10.12, 7.676, 14.03, 8.221],
])
"""The thesis code's table-tennis kernels, one per output (q1–q6, q̇1–q̇6, t_hit), over the 6-D launch state
(docs/reference-values.md §1)."""


def thesis_table_tennis_kernels() -> list[SEARD]:
    """The 13 SE-ARD kernels of :data:`THESIS_TABLE_TENNIS`, converted to eq. 5's convention."""
    return [SEARD.from_code_convention(row[0], row[1:]) for row in THESIS_TABLE_TENNIS]

