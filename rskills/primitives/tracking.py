"""The acceleration-based tracking controller of eq. 19, integrated with explicit Euler."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rskills.primitives.trajectory import Trajectory, per_dof


@dataclass(frozen=True)
class AccelerationStep:
    """An acceleration ``acceleration`` [rad/s²] added to every DOF for ``start ≤ t < end`` [s] (Fig. 7)."""

    start: float
    end: float
    acceleration: float

    def __call__(self, t: np.ndarray) -> np.ndarray:
        """The disturbance at times ``t``, shape (len(t),)."""
        return np.where((t >= self.start) & (t < self.end), self.acceleration, 0.0)


def reference_at(reference: Trajectory, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Reference position, velocity and acceleration at times ``t``, each (len(t), D).

    The project's one sampling of a reference. Linear interpolation between samples; before the first sample the
    first is held; after the reference ends it *extrapolates*: it keeps its final velocity with zero acceleration
    (Section VI.A: "after the final time both the DMP and the QP accelerations are set to zero"). The simulated arm
    never uses the extrapolation: it samples its swing within the swing's span and brakes after it
    (:func:`rskills.sim.blocks.swing_at`, :func:`rskills.sim.blocks.follow_through`).
    """
    after, inside = _extrapolated(reference, t)
    g = _interp(reference, inside, reference.q) + after * reference.qd[-1]
    gd = _interp(reference, inside, reference.qd)
    gdd = np.where(after > 0, 0.0, _interp(reference, inside, reference.qdd))
    return g, gd, gdd


def position_at(reference: Trajectory, t: np.ndarray) -> np.ndarray:
    """Reference position at times ``t``, (len(t), D): :func:`reference_at`'s first output, without computing the
    other two (for callers that only compare positions)."""
    after, inside = _extrapolated(reference, t)
    return _interp(reference, inside, reference.q) + after * reference.qd[-1]


def _extrapolated(reference: Trajectory, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Time past the reference's end (len(t), 1) [s] and ``t`` clipped to its span (len(t),)."""
    first, last = reference.t[0], reference.t[-1]  # np.minimum(np.maximum(...)): np.clip's rule, without its wrapper
    return np.maximum(t - last, 0.0)[:, None], np.minimum(np.maximum(t, first), last)


def _interp(reference: Trajectory, inside: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Linear interpolation of ``values`` (T, D) sampled at ``reference.t`` at the times ``inside``, (len, D)."""
    return np.stack([np.interp(inside, reference.t, column) for column in values.T], axis=1)


def track(
    reference: Trajectory,
    y0=None,
    v0=None,
    *,
    alpha: float = 15.0,
    beta: float | None = None,
    dt: float = 0.001,
    t_end: float | None = None,
    noise: float = 0.0,
    disturbance: AccelerationStep | None = None,
    rng: np.random.Generator | None = None,
) -> Trajectory:
    """Follow a reference with ``ÿ = α(β(g - y) + ġ - ẏ) + g̈`` (eq. 19), explicit Euler at ``dt``.

    Parameters
    ----------
    reference : Trajectory
        The desired trajectory g(t), shape (T, D).
    y0, v0 : ndarray, shape (D,), optional
        Initial position [rad] and velocity [rad/s]; the reference's start by default.
    alpha, beta : float
        Gains; ``beta = alpha / 4`` (critical damping) by default. The thesis's code uses α = 15.
    dt : float
        Integration step [s] (1 ms in the thesis).
    t_end : float, optional
        Integrate until this time [s]; the reference's end by default.
    noise : float
        Relative sensor noise: the controller sees ``y (1 + noise ε)`` and ``ẏ (1 + noise ε')`` with independent
        standard normal ε, ε' at every step (Fig. 7 uses 0.01, "1 % noise"). Needs ``rng`` when non-zero.
    disturbance : AccelerationStep, optional
        An acceleration added to the plant, not seen by the controller (Fig. 7).
    rng : numpy.random.Generator, optional
        Source of the sensor noise.

    Returns
    -------
    Trajectory
        The executed positions, velocities and accelerations (plant acceleration, disturbance included).
    """
    if not dt > 0:
        raise ValueError(f"dt must be positive, got {dt}")
    if noise and rng is None:
        raise ValueError("sensor noise needs a numpy.random.Generator `rng`")
    beta = alpha / 4.0 if beta is None else beta
    t_end = reference.t[-1] if t_end is None else t_end
    if not t_end > reference.t[0]:
        raise ValueError(f"t_end={t_end} s must be after the reference's start {reference.t[0]} s")
    t = reference.t[0] + np.arange(int(round((t_end - reference.t[0]) / dt)) + 1) * dt
    g, gd, gdd = reference_at(reference, t)
    D = reference.dofs
    y = per_dof("y0", reference.q[0] if y0 is None else y0, D)
    v = per_dof("v0", reference.qd[0] if v0 is None else v0, D)
    push = np.zeros(t.size) if disturbance is None else disturbance(t)
    n_pos, n_vel = (rng.standard_normal((2, t.size, D)) * noise if noise else np.zeros((2, t.size, D)))
    q, qd, qdd = np.empty((t.size, D)), np.empty((t.size, D)), np.empty((t.size, D))
    for k in range(t.size):
        y_seen, v_seen = y * (1.0 + n_pos[k]), v * (1.0 + n_vel[k])
        a = alpha * (beta * (g[k] - y_seen) + gd[k] - v_seen) + gdd[k] + push[k]
        q[k], qd[k], qdd[k] = y, v, a
        y, v = y + v * dt, v + a * dt
    return Trajectory(t, q, qd, qdd)
