"""Gaussian process regression (eq. 3) with marginal-likelihood hyper-parameters (eq. 6–7), and SE-ARD length-scales
fitted by marginal likelihood (:func:`fit_lengthscales`)."""

from __future__ import annotations

import numpy as np
from scipy.linalg import LinAlgError, cho_solve, lapack, solve_triangular
from scipy.optimize import minimize

from rskills.learning._validation import finite_rows, jittered_cholesky, non_negative, positive, uncertainty
from rskills.learning.kernels import SEARD, Kernel

LOG_BOUNDS = (float(np.log(1e-5)), float(np.log(1e5)))
"""Default bounds of every log hyper-parameter (kernel and noise variance) during optimisation."""


class GaussianProcess:
    """Zero-mean GP regression, ``y = f(x) + ε``, ``f ~ GP(0, k)``, ``ε ~ N(0, σ_n²)`` (eq. 1–3).

    Parameters
    ----------
    kernel : Kernel
        Prior covariance ``k`` (e.g. :class:`~rskills.learning.kernels.SEARD`); the starting point of the
        optimisation when ``optimize`` is true.
    noise_variance : float
        Observation noise variance σ_n² > 0 (output units²).
    jitter : float
        Added to the diagonal of ``K + σ_n² I`` for numerical stability; raised ×10 (up to a cap) while the
        Cholesky factorisation fails. The value used is ``jitter_`` after ``fit``.
    optimize : bool
        Whether ``fit`` maximises the log marginal likelihood (eq. 6) over the kernel's log hyper-parameters
        and log σ_n², with L-BFGS-B and the analytic gradient (eq. 7).
    n_restarts : int
        Random starts of the optimisation in addition to the first one (the current hyper-parameters); drawn
        uniformly in log space within ``log_bounds`` from ``rng``.
    rng : numpy.random.Generator or int, optional
        Source of the random starts; required when ``optimize`` and ``n_restarts > 0``.
    log_bounds : (float, float)
        Lower and upper bound of every log hyper-parameter during optimisation.

    Attributes
    ----------
    kernel_ : Kernel
        The kernel after ``fit`` (optimised if ``optimize``).
    noise_variance_ : float
        σ_n² after ``fit``.
    log_marginal_likelihood_value_ : float
        log p(y | X, θ) at the fitted hyper-parameters (eq. 7), or None before ``fit``.
    """

    def __init__(self, kernel: Kernel, noise_variance: float = 1e-2, jitter: float = 1e-10,
                 optimize: bool = False, n_restarts: int = 3, rng: np.random.Generator | int | None = None,
                 log_bounds: tuple[float, float] = LOG_BOUNDS) -> None:
        if not isinstance(kernel, Kernel):
            raise TypeError(f"kernel must be a rskills.learning.kernels.Kernel, got {type(kernel).__name__}")
        if int(n_restarts) != n_restarts or n_restarts < 0:
            raise ValueError(f"n_restarts must be an integer >= 0, got {n_restarts}")
        low, high = (float(b) for b in log_bounds)
        if not (np.isfinite([low, high]).all() and low < high):
            raise ValueError(f"log_bounds must be finite with low < high, got {log_bounds}")
        if optimize and n_restarts > 0 and rng is None:
            raise ValueError("optimize with n_restarts > 0 needs rng (a numpy.random.Generator or a seed)")
        self.kernel = kernel
        self.noise_variance = positive("noise_variance", noise_variance)
        self.jitter = non_negative("jitter", jitter)
        self.optimize = bool(optimize)
        self.n_restarts = int(n_restarts)
        self.rng = np.random.default_rng(rng) if isinstance(rng, int | np.integer) else rng
        self.log_bounds = (low, high)
        self.kernel_ = kernel
        self.noise_variance_ = self.noise_variance
        self.jitter_ = self.jitter
        self.log_marginal_likelihood_value_: float | None = None
        self._X: np.ndarray | None = None
        self._y: np.ndarray | None = None  # (n, k)
        self._vector_y = True
        self._L: np.ndarray | None = None
        self._alpha: np.ndarray | None = None

    # ------------------------------------------------------------------------------------------------ fit

    def fit(self, X, y) -> GaussianProcess:
        """Condition on training data (and optimise the hyper-parameters if ``optimize``).

        Parameters
        ----------
        X : array_like, shape (n, d)
            Training inputs.
        y : array_like, shape (n,) or (n, k)
            Training outputs; k independent outputs share the kernel and noise.

        Returns
        -------
        GaussianProcess
            ``self``.

        Raises
        ------
        ValueError
            If a shape is wrong or an input or output is not finite (the sample is named).
        """
        X = finite_rows("GP inputs X", X)
        y_array = np.asarray(y, dtype=float)
        self._vector_y = y_array.ndim == 1
        Y = finite_rows("GP outputs y", y_array[:, None] if self._vector_y else y_array, n=X.shape[0])
        self._X, self._y = X, Y
        self.kernel_, self.noise_variance_ = self.kernel, self.noise_variance
        if self.optimize and X.shape[0] > 0:
            self.kernel_, self.noise_variance_ = self._optimise()
        self._factorise()
        return self

    def _factorise(self) -> None:
        K = self.kernel_(self._X, self._X)
        K[np.diag_indices_from(K)] += self.noise_variance_
        self._L, self.jitter_ = jittered_cholesky(K, self.jitter)
        self._alpha = cho_solve((self._L, True), self._y, check_finite=False)
        self.log_marginal_likelihood_value_ = self._lml_from_factor(self._L, self._alpha)

    # --------------------------------------------------------------------------------------------- predict

    def predict(self, X, return_std: bool = False, return_var: bool = False):
        """Posterior mean ``f(x*) = k*ᵀ (K + σ_n² I)⁻¹ y`` and variance ``k(x*, x*) - k*ᵀ (K + σ_n² I)⁻¹ k*``
        (eq. 3) of the latent function at each row of ``X``.

        Before ``fit`` (or after fitting zero samples) this is the prior: mean 0, variance ``k(x*, x*)``.

        Parameters
        ----------
        X : array_like, shape (m, d)
            Test inputs.
        return_std : bool
            Also return the standard deviation (scikit-learn's convention).
        return_var : bool
            Also return the variance instead (not with ``return_std``).

        Returns
        -------
        mean : ndarray, shape (m,) or (m, k)
            As the training ``y`` was (m,) before ``fit``.
        std or var : ndarray, shape (m,)
            Latent standard deviation or variance (without σ_n²; the variance clipped at 0); only if asked for.
        """
        return_var = uncertainty(return_std, return_var)
        X = finite_rows("GP test inputs X", X)
        k = 1 if self._y is None else self._y.shape[1]
        if self._X is None or self._X.shape[0] == 0:
            mean = np.zeros((X.shape[0], k))
            var = self.kernel_.diag(X)
        else:
            Ks = self.kernel_(self._X, X)  # (n, m)
            mean = Ks.T @ self._alpha
            if return_var:
                V = solve_triangular(self._L, Ks, lower=True, check_finite=False)
                var = np.maximum(self.kernel_.diag(X) - np.einsum("ij,ij->j", V, V), 0.0)
        mean = mean[:, 0] if self._vector_y else mean
        if not return_var:
            return mean
        return (mean, np.sqrt(var)) if return_std else (mean, var)

    # --------------------------------------------------------------------------- marginal likelihood

    @property
    def theta(self) -> np.ndarray:
        """Current log hyper-parameters ``[kernel_.theta, log σ_n²]``, shape (p + 1,)."""
        return np.append(self.kernel_.theta, np.log(self.noise_variance_))

    def log_marginal_likelihood(self, theta=None, return_gradient: bool = False):
        """Log evidence ``log p(y | X, θ) = -½ yᵀ K_y⁻¹ y - ½ log|K_y| - n/2 log 2π`` (eq. 6, log form eq. 7).

        ``K_y = K + (σ_n² + jitter) I``. Eq. 6 as printed has ``|K|^{-n/2}``; the normalised Gaussian has
        ``|K|^{-1/2}``, which is what eq. 7 (the log form) and this function use. With k output columns the
        log likelihoods of the columns are summed. The gradient is eq. 7,
        ``∂/∂θ_j = ½ tr((α αᵀ - K_y⁻¹) ∂K_y/∂θ_j)``, ``α = K_y⁻¹ y``.

        Parameters
        ----------
        theta : array_like, shape (p + 1,), optional
            Log hyper-parameters ``[kernel log-params, log σ_n²]``; default the fitted ones (``self.theta``).
        return_gradient : bool
            Also return the gradient with respect to ``theta``.

        Returns
        -------
        lml : float
        gradient : ndarray, shape (p + 1,)
            Only if ``return_gradient``.

        Raises
        ------
        RuntimeError
            Before ``fit``.
        """
        if self._X is None:
            raise RuntimeError("log_marginal_likelihood needs training data: call fit first")
        theta = self.theta if theta is None else np.asarray(theta, dtype=float)
        if theta.shape != (self.kernel_.n_params + 1,):
            raise ValueError(f"theta must have shape ({self.kernel_.n_params + 1},), got {theta.shape}")
        kernel = self.kernel_.with_theta(theta[:-1])
        noise = float(np.exp(theta[-1]))
        if not return_gradient:
            K = kernel(self._X, self._X)
            K[np.diag_indices_from(K)] += noise
            L, _ = jittered_cholesky(K, self.jitter)
            return self._lml_from_factor(L, cho_solve((L, True), self._y, check_finite=False))
        K, dK = kernel.value_and_gradient(self._X)
        K = K.copy()
        K[np.diag_indices_from(K)] += noise
        L, _ = jittered_cholesky(K, self.jitter)
        alpha = cho_solve((L, True), self._y, check_finite=False)
        lml = self._lml_from_factor(L, alpha)
        K_inv, info = lapack.dpotri(L, lower=1)
        if info != 0:
            raise LinAlgError(f"dpotri failed with info={info}")
        K_inv = np.tril(K_inv) + np.tril(K_inv, -1).T
        W = alpha @ alpha.T - alpha.shape[1] * K_inv  # Σ_columns α αᵀ - k K_y⁻¹
        grad = np.empty(theta.size)
        grad[:-1] = 0.5 * dK.reshape(dK.shape[0], -1) @ W.ravel()
        grad[-1] = 0.5 * noise * np.trace(W)
        return lml, grad

    def _lml_from_factor(self, L: np.ndarray, alpha: np.ndarray) -> float:
        n, k = self._y.shape
        return float(-0.5 * np.sum(self._y * alpha) - k * np.sum(np.log(np.diag(L)))
                     - 0.5 * n * k * np.log(2 * np.pi))

    def _optimise(self) -> tuple[Kernel, float]:
        """Maximise eq. 6 from the current hyper-parameters and ``n_restarts`` random starts (L-BFGS-B)."""
        low, high = self.log_bounds
        start = np.clip(np.append(self.kernel.theta, np.log(self.noise_variance)), low, high)
        starts = [start] + [self.rng.uniform(low, high, start.size) for _ in range(self.n_restarts)]

        def negative(theta: np.ndarray) -> tuple[float, np.ndarray]:
            try:
                lml, grad = self.log_marginal_likelihood(theta, return_gradient=True)
            except LinAlgError:
                return np.inf, np.zeros_like(theta)
            return -lml, -grad

        best_theta, best_value = None, np.inf
        for theta0 in starts:
            result = minimize(negative, theta0, jac=True, method="L-BFGS-B", bounds=[(low, high)] * start.size)
            if np.isfinite(result.fun) and result.fun < best_value:
                best_theta, best_value = result.x, float(result.fun)
        if best_theta is None:
            raise RuntimeError("hyper-parameter optimisation failed from every start (no finite likelihood)")
        return self.kernel.with_theta(best_theta[:-1]), float(np.exp(best_theta[-1]))

    @property
    def n_samples(self) -> int:
        """Number of training samples (0 before ``fit``)."""
        return 0 if self._X is None else self._X.shape[0]


def fit_lengthscales(kernel: SEARD, X, y, noise_variance: float = 1e-2) -> SEARD:
    """``kernel`` with its length-scales replaced by those that maximise the log marginal likelihood (eq. 6–7) of a
    zero-mean GP on ``(X, y)``.

    The GP's signal variance and noise variance are optimised with the length-scales (L-BFGS-B from ``kernel``'s
    hyper-parameters and ``noise_variance``, no random restarts: :class:`GaussianProcess`); only the length-scales
    are kept, so the returned kernel has ``kernel``'s signal variance. The GP is zero-mean as CrKR is.

    Parameters
    ----------
    kernel : SEARD
        The starting kernel, (D,) length-scales [input units].
    X : array_like, shape (n, D)
        Inputs.
    y : array_like, shape (n,)
        Outputs of one dimension.
    noise_variance : float
        The starting observation noise variance σ_n² [output units²].

    Returns
    -------
    SEARD
        ``SEARD(kernel.variance, fitted length-scales)``.
    """
    if not isinstance(kernel, SEARD):
        raise TypeError(f"kernel must be a SEARD, got {type(kernel).__name__}")
    gp = GaussianProcess(kernel, noise_variance=noise_variance, optimize=True, n_restarts=0).fit(X, y)
    return SEARD(kernel.variance, gp.kernel_.lengthscales)
