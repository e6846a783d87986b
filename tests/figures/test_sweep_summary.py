"""The sweep summary's lines per state source and λ: last epoch against the final set, with the binomial noise."""

import math

from rskills.figures.sweep_summary import FINISHED, INTERRUPTED, RunSummary, grouped


def summary(seed, source, test, final, status=FINISHED):
    return RunSummary(job=f"s{seed}", lam=1.0, seed=seed, status=status, state_source=source, evaluation="test",
                      epochs=25, test_success_rate=test, final_success_rate=final, test_throws=50, final_throws=200)


def test_the_final_set_is_set_beside_the_last_epoch_with_its_binomial_standard_error():
    rows = [summary(0, "ekf", 0.8, 0.9), summary(1, "ekf", 0.9, 0.9), summary(2, "ekf", 0.1, 0.1, INTERRUPTED),
            summary(0, "launch", 0.5, 0.5)]
    ekf, launch = grouped(rows)
    assert ekf.startswith("ekf λ=1.0: test success at epoch 25 0.850 ± 0.050") and "seeds [0, 1]" in ekf
    noise = math.sqrt(0.8 * 0.2 / 50 + 0.9 * 0.1 / 200 + 0.9 * 0.1 / 50 + 0.9 * 0.1 / 200) / 2
    assert f"final − last epoch +0.050 (binomial s.e. {noise:.3f})" in ekf
    assert launch.startswith("launch λ=1.0") and "final set 0.500 ± 0.000" in launch
    no_final = summary(0, "ekf", 0.8, math.nan)
    assert "final" not in grouped([no_final])[0]
    assert grouped([]) == []
