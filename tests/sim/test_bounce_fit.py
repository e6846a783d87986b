"""fit_table_bounce: the tracker's bounce model (restitution, spin lift, contact time) fitted on simulated flights."""

import numpy as np
import pytest

from rskills.sim import Thrower
from rskills.sim.calibration import bounce_flights, bounce_prediction_errors, fit_table_bounce, world_table


@pytest.fixture(scope="module")
def fit(sim):
    positions, velocities = Thrower().sample_many(np.random.default_rng(77), 12)
    return fit_table_bounce(sim, list(zip(positions, velocities)))


def test_the_fit_finds_the_spin_and_the_contact_time(fit):
    assert fit["throws"] == 12
    assert fit["rms"] < fit["rms_instant_no_spin"]
    # the ball leaves with topspin (κ > 0: the lift pushes a ball moving in +y down) after a contact of ~ 7 ms
    # (the table contact's spring: π/ω = 7.3 ms); tangential and normal factors near the contact's measured 0.92, -0.92
    assert 0.02 < fit["spin_lift"] < 0.1
    assert 0.006 < fit["contact_time"] < 0.008
    assert fit["tangential"] == pytest.approx(0.92, abs=0.02)
    assert fit["normal"] == pytest.approx(-0.925, abs=0.02)


def test_prediction_errors_are_zero_for_the_models_own_flights():
    """The errors compare the model with the flights given: flights the model made itself give zero."""
    from rskills.perception.ball_model import predict_path

    table = world_table((0.9, 0.9, -0.9), 0.05, 0.004)
    x0 = np.array([-0.4, -2.0, 1.8, 0.1, 3.0, 2.5])
    times, states = predict_path(x0, 1.0, 1 / 120, table)
    times, states = np.concatenate([[0.0], times]), np.vstack([x0, states])
    bounce = int(np.flatnonzero((states[:-1, 5] < 0) & (states[1:, 5] > 0))[0]) + 1
    errors = bounce_prediction_errors([(times, states, bounce)], table)
    assert errors.shape[0] > 100 and np.abs(errors).max() < 1e-9


def test_a_throw_that_does_not_bounce_is_named(sim):
    with pytest.raises(ValueError, match="throw 0 does not bounce"):
        bounce_flights(sim, [(np.array([-0.4, -2.0, 1.8]), np.array([0.0, 3.0, 2.5]))], duration=0.1)
