"""Reference ball flights: the process model's ODE integrated accurately (SciPy ``solve_ivp``) with exact
bounce times, for testing the tracker and checking a simulator against the model."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from rskills.perception.ball_model import GRAVITY, K_D, Table, derivative

MAX_BOUNCES = 20


def simulate_flight(state: np.ndarray, times: np.ndarray, table: Table | None = None, g: float = GRAVITY,
                    k_d: float = K_D, rtol: float = 1e-10, atol: float = 1e-12) -> np.ndarray:
    """Integrate ``ṗ = v, v̇ = −g e_z − k_D|v|v (+ ℓ × v)`` from ``state`` at ``times[0]``, bouncing on ``table``.

    A bounce is the event "centre at the contact plane, moving down, over the table"; the state is reflected
    (``table.reflection()``: the velocity multiplied by ``table.restitution``, the contact time), the lift becomes
    ``table.lift_after_bounce`` of the velocity at the contact (``ℓ = 0`` before the first bounce) and
    integration restarts.

    Parameters
    ----------
    state : array_like, shape (6,)
        ``[p, v]`` at ``times[0]`` [m, m/s].
    times : array_like, shape (K,)
        Increasing output times [s].
    table : Table or None
        Bounce surface; ``None`` for free flight.

    Returns
    -------
    ndarray, shape (K, 6)
        The state at ``times``.
    """
    t = np.asarray(times, dtype=float)
    x = np.asarray(state, dtype=float)
    if x.shape != (6,) or t.ndim != 1 or t.size == 0 or (np.diff(t) <= 0).any():
        raise ValueError(f"need a (6,) state and increasing (K,) times, got {x.shape} and {t.shape}")
    out = np.empty((t.size, 6))
    out[0] = x
    lift = None
    events = None
    if table is not None:
        def touch(_, y):
            return y[2] - table.contact_height
        touch.terminal, touch.direction = True, -1.0
        events = [touch]
    start, done = t[0], 1
    for _ in range(MAX_BOUNCES + 1):
        pending = t[done:]
        if pending.size == 0:
            return out
        fun = lambda _, y, lift=lift: derivative(y, g, k_d, lift)
        sol = solve_ivp(fun, (start, pending[-1]), x, method="DOP853", t_eval=pending, events=events,
                        rtol=rtol, atol=atol)
        if not sol.success:
            raise RuntimeError(f"solve_ivp failed: {sol.message}")
        out[done:done + sol.t.size] = sol.y.T
        done += sol.t.size
        if sol.status != 1:
            return out
        start, x = sol.t_events[0][0], sol.y_events[0][0].copy()
        if table.covers(x[0], x[1]):
            lift = table.lift_after_bounce(x[3:])
            x = table.reflection() @ x
        else:  # falls past the table: no more bounces
            events = None
    raise RuntimeError(f"more than {MAX_BOUNCES} bounces")
