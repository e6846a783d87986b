"""No MuJoCo warnings over many random throws with the arm holding a random pose (ball may hit it)."""

import numpy as np
import pytest

from rskills.sim import HOME, STEPS_PER_FRAME, Thrower


@pytest.mark.slow
def test_no_warnings_over_1000_random_throws(sim):
    rng = np.random.default_rng(42)
    thrower = Thrower()
    for i in range(1000):
        position, velocity = thrower.sample(rng)
        q = np.clip(HOME + rng.uniform(-0.4, 0.4, 6), -1.5, 1.5)
        sim.reset(position, velocity, q=q)
        for _ in range(150):  # 1.25 s: past the bounce
            sim.step_pd(q, np.zeros(6), 100.0, 2.0, sim.gravity_torques(), STEPS_PER_FRAME)
        assert not sim.warnings(), (i, sim.warnings())
        assert np.all(np.isfinite(sim.data.qpos))
