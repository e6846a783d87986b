"""The ball tracker (thesis Section VIII): an extended Kalman filter on filterpy, with a Mahalanobis
validation gate, resets, a line-fit initialisation and bounce-aware prediction."""

from __future__ import annotations

import math
import numbers
from collections import deque
from enum import StrEnum

import numpy as np
from filterpy.kalman import ExtendedKalmanFilter
from scipy.stats import chi2

from rskills.perception.ball_model import (
    DT,
    GRAVITY,
    K_D,
    SCHEMES,
    Table,
    acceleration,
    predict_path,
    step_with_bounce,
)

GATE_CHI2 = float(chi2.ppf(0.9999, 3))
"""Default gate on the squared Mahalanobis distance of a 3-D innovation: χ²₃ quantile 0.9999 (≈ 21.1)."""
GATE_THESIS = 100.0**2
"""The thesis code's (very loose) gate on the squared Mahalanobis distance."""
INITIAL_COVARIANCE_THESIS = 1e5**2
"""The thesis code's P₀ = (1e5)² I (not the default: the line fit gives a consistent covariance)."""
DEFAULT_TABLE = Table()
"""A table top at 0.76 m, unbounded in x and y, with the thesis's restitution (set the real one)."""
H = np.hstack([np.eye(3), np.zeros((3, 3))])
"""Measurement matrix: the mocap measures the position, ``z = H x``."""


class TrackStatus(StrEnum):
    """What one :meth:`BallEKF.update` did with its measurement."""

    NO_ESTIMATE = "no_estimate"
    """No measurement yet (or only dropouts): there is no estimate."""
    INITIALISING = "initialising"
    """The measurement was buffered for the line-fit initialisation; no estimate yet."""
    TRACKING = "tracking"
    """The measurement passed the gate (or completed the initialisation) and updated the estimate."""
    DROPOUT = "dropout"
    """No measurement (NaN): the estimate was predicted to this time only."""
    REJECTED = "rejected"
    """The measurement failed the gate; the estimate was predicted only."""
    RESET = "reset"
    """Too many rejections in a row: the estimate was dropped and initialisation restarts from the
    rejected run (it may succeed at once, then ``has_estimate`` is true again)."""


class NoEstimateError(RuntimeError):
    """The tracker was asked for an estimate it does not have (no or too few measurements)."""


class _Filter(ExtendedKalmanFilter):
    """filterpy's EKF whose state prediction is the (nonlinear) ball model, not ``F x``."""

    def predict_x(self, u=0):
        self.x = self.next_x


def _mahalanobis2(y: list[float], s: list[float]) -> float:
    """``yᵀ S⁻¹ y`` for a 3-vector and a symmetric positive-definite 3×3 ``S`` (row-major), by its adjugate
    (floats: the gate is evaluated at every frame)."""
    a, b, c, _, e, f, _, _, i = s
    cof = (e * i - f * f, c * f - b * i, b * f - c * e, a * i - c * c, b * c - a * f, a * e - b * b)
    det = a * cof[0] + b * cof[1] + c * cof[2]
    if not det > 0.0:
        raise np.linalg.LinAlgError(f"innovation covariance is not positive definite: {s}")
    x, y2, z = y
    quad = (cof[0] * x * x + cof[3] * y2 * y2 + cof[5] * z * z
            + 2.0 * (cof[1] * x * y2 + cof[2] * x * z + cof[4] * y2 * z))
    return quad / det


def _hx(x: np.ndarray) -> np.ndarray:
    return x[:3]


def _hjacobian(x: np.ndarray) -> np.ndarray:
    return H


def _count(name: str, value, minimum: int) -> int:
    """``value`` as an int ≥ ``minimum`` (a float such as 2.5, or a bool, is refused), else ValueError."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def _stds(name: str, value, size: int, zero_allowed: bool) -> np.ndarray:
    """Standard deviations ``value`` (a scalar or shape (size,)) as a finite array (size,) > 0 (or ≥ 0)."""
    try:
        std = np.broadcast_to(np.asarray(value, dtype=float), (size,))
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number or an array of shape ({size},), got {value!r}") from None
    if not np.all(np.isfinite(std)) or np.any(std < 0 if zero_allowed else std <= 0):
        raise ValueError(f"{name} must be finite and {'>=' if zero_allowed else '>'} 0, got {value!r}")
    return std


class BallEKF:
    """Track a ball from timestamped position measurements.

    State ``x = [p, v]`` (6-D, robot frame, m and m/s); see :mod:`rskills.perception.ball_model` for why
    the thesis's acceleration is not a state. Process model: :func:`~rskills.perception.ball_model.
    step_with_bounce` in steps of at most ``dt``; covariance through its exact Jacobian.

    Parameters
    ----------
    dt : float
        Longest model step [s]; a longer gap between measurements is split into equal steps ≤ ``dt``.
    measurement_std : float or array_like, shape (3,)
        Measurement noise R = diag(std²) [m], each > 0 (R is inverted; default 2 mm, the default of
        ``MotionCapture``; the thesis used 1 mm).
    process_std : float or array_like, shape (6,)
        Process noise Q = diag(std²) per step of ``dt`` (scaled by the step's length) [m, m/s], each ≥ 0
        (thesis: 1e-3).
    gate : float
        Threshold on the squared Mahalanobis distance of the innovation (default ``GATE_CHI2``;
        ``GATE_THESIS`` is the thesis's 100²).
    max_rejections : int
        Reset after more than this many rejections in a row (thesis: 4), ≥ 0.
    init_samples : int
        Measurements for the line-fit initialisation (thesis: 5), an integer ≥ 2.
    table : Table or None
        Bounce surface in the tracker's frame (default ``DEFAULT_TABLE``); ``None`` for no bounces.
    gravity, drag : float
        g [m/s²] and k_D [1/m].
    initial_covariance : float or None
        ``None``: the line fit's covariance; a number c: P₀ = c I (e.g. ``INITIAL_COVARIANCE_THESIS``).
    scheme : {"midpoint", "thesis"}
        Discretisation of the flight (``ball_model.SCHEMES``); the thesis's Euler step drifts ≈ 2 cm in a
        0.5 s look-ahead.
    bounce_std : float
        Extra velocity process noise [m/s] added in a step with a bounce: the reflection model ignores the spin
        and friction of the contact, so the filter should trust it less there (0 = the thesis's model).

    Raises
    ------
    ValueError
        Naming the argument: a ``dt`` or ``gate`` not > 0, a ``measurement_std`` not finite and > 0 (or not of
        shape (3,)), a ``process_std`` not finite and ≥ 0, a ``bounce_std`` < 0, an ``init_samples`` that is not
        an integer ≥ 2 or a ``max_rejections`` that is not an integer ≥ 0.
    """

    def __init__(self, *, dt: float = DT, measurement_std=0.002, process_std=1e-3, gate: float = GATE_CHI2,
                 max_rejections: int = 4, init_samples: int = 5, table: Table | None = DEFAULT_TABLE,
                 gravity: float = GRAVITY, drag: float = K_D, initial_covariance: float | None = None,
                 scheme: str = "midpoint", bounce_std: float = 0.0):
        if not dt > 0:
            raise ValueError(f"dt must be > 0, got {dt}")
        if not gate > 0:
            raise ValueError(f"gate must be > 0, got {gate}")
        init_samples, max_rejections = _count("init_samples", init_samples, 2), _count("max_rejections",
                                                                                   max_rejections, 0)
        self.dt, self.gate, self.max_rejections, self.init_samples = dt, gate, max_rejections, init_samples
        self.table = table
        if scheme not in SCHEMES:
            raise ValueError(f"scheme must be one of {SCHEMES}, got {scheme!r}")
        self.gravity, self.drag, self.initial_covariance, self.scheme = gravity, drag, initial_covariance, scheme
        if not bounce_std >= 0:
            raise ValueError(f"bounce_std must be >= 0, got {bounce_std}")
        self.Q_bounce = np.diag([0.0, 0.0, 0.0] + [bounce_std**2] * 3)
        self.R = np.diag(_stds("measurement_std", measurement_std, 3, zero_allowed=False) ** 2)
        self.Q = np.diag(_stds("process_std", process_std, 6, zero_allowed=True) ** 2)
        self._R_inv = np.linalg.inv(self.R)
        self._kf = _Filter(dim_x=6, dim_z=3)
        self._kf.R = self.R.copy()
        self._time: float | None = None
        self._has_estimate = False
        self._buffer: deque = deque()
        self._rejected_run: list = []
        self._count = 0
        self.status = TrackStatus.NO_ESTIMATE
        self.last_mahalanobis2 = math.nan
        """Squared Mahalanobis distance of the last update's measurement (NaN if it was not gated)."""
        self.initialisations: list[tuple[int, ...]] = []
        """Update indices (0-based call number) of the measurements each initialisation used."""
        self.discarded: list[int] = []
        """Update indices of buffered measurements the initialisation discarded as inconsistent."""

    # ------------------------------------------------------------------------------------------ estimate

    @property
    def has_estimate(self) -> bool:
        return self._has_estimate

    @property
    def time(self) -> float | None:
        """Time of the last update [s] (None before the first)."""
        return self._time

    def _require(self) -> None:
        if not self._has_estimate:
            raise NoEstimateError(f"no estimate yet (status {self.status.value}): the tracker needs "
                                  f"{self.init_samples} consistent measurements first")

    @property
    def state(self) -> np.ndarray:
        """Estimate ``[p, v]`` at :attr:`time`, shape (6,) [m, m/s]; NoEstimateError if there is none."""
        self._require()
        return self._kf.x[:, 0].copy()

    @property
    def covariance(self) -> np.ndarray:
        """Covariance of :attr:`state`, shape (6, 6)."""
        self._require()
        return self._kf.P.copy()

    @property
    def acceleration(self) -> np.ndarray:
        """``a(v)`` of the estimate, shape (3,) [m/s²] (the thesis's third state block)."""
        return acceleration(self.state[3:], self.gravity, self.drag)

    # -------------------------------------------------------------------------------------------- update

    def update(self, time: float, measurement) -> TrackStatus:
        """Advance to ``time`` and use the measurement if it passes the gate.

        Parameters
        ----------
        time : float
            Time stamp [s], not earlier than the previous one (equal: a second detection in a frame).
        measurement : array_like, shape (3,) or (3, 1)
            Measured position [m]; any NaN means no detection (dropout: predict only).

        Returns
        -------
        TrackStatus

        Raises
        ------
        ValueError
            If ``time`` is earlier than the previous update's (both are named), not finite, or the
            measurement has the wrong shape or an infinite entry.
        """
        t = float(time)
        if not math.isfinite(t):
            raise ValueError(f"measurement time must be finite, got {time}")
        if self._time is not None and t < self._time:
            raise ValueError(f"measurements out of time order: t = {t} s after t = {self._time} s")
        z = self._as_measurement(measurement)
        index = self._count
        self._count += 1
        self.last_mahalanobis2 = math.nan
        if self._has_estimate:
            self._predict_to(t)
        self._time = t
        if z is None:
            self.status = TrackStatus.DROPOUT if self._has_estimate else self.status
            return self.status
        if not self._has_estimate:
            self._buffer.append((index, t, z))
            self.status = TrackStatus.TRACKING if self._try_initialise() else TrackStatus.INITIALISING
            return self.status
        self.status = self._gated_update(index, t, z)
        return self.status

    @staticmethod
    def _as_measurement(measurement) -> np.ndarray | None:
        """``measurement`` as a (3, 1) column (filterpy's shape: a (3,) z broadcasts x to (6, 3)), or None."""
        z = np.asarray(measurement, dtype=float)
        if z.shape not in ((3,), (3, 1), (1, 3)):
            raise ValueError(f"a measurement must have shape (3,) or (3, 1), got {z.shape}")
        z = z.reshape(3, 1)
        if np.isfinite(z).all():
            return z
        if np.isnan(z).any():
            return None
        raise ValueError(f"a measurement must be finite or NaN (dropout), got {z.ravel().tolist()}")

    def _gated_update(self, index: int, t: float, z: np.ndarray) -> TrackStatus:
        kf = self._kf
        d2 = _mahalanobis2((z - kf.x[:3]).ravel().tolist(), (kf.P[:3, :3] + self.R).ravel().tolist())
        self.last_mahalanobis2 = d2
        if d2 <= self.gate:
            kf.update(z, _hjacobian, _hx)
            self._rejected_run.clear()
            return TrackStatus.TRACKING
        self._rejected_run.append((index, t, z))
        if len(self._rejected_run) <= self.max_rejections:
            return TrackStatus.REJECTED
        self._has_estimate = False
        self._buffer = deque(self._rejected_run)
        self._rejected_run = []
        self._try_initialise()
        return TrackStatus.RESET

    def _predict_to(self, t: float) -> None:
        gap = t - self._time
        if gap <= 0.0:
            return
        n = max(1, math.ceil(gap / self.dt - 1e-9))
        h = gap / n
        kf = self._kf
        Q = self.Q if n == 1 and abs(h - self.dt) < 1e-12 else self.Q * (h / self.dt)
        for _ in range(n):
            x, kf.F, bounced = step_with_bounce(kf.x[:, 0], h, self.table, self.gravity, self.drag, self.scheme)
            kf.next_x = x.reshape(6, 1)
            kf.Q = Q + self.Q_bounce if bounced else Q
            kf.predict()

    # ---------------------------------------------------------------------------------- initialisation

    def _try_initialise(self) -> bool:
        """Line fit over the buffer once it holds ``init_samples`` measurements; on an inconsistent fit
        (a residual beyond the gate) discard the worst measurement and wait for the next."""
        while len(self._buffer) > self.init_samples:
            self.discarded.append(self._buffer.popleft()[0])
        if len(self._buffer) < self.init_samples:
            return False
        indices, times, points = zip(*self._buffer)
        state, covariance, chi2_residuals = self._line_fit(np.array(times), np.hstack(points).T)
        worst = int(np.argmax(chi2_residuals))
        if chi2_residuals[worst] > self.gate:
            self.discarded.append(indices[worst])
            del self._buffer[worst]
            return False
        if self.initial_covariance is not None:
            covariance = self.initial_covariance * np.eye(6)
        self._kf.x = state.reshape(6, 1)
        self._kf.P = covariance
        self._has_estimate = True
        self.initialisations.append(tuple(indices))
        self._buffer.clear()
        self._rejected_run = []
        return True

    def _line_fit(self, times: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position and velocity at the last time by a least-squares line through ``points`` after
        removing the model's acceleration (twice: gravity, then gravity + drag at the fitted velocity).

        Returns the state (6,), its covariance (6, 6) from R, and each sample's studentised χ² residual
        (N,), ~χ²₃ for a consistent sample.
        """
        tau = times - times[-1]
        design = np.stack([np.ones_like(tau), tau], axis=1)
        gram_inv = np.linalg.pinv(design.T @ design)
        solve = gram_inv @ design.T
        accel = np.array([0.0, 0.0, -self.gravity])
        for _ in range(2):
            target = points - 0.5 * tau[:, None] ** 2 * accel
            coef = solve @ target  # (2, 3): position, velocity at times[-1]
            accel = acceleration(coef[1], self.gravity, self.drag)
        residuals = target - design @ coef
        # Studentised: a residual's variance is (1 - h) R, h the sample's leverage; this also makes the
        # worst sample the outlier when one is at the end of the window (where it drags the line along).
        leverage = np.einsum("ni,ij,nj->n", design, gram_inv, design)
        chi2_residuals = np.einsum("ni,ij,nj->n", residuals, self._R_inv, residuals) / (1.0 - leverage)
        covariance = np.kron(gram_inv, self.R)
        return coef.ravel(), covariance, chi2_residuals

    # -------------------------------------------------------------------------------------- look-ahead

    def predict_ahead(self, horizon: float = 0.5, dt: float | None = None
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Predict the ball ``horizon`` ahead through bounces (Fig. 11), without changing the filter.

        Parameters
        ----------
        horizon : float
            How far ahead [s].
        dt : float, optional
            Prediction step [s] (default: the filter's).

        Returns
        -------
        times : ndarray, shape (K,)
            Absolute times of the predictions [s], the last at ``time + horizon``.
        positions : ndarray, shape (K, 3)
            Predicted positions [m].
        covariances : ndarray, shape (K, 3, 3)
            Their covariances [m²] (state covariance propagated with the Jacobian and Q).
        """
        self._require()
        step = self.dt if dt is None else dt
        offsets, states, jacobians = predict_path(self._kf.x[:, 0], horizon, step, self.table, self.gravity,
                                                  self.drag, self.scheme, return_jacobians=True)
        steps = np.diff(offsets, prepend=0.0)
        covariance = self._kf.P
        covariances = np.empty((offsets.size, 3, 3))
        for k, jac in enumerate(jacobians):
            covariance = jac @ covariance @ jac.T + self.Q * (steps[k] / self.dt)
            covariances[k] = covariance[:3, :3]
        return self._time + offsets, states[:, :3], covariances
