"""The discrete DMP of Ijspeert et al. (eq. 9–13): imitation from one demonstration, generalisation to a new
start, goal and duration.

The functional core is shared with the hitting DMP (:mod:`rskills.primitives.hitting_dmp`): the forcing term
(eq. 11), locally weighted regression (eq. 12–13) and the explicit-Euler integration of the transformation
system. The integration is exact to rounding against a per-step Euler loop but runs as a second-order IIR
filter (``scipy.signal.lfilter``): with the phase, forcing term and goal precomputed for every step, the Euler
recursion on ``(y, v)`` is linear and time-invariant with a known input.
"""

from __future__ import annotations

import math
from typing import Self

import numpy as np
from numpy.typing import ArrayLike

from rskills.primitives.basis import GaussianBasis
from rskills.primitives.canonical import phase
from rskills.primitives.trajectory import Trajectory, per_dof

_MIN_EXPONENT = -700.0
"""Floor of the Gaussians' exponent: ``exp(-700) ≈ 1e-304`` is still a normal float. Exponents in
(-745, -708) give subnormal results, which ``numpy.exp`` computes about 15 times slower."""

_CUTOFF = 60.0
"""A Gaussian whose exponent exceeds this over a whole block of samples is left out: ``exp(-60) ≈ 9e-27``,
next to a normalising sum of at least ~0.5 inside the span of the centres."""

_BLOCK = 48
"""Samples per block in :func:`normalised_basis_sums`."""


def normalised_basis_sums(basis: GaussianBasis, z: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """``Σ_i ψ_i(z) w_i / Σ_i ψ_i(z)`` (eq. 11 without ξ), for every phase sample and DOF at once.

    Equal to ``basis(z) @ weights / basis(z).sum(1)`` to ~1e-26 relative, computed in blocks of consecutive
    samples, each over only the Gaussians that reach it (exponent below 60 somewhere in the block): with 100
    Gaussians over 1000 samples about a quarter of the dense work. The exponent is floored at -700 so that
    no subnormal number is formed.

    Parameters
    ----------
    basis : GaussianBasis
        The N Gaussians ψ_i in phase.
    z : ndarray, shape (T,)
        Phase samples, monotone (consecutive samples close together), within the span of the centres.
    weights : ndarray, shape (N, D)
        Weights w_i per DOF.

    Returns
    -------
    ndarray, shape (T, D)
    """
    n_samples, n_basis = z.size, basis.size
    if n_samples == 0:
        return np.zeros((0, weights.shape[1]))
    n_blocks = -(-n_samples // _BLOCK)
    length = -(-n_samples // n_blocks)
    blocks = np.concatenate([z, np.full(n_blocks * length - n_samples, z[-1])]).reshape(n_blocks, length)
    reach = np.sqrt(_CUTOFF / basis.widths)
    relevant = (basis.centres - reach <= blocks.max(axis=1)[:, None]) & (
        basis.centres + reach >= blocks.min(axis=1)[:, None]
    )
    first = relevant.argmax(axis=1)
    width = int((n_basis - relevant[:, ::-1].argmax(axis=1) - first).max())  # all N if none is relevant
    index = np.minimum(first, n_basis - width)[:, None] + np.arange(width)
    sqrt_h = np.sqrt(basis.widths)[index][:, None, :]
    x = blocks[:, :, None] * sqrt_h
    x -= basis.centres[index][:, None, :] * sqrt_h
    np.multiply(x, x, out=x)
    np.minimum(x, -_MIN_EXPONENT, out=x)
    np.negative(x, out=x)
    psi = np.exp(x, out=x)
    sums = psi @ np.hstack([weights, np.ones((n_basis, 1))])[index]  # Σψw and Σψ in one product
    return (sums[..., :-1] / sums[..., -1:]).reshape(n_blocks * length, -1)[:n_samples]


def locally_weighted_regression(
    psi: np.ndarray, s: np.ndarray, f_target: np.ndarray, ridge: float
) -> np.ndarray:
    """Forcing-term weights by locally weighted regression (eq. 12–13), all DOFs at once.

    ``w_i = sᵀ Γ_i f_target / (sᵀ Γ_i s + ridge)`` with ``Γ_i = diag(ψ_i(z_p))``.

    Parameters
    ----------
    psi : ndarray, shape (P, N)
        Unnormalised Gaussians ψ_i at the demonstration's phase samples z_p.
    s : ndarray, shape (P, D)
        Scaling term ξ(z_p) per DOF (``z (g - y0)`` for eq. 11; ``z`` for the hitting DMP).
    f_target : ndarray, shape (P, D)
        Target forcing term (eq. 10) per sample and DOF [rad].
    ridge : float
        Added to the denominator so that ``s = 0`` (a DOF whose goal equals its start) gives zero weights
        instead of a division by zero. In units of s²; 1e-10 is negligible for any moving DOF.

    Returns
    -------
    ndarray, shape (N, D)
        Weights w_i per DOF.
    """
    return psi.T @ (s * f_target) / (psi.T @ (s * s) + ridge)


def euler_transformation(
    y0: np.ndarray,
    yd0: np.ndarray,
    goal: np.ndarray,
    u: np.ndarray,
    alpha_y: float,
    beta_y: float,
    tau: float,
    dt: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Explicit-Euler integration of the transformation system ``τ v̇ = α_y(β_y(g - y) - v) + u``, ``τ ẏ = v``.

    This is eq. 9 with ``u = f(z)``, and eq. 14 with ``u = α_y ġ τ + g̈ τ² + η f(z)``. One step is
    ``x_{k+1} = x_k + dt ẋ(x_k, t_k)`` for ``x = (y, v)``. With ``a = dt/τ`` and the known input
    ``c_k = a (α_y β_y g_k + u_k)`` it is the LTI recursion ``x_{k+1} = A x_k + (0, c_k)``,
    ``A = [[1, a], [-a α_y β_y, 1 - a α_y]]``. By Cayley–Hamilton both y and v obey
    ``y_n = tr(A) y_{n-1} - det(A) y_{n-2} + a c_{n-2}``, which ``scipy.signal.lfilter`` solves from the
    exact first two samples; v follows from ``v_k = (y_{k+1} - y_k)/a``. The result equals the per-step loop
    to rounding (~1e-13 over 1000 steps).

    Parameters
    ----------
    y0, yd0 : ndarray, shape (D,)
        Start position [rad] and velocity [rad/s].
    goal : ndarray, shape (K + 1, D)
        Goal position g at every sample time ``t_k = k dt`` [rad].
    u : ndarray, shape (K + 1, D)
        Input u at every sample time [rad].
    alpha_y, beta_y : float
        Gains of the transformation system.
    tau : float
        Temporal scaling τ [s].
    dt : float
        Euler step [s].

    Returns
    -------
    q, qd, qdd : ndarray, shape (K + 1, D) each
        Positions [rad], velocities ``v/τ`` [rad/s] and accelerations ``τ v̇ / τ²`` [rad/s²]; ``qdd[k]`` is
        evaluated at the state of sample k.
    """
    n = goal.shape[0]
    a = dt / tau
    ab = alpha_y * beta_y
    c = a * (ab * goal + u)
    y = np.empty_like(goal)
    v = np.empty_like(goal)
    y[0] = y0
    v[0] = tau * yd0
    if n > 1:
        y[1] = y[0] + a * v[0]
        v[1] = v[0] - a * ab * y[0] - a * alpha_y * v[0] + c[0]
    if n > 2:
        # Imported here: scipy.signal adds ~0.08 s of import to every job without a DMP (a sweep job).
        from scipy.signal import lfilter

        trace, det = 2.0 - a * alpha_y, 1.0 - a * alpha_y + a * a * ab
        # Direct-form-II-transposed state that continues the recursion of y from samples 0 and 1.
        state = np.stack([trace * y[1] - det * y[0], -det * y[1]])
        y[2:] = lfilter(np.array([1.0]), np.array([1.0, -trace, det]), a * c[:-2], axis=0, zi=state)[0]
        # The Euler step of y, y_{k+1} = y_k + a v_k, gives v back; the last v takes one more step.
        np.subtract(y[2:], y[1:-1], out=v[1:-1])
        v[1:-1] /= a
        v[-1] = (1.0 - a * alpha_y) * v[-2] - a * ab * y[-2] + c[-2]
    tau_vdot = alpha_y * (beta_y * (goal - y) - v) + u
    return y, v / tau, tau_vdot / (tau * tau)


def step_count(duration: float, dt: float, t_end: float | None) -> tuple[float, int]:
    """Check the timing of a rollout and return ``(t_end, K)``: samples ``t_k = k dt``, ``k = 0..K``.

    K is the smallest count with ``K dt ≥ t_end`` (up to 1e-9 dt), so the last sample is at or just after
    ``t_end``; when ``duration`` is a multiple of dt the goal time is a sample.

    Raises
    ------
    ValueError
        If duration or dt is not positive and finite, dt is not smaller than duration, or
        ``t_end < duration``.
    """
    if not (math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be positive and finite, got {duration}")
    if not (math.isfinite(dt) and 0 < dt < duration):
        raise ValueError(f"dt must be positive and smaller than the duration {duration}, got {dt}")
    t_end = duration if t_end is None else float(t_end)
    if not (math.isfinite(t_end) and t_end >= duration):
        raise ValueError(f"t_end must be finite and at least the duration {duration}, got {t_end}")
    return t_end, math.ceil(t_end / dt - 1e-9)


class ForcingTermPrimitive:
    """What the DMP (eq. 9) and the hitting DMP (eq. 14) share: gains, a basis in phase, weights fitted to one
    demonstration by locally weighted regression (eq. 12), and the forcing term of eq. 11.

    Subclasses define :meth:`target_forcing` (eq. 10 for the DMP) and ``rollout``.

    Parameters
    ----------
    n_basis : int
        Number N of Gaussians in phase (thesis: 100).
    alpha_y : float
        Gain α_y (thesis code: 15; the script of the thesis's figures: 50).
    beta_y : float, optional
        Gain β_y; ``α_y / 4`` (critical damping) by default.
    alpha_z : float
        Decay rate of the canonical system (thesis: 4).
    ridge : float
        Regulariser of the regression's denominator (eq. 12), see :func:`locally_weighted_regression`.

    Attributes
    ----------
    basis_ : GaussianBasis
        The N Gaussians in phase (eq. 11).
    weights_ : ndarray, shape (N, D)
        Forcing-term weights, after :meth:`fit`.
    tau_demo_ : float
        Demonstrated duration [s], after :meth:`fit`.
    y0_demo_, g_demo_ : ndarray, shape (D,)
        Demonstrated start and final positions [rad], after :meth:`fit`.
    v0_demo_, gd_demo_ : ndarray, shape (D,)
        Demonstrated start and final velocities [rad/s], after :meth:`fit`.
    """

    def __init__(
        self,
        n_basis: int = 100,
        alpha_y: float = 15.0,
        beta_y: float | None = None,
        alpha_z: float = 4.0,
        ridge: float = 1e-10,
    ) -> None:
        self.n_basis = int(n_basis)
        self.alpha_y = float(alpha_y)
        self.beta_y = self.alpha_y / 4.0 if beta_y is None else float(beta_y)
        self.alpha_z = float(alpha_z)
        self.ridge = float(ridge)
        for name, value in (("alpha_y", self.alpha_y), ("beta_y", self.beta_y), ("alpha_z", self.alpha_z)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be positive and finite, got {value}")
        if not (math.isfinite(self.ridge) and self.ridge >= 0):
            raise ValueError(f"ridge must be non-negative and finite, got {self.ridge}")
        self.basis_ = GaussianBasis.in_phase(self.n_basis, self.alpha_z)

    @property
    def fitted(self) -> bool:
        """Whether :meth:`fit` has been called."""
        return hasattr(self, "weights_")

    def _require_fit(self) -> None:
        if not self.fitted:
            raise RuntimeError(f"{type(self).__name__} has no demonstration yet: call fit(demo) first")

    def target_forcing(self, demo: Trajectory, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Target forcing term and scaling term ξ at the demonstration's samples, shape (P, D) each."""
        raise NotImplementedError

    def fit(self, demo: Trajectory) -> Self:
        """Learn the forcing-term weights from one demonstration (eq. 10–13), every DOF at once.

        Parameters
        ----------
        demo : Trajectory
            The demonstration: times (P,) [s], positions, velocities and accelerations (P, D). Its first
            and last samples are the demonstrated start and goal; its duration is the demonstrated τ.

        Returns
        -------
        self
        """
        if not isinstance(demo, Trajectory):
            raise TypeError(f"fit() needs a Trajectory, got {type(demo).__name__}")
        z = phase(demo.t - demo.t[0], demo.duration, self.alpha_z)
        f_target, xi = self.target_forcing(demo, z)
        self.weights_ = locally_weighted_regression(self.basis_(z), xi, f_target, self.ridge)
        self.tau_demo_ = demo.duration
        self.y0_demo_, self.g_demo_ = demo.q[0].copy(), demo.q[-1].copy()
        self.v0_demo_, self.gd_demo_ = demo.qd[0].copy(), demo.qd[-1].copy()
        return self

    def forcing(self, t: np.ndarray, tau: float) -> np.ndarray:
        """``Σψ_i w_i / Σψ_i · z`` (eq. 11) at times ``t`` [s] of a movement of duration τ [s], zero after τ.

        The amplitude factor of ξ (``g - y0`` for eq. 11, η for eq. 14) is left to the caller.

        Returns
        -------
        ndarray, shape (T, D)
        """
        self._require_fit()
        t = np.asarray(t, dtype=float)
        active = t <= tau * (1 + 1e-12)
        z = phase(t[active], tau, self.alpha_z)
        out = np.zeros((t.size, self.weights_.shape[1]))
        out[active] = normalised_basis_sums(self.basis_, z, self.weights_) * z[:, None]
        return out


class DMP(ForcingTermPrimitive):
    """Discrete dynamic movement primitive (Ijspeert et al.; eq. 9–13), one phase shared by D DOFs.

    ``τ v̇ = α_y(β_y(g - y) - v) + f(z)``, ``τ ẏ = v``, ``τ ż = -α_z z``, with the forcing term
    ``f(z) = Σψ_i(z) w_i / Σψ_i(z) · ξ(z)``, ``ξ(z) = z (g - y0)`` (eq. 11): a new start or goal scales the
    forcing term by the ratio of the new to the demonstrated amplitude. A DOF whose demonstrated goal equals
    its start has ξ = 0 and gets zero weights (the ridge of eq. 12): it then moves as a plain spring-damper.

    Parameters and attributes: see :class:`ForcingTermPrimitive`.
    """

    def target_forcing(self, demo: Trajectory, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Target forcing term (eq. 10) and scaling term ξ (eq. 11) at the demonstration's samples.

        ``f_target = τ² d̈ - α_y(β_y(g - d) - τ ḋ)``, ``ξ = z (g - d(0))``, with ``g = d(t_end)`` and τ the
        demonstrated duration.

        Returns
        -------
        f_target, xi : ndarray, shape (P, D) each
        """
        tau = demo.duration
        goal = demo.q[-1]
        f_target = tau**2 * demo.qdd - self.alpha_y * (self.beta_y * (goal - demo.q) - tau * demo.qd)
        return f_target, z[:, None] * (goal - demo.q[0])

    def rollout(
        self,
        y0: ArrayLike,
        g: ArrayLike,
        duration: float,
        dt: float = 0.001,
        t_end: float | None = None,
        *,
        v0: ArrayLike = 0.0,
    ) -> Trajectory:
        """Execute the primitive from ``y0`` to ``g`` in ``duration`` seconds (eq. 9, explicit Euler).

        Parameters
        ----------
        y0, g : float or array_like, shape (D,)
            Start and goal positions [rad]; a scalar applies to every DOF.
        duration : float
            Movement duration τ [s] (the demonstration's for an unscaled reproduction).
        dt : float
            Euler step and sample spacing [s].
        t_end : float, optional
            Integrate until ``t_end ≥ duration`` [s]. After τ the forcing term is off and the system settles
            on g.
        v0 : float or array_like, shape (D,)
            Start velocity [rad/s]; 0 by default.

        Returns
        -------
        Trajectory
            Samples at ``t_k = k dt`` [s], k = 0..K with ``K dt ≥ t_end``.

        Raises
        ------
        RuntimeError
            Before :meth:`fit`.
        ValueError
            For a start, goal or velocity of the wrong shape, or bad timing (see :func:`step_count`).
        """
        self._require_fit()
        dofs = self.weights_.shape[1]
        y0 = per_dof("y0", y0, dofs)
        g = per_dof("g", g, dofs)
        v0 = per_dof("v0", v0, dofs)
        t_end, n_steps = step_count(duration, dt, t_end)
        t = np.arange(n_steps + 1) * dt
        u = self.forcing(t, duration) * (g - y0)
        goal = np.broadcast_to(g, u.shape)
        q, qd, qdd = euler_transformation(y0, v0, goal, u, self.alpha_y, self.beta_y, duration, dt)
        return Trajectory(t, q, qd, qdd)
