"""Demonstrations: the thesis's test signal and 6-DOF swing, smoothing and differentiation (Section VI.F),
resampling."""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline

from rskills.primitives.trajectory import Trajectory, as_samples


def thesis_demonstration(dt: float = 0.001, duration: float = 1.0) -> Trajectory:
    """The thesis's 1-DOF test demonstration ``d(t) = 2t² + cos(4πt)(1 - t) - 1``, ``t ∈ [0, duration)``.

    Returns the analytic positions, velocities and accelerations, shape (T, 1) each, T = duration/dt.
    """
    if not dt > 0 or not duration > dt:
        raise ValueError(f"need 0 < dt < duration, got dt={dt}, duration={duration}")
    t = np.arange(round(duration / dt)) * dt
    w = 4 * np.pi
    q = 2 * t**2 + np.cos(w * t) * (1 - t) - 1
    qd = 4 * t - w * np.sin(w * t) * (1 - t) - np.cos(w * t)
    qdd = 4 - w**2 * np.cos(w * t) * (1 - t) + 2 * w * np.sin(w * t)
    return Trajectory(t, q[:, None], qd[:, None], qdd[:, None])


SWING_HOME = (0.0, 0.52, 0.82, -0.2, 0.0, 0.09)
"""Home pose [rad] of the thesis code's artificial swing (the BioRob's home pose)."""
SWING_PREPARE = (-0.14, 0.52, 0.82, 0.1645, 0.0, -0.0353)
"""Backswing pose [rad] of the artificial swing."""
SWING_HIT = (0.17, 0.47, 0.86, -0.0822, 0.0, 0.1058)
"""Hitting pose [rad] of the artificial swing."""
SWING_VIA_TIMES = (0.0, 0.01, 0.02, 0.1, 0.5, 0.51, 0.52)
"""The artificial swing's via times [s]: home ×3, prepare, hit ×3 (docs/reference-values.md)."""


def swing_demonstration(dt: float = 0.001, duration: float = 0.5) -> Trajectory:
    """The thesis code's artificial 6-DOF swing: a least-squares 5th-order polynomial per joint through the via
    poses (home ×3, prepare, hit ×3 at :data:`SWING_VIA_TIMES`), sampled every ``dt`` over ``[0, duration]`` with
    its exact derivatives; q, q̇, q̈ (T, 6) [rad, rad/s, rad/s²]."""
    poses = np.array([SWING_HOME, SWING_HOME, SWING_HOME, SWING_PREPARE, SWING_HIT, SWING_HIT, SWING_HIT])
    t = np.arange(round(duration / dt) + 1) * dt
    q, qd, qdd = (np.empty((t.size, poses.shape[1])) for _ in range(3))
    for j in range(poses.shape[1]):
        poly = np.polynomial.Polynomial.fit(SWING_VIA_TIMES, poses[:, j], 5)
        q[:, j], qd[:, j], qdd[:, j] = poly(t), poly.deriv(1)(t), poly.deriv(2)(t)
    return Trajectory(t, q, qd, qdd)


def _uniform_step(t: np.ndarray) -> float:
    steps = np.diff(t)
    if t.ndim != 1 or t.size < 2:
        raise ValueError(f"demonstration times must have shape (T,), T >= 2, got {t.shape}")
    if not np.allclose(steps, steps[0], rtol=1e-6, atol=1e-12) or steps[0] <= 0:
        raise ValueError("demonstration times must be uniformly spaced and increasing; resample() first")
    return float(steps[0])


def differentiate(t: np.ndarray, q: np.ndarray, window: int | None = 201, order: int = 5) -> Trajectory:
    """Demonstration velocities and accelerations from sampled positions.

    Parameters
    ----------
    t : ndarray, shape (T,)
        Uniformly spaced sample times [s].
    q : ndarray, shape (T,) or (T, D)
        Demonstrated positions [rad].
    window : int or None
        Savitzky–Golay window length in samples (odd). The positions are smoothed and differentiated with
        ``scipy.signal.savgol_filter`` (Fig. 8). ``None`` differentiates the raw positions with second-order
        finite differences (``numpy.gradient``), which amplifies noise by 1/dt per derivative.
    order : int
        Polynomial order of the Savitzky–Golay filter, less than ``window``.

    Returns
    -------
    Trajectory
        Positions (smoothed when ``window`` is set), velocities [rad/s] and accelerations [rad/s²].

    Raises
    ------
    ValueError
        For NaN or infinite samples (naming the first), non-uniform times, or a demonstration shorter than
        the window.
    """
    t = np.asarray(t, dtype=float)
    positions = as_samples("demonstration positions", q, t.size if t.ndim == 1 else None)
    dt = _uniform_step(t)
    if window is None:
        qd = np.gradient(positions, dt, axis=0, edge_order=2)
        return Trajectory(t, positions, qd, np.gradient(qd, dt, axis=0, edge_order=2))
    if window % 2 == 0 or window <= order:
        raise ValueError(f"the smoothing window must be odd and longer than the order {order}, got {window}")
    if positions.shape[0] < window:
        raise ValueError(
            f"the demonstration has {positions.shape[0]} samples, fewer than the smoothing window {window}"
        )

    # Imported here: scipy.signal adds ~0.08 s of import to every job that never smooths (a sweep job).
    from scipy.signal import savgol_filter

    def smooth(deriv: int) -> np.ndarray:
        return savgol_filter(positions, window, order, deriv=deriv, delta=dt, axis=0, mode="interp")

    return Trajectory(t, smooth(0), smooth(1), smooth(2))


def resample(trajectory: Trajectory, dt: float) -> Trajectory:
    """Resample onto a uniform grid of step ``dt`` [s] with a C² cubic spline through the positions.

    The velocities and accelerations of the result are the spline's derivatives.
    """
    if not dt > 0:
        raise ValueError(f"dt must be positive, got {dt}")
    spline = CubicSpline(trajectory.t, trajectory.q, axis=0)
    t = trajectory.t[0] + np.arange(int(np.floor(trajectory.duration / dt + 1e-9)) + 1) * dt
    return Trajectory(t, spline(t), spline(t, 1), spline(t, 2))


def time_scaled(trajectory: Trajectory, duration: float) -> Trajectory:
    """The same movement played over ``duration`` [s]: ``q(t τ)``, ``τ q̇``, ``τ² q̈`` with ``τ = T / duration``.

    This is the "scaled demo" of Fig. 4, the target the primitives imitate at a new duration.
    """
    if not duration > 0:
        raise ValueError(f"duration must be positive, got {duration}")
    tau = trajectory.duration / duration
    t = trajectory.t[0] + (trajectory.t - trajectory.t[0]) / tau
    return Trajectory(t, trajectory.q, tau * trajectory.qd, tau**2 * trajectory.qdd)
