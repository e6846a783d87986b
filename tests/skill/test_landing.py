"""The landing term of a success's cost: eq. 8's form on the bounce against the far half's centre."""

import numpy as np
import pytest

from rskills.sim.world import NET_Y, TABLE_CENTRE_X, TABLE_END_Y, TABLE_LENGTH
from rskills.skill import LearningLoop, Policy, output_bounds
from rskills.skill.landing import LANDING_TARGET, landing_cost


def test_the_landing_cost_is_zero_at_the_far_halfs_centre_and_grows_toward_the_net():
    far_end = TABLE_END_Y - TABLE_LENGTH
    assert LANDING_TARGET == pytest.approx([TABLE_CENTRE_X, (NET_Y + far_end) / 2])
    centre = np.r_[LANDING_TARGET, 0.76]
    assert landing_cost(centre, 0.4) == pytest.approx(0.0, abs=1e-12)
    near_net = centre + [0.0, 0.6, 0.0]
    assert landing_cost(near_net, 0.4) == pytest.approx(1 - np.exp(-0.5 * 0.6**2 / 0.4**2))
    assert landing_cost(centre + [0.0, 0.3, 0.0], 0.4) < landing_cost(near_net, 0.4)
    assert landing_cost(np.full(3, np.nan), 0.4) == 1.0  # no bounce: saturated
    with pytest.raises(ValueError, match="shape"):
        landing_cost([0.0, 0.0], 0.4)


def test_a_success_is_learned_with_eq_8s_cost_plus_the_weighted_landing_term():
    class Outcome:
        success, executed, cost = True, True, 0.05
        bounce_position = np.r_[LANDING_TARGET + [0.0, 0.5], 0.76]

    def loop(**options):
        return LearningLoop(policy=Policy.crkr(output_bounds()), rng=np.random.default_rng(0), **options)

    assert loop().learned_cost(Outcome()) == 0.05  # the thesis: eq. 8 alone
    weighted = loop(landing_weight=2.0, landing_width=0.4).learned_cost(Outcome())
    assert weighted == pytest.approx(0.05 + 2.0 * landing_cost(Outcome.bounce_position, 0.4))
    for options in ({"landing_weight": -1.0}, {"landing_width": 0.0}):
        with pytest.raises(ValueError, match="landing"):
            loop(**options)
