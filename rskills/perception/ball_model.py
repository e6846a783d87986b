"""The ball's process model (thesis Section VIII): flight under gravity and drag, bounces on the table.

State
-----
The tracker's state is 6-D, ``x = [p, v]`` (position [m], velocity [m/s]). The thesis's code carries a 9-D
state ``[p, v, a]``, but its acceleration is recomputed from the velocity at every step, ``a = g − k_D|v|v``:
it is a function of ``v``, not a state. Every function here also accepts that 9-D state (the thesis's unit
test is reproduced on it); its ``[p, v]`` part evolves exactly as the 6-D state does.

Flight (Section VIII, "process model")
--------------------------------------
``ṗ = v``, ``v̇ = a(v) = −g e_z − k_D |v| v`` with ``k_D = C_w ρ A / (2 m)``. Two discretisations
(:data:`SCHEMES`): the thesis code's semi-implicit Euler, ``a = a(v_k)``, ``v_{k+1} = v_k + a dt``,
``p_{k+1} = p_k + v_{k+1} dt`` (reproduced by :func:`step`'s default, but first order: at 120 Hz its
position drifts ≈ 2 cm in a 0.5 s look-ahead), and an explicit-midpoint step, second order, that the tracker
uses.

Bounce (Section VIII, "reflection coefficient")
-----------------------------------------------
When a step takes the ball's centre down through the contact plane (table height + ball radius) above the
table, the step is split at the contact: flight to the plane, ``v ← v ⊙ e`` with ``e = [0.73, 0.73, −0.92]``,
flight for the rest of the step. (The thesis's code reflects the velocity and re-predicts the whole step,
which bounces up to one step early.) Beyond the thesis, the bounce may last :attr:`Table.contact_time` Δ: the
height after the bounce is moved back by ``Δ v_z`` (the ball leaves the plane Δ later).

Spin from the bounce (beyond the thesis)
----------------------------------------
A ball that arrives without spin leaves the table with topspin: friction at the contact point turns some of its
tangential velocity into ``ω ∝ e_z × v``, and in the air that spin adds the Magnus acceleration
``a_M = c_L ω × v``. The tracker does not see the spin, only its effect, so it carries the product
``ℓ = c_L ω`` [1/s] (the *lift*), set at a bounce to ``ℓ = κ e_z × v_contact`` with ``κ`` =
:attr:`Table.spin_lift` [1/m], and constant afterwards (the simulated ball's spin decays < 1 % in 0.5 s).
``κ = 0`` is the thesis's model. The flight with lift is ``v̇ = −g e_z − k_D |v| v + ℓ × v``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

GRAVITY = 9.81
"""Standard gravity [m/s²] (the thesis's unit test uses 9.8)."""
DRAG_COEFFICIENT = 0.47
"""C_w of a sphere (thesis code)."""
AIR_DENSITY = 1.293
"""ρ [kg/m³] (thesis code)."""
BALL_MASS = 0.0027
"""m [kg] (ITTF)."""
BALL_RADIUS = 0.02
"""[m] (ITTF: 40 mm diameter)."""
BALL_AREA = math.pi * BALL_RADIUS**2
"""Cross-section A = π r² [m²] of the ball, ≈ 0.00126 (the thesis code rounds it to 0.0013, which makes k_D 3 %
too large); the simulator's ball has the same radius, C_d and ρ (``rskills.sim.world`` imports them from here)."""
DT = 1.0 / 120.0
"""Model step [s]: one frame of the 120 FPS motion capture."""
RESTITUTION = (0.73, 0.73, -0.92)
"""Velocity factors (x, y, z) of a table bounce (thesis code)."""


def drag_constant(c_w: float = DRAG_COEFFICIENT, rho: float = AIR_DENSITY, area: float = BALL_AREA,
                  mass: float = BALL_MASS) -> float:
    """``k_D = C_w ρ A / (2 m)`` [1/m], the drag constant of ``a = g − k_D |v| v`` (Section VIII)."""
    return c_w * rho * area / (2.0 * mass)


K_D = drag_constant()
"""The ball's drag constant, ≈ 0.1414 1/m (the simulator's; the thesis's rounded area gives 0.1463)."""
K_D_THESIS = drag_constant(area=0.0013)
"""The thesis code's drag constant, with its A = 0.0013 m², ≈ 0.1463 1/m."""


Lift = tuple[float, float, float] | None
"""The lift ``ℓ = c_L ω`` [1/s] of a spinning ball (``a_M = ℓ × v``); ``None`` for no spin."""


@dataclass(frozen=True)
class Table:
    """The bounce surface: a horizontal rectangle at ``height``, and the ball–table restitution.

    Attributes
    ----------
    height : float
        Height of the table's top surface in the tracker's frame [m].
    x_limits, y_limits : tuple of float
        Extent of the top in x and y [m]; a ball outside falls past (default: unbounded).
    restitution : tuple of float, shape (3,)
        Velocity factors ``e`` of a bounce, ``v ← v ⊙ e`` (the z factor is negative).
    ball_radius : float
        The ball's centre touches the table at ``height + ball_radius`` [m].
    spin_lift : float
        κ [1/m]: a bounce gives the ball the lift ``ℓ = κ e_z × v`` (``v`` its velocity at the contact), the
        Magnus effect of the topspin the contact's friction gives it (module docstring); 0 = the thesis's model.
    contact_time : float
        Δ [s] ≥ 0: the ball leaves the contact plane Δ after it reached it (a real contact lasts a few
        milliseconds; its horizontal motion goes on meanwhile); 0 = the thesis's instantaneous bounce.
    """

    height: float = 0.76
    x_limits: tuple[float, float] = (-math.inf, math.inf)
    y_limits: tuple[float, float] = (-math.inf, math.inf)
    restitution: tuple[float, float, float] = RESTITUTION
    ball_radius: float = BALL_RADIUS
    spin_lift: float = 0.0
    contact_time: float = 0.0

    def __post_init__(self):
        if len(self.restitution) != 3 or not self.restitution[2] < 0:
            raise ValueError(f"restitution must be 3 factors with a negative z factor, got {self.restitution}")
        if not math.isfinite(self.spin_lift):
            raise ValueError(f"Table.spin_lift must be finite, got {self.spin_lift}")
        if not (math.isfinite(self.contact_time) and self.contact_time >= 0):
            raise ValueError(f"Table.contact_time must be finite and >= 0, got {self.contact_time}")
        for name in ("x_limits", "y_limits"):
            low, high = getattr(self, name)
            if not low < high:
                raise ValueError(f"Table.{name} must be (low, high) with low < high, got {(low, high)}")

    def reflection(self) -> np.ndarray:
        """The bounce's linear map of the state at the contact, shape (6, 6): ``v ← v ⊙ e``, and the height
        moved back by ``Δ v_z'`` so that the ball leaves the plane :attr:`contact_time` later."""
        e = np.asarray(self.restitution, dtype=float)
        reflect = np.diag(np.concatenate([np.ones(3), e]))
        reflect[2, 5] = -self.contact_time * e[2]
        return reflect

    @property
    def contact_height(self) -> float:
        """Height of the ball's centre when it touches the table [m]."""
        return self.height + self.ball_radius

    def covers(self, x: float, y: float) -> bool:
        """Whether the point (x, y) [m] is above the table's top."""
        return self.x_limits[0] <= x <= self.x_limits[1] and self.y_limits[0] <= y <= self.y_limits[1]

    def lift_after_bounce(self, velocity) -> Lift:
        """The lift ``ℓ = κ e_z × v`` [1/s] that a bounce at velocity ``v`` (3,) [m/s] gives; ``None`` if κ = 0."""
        if self.spin_lift == 0.0:
            return None
        return (-self.spin_lift * float(velocity[1]), self.spin_lift * float(velocity[0]), 0.0)


# ------------------------------------------------------------------------------------------------- flight

def _accel(vx: float, vy: float, vz: float, g: float, k_d: float,
           lift: Lift = None) -> tuple[float, float, float]:
    """Scalar kernel of :func:`acceleration` (the per-step code runs on floats: ~10× faster than numpy
    on 3-vectors)."""
    c = -k_d * math.sqrt(vx * vx + vy * vy + vz * vz)
    if lift is None:
        return c * vx, c * vy, c * vz - g
    lx, ly, lz = lift
    return c * vx + ly * vz - lz * vy, c * vy + lz * vx - lx * vz, c * vz - g + lx * vy - ly * vx


def _drag_jac(vx: float, vy: float, vz: float, k_d: float, lift: Lift = None) -> list[float]:
    """Scalar kernel of :func:`drag_jacobian` (plus the lift's ``[ℓ]×``): the 3×3 matrix row-major, 9 floats."""
    speed = math.sqrt(vx * vx + vy * vy + vz * vz)
    if speed == 0.0:
        jac = [0.0] * 9
    else:
        c = -k_d / speed
        d = -k_d * speed
        jac = [d + c * vx * vx, c * vx * vy, c * vx * vz,
               c * vy * vx, d + c * vy * vy, c * vy * vz,
               c * vz * vx, c * vz * vy, d + c * vz * vz]
    if lift is not None:
        lx, ly, lz = lift
        jac[1] -= lz
        jac[2] += ly
        jac[3] += lz
        jac[5] -= lx
        jac[6] -= ly
        jac[7] += lx
    return jac


def acceleration(velocity: np.ndarray, g: float = GRAVITY, k_d: float = K_D, lift: Lift = None) -> np.ndarray:
    """``a(v) = −g e_z − k_D |v| v (+ ℓ × v)`` [m/s²], gravity, quadratic air drag (Section VIII process model)
    and the Magnus lift of a spinning ball.

    Parameters
    ----------
    velocity : array_like, shape (3,)
        Ball velocity [m/s].
    g : float
        Gravity [m/s²], along −z.
    k_d : float
        Drag constant k_D [1/m].
    lift : tuple of 3 floats or None
        ``ℓ = c_L ω`` [1/s] (module docstring); ``None``: no spin.
    """
    vx, vy, vz = np.asarray(velocity, dtype=float).tolist()
    return np.array(_accel(vx, vy, vz, g, k_d, lift))


def drag_jacobian(velocity: np.ndarray, k_d: float = K_D, lift: Lift = None) -> np.ndarray:
    """``∂a/∂v = −k_D (|v| I + v vᵀ / |v|) (+ [ℓ]×)``, shape (3, 3) [1/s]; the drag part is zero at ``v = 0`` (its
    limit).

    The thesis's code differentiates with the *positions* in place of the velocities; this is the correct
    derivative of ``−k_D |v| v_i`` with respect to ``v_j``.
    """
    vx, vy, vz = np.asarray(velocity, dtype=float).tolist()
    return np.array(_drag_jac(vx, vy, vz, k_d, lift)).reshape(3, 3)


def _check_state(state) -> np.ndarray:
    x = np.asarray(state, dtype=float)
    if x.shape not in ((6,), (9,)):
        raise ValueError(f"a ball state must have shape (6,) [p, v] or (9,) [p, v, a], got {x.shape}")
    return x


def derivative(state: np.ndarray, g: float = GRAVITY, k_d: float = K_D, lift: Lift = None) -> np.ndarray:
    """Time derivative of the state, ``[v, a(v)]`` (and ``ȧ = (∂a/∂v) a`` for a 9-D state).

    Parameters
    ----------
    state : array_like, shape (6,) or (9,)
        ``[p, v]`` or the thesis's ``[p, v, a]`` [m, m/s, m/s²].
    g, k_d : float
        Gravity [m/s²] and drag constant [1/m].
    lift : tuple of 3 floats or None
        ``ℓ`` [1/s] of a spinning ball (module docstring).

    Returns
    -------
    ndarray, shape of ``state``
    """
    x = _check_state(state)
    a = acceleration(x[3:6], g, k_d, lift)
    if x.size == 6:
        return np.concatenate([x[3:6], a])
    return np.concatenate([x[3:6], a, drag_jacobian(x[3:6], k_d, lift) @ a])


SCHEMES = ("midpoint", "thesis")
"""Discretisations of the flight: ``"thesis"`` is the thesis code's semi-implicit Euler (first order: its
position drifts by ``g dt t / 2`` ≈ 2 cm after 0.5 s at 120 Hz); ``"midpoint"`` (the tracker's default)
evaluates the acceleration at the explicit midpoint velocity (second order; ≈ 0.2 mm after 0.5 s)."""


def flight_step(state: np.ndarray, dt: float, g: float = GRAVITY, k_d: float = K_D,
                scheme: str = "midpoint", lift: Lift = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One step of the 6-D state in free flight, its Jacobian and its rate (the kernel of :func:`step`).

    ``"thesis"``: ``a = a(v)``, ``v' = v + a dt``, ``p' = p + v' dt``.
    ``"midpoint"``: ``a = a(v + a(v) dt/2)``, ``v' = v + a dt``, ``p' = p + v dt + a dt²/2``.

    Parameters
    ----------
    state : ndarray, shape (6,)
        ``[p, v]`` [m, m/s].
    dt : float
        Step [s].
    g, k_d : float
        Gravity [m/s²] and drag constant [1/m].
    scheme : {"midpoint", "thesis"}
    lift : tuple of 3 floats or None
        ``ℓ`` [1/s] of a spinning ball (module docstring), constant over the step.

    Returns
    -------
    next_state : ndarray, shape (6,)
    jacobian : ndarray, shape (6, 6)
        ``∂ next_state / ∂ state``.
    rate : ndarray, shape (6,)
        ``∂ next_state / ∂ dt``.
    """
    px, py, pz, vx, vy, vz = state.tolist()
    a0 = _accel(vx, vy, vz, g, k_d, lift)
    m0 = _drag_jac(vx, vy, vz, k_d, lift)  # ∂a/∂v at v
    if scheme == "thesis":
        a, da, da_dt = a0, m0, (0.0, 0.0, 0.0)
        rate_p = [vx + 2.0 * dt * a0[0], vy + 2.0 * dt * a0[1], vz + 2.0 * dt * a0[2]]
        dp_dv = [dt * (float(i % 4 == 0) + dt * m) for i, m in enumerate(m0)]  # dt (I + dt ∂a/∂v)
        p_next = [px + (vx + a0[0] * dt) * dt, py + (vy + a0[1] * dt) * dt, pz + (vz + a0[2] * dt) * dt]
    elif scheme == "midpoint":
        h = 0.5 * dt
        mx, my, mz = vx + h * a0[0], vy + h * a0[1], vz + h * a0[2]
        a = _accel(mx, my, mz, g, k_d, lift)
        mm = _drag_jac(mx, my, mz, k_d, lift)  # ∂a/∂v at the midpoint velocity
        # ∂a/∂v = M_mid (I + dt/2 M_0);  ∂a/∂dt = M_mid a0 / 2
        da = [mm[3 * i + j] + h * (mm[3 * i] * m0[j] + mm[3 * i + 1] * m0[3 + j] + mm[3 * i + 2] * m0[6 + j])
              for i in range(3) for j in range(3)]
        da_dt = [0.5 * (mm[3 * i] * a0[0] + mm[3 * i + 1] * a0[1] + mm[3 * i + 2] * a0[2]) for i in range(3)]
        hh = 0.5 * dt * dt
        p_next = [px + vx * dt + hh * a[0], py + vy * dt + hh * a[1], pz + vz * dt + hh * a[2]]
        rate_p = [vx + dt * a[0] + hh * da_dt[0], vy + dt * a[1] + hh * da_dt[1], vz + dt * a[2] + hh * da_dt[2]]
        dp_dv = [dt * float(i % 4 == 0) + hh * m for i, m in enumerate(da)]  # dt I + dt²/2 ∂a/∂v
    else:
        raise ValueError(f"scheme must be one of {SCHEMES}, got {scheme!r}")
    out = np.array([*p_next, vx + a[0] * dt, vy + a[1] * dt, vz + a[2] * dt])
    rate = np.array([*rate_p, a[0] + dt * da_dt[0], a[1] + dt * da_dt[1], a[2] + dt * da_dt[2]])
    dv = [float(i % 4 == 0) + dt * m for i, m in enumerate(da)]  # ∂v'/∂v = I + dt ∂a/∂v
    jac = np.array([1.0, 0.0, 0.0, *dp_dv[0:3], 0.0, 1.0, 0.0, *dp_dv[3:6], 0.0, 0.0, 1.0, *dp_dv[6:9],
                    0.0, 0.0, 0.0, *dv[0:3], 0.0, 0.0, 0.0, *dv[3:6], 0.0, 0.0, 0.0, *dv[6:9]]).reshape(6, 6)
    return out, jac, rate


def step(state: np.ndarray, dt: float = DT, g: float = GRAVITY, k_d: float = K_D,
         scheme: str = "thesis") -> np.ndarray:
    """The state ``dt`` later in free flight (no bounce).

    Parameters
    ----------
    state : array_like, shape (6,) or (9,)
        ``[p, v]`` or ``[p, v, a]``; a 9-D state's ``a`` is ignored and returned as ``a(v_k)``, the
        acceleration of the thesis's step (as in the thesis's code).
    dt : float
        Step [s].
    g, k_d : float
        Gravity [m/s²] and drag constant [1/m].
    scheme : {"thesis", "midpoint"}
        See :data:`SCHEMES`; the default is the thesis's, the tracker uses ``"midpoint"``.

    Returns
    -------
    ndarray, shape of ``state``
    """
    x = _check_state(state)
    nxt, _, _ = flight_step(x[:6].copy(), dt, g, k_d, scheme)
    if x.size == 6:
        return nxt
    return np.concatenate([nxt, acceleration(x[3:6], g, k_d)])


def jacobian(state: np.ndarray, dt: float = DT, g: float = GRAVITY, k_d: float = K_D,
             scheme: str = "thesis") -> np.ndarray:
    """``∂ step(state, dt) / ∂ state`` with the correct drag derivative, shape (n, n) for an n-D state.

    For the 9-D state the rows of ``a`` are ``[0, ∂a/∂v, 0]`` and the columns of ``a`` are zero (the step
    recomputes ``a`` from ``v``).
    """
    x = _check_state(state)
    _, jac6, _ = flight_step(x[:6].copy(), dt, g, k_d, scheme)
    if x.size == 6:
        return jac6
    jac = np.zeros((9, 9))
    jac[:6, :6] = jac6
    jac[6:, 3:6] = drag_jacobian(x[3:6], k_d)
    return jac


# ------------------------------------------------------------------------------------------------- bounce

def bounce(state: np.ndarray, table_height: float, restitution=RESTITUTION,
           ball_radius: float = BALL_RADIUS) -> np.ndarray:
    """The state after a table bounce, ``v ← v ⊙ e``, if the ball is at or below the contact plane
    (``table_height + ball_radius``) and moving down; otherwise the state unchanged (a copy).

    Parameters
    ----------
    state : array_like, shape (6,) or (9,)
        ``[p, v]`` or ``[p, v, a]`` [m, m/s, m/s²]; a 9-D state's ``a`` is kept.
    table_height : float
        Height of the table top [m].
    restitution : array_like, shape (3,)
        Velocity factors ``e`` (the z factor negative).
    ball_radius : float
        [m].
    """
    x = _check_state(state).copy()
    if x[2] <= table_height + ball_radius and x[5] < 0.0:
        x[3:6] *= np.asarray(restitution, dtype=float)
    return x


def step_with_bounce(state: np.ndarray, dt: float, table: Table | None, g: float = GRAVITY,
                     k_d: float = K_D, scheme: str = "midpoint", lift: Lift = None
                     ) -> tuple[np.ndarray, np.ndarray, bool, Lift]:
    """One step of the 6-D state through at most one table bounce, and its Jacobian.

    A bounce happens when the step ends below the contact plane, lower than it started, and the contact
    point is over the table. The step is split at the contact time ``τ`` (the root of the flight step's
    height: Newton's method from the constant-acceleration root; ``τ = 0`` if the ball starts below the
    plane). The Jacobian includes the dependence of ``τ`` on the state (implicit function theorem), so it is the
    exact derivative of the map for a given lift; the new lift's dependence on the contact velocity is left out
    (the lift is a parameter of the flight, not a state).

    Parameters
    ----------
    state : ndarray, shape (6,)
        ``[p, v]`` [m, m/s].
    dt : float
        Step [s].
    table : Table or None
        The bounce surface; ``None`` for free flight.
    scheme : {"midpoint", "thesis"}
        Discretisation of the flight (:data:`SCHEMES`).
    lift : tuple of 3 floats or None
        The ball's lift ``ℓ`` [1/s] before the step (module docstring); ``None``: no spin.

    Returns
    -------
    next_state : ndarray, shape (6,)
    jacobian : ndarray, shape (6, 6)
    bounced : bool
    lift : tuple of 3 floats or None
        The lift after the step: ``table.lift_after_bounce`` of the contact velocity if it bounced, else ``lift``.
    """
    nxt, jac, _ = flight_step(state, dt, g, k_d, scheme, lift)
    if table is None:
        return nxt, jac, False, lift
    zc = table.contact_height
    if not (nxt[2] < zc and nxt[2] < state[2]):
        return nxt, jac, False, lift
    tau, contact, jac1 = _contact(state, dt, zc, g, k_d, scheme, lift)
    if not table.covers(contact[0], contact[1]):
        return nxt, jac, False, lift
    reflect = table.reflection()
    reflected = reflect @ contact
    lift = table.lift_after_bounce(contact[3:6])
    nxt, jac2, rate2 = flight_step(reflected, dt - tau, g, k_d, scheme, lift)
    dtau = jac1[6]
    jac = (jac2 @ reflect) @ jac1[:6] - np.outer(rate2, dtau)
    return nxt, jac, True, lift


def _contact(state: np.ndarray, dt: float, zc: float, g: float, k_d: float,
             scheme: str, lift: Lift) -> tuple[float, np.ndarray, np.ndarray]:
    """Time ``τ ∈ [0, dt]`` at which a step from ``state`` reaches height ``zc``, the state then, and the
    (7, 6) derivative of [that state, τ] with respect to ``state``."""
    c = state[2] - zc
    if c <= 0.0:
        return 0.0, state.copy(), np.vstack([np.eye(6), np.zeros((1, 6))])
    az = acceleration(state[3:6], g, k_d, lift)[2]
    b = state[5]
    disc = b * b - 4.0 * az * c
    tau = 2.0 * c / (-b + math.sqrt(disc)) if disc >= 0.0 and -b + math.sqrt(disc) > 0.0 else dt
    tau = min(max(tau, 0.0), dt)
    for _ in range(8):  # Newton on the scheme's height (exact for "thesis" after the first)
        contact, jac, rate = flight_step(state, tau, g, k_d, scheme, lift)
        if rate[2] >= 0.0:
            break
        delta = (contact[2] - zc) / rate[2]
        tau = min(max(tau - delta, 0.0), dt)
        if abs(delta) < 1e-15:
            break
    contact, jac, rate = flight_step(state, tau, g, k_d, scheme, lift)
    dtau = -jac[2] / rate[2] if rate[2] < 0.0 else np.zeros(6)
    return tau, contact, np.vstack([jac + np.outer(rate, dtau), dtau])


def predict_path(state: np.ndarray, horizon: float, dt: float = DT, table: Table | None = None,
                 g: float = GRAVITY, k_d: float = K_D, scheme: str = "midpoint",
                 return_jacobians: bool = False, lift: Lift = None) -> tuple[np.ndarray, ...]:
    """Look-ahead: iterate the model in steps of ``dt`` (the last one shortened to end at ``horizon``),
    through table bounces (Section VIII, Fig. 11).

    Parameters
    ----------
    state : array_like, shape (6,) or (9,)
        The current state; only ``[p, v]`` is used.
    horizon : float
        How far ahead [s], > 0.
    dt : float
        Step [s].
    table : Table or None
        Bounce surface; ``None`` for free flight.
    scheme : {"midpoint", "thesis"}
        Discretisation (:data:`SCHEMES`).
    return_jacobians : bool
        Also return each step's Jacobian and whether it bounced.
    lift : tuple of 3 floats or None
        The ball's lift ``ℓ`` [1/s] now (module docstring); ``None``: no spin.

    Returns
    -------
    times : ndarray, shape (K,)
        Time of each predicted state after ``state`` [s], ending at ``horizon``.
    states : ndarray, shape (K, 6)
        ``[p, v]`` at ``times``.
    jacobians : ndarray, shape (K, 6, 6)
        Only with ``return_jacobians``: ``∂ states[k] / ∂ states[k-1]``.
    bounced : ndarray of bool, shape (K,)
        Only with ``return_jacobians``: whether step ``k`` had a bounce.
    """
    x = _check_state(state)[:6].copy()
    if not (horizon > 0 and dt > 0 and math.isfinite(horizon)):
        raise ValueError(f"horizon and dt must be positive and finite, got horizon={horizon}, dt={dt}")
    n = max(1, math.ceil(horizon / dt - 1e-9))
    times = np.minimum(np.arange(1, n + 1) * dt, horizon)
    times[-1] = horizon
    states = np.empty((n, 6))
    jacobians = np.empty((n, 6, 6)) if return_jacobians else None
    bounced = np.zeros(n, dtype=bool)
    previous = 0.0
    for k, t in enumerate(times):
        x, jac, bounced[k], lift = step_with_bounce(x, t - previous, table, g, k_d, scheme, lift)
        states[k] = x
        if jacobians is not None:
            jacobians[k] = jac
        previous = t
    return (times, states, jacobians, bounced) if return_jacobians else (times, states)
