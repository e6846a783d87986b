"""The loop's between-epoch changes to CrKR: a λ schedule, and length-scales refitted by marginal likelihood."""

import numpy as np
import pytest

from rskills.logs import Recorder
from rskills.skill import LearningLoop, Policy, output_bounds
from rskills.skill.schedule import lam_at


def test_the_schedule_gives_lam_in_the_first_epoch_lam_times_decay_in_the_last_and_geometric_steps_between():
    lams = [lam_at(e, 25, 2.0, 0.15) for e in range(26)]
    assert lams[0] == lams[1] == 2.0 and lams[25] == pytest.approx(0.3)
    np.testing.assert_allclose(np.diff(np.log(lams[1:])), np.log(0.15) / 24)
    assert [lam_at(e, 25, 1.0) for e in (0, 7, 25)] == [1.0, 1.0, 1.0]  # no decay: fixed, the thesis
    assert lam_at(1, 1, 2.0, 0.3) == pytest.approx(0.6)
    for bad in (0.0, -1.0, np.inf, np.nan):
        with pytest.raises(ValueError, match="decay"):
            lam_at(1, 25, 1.0, bad)
    with pytest.raises(ValueError, match="epoch"):
        lam_at(26, 25, 1.0, 0.5)


def test_the_loop_sets_the_scheduled_lam_before_each_training_epoch_and_refits_the_lengthscales(tmp_path, monkeypatch):
    policy = Policy.crkr(output_bounds(), lam=1.0)
    thesis = policy.lengthscales
    seen, fits = [], []
    set_lam, fit = policy.set_lam, policy.fit_lengthscales
    monkeypatch.setattr(policy, "set_lam", lambda lam: (seen.append(lam), set_lam(lam)))
    monkeypatch.setattr(policy, "fit_lengthscales", lambda n: (fits.append(n), fit(n)))
    loop = LearningLoop(policy=policy, rng=np.random.default_rng(0), train_throws=2, test_throws=1, demonstrations=3,
                        lam_decay=0.25, lengthscale_every=2, lengthscale_samples=50)
    with Recorder(tmp_path / "log.mcap", experiment="schedule", config={}, seed=0) as recorder:
        loop.run(epochs=3, recorder=recorder)
    np.testing.assert_allclose(seen, [1.0, 0.5, 0.25])
    assert policy.regressor.lam == pytest.approx(0.25)
    assert fits == [50]  # epoch 2 only
    assert policy.lengthscales != thesis


def test_the_loop_refuses_a_bad_schedule_or_lengthscale_setting():
    def loop(**options):
        return LearningLoop(policy=Policy.crkr(output_bounds()), rng=np.random.default_rng(0), **options)

    with pytest.raises(ValueError, match="decay"):
        loop(lam_decay=0.0)
    with pytest.raises(ValueError, match="lengthscale_every"):
        loop(lengthscale_every=-1)
    with pytest.raises(ValueError, match="lengthscale_samples"):
        loop(lengthscale_samples=1)
    with pytest.raises(ValueError, match="max_samples"):
        Policy.crkr(output_bounds()).fit_lengthscales(1)
