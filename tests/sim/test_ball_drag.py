"""One ball: the tracker's drag constant is the one the compiled MJCF gives the simulated ball."""

import math

import mujoco
import numpy as np
import pytest

from rskills.perception import ball_model


def _ball(sim):
    geom = mujoco.mj_name2id(sim.model, mujoco.mjtObj.mjOBJ_GEOM, "ball")
    return geom, sim.model.geom_bodyid[geom]


def test_the_trackers_drag_constant_is_the_compiled_models(sim):
    """k_D = C_blunt ρ π r² / m from the compiled model's own numbers (MuJoCo's ellipsoid model: the blunt drag
    force is C_blunt ρ A |v|², and our C_blunt is C_d / 2)."""
    m = sim.model
    geom, body = _ball(sim)
    assert m.geom_fluid[geom, 0] == 1.0  # the ellipsoid fluid model is on for the ball
    blunt, radius, mass = m.geom_fluid[geom, 1], m.geom_size[geom, 0], m.body_mass[body]
    k_model = blunt * m.opt.density * math.pi * radius**2 / mass
    assert ball_model.K_D == pytest.approx(k_model, rel=1e-9)
    assert abs(ball_model.K_D_THESIS - k_model) > 0.02 * k_model  # the thesis's rounded area would fail


@pytest.mark.parametrize("velocity", [[0.0, 8.0, 0.0], [3.0, 4.0, -5.0]])
def test_the_simulated_ball_decelerates_as_the_trackers_model(sim, velocity):
    """One physics step of a spin-free ball: its acceleration is the tracker's ``a(v)`` to within MuJoCo's small
    viscous (Stokes) term, 6πμr/m ≈ 0.0025 1/s, 0.3 % of the drag at 8 m/s."""
    v = np.array(velocity)
    sim.reset(np.array([-0.4, -1.0, 2.0]), v, q=sim.robot.park)
    sim.step(sim.gravity_torques())
    measured = (sim.ball_velocity() - v) / sim.timestep
    midpoint = v + 0.5 * measured * sim.timestep  # the step's mean velocity
    model = ball_model.acceleration(midpoint)
    drag = model - ball_model.acceleration(np.zeros(3))
    assert np.linalg.norm(measured - model) < 0.005 * np.linalg.norm(drag)
    thesis = ball_model.acceleration(midpoint, k_d=ball_model.K_D_THESIS)
    assert np.linalg.norm(measured - thesis) > 0.02 * np.linalg.norm(drag)
