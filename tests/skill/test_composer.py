"""The learning loop without Hydra, on the fast path and through dm_env (experiment.backend=composer): the same
records for the same seed."""

import numpy as np
import pytest

from rskills.logs import LogReader, Recorder
from rskills.sim.robots import BIOROB
from rskills.skill import LaunchState, LearningLoop, Policy, Striker, output_bounds
from rskills.skill.composer import composer_striker


def run(path, striker):
    policy = Policy.crkr(output_bounds(), lam=1.0)
    loop = LearningLoop(policy=policy, robot=BIOROB, state_source=LaunchState(), striker=striker,
                        rng=np.random.default_rng(5), train_throws=2, test_throws=2, demonstrations=2,
                        record_trials=3)
    with Recorder(path, experiment="loop", config={}, seed=5) as rec:
        loop.run(1, rec)
    return LogReader(path)


def records(reader):
    out = {}
    for topic in reader.topics():
        out[topic] = [(r.time, {k: repr(np.asarray(v).tolist()) for k, v in r.arrays_dict().items()  # NaN == NaN
                                if k != "seconds_per_trial"}, r.attrs_dict()) for r in reader.read(topic)]
    return out


@pytest.mark.slow
def test_the_composer_backend_gives_the_fast_paths_records(tmp_path):
    fast = run(tmp_path / "fast.mcap", Striker(BIOROB, 0.5))
    striker = composer_striker(BIOROB, 0.5)
    composer = run(tmp_path / "composer.mcap", striker)
    assert len(fast.read("/trials")) == 2 + 2 + 2 and "/trial/executed" in fast.topics()
    assert records(composer) == records(fast)
    sim = striker.sim
    assert sim.episodes > 6  # every trial, demonstration and flight was an episode of the environment
    successes = sum(int(r.outcome["success"]) for r in composer.read("/trials"))
    demonstrated = len([r for r in composer.read("/learner/sample") if r.time == 0.0])
    assert set(sim.rewards) <= {0.0, 1.0}  # the task's reward: 1 for every successful trial and demonstration
    assert sum(sim.rewards) >= successes + demonstrated == successes + 2
