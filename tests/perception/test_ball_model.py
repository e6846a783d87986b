"""The process model: the thesis's regression value, Jacobians against finite differences, bounces."""

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rskills.perception import ball_model as bm
from rskills.perception import simulate_flight

THESIS_START = np.array([0.5, 0.5, 0.5, 0.1, 0.1, 0.1, 0.0, 0.0, 0.0])


def numeric_jacobian(fun, x, h=1e-6):
    columns = []
    for i in range(x.size):
        e = np.zeros_like(x)
        e[i] = h
        columns.append((fun(x + e) - fun(x - e)) / (2 * h))
    return np.stack(columns, axis=1)


def thesis_code_jacobian(state, dt, k_d=bm.K_D):
    """The thesis code's Jacobian: the drag derivative written with the positions instead of the velocities."""
    p = state[:3]
    jac = bm.jacobian(state, dt)
    speed = np.linalg.norm(p)
    wrong = -k_d * (speed * np.eye(3) + np.outer(p, p) / speed)
    jac[:3, 3:6] = dt * (np.eye(3) + dt * wrong)
    jac[3:6, 3:6] = np.eye(3) + dt * wrong
    jac[6:, 3:6] = wrong
    return jac


def test_drag_constant_is_the_balls_and_the_thesis_rounds_its_area():
    assert bm.K_D == pytest.approx(0.47 * 1.293 * np.pi * 0.02**2 / (2 * 0.0027))
    assert bm.K_D == pytest.approx(0.1414, abs=1e-4)
    assert bm.K_D_THESIS == pytest.approx(0.146, abs=1e-3)


def test_thesis_one_step_regression_value():
    nxt = bm.step(THESIS_START, 1 / 120, g=9.8, k_d=bm.K_D_THESIS)  # the thesis code's A = 0.0013 m²
    np.testing.assert_allclose(nxt[:3], [0.500833, 0.500833, 0.500153], atol=1e-6)
    np.testing.assert_allclose(nxt[3:6], [0.099979, 0.099979, 0.018312], atol=1e-6)
    np.testing.assert_allclose(nxt[6:], [-0.002534, -0.002534, -9.802534], atol=1e-6)
    np.testing.assert_allclose(bm.step(THESIS_START[:6], 1 / 120, g=9.8, k_d=bm.K_D_THESIS), nxt[:6])  # 6-D too


def test_derivative_is_velocity_and_model_acceleration():
    x = np.array([0.0, 0.0, 1.0, 3.0, -1.0, 2.0])
    d = bm.derivative(x)
    np.testing.assert_allclose(d[:3], x[3:])
    np.testing.assert_allclose(d[3:], [0, 0, -bm.GRAVITY] - bm.K_D * np.linalg.norm(x[3:]) * x[3:])
    assert bm.derivative(np.zeros(9)).shape == (9,)
    with pytest.raises(ValueError, match="shape"):
        bm.derivative(np.zeros(4))


@pytest.mark.parametrize("scheme", bm.SCHEMES)
@pytest.mark.parametrize("dim", [6, 9])
def test_jacobian_matches_finite_differences(scheme, dim):
    x = np.array([0.3, -1.2, 1.1, 1.5, 4.0, -2.5, 0.0, 0.0, 0.0])[:dim]
    jac = bm.jacobian(x, 1 / 120, scheme=scheme)
    numeric = numeric_jacobian(lambda s: bm.step(s, 1 / 120, scheme=scheme), x)
    np.testing.assert_allclose(jac, numeric, atol=1e-8)
    assert np.abs(jac[3:6, 3:6] - np.eye(3)).max() > 1e-3  # the drag part is really exercised


def test_thesis_code_jacobian_fails_finite_differences():
    x = np.array([0.3, -1.2, 1.1, 1.5, 4.0, -2.5, 0.0, 0.0, 0.0])
    numeric = numeric_jacobian(lambda s: bm.step(s, 1 / 120), x)
    assert np.abs(thesis_code_jacobian(x, 1 / 120) - numeric).max() > 1e-2


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-8, 8), min_size=3, max_size=3), st.floats(1e-3, 0.05),
       st.sampled_from(bm.SCHEMES))
def test_jacobian_property(velocity, dt, scheme):
    x = np.concatenate([[0.1, 0.2, 1.5], velocity])
    np.testing.assert_allclose(bm.jacobian(x, dt, scheme=scheme),
                               numeric_jacobian(lambda s: bm.step(s, dt, scheme=scheme), x), atol=1e-7)


def test_drag_jacobian_at_rest_is_zero():
    np.testing.assert_array_equal(bm.drag_jacobian(np.zeros(3)), np.zeros((3, 3)))


def test_bounce_reflects_only_a_falling_ball_at_the_table():
    falling = np.array([0.0, 0.0, 0.78, 1.0, 2.0, -3.0])
    np.testing.assert_allclose(bm.bounce(falling, 0.76, bm.RESTITUTION)[3:], [0.73, 1.46, 2.76])
    rising = falling * [1, 1, 1, 1, 1, -1]
    np.testing.assert_array_equal(bm.bounce(rising, 0.76, bm.RESTITUTION), rising)
    above = falling + [0, 0, 0.1, 0, 0, 0]
    np.testing.assert_array_equal(bm.bounce(above, 0.76, bm.RESTITUTION), above)


@pytest.mark.parametrize("scheme", bm.SCHEMES)
@pytest.mark.parametrize("height", [0.81, 0.795, 0.785, 0.77])
def test_bounce_step_jacobian_matches_finite_differences(table, scheme, height):
    x = np.array([0.1, 0.0, height, 2.0, 3.0, -3.5])
    nxt, jac, bounced, lift = bm.step_with_bounce(x, 1 / 120, table, scheme=scheme)
    assert bounced == (height < 0.81) and lift is None  # the table gives no spin (spin_lift = 0)
    numeric = numeric_jacobian(lambda s: bm.step_with_bounce(s, 1 / 120, table, scheme=scheme)[0], x)
    np.testing.assert_allclose(jac, numeric, atol=1e-7)


@pytest.mark.parametrize("scheme", bm.SCHEMES)
@pytest.mark.parametrize("height", [0.81, 0.785])
def test_spinning_bounce_step_jacobian_matches_finite_differences(table, scheme, height):
    """With lift before the step and a table that gives spin: the Jacobian for the lift the step starts with."""
    spinning = replace(table, spin_lift=0.05, contact_time=0.004)
    x = np.array([0.1, 0.0, height, 2.0, 3.0, -3.5])
    before = (0.3, -0.2, 0.1)
    _, jac, bounced, lift = bm.step_with_bounce(x, 1 / 120, spinning, scheme=scheme, lift=before)
    assert bounced == (height < 0.81)
    if bounced:  # ℓ = κ e_z × v at the contact: (−κ v_y, κ v_x, 0), v near the launch's
        assert lift[0] == pytest.approx(-0.05 * 3.0, rel=0.05) and lift[1] == pytest.approx(0.05 * 2.0, rel=0.05)
        assert lift[2] == 0.0
    else:
        assert lift == before
    numeric = numeric_jacobian(lambda s: bm.step_with_bounce(s, 1 / 120, spinning, scheme=scheme,
                                                             lift=before)[0], x)
    # exact without a bounce; with one, the Jacobian leaves out the new lift's dependence on the contact
    # velocity (the lift is a parameter of the flight): ∂(ℓ × v)/∂v_c over the rest of the step, ~ κ v dt ~ 1e-3
    np.testing.assert_allclose(jac, numeric, atol=2e-3 if bounced else 1e-7)
    if bounced:
        assert np.abs(jac - numeric).max() > 1e-5  # the left-out term is really there


def test_lift_is_the_magnus_cross_product():
    v = np.array([0.3, 2.0, 4.0])
    lift = (-0.1, 0.02, 0.0)
    np.testing.assert_allclose(bm.acceleration(v, lift=lift) - bm.acceleration(v), np.cross(lift, v))
    numeric = numeric_jacobian(lambda u: bm.acceleration(u, lift=lift), v)
    np.testing.assert_allclose(bm.drag_jacobian(v, lift=lift), numeric, atol=1e-8)


def test_predict_path_through_a_spinning_bounce_matches_the_ode(table):
    spinning = replace(table, spin_lift=0.05, contact_time=0.004)
    x0 = np.array([0.0, -1.5, 1.2, 0.2, 4.0, 1.0])
    times, states = bm.predict_path(x0, 0.8, table=spinning)
    exact = simulate_flight(x0, np.concatenate([[0.0], times]), spinning)[1:]
    plain = simulate_flight(x0, np.concatenate([[0.0], times]), table)[1:]
    assert np.abs(plain[:, :3] - exact[:, :3]).max() > 0.01  # the lift matters
    assert np.abs(states[:, :3] - exact[:, :3]).max() < 2e-3


def test_no_bounce_off_the_table(table):
    x = np.array([1.0, 0.0, 0.785, 0.0, 1.0, -3.0])  # x = 1 m is beyond the table's side
    assert not bm.step_with_bounce(x, 1 / 120, table)[2]
    with pytest.raises(ValueError, match="spin_lift"):
        replace(table, spin_lift=float("nan"))
    with pytest.raises(ValueError, match="contact_time"):
        replace(table, contact_time=-0.001)


def test_predict_path_through_a_bounce_matches_the_ode(table):
    x0 = np.array([0.0, -1.5, 1.2, 0.2, 4.0, 1.0])
    times, states = bm.predict_path(x0, 0.8, table=table)
    assert times[-1] == pytest.approx(0.8) and states.shape == (times.size, 6)
    exact = simulate_flight(x0, np.concatenate([[0.0], times]), table)[1:]
    assert (np.diff(np.sign(exact[:, 5])) > 0).any()  # it bounced
    assert np.abs(states[:, :3] - exact[:, :3]).max() < 2e-3
    # the thesis's first-order step drifts by ~ g dt t / 2 (2 cm after 0.5 s) even before the bounce
    _, euler = bm.predict_path(x0, 0.3, table=table, scheme="thesis")
    free = simulate_flight(x0, [0.0, 0.3])[-1]
    assert 0.5e-2 < np.linalg.norm(euler[-1, :3] - free[:3]) < 2e-2


def test_predict_path_partial_last_step():
    times, _ = bm.predict_path(np.zeros(6), 0.1, dt=0.03)
    np.testing.assert_allclose(times, [0.03, 0.06, 0.09, 0.1])
    with pytest.raises(ValueError, match="horizon"):
        bm.predict_path(np.zeros(6), 0.0)


def test_table_validation():
    with pytest.raises(ValueError, match="restitution"):
        bm.Table(restitution=(0.7, 0.7, 0.9))
    with pytest.raises(ValueError, match="x_limits"):
        bm.Table(x_limits=(1.0, -1.0))
