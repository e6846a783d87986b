"""BallEKF: shapes, dropouts, ordering, the gate, resets, initialisation and the look-ahead."""

import numpy as np
import pytest
from filterpy.kalman import ExtendedKalmanFilter

from rskills.perception import GATE_THESIS, BallEKF, NoEstimateError, TrackStatus, ball_model, track_offline
from tests.perception.conftest import TABLE, synthetic_throw

S = TrackStatus


def straight_stream(n=30, rng=None, noise=0.002):
    """A free flight (no table) sampled at 120 Hz with noise."""
    x0 = np.array([0.0, -1.5, 1.2, 0.1, 4.0, 1.5])
    t = np.arange(n) / 120
    _, states = ball_model.predict_path(x0, t[-1], scheme="midpoint") if n > 1 else (None, x0[None])
    truth = np.vstack([x0, states])[:n]
    rng = rng or np.random.default_rng(0)
    return t, truth, truth[:, :3] + rng.normal(0, noise, (n, 3))


def tracking_filter(n=30, **kwargs):
    t, truth, z = straight_stream(n)
    ekf = BallEKF(table=None, **kwargs)
    for ti, zi in zip(t, z):
        ekf.update(ti, zi)
    return ekf, t, truth


def test_statuses_through_initialisation():
    t, _, z = straight_stream(8)
    ekf = BallEKF(table=None)
    assert ekf.status is S.NO_ESTIMATE and not ekf.has_estimate
    statuses = [ekf.update(ti, zi) for ti, zi in zip(t, z)]
    assert statuses == [S.INITIALISING] * 4 + [S.TRACKING] * 4
    assert ekf.initialisations == [(0, 1, 2, 3, 4)]
    assert ekf.state.shape == (6,) and ekf.covariance.shape == (6, 6) and ekf.acceleration.shape == (3,)


def test_filterpy_shape_pitfall_is_real_and_handled():
    # the pitfall itself: filterpy with a (3,) measurement broadcasts the state to (n, 3)
    kf = ExtendedKalmanFilter(dim_x=6, dim_z=3)
    kf.x = np.zeros((6, 1))
    kf.R = np.eye(3) * 1e-6
    H = np.hstack([np.eye(3), np.zeros((3, 3))])
    kf.update(np.ones(3), lambda x: H, lambda x: H @ x)
    assert kf.x.shape == (6, 3)
    # ours: (3,) and (3, 1) give the same result
    flat, column = BallEKF(table=None), BallEKF(table=None)
    t, _, z = straight_stream(12)
    for ti, zi in zip(t, z):
        flat.update(ti, zi)
        column.update(ti, zi.reshape(3, 1))
        if flat.has_estimate:  # the same estimate after every frame, a (6,) state and a (6, 6) covariance
            np.testing.assert_array_equal(flat.state, column.state)
            assert flat.state.shape == (6,) and flat.covariance.shape == (6, 6)
    assert flat.has_estimate
    np.testing.assert_array_equal(flat.covariance, column.covariance)
    with pytest.raises(ValueError, match="shape"):
        flat.update(1.0, np.ones(4))


def test_nan_measurement_is_a_dropout():
    ekf, t, truth = tracking_filter()
    before = ekf.state
    assert ekf.update(t[-1] + 1 / 120, [np.nan, 0.0, 0.0]) is S.DROPOUT
    np.testing.assert_allclose(ekf.state, ball_model.step(before, 1 / 120, scheme="midpoint"), atol=1e-12)
    assert ekf.time == pytest.approx(t[-1] + 1 / 120)
    fresh = BallEKF()
    assert fresh.update(0.0, np.full(3, np.nan)) is S.NO_ESTIMATE
    with pytest.raises(ValueError, match="finite"):
        fresh.update(0.1, [np.inf, 0, 0])


def test_out_of_order_measurement_names_the_times():
    ekf, t, _ = tracking_filter(10)
    with pytest.raises(ValueError, match=r"t = 0\.01 s after t = 0\.075 s"):
        ekf.update(0.01, [0.0, 0.0, 1.0])
    with pytest.raises(ValueError, match="out of time order"):
        track_offline([0.0, 0.02, 0.01], np.zeros((3, 3)))


def test_empty_stream_gives_no_estimate():
    ekf = BallEKF()
    assert ekf.status is S.NO_ESTIMATE and ekf.time is None
    with pytest.raises(NoEstimateError, match="no estimate"):
        _ = ekf.state
    with pytest.raises(NoEstimateError):
        ekf.predict_ahead()
    result = track_offline(np.zeros(0), np.zeros((0, 3)))
    assert result.states.shape == (0, 6) and result.statuses.shape == (0,) and not result.accepted.any()


def test_gate_rejects_a_planted_outlier():
    ekf, t, truth = tracking_filter()
    planted = ball_model.step(truth[-1], 1 / 120, scheme="midpoint")[:3] + [0.0, 0.05, 0.0]  # 5 cm off
    before = ekf.state
    assert ekf.update(t[-1] + 1 / 120, planted) is S.REJECTED
    assert ekf.last_mahalanobis2 > ekf.gate
    np.testing.assert_allclose(ekf.state, ball_model.step(before, 1 / 120, scheme="midpoint"), atol=1e-12)
    # the thesis's 100² gate lets the same outlier through
    loose, _, _ = tracking_filter(gate=GATE_THESIS)
    assert loose.update(t[-1] + 1 / 120, planted) is S.TRACKING


def test_reset_after_more_than_four_rejections_in_a_row():
    ekf, t, truth = tracking_filter()
    x = truth[-1]
    # the ball is suddenly 20 cm higher: a consistent new trajectory the gate refuses
    statuses = []
    for k in range(1, 8):
        x = ball_model.step(x, 1 / 120, scheme="midpoint")
        statuses.append(ekf.update(t[-1] + k / 120, x[:3] + [0, 0, 0.2]))
    assert statuses[:5] == [S.REJECTED] * 4 + [S.RESET]
    assert statuses[5:] == [S.TRACKING] * 2  # re-initialised from the rejected run
    np.testing.assert_allclose(ekf.state[:3], x[:3] + [0, 0, 0.2], atol=1e-3)
    np.testing.assert_allclose(ekf.state[3:], x[3:], atol=0.05)


def test_reset_on_garbage_waits_for_a_consistent_window():
    ekf, t, truth = tracking_filter()
    rng = np.random.default_rng(3)
    statuses = [ekf.update(t[-1] + k / 120, rng.uniform(-2, 2, 3)) for k in range(1, 6)]
    assert statuses[-1] is S.RESET and not ekf.has_estimate
    assert ekf.update(t[-1] + 6 / 120, rng.uniform(-2, 2, 3)) is S.INITIALISING


def test_initialisation_discards_an_outlier_in_its_window():
    t, truth, z = straight_stream(12)
    z[0] += [0.5, -0.3, 0.2]
    result = track_offline(t, z, lambda: BallEKF(table=None))
    assert result.rejected[0] and not result.accepted[0]
    assert result.accepted[1:].all()
    assert np.abs(result.states[-1, :3] - truth[-1, :3]).max() < 5e-3


def test_thesis_initial_covariance_option():
    ekf, t, truth = tracking_filter(60, initial_covariance=1e5**2)
    assert np.abs(ekf.state[:3] - truth[-1, :3]).max() < 5e-3


def test_nine_d_thesis_filter_has_the_same_position_velocity_estimate():
    """Why 6-D: a 9-D [p, v, a] filter with the thesis's recomputed a gives exactly our [p, v] estimate."""
    ekf = BallEKF(table=None, scheme="thesis", measurement_std=1e-3)
    t, _, z = straight_stream(40, noise=1e-3)
    kf9 = ExtendedKalmanFilter(dim_x=9, dim_z=3)
    kf9.R = ekf.R.copy()
    kf9.Q = np.eye(9) * 1e-6
    H9 = np.hstack([np.eye(3), np.zeros((3, 6))])
    for k, (ti, zi) in enumerate(zip(t, z)):
        ekf.update(ti, zi)
        if k == 4:  # start the 9-D filter from our initialisation
            kf9.x = np.concatenate([ekf.state, ball_model.acceleration(ekf.state[3:])])[:, None]
            kf9.P = np.eye(9)
            kf9.P[:6, :6] = ekf.covariance
        elif k > 4:
            kf9.F = ball_model.jacobian(kf9.x[:, 0], 1 / 120)
            kf9.x = ball_model.step(kf9.x[:, 0], 1 / 120)[:, None]
            kf9.P = kf9.F @ kf9.P @ kf9.F.T + kf9.Q
            kf9.update(zi.reshape(3, 1), lambda x: H9, lambda x: H9 @ x)
    np.testing.assert_allclose(kf9.x[:6, 0], ekf.state, atol=1e-9)
    np.testing.assert_allclose(kf9.P[:6, :6], ekf.covariance, atol=1e-12)


def test_predict_ahead_shapes_and_growing_uncertainty():
    ekf, t, _ = tracking_filter()
    times, positions, covariances = ekf.predict_ahead(0.5)
    assert times.shape == (60,) and positions.shape == (60, 3) and covariances.shape == (60, 3, 3)
    assert times[-1] == pytest.approx(t[-1] + 0.5)
    traces = np.trace(covariances, axis1=1, axis2=2)
    assert (np.diff(traces) > 0).all()
    assert (np.linalg.eigvalsh(covariances) > 0).all()
    np.testing.assert_array_equal(ekf.predict_ahead(0.5)[1], positions)  # the filter is unchanged


def test_time_gaps_are_split_into_model_steps():
    ekf, t, truth = tracking_filter()
    x = truth[-1]
    for _ in range(10):
        x = ball_model.step(x, 1 / 120, scheme="midpoint")
    assert ekf.update(t[-1] + 10 / 120, x[:3]) is S.TRACKING  # after nine dropped frames


def test_bounce_during_tracking():
    dense, truth, rec = synthetic_throw(np.random.default_rng(11), outlier_probability=0.0)
    result = track_offline(rec.times, rec.positions, lambda: BallEKF(table=TABLE))
    assert (np.diff(np.sign(truth[: rec.times.size, 5])) > 0).any()  # the throw bounced
    assert not result.rejected.any()
    assert np.abs(result.states[5:, :3] - rec.true_positions[5:]).max() < 6e-3


def test_bad_parameters():
    with pytest.raises(ValueError, match="scheme"):
        BallEKF(scheme="rk4")
    with pytest.raises(ValueError, match="gate"):
        BallEKF(gate=0.0)


@pytest.mark.parametrize(("arguments", "message"), [
    ({"measurement_std": 0.0}, r"measurement_std must be finite and > 0, got 0\.0"),
    ({"measurement_std": -0.002}, r"measurement_std must be finite and > 0, got -0\.002"),
    ({"measurement_std": [0.002, 0.0, 0.002]}, "measurement_std must be finite and > 0"),
    ({"measurement_std": [0.002, 0.002]}, r"measurement_std must be a number or an array of shape \(3,\)"),
    ({"process_std": -1e-3}, "process_std must be finite and >= 0"),
    ({"process_std": float("nan")}, "process_std must be finite and >= 0"),
    ({"init_samples": 2.5}, "init_samples must be an integer >= 2, got 2.5"),
    ({"init_samples": 1}, "init_samples must be an integer >= 2, got 1"),
    ({"init_samples": True}, "init_samples must be an integer >= 2, got True"),
    ({"max_rejections": -1}, "max_rejections must be an integer >= 0, got -1"),
])
def test_bad_noise_and_counts_name_the_argument(arguments, message):
    with pytest.raises(ValueError, match=message):
        BallEKF(**arguments)


def test_a_zero_process_noise_is_allowed():
    assert np.all(BallEKF(process_std=0.0).Q == 0)


def test_bounce_noise_only_widens_the_covariance_at_a_bounce():
    from rskills.perception import BallEKF, Table

    table = Table(height=0.0)
    plain, noisy = BallEKF(table=table), BallEKF(table=table, bounce_std=0.1)
    start = np.array([0.0, 0.0, 0.3])
    velocity = np.array([0.0, 1.0, -1.0])
    for k in range(8):  # initialise both on the same straight-ish samples, far above the table
        t = k / 120
        z = start + velocity * t
        plain.update(t, z)
        noisy.update(t, z)
    np.testing.assert_allclose(plain.covariance, noisy.covariance)  # no bounce yet
    # the same verdict on a measurement after the bounce (the gate refuses it): only the covariance differs
    assert plain.update(0.5, [0.0, 0.5, 0.05]) == noisy.update(0.5, [0.0, 0.5, 0.05]) == TrackStatus.REJECTED
    assert plain.time == noisy.time == 0.5  # both predicted across the bounce
    assert np.trace(noisy.covariance[3:, 3:]) > np.trace(plain.covariance[3:, 3:])
    with pytest.raises(ValueError, match="bounce_std"):
        BallEKF(bounce_std=-1.0)
