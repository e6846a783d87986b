"""Ball-only flights sampled at the cameras' 120 Hz (for the tracker, the referee and the tests)."""

from __future__ import annotations

import numpy as np

from rskills.sim import world
from rskills.sim.simulator import Simulator


def fly_ball(sim: Simulator, position, velocity, duration: float, q=None
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Launch the ball and sample it every 1/120 s, bounces included, with the arm parked out of the way.

    The arm is reset to ``q`` at rest and held there by its constant gravity torques (an equilibrium, so it
    stays put); the ball starts at ``position`` with ``velocity`` and no spin. Samples are exact (every
    :data:`world.STEPS_PER_FRAME` steps), not interpolated.

    Parameters
    ----------
    sim : Simulator
        Reset by this call.
    position : (3,) array
        Launch position [m].
    velocity : (3,) array
        Launch velocity [m/s].
    duration : float
        Flight time [s] to cover; samples at ``k / 120`` s for ``k = 0 … floor(duration · 120)``.
    q : (6,) array, optional
        Arm pose [rad]; default the simulator's robot's park pose (``sim.robot.park``).

    Returns
    -------
    times : (K,) array
        Sample times [s] from launch.
    positions : (K, 3) array
        Ball centre [m].
    velocities : (K, 3) array
        Ball velocity [m/s].
    """
    if not np.isfinite(duration) or duration < 0:
        raise ValueError(f"duration must be a finite non-negative number, got {duration}")
    steps = world.STEPS_PER_FRAME
    if abs(steps * sim.timestep * world.CAMERA_RATE - 1.0) > 1e-9:
        raise ValueError(f"the timestep {sim.timestep} s does not divide 1/{world.CAMERA_RATE:g} s")
    sim.reset(position, velocity, q=sim.robot.park if q is None else q)
    hold = sim.gravity_torques()
    count = int(np.floor(duration * world.CAMERA_RATE + 1e-9)) + 1
    positions = np.empty((count, 3))
    velocities = np.empty((count, 3))
    positions[0], velocities[0] = sim.ball_position(), sim.ball_velocity()
    for k in range(1, count):
        sim.step(hold, steps)
        positions[k], velocities[k] = sim.ball_position(), sim.ball_velocity()
    return np.arange(count) / world.CAMERA_RATE, positions, velocities


def first_bounce(velocities: np.ndarray) -> int:
    """Index of the first sample after the ball's first bounce, where its vertical velocity has turned from down
    (< 0) to up (> 0); ``len(velocities)`` if it never does. ``velocities`` (K, 3) [m/s]."""
    vz = np.asarray(velocities)[:, 2]
    rising = np.flatnonzero((vz[:-1] < 0) & (vz[1:] > 0))
    return int(rising[0] + 1) if rising.size else len(vz)


def in_play(positions: np.ndarray, velocities: np.ndarray) -> tuple[int, int]:
    """``(end, bounce)`` of a sampled flight: ``end`` the first sample below the table's plane (the ball is out of
    play: it falls to the floor, which the tracker does not model; K if none), ``bounce`` :func:`first_bounce` of the
    samples before it. ``positions``, ``velocities`` (K, 3)."""
    below = np.flatnonzero(np.asarray(positions)[:, 2] < world.TABLE_HEIGHT)
    end = int(below[0]) if below.size else len(positions)
    return end, first_bounce(np.asarray(velocities)[:end])
