"""θ of eq. 20: second-order accurate up to the acceleration cut, and scaled by (T_d/t_f)² for a new duration."""

import numpy as np
import pytest

from rskills.primitives.demo import thesis_demonstration
from rskills.primitives.qpmp import QPMP
from rskills.primitives.trajectory import Trajectory


def analytic_demo(samples: int) -> Trajectory:
    """The thesis demonstration on exactly [0, 1] s with its analytic derivatives."""
    t = np.linspace(0.0, 1.0, samples)
    w = 4 * np.pi
    q = 2 * t**2 + np.cos(w * t) * (1 - t) - 1
    qd = 4 * t - w * np.sin(w * t) * (1 - t) - np.cos(w * t)
    qdd = 4 - w**2 * np.cos(w * t) * (1 - t) + 2 * w * np.sin(w * t)
    return Trajectory(t, q, qd, qdd)


@pytest.mark.parametrize("fraction", [0.0, 0.1234])  # 0.1234: the cut falls between samples
def test_theta_is_second_order_accurate_with_and_without_the_acceleration_cut(fraction):
    reference = QPMP(analytic_demo(100_001), accel_off_fraction=fraction, n_basis=30).theta
    errors = [np.abs(QPMP(analytic_demo(n), accel_off_fraction=fraction, n_basis=30).theta - reference).max()
              for n in (251, 501, 1001)]
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert np.all(ratios > 3.5), f"errors {errors} halve the step with ratios {ratios}, not ~4"


@pytest.mark.parametrize("tf", [0.8, 1.25])
def test_a_new_duration_imitates_the_time_scaled_demonstration_acceleration(tf):
    """The demonstration's own start and end at t_f ≠ T_d, velocities scaled by T_d/t_f: the acceleration must be
    d̈(t T_d/t_f) (T_d/t_f)² over the interior (measured 2.6 % of its peak; θ scaled by T_d/t_f instead gives 18 %)."""
    demo = thesis_demonstration()
    k = demo.duration / tf
    solution = QPMP(demo).generate(demo.q[0], demo.qd[0] * k, demo.q[-1], demo.qd[-1] * k, tf)
    t = solution.trajectory.t
    target = np.interp(t * k, demo.t, demo.qdd[:, 0]) * k**2
    interior = (t > 0.1 * tf) & (t < 0.9 * tf)
    error = np.abs(solution.trajectory.qdd[interior, 0] - target[interior]).max()
    assert error < 0.05 * np.abs(target).max()
