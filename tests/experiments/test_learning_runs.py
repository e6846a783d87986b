"""Real (small) runs of the learning experiments: Fig. 2 and the sparsification study."""

import numpy as np
import pytest
from paths import run

from rskills.figures.registry import FIGURES
from rskills.figures.save import save


def test_fig2_runs_the_thesis_toy(tmp_path):
    reader = run(tmp_path, "experiment=fig2")
    assert reader.config()["learner"]["lam"] == 1.0  # the experiment chose the toy learner
    samples = reader.read("/learner/sample")
    assert len(samples) == 6  # a demonstration and five exploration iterations
    assert samples[0].cost == 0.0
    posterior = reader.read("/crkr/posterior")[-1].arrays
    assert np.all(posterior["variance"] >= -1e-12)
    k = int(np.argmin(np.abs(posterior["x"] - samples[0].state[0])))
    assert posterior["variance"][k] < 1e-3 < posterior["variance"].max()  # certain at the demonstration only
    from matplotlib.collections import LineCollection

    figure = FIGURES["fig2"].draw([reader])
    costs = np.array([s.cost for s in samples])
    for ax in figure.axes:  # every cost bar stays on the axes; a clipped one has its cost written
        low, high = ax.get_ylim()
        bars = [c for c in ax.collections if isinstance(c, LineCollection)]
        ends = np.concatenate([np.asarray(seg)[:, 1] for c in bars for seg in c.get_segments()])
        assert len(ends) == 2 * len(samples) and np.all((ends >= low) & (ends <= high))
        clipped = (np.array([s.goal[0] for s in samples]) + costs > high) | \
            (np.array([s.goal[0] for s in samples]) - costs < low)
        assert clipped.any()  # the toy's bad samples cost far more than the axis
        written = sorted(t.get_text() for t in ax.texts)
        assert written == sorted(f"cost {c:.1f}" for c in costs[clipped])
    first = save(FIGURES["fig2"].draw([reader]), tmp_path / "a" / "fig2")
    second = save(FIGURES["fig2"].draw([reader]), tmp_path / "b" / "fig2")
    assert [p.read_bytes() for p in first] == [p.read_bytes() for p in second]


@pytest.mark.slow
def test_sparsification_study_keeps_its_budgets(tmp_path):
    reader = run(tmp_path, "experiment=sparsification", "experiment.samples=400", "experiment.full_limit=200",
                 "experiment.evaluate_every=100", "experiment.test_states=50", "learner.budget=60")
    for task in ("toy1d", "synthetic6d"):
        for scheme in ("full", "first", "nguyen-tuong", "anms"):
            curve = [m.values for m in reader.read(f"/{task}/{scheme}/learning_curve")]
            assert curve, (task, scheme)
            assert curve[-1]["samples"] == (200 if scheme == "full" else 400)
            for point in curve:
                assert np.isfinite(point["test_cost"])
                if scheme == "full":
                    assert point["regressed_on"] == point["samples"]
                else:
                    assert point["regressed_on"] <= 60
    FIGURES["sparsification"].draw([reader])


@pytest.mark.parametrize("override", ["experiment.iterations=abc", "experiment.foo=1"])
def test_learning_configs_reject_bad_overrides(compose_config, override):
    with pytest.raises(Exception, match=override.split("=")[0].split(".")[-1]):
        compose_config("experiment=fig2", override)


def test_the_lambda_sweep_figure_reads_one_run_per_job(tmp_path):
    readers = [run(tmp_path / f"lam{lam}-seed{seed}", "experiment=lambda_sweep", f"learner.lam={lam}",
                   f"seed={seed}", "experiment.samples=120", "experiment.evaluate_every=40",
                   "experiment.test_states=20", "learner.budget=30")
               for lam in (0.1, 1.0) for seed in (0, 1)]
    assert {r.config()["learner"]["lam"] for r in readers} == {0.1, 1.0}
    first = [m.values["test_cost"] for m in readers[0].read("/synthetic6d/anms/learning_curve")]
    other_seed = [m.values["test_cost"] for m in readers[1].read("/synthetic6d/anms/learning_curve")]
    assert first != other_seed  # the seed drives the learning; the task stays the same
    figure = FIGURES["lambda_sweep"].draw(readers)
    assert len(figure.axes[0].lines) == 2


def test_sweep_figures_find_their_runs(tmp_path):
    spec = FIGURES["lambda_sweep"]
    for job in ("learner.lam=0.1,seed=0", "learner.lam=1.0,seed=0"):
        (tmp_path / "lambda_sweep" / "sweep" / job).mkdir(parents=True)
        (tmp_path / "lambda_sweep" / "sweep" / job / "log.mcap").touch()
    assert [p.name for p in spec.default_runs(tmp_path)] == ["learner.lam=0.1,seed=0", "learner.lam=1.0,seed=0"]
