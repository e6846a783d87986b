"""Real (small) runs of the tracking experiments: Fig. 11 and the accuracy study."""

import numpy as np
import pytest
from paths import run

from rskills.figures.registry import FIGURES
from rskills.figures.save import save


@pytest.mark.slow
def test_fig11_tracks_a_bouncing_throw(tmp_path):
    reader = run(tmp_path, "experiment=fig11")
    summary = reader.read("/tracking/2mm/3pct/chi2/summary")[0].values
    assert summary["outliers"] > 0 and summary["outliers_rejected"] == summary["outliers"]
    assert summary["median_before"] < 0.03  # the goal; measured 17 mm on this throw
    assert summary["reset_throws"] == 0 and summary["diverged"] == 0
    frames = reader.read("/tracking/frames")[0].arrays
    assert frames["rejected"][frames["outlier"].astype(bool)].all()
    estimates = reader.read("/ball/estimate")
    assert estimates and estimates[-1].predictions.shape[1] == 3
    assert np.isclose(estimates[-1].prediction_times[-1] - estimates[-1].time, 0.5)
    first = save(FIGURES["fig11"].draw([reader]), tmp_path / "a" / "fig11")
    second = save(FIGURES["fig11"].draw([reader]), tmp_path / "b" / "fig11")
    assert [p.read_bytes() for p in first] == [p.read_bytes() for p in second]


@pytest.mark.slow
def test_the_gate_is_what_rejects_outliers(tmp_path):
    reader = run(tmp_path, "experiment=tracking", "experiment.throws=2", "experiment.noise_stds=[0.002]",
                 "experiment.outlier_rates=[0.1]", "experiment.gates=[chi2,none]")
    gated = reader.read("/tracking/2mm/10pct/chi2/summary")[0].values
    ungated = reader.read("/tracking/2mm/10pct/none/summary")[0].values
    assert gated["outliers_rejected"] == gated["outliers"] > 0
    assert ungated["outliers_rejected"] == 0
    assert gated["median_before"] < ungated["median_before"]
    FIGURES["tracking"].draw([reader])


@pytest.mark.slow
def test_a_recorded_stream_replays_through_the_same_tracker(tmp_path):
    from omegaconf import OmegaConf

    from experiments.tracking import tracker_settings
    from rskills.skill.state import ROBOT_TO_WORLD
    from rskills.skill.tracking import track_measurements

    reader = run(tmp_path, "experiment=fig11")
    result = track_measurements(*reader.measurements(), tracker_settings(OmegaConf.create(reader.config()["tracker"])))
    frames = reader.read("/tracking/frames")[0].arrays
    np.testing.assert_array_equal(result.rejected, frames["rejected"].astype(bool))
    logged = [e for e in reader.read("/ball/estimate")]
    replayed = ROBOT_TO_WORLD.apply(result.states[result.has_estimate][:, :3])
    np.testing.assert_allclose(replayed, [e.mean[:3] for e in logged], atol=1e-9)
