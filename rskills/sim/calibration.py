"""Measurements of the ball contacts, used to calibrate :mod:`rskills.sim.contacts` and by the tests.

``drop_bounce_height`` drops the ball onto the table; ``paddle_restitution`` throws it along the normal onto the
paddle while a PD controller (with gravity compensation) holds the arm; ``calibrate_damping`` bisects one pair's
direct-form damping for a target measurement; ``table_velocity_factors`` measures what the ball tracker's bounce
model needs (the velocity factors of a table bounce); ``fit_table_bounce`` fits the tracker's bounce model, with the
spin the contact gives the ball and its duration, by least squares on simulated flights (``tracker.restitution``,
``tracker.spin_lift``, ``tracker.contact_time``). They change only the ``Simulator``'s state, and
``calibrate_damping`` the pair's ``solref`` in its model (restored afterwards).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.optimize import least_squares

from rskills.perception.ball_model import Table, predict_path
from rskills.sim import arm, world
from rskills.sim.flight import fly_ball, in_play
from rskills.sim.index import arm_element
from rskills.sim.simulator import Simulator

PADDLE_TEST_POSE = np.array([0.0, 0.6, 0.9, 0.0, 0.0, 0.0])
"""Arm pose [rad] for the paddle measurements (paddle in front of the robot, face tilted up)."""
HOLD_GAINS = (100.0, 2.0)
"""PD gains (kp [N·m/rad], kd [N·m·s/rad]) used to hold the arm during measurements."""
DROP_POINT_XY = (-0.5, -0.5)
"""Where on the table [m] the ball is dropped (robot's half, away from the arm and the net)."""


def hold_torques(sim: Simulator, q_target: np.ndarray, kp: float = HOLD_GAINS[0],
                 kd: float = HOLD_GAINS[1]) -> np.ndarray:
    """PD torques toward ``q_target`` (6,) [rad] plus the bias torques, (6,) [N·m]."""
    return kp * (q_target - sim.joint_positions()) - kd * sim.joint_velocities() + sim.gravity_torques()


def drop_bounce_height(sim: Simulator, drop_height: float = 0.30, xy=DROP_POINT_XY) -> float:
    """Apex [m] of the first bounce of a ball dropped from rest onto the table, arm parked.

    Heights are of the ball's lowest point above the table top (so ``drop_height`` is the ITTF 30 cm).
    """
    start = np.array([xy[0], xy[1], world.TABLE_HEIGHT + world.BALL_RADIUS + drop_height])
    sim.reset(start, np.zeros(3), q=sim.robot.park)
    hold = sim.gravity_torques()
    rising = False
    for _ in range(int(2.0 / sim.timestep)):
        sim.step(hold)
        vz = sim.ball_velocity()[2]
        if vz > 0:
            rising = True
        elif rising:  # the first step after the apex of the first bounce
            return float(sim.ball_position()[2] - world.TABLE_HEIGHT - world.BALL_RADIUS)
    raise RuntimeError("the dropped ball did not bounce within 2 s")


def paddle_restitution(sim: Simulator, speed: float, q: np.ndarray = PADDLE_TEST_POSE,
                       gap: float = 0.003) -> float:
    """Normal restitution of a ball thrown at ``speed`` [m/s] along the normal onto the paddle's centre.

    The ratio ``-(v_ball - v_paddle)ₙ' / (v_ball - v_paddle)ₙ`` of the normal relative velocity just after the
    ball leaves the paddle to that just before it touches, with the arm held at ``q`` by PD control.
    """
    if not speed > 0:
        raise ValueError(f"speed must be positive, got {speed}")
    sim.reset(q=q)
    centre, normal = sim.paddle_pose()
    start = centre + normal * (world.BALL_RADIUS + arm.PADDLE_THICKNESS / 2 + gap)
    sim.reset(start, -speed * normal, q=q)
    before = after = None
    touching = False
    for _ in range(int(0.05 / sim.timestep)):
        relative = sim.ball_velocity() - sim.paddle_velocity()
        sim.step(hold_torques(sim, q))
        now = arm_element("paddle") in sim.ball_contacts()
        if now and not touching and before is None:
            before = float(relative @ normal)
        if touching and not now:
            after = float((sim.ball_velocity() - sim.paddle_velocity()) @ normal)
            break
        touching = now
    if before is None or after is None:
        raise RuntimeError(f"the ball did not hit and leave the paddle at {speed} m/s")
    return -after / before


def calibrate_damping(sim: Simulator, pair: str, measure: Callable[[Simulator], float], target: float,
                      low: float = 1.0, high: float = 2000.0, iterations: int = 30) -> float:
    """Damping [1/s] of ``pair``'s direct ``solref`` at which ``measure(sim)`` equals ``target`` (bisection).

    ``measure`` must decrease with damping (restitution, bounce height). The pair's stiffness is kept.
    """
    index = sim.model.pair(pair).id
    original = sim.model.pair_solref[index].copy()
    try:
        for _ in range(iterations):
            middle = 0.5 * (low + high)
            sim.model.pair_solref[index, 1] = -middle
            if measure(sim) > target:
                low = middle
            else:
                high = middle
        return 0.5 * (low + high)
    finally:
        sim.model.pair_solref[index] = original


CALIBRATION_SPEEDS = (2.0, 5.0, 8.0)
"""Impact speeds [m/s] over which the paddle's restitution is calibrated (the issue's 2–8 m/s)."""
CALIBRATION_PHASES = 5
"""Contact phases averaged over: the contact begins at these fractions of a step (0, 1/5, …, 4/5)."""


def drop_bounce_mean(sim: Simulator, drop_height: float = 0.30, phases: int = CALIBRATION_PHASES) -> float:
    """Mean of :func:`drop_bounce_height` [m] over contact phases (drop heights offset by fractions of the distance
    the ball falls in one step at impact)."""
    step = np.sqrt(2 * world.GRAVITY * drop_height) * sim.timestep
    return float(np.mean([drop_bounce_height(sim, drop_height + step * f) for f in np.arange(phases) / phases]))


def paddle_restitution_mean(sim: Simulator, speeds=CALIBRATION_SPEEDS, phases: int = CALIBRATION_PHASES) -> float:
    """Mean of :func:`paddle_restitution` over ``speeds`` [m/s] and contact phases (gaps offset by fractions of the
    distance the ball travels in one step)."""
    return float(np.mean([paddle_restitution(sim, v, gap=0.001 + v * sim.timestep * f)
                          for v in speeds for f in np.arange(phases) / phases]))


TABLE_DAMPING_MAX = 200.0
"""Upper end [1/s] of the table damping's bisection: the soft table contact stops bouncing a dropped ball well
below the default 2000 (the paddle's stiffer contact does not)."""


def calibrate_contacts(sim: Simulator, drop_target: float = 0.23, restitution_target: float = 0.78,
                       iterations: int = 30) -> dict[str, float]:
    """Direct-form dampings [1/s] of ball–table and ball–paddle for the ITTF bounce and the paddle restitution.

    Bisects :func:`drop_bounce_mean` to ``drop_target`` [m] (pair ``ball_table``) and
    :func:`paddle_restitution_mean` to ``restitution_target`` (pair ``ball_paddle``), at the model's timestep and
    stiffness; the model is left unchanged. The values in :mod:`rskills.sim.contacts` come from this call.

    Returns
    -------
    dict
        ``{"ball_table": damping, "ball_paddle": damping}``.
    """
    return {"ball_table": calibrate_damping(sim, "ball_table", drop_bounce_mean, drop_target, high=TABLE_DAMPING_MAX,
                                            iterations=iterations),
            "ball_paddle": calibrate_damping(sim, "ball_paddle", paddle_restitution_mean, restitution_target,
                                             iterations=iterations)}


def table_velocity_factors(sim: Simulator, throws, max_time: float = 1.5) -> np.ndarray:
    """Velocity factors ``v_after / v_before`` of the first table bounce of each throw, arm parked, (n, 3).

    ``v_before`` is the ball's velocity at the last step before the ball–table contact begins, ``v_after`` at the
    first step after it ends (the contact lasts a few steps; gravity and drag over them are included, as in a
    tracker that sees the ball before and after). Columns: x (NaN when the throw's ``ẋ`` is below 0.05 m/s, too
    small for a ratio), y (tangential) and z (normal, negative).

    Parameters
    ----------
    throws : sequence of (position (3,), velocity (3,))
        Launch states [m], [m/s]; each must reach the table within ``max_time`` [s].
    """
    rows = []
    for k, (position, velocity) in enumerate(throws):
        sim.reset(position, velocity, q=sim.robot.park)
        hold = sim.gravity_torques()
        before = after = None
        for _ in range(round(max_time / sim.timestep)):
            v = sim.ball_velocity()
            sim.step(hold)
            touching = "table" in sim.ball_contacts()
            if before is None and touching:
                before = v
            elif before is not None and not touching:
                after = sim.ball_velocity()
                break
        if after is None:
            raise ValueError(f"throw {k} does not bounce on the table within {max_time} s")
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = after / before
        ratio[0] = ratio[0] if abs(before[0]) >= 0.05 else np.nan
        rows.append(ratio)
    return np.array(rows)


BOUNCE_FIT_SEED = 20261213
"""Seed of the throws :func:`fit_table_bounce` was run on for ``conf/tracker/ekf.yaml`` (disjoint from the tests'
held-out throws, the tracking study's seeds and the fixed test set)."""
BOUNCE_FIT_STARTS = (30, 20, 10, 3)
"""Frames before the first bounce from which the fit's predictions start."""


def world_table(restitution=(0.92, 0.92, -0.905), spin_lift: float = 0.0, contact_time: float = 0.0) -> Table:
    """The simulator's table top as the tracker's bounce surface, in the world frame."""
    x = (world.TABLE_CENTRE_X - world.TABLE_WIDTH / 2, world.TABLE_CENTRE_X + world.TABLE_WIDTH / 2)
    y = (world.TABLE_END_Y - world.TABLE_LENGTH, world.TABLE_END_Y)
    return Table(height=world.TABLE_HEIGHT, x_limits=x, y_limits=y, restitution=tuple(restitution),
                 spin_lift=spin_lift, contact_time=contact_time)


def bounce_flights(sim: Simulator, throws, duration: float = 1.2) -> list[tuple[np.ndarray, np.ndarray, int]]:
    """Each throw's flight at 120 Hz while in play (above the table plane): times (K,) [s], states (K, 6)
    ``[p, v]`` [m, m/s], and the frame of its first bounce (the first frame after the ball turned upward)."""
    flights = []
    for k, (position, velocity) in enumerate(throws):
        times, positions, velocities = fly_ball(sim, position, velocity, duration)
        end, bounce = in_play(positions, velocities)
        if bounce >= end:
            raise ValueError(f"throw {k} does not bounce on the table within {duration} s")
        flights.append((times[:end], np.hstack([positions, velocities])[:end], bounce))
    return flights


def bounce_prediction_errors(flights, table: Table, horizon_frames: int = 60,
                             starts=BOUNCE_FIT_STARTS) -> np.ndarray:
    """Position errors (N, 3) [m] of the tracker's process model (``ball_model.predict_path`` through ``table``'s
    bounce, ``K_D``) predicting each flight from its exact state ``starts`` frames before the bounce, at every
    frame after the bounce up to ``horizon_frames`` after the start (and while the ball is in play)."""
    errors = []
    for times, states, bounce in flights:
        for before in starts:
            start = bounce - before
            stop = min(start + horizon_frames, times.size - 1)
            if start < 0 or stop <= bounce:
                continue
            offsets, predicted = predict_path(states[start], times[stop] - times[start], times[1] - times[0],
                                              table)
            frames = start + 1 + np.arange(offsets.size)
            after = frames >= bounce
            errors.append(predicted[after, :3] - states[frames[after], :3])
    return np.vstack(errors)


def fit_table_bounce(sim: Simulator, throws, duration: float = 1.2) -> dict[str, float]:
    """Least-squares fit of the tracker's bounce model to the simulator's table bounces.

    The model (``ball_model``): at a bounce ``v ← v ⊙ (e_t, e_t, e_n)``, the ball leaves the table a contact time
    ``Δ`` after it reached it, and its flight afterwards carries the Magnus lift ``ℓ = κ e_z × v_contact`` of the
    topspin that the contact's friction gives it. ``e_t``, ``e_n``, ``κ`` and ``Δ`` minimise the squared position
    errors of predictions through the bounce from exact simulated states (:func:`bounce_prediction_errors`), so
    they describe the contact as the tracker sees it.

    Parameters
    ----------
    throws : sequence of (position (3,), velocity (3,))
        Launch states [m], [m/s], arm parked; each must bounce on the table within ``duration`` [s].

    Returns
    -------
    dict
        ``tangential`` (e_t), ``normal`` (e_n, negative), ``spin_lift`` (κ [1/m]), ``contact_time`` (Δ [s]),
        ``rms`` [m] of the fitted errors, ``rms_instant_no_spin`` [m] of the best fit of ``e_t, e_n`` alone
        (κ = Δ = 0, the thesis's form), ``throws``.
    """
    flights = bounce_flights(sim, throws, duration)

    def residuals(theta):
        e_t, e_n, spin_lift, contact_time = theta
        table = world_table((e_t, e_t, e_n), spin_lift, contact_time)
        return bounce_prediction_errors(flights, table).ravel()

    scale = np.array([0.01, 0.01, 0.01, 0.001])
    low, high = np.array([0.0, -1.0, -np.inf, 0.0]), np.array([1.0, -1e-3, np.inf, world.STEPS_PER_FRAME *
                                                                 world.TIMESTEP])  # a contact within a frame
    fit = least_squares(residuals, np.array([0.92, -0.905, 0.0, 0.004]), bounds=(low, high), x_scale=scale,
                        diff_step=1e-4)
    plain = least_squares(lambda theta: residuals(np.append(theta, [0.0, 0.0])), np.array([0.92, -0.905]),
                          bounds=(low[:2], high[:2]), x_scale=scale[:2], diff_step=1e-4)
    rms = lambda r: float(np.sqrt(np.mean(r**2)))
    return {"tangential": float(fit.x[0]), "normal": float(fit.x[1]), "spin_lift": float(fit.x[2]),
            "contact_time": float(fit.x[3]), "rms": rms(fit.fun), "rms_instant_no_spin": rms(plain.fun),
            "throws": len(flights)}
