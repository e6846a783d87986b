"""End to end on synthetic throws: the process model's ODE (solve_ivp) with bounces, 2 mm noise, 3 % gross
outliers, 2 % dropouts, tracked by BallEKF; the 0.5 s look-ahead is compared with the exact flight."""

import numpy as np
import pytest

from rskills.perception import BallEKF, track_offline
from tests.perception.conftest import TABLE, synthetic_throw

THROWS = 12
LOOKAHEAD_STEPS = 60  # 0.5 s at 120 Hz


@pytest.fixture(scope="module")
def runs():
    rng = np.random.default_rng(2024)
    out = []
    for _ in range(THROWS):
        dense, truth, rec = synthetic_throw(rng, outlier_probability=0.03, dropout_probability=0.02)
        ekf = BallEKF(table=TABLE)
        first_bounce = dense[np.argmax(np.diff(np.sign(truth[:, 5])) > 0) + 1]
        errors, sigmas = [], []
        for k, (t, z) in enumerate(zip(rec.times, rec.positions)):
            ekf.update(t, z)
            if ekf.has_estimate and t < first_bounce:
                _, positions, covariances = ekf.predict_ahead(0.5)
                errors.append(np.linalg.norm(positions[-1] - truth[k + LOOKAHEAD_STEPS, :3]))
                sigmas.append(np.sqrt(np.trace(covariances[-1])))
        result = track_offline(rec.times, rec.positions, lambda: BallEKF(table=TABLE))
        out.append((rec, result, np.array(errors), np.array(sigmas)))
    return out


@pytest.mark.slow
def test_every_injected_outlier_is_rejected(runs):
    outliers = sum(int(rec.is_outlier.sum()) for rec, *_ in runs)
    assert outliers > 10
    for rec, result, *_ in runs:
        assert result.rejected[rec.is_outlier].all()
        assert not result.accepted[rec.is_outlier].any()
        good = ~rec.is_outlier & ~rec.is_dropout
        assert result.rejected[good].mean() < 0.01


def test_median_half_second_ahead_error_before_the_bounce(runs):
    errors = np.concatenate([e for *_, e, _ in runs])
    # measured: median ≈ 5 mm, 90th percentile ≈ 1.6 cm (the early predictions, right after initialisation)
    assert np.median(errors) < 0.01
    assert np.percentile(errors, 90) < 0.03


def test_no_divergence(runs):
    for rec, result, errors, sigmas in runs:
        tracked = result.has_estimate
        assert tracked[10:].all()
        assert np.isfinite(result.covariances[tracked]).all()
        position_error = np.linalg.norm(result.states[tracked, :3] - rec.true_positions[tracked], axis=1)
        # 2 mm per axis is a 3.2 mm median 3-D error; the thesis's Q = (1 mm)² per step smooths little
        assert position_error.max() < 0.012 and np.median(position_error) < 4e-3
        velocity = np.linalg.norm(result.states[-1, 3:] - (rec.true_positions[-1] - rec.true_positions[-2]) * 120)
        assert velocity < 0.3
        assert np.median(errors / sigmas) < 3  # the look-ahead's covariance is not wildly overconfident
