"""Real runs of the imitation experiments (Figs. 3-8): their claims, reproducibility and figures."""

import subprocess
import sys

import numpy as np
import pytest
from mcap.reader import make_reader
from paths import ROOT, compose, run

from experiments.run import run_experiment
from rskills.figures.registry import FIGURES, MissingRunError
from rskills.figures.save import save
from rskills.logs import LogReader

TOL = 1e-6


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Run every imitation experiment once; ``runs[name]`` is its LogReader."""
    root = tmp_path_factory.mktemp("runs")
    return {name: run(root / name / "default", f"experiment={name}")
            for name in ("fig3", "fig4", "fig5", "fig6", "fig7", "fig8")}


def claims(reader, prefix=""):
    return reader.read(prefix + "/claims")[0].values


@pytest.mark.parametrize("name", ["fig3", "fig4", "fig5", "fig6", "fig7", "fig8"])
def test_qp_meets_its_final_state(runs, name):
    values = claims(runs[name])
    assert values["qp_final_position_error"] < TOL
    assert values["qp_final_velocity_error"] < TOL


def test_fig4_qp_uses_the_new_duration_and_start(runs):
    planned = runs["fig4"].read("/qp/planned")[0]
    assert planned.t[-1] == pytest.approx(0.8)
    assert planned.q[0, 0] == pytest.approx(-0.5)


def test_fig5_dmp_leaves_the_limits_and_qp_stays_inside(runs):
    values = claims(runs["fig5"])
    limit = values["position_limit"]
    assert values["dmp_max_abs_position"] > limit + 0.1
    planned = runs["fig5"].read("/qp/planned")[0]
    assert np.all(np.abs(planned.q) <= limit + TOL)


def test_fig6_via_point_is_met(runs):
    values = claims(runs["fig6"])
    assert values["via_position_error"] < TOL
    assert values["via_velocity_error"] < TOL


def test_fig7_controller_recovers_from_the_disturbance(runs):
    """Critically damped error dynamics (poles at -7.5 s⁻¹ for α = 15): measured 0.89 rad peak, 0.043 rad at
    t_f. Stated tolerance: below 0.06 rad at t_f, i.e. under 7 % of the peak."""
    values = claims(runs["fig7"])
    assert values["disturbance_peak_error"] > 0.5
    assert values["recovery_error_at_tf"] < 0.06


def test_fig8_smoothing_is_needed_for_the_qp(runs):
    filtered, raw = claims(runs["fig8"]), claims(runs["fig8"], "/raw")
    assert filtered["qp_rms_acceleration_error_vs_truth"] < 10.0  # measured 2.8 rad/s²
    assert raw["qp_rms_acceleration_error_vs_truth"] > 20 * filtered["qp_rms_acceleration_error_vs_truth"]


def test_fig3_logs_30_weighted_gaussians(runs):
    basis = runs["fig3"].read("/qp/basis")[0].arrays
    assert basis["weights"].shape == (30,)
    np.testing.assert_allclose(basis["weighted"].sum(axis=1), runs["fig3"].read("/qp/planned")[0].qdd[:, 0],
                               atol=1e-9)


def test_the_same_config_twice_gives_identical_messages(runs, tmp_path):
    again = run_experiment(compose("experiment=fig7"), tmp_path / "again")

    def messages(path):
        with open(path, "rb") as f:
            return [(c.topic, m.log_time, m.data) for _, c, m in make_reader(f).iter_messages()]

    assert messages(runs["fig7"].path) == messages(again)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["fig3", "fig4", "fig5", "fig6", "fig7", "fig8"])
def test_a_figure_drawn_twice_is_byte_identical(runs, tmp_path, name):
    spec = FIGURES[name]
    first = save(spec.draw([runs[name]]), tmp_path / "a" / name)
    second = save(spec.draw([runs[name]]), tmp_path / "b" / name)
    for a, b in zip(first, second):
        assert a.read_bytes() == b.read_bytes(), a.name


def test_a_missing_run_names_the_make_target(tmp_path):
    with pytest.raises(MissingRunError, match="make fig5"):
        FIGURES["fig5"].open_runs([tmp_path / "nowhere"])


@pytest.mark.slow
def test_a_joblib_multirun_writes_one_log_per_job(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "experiments.run", "-m", "experiment=fig4", "primitive.qpmp.n_basis=30,60",
         "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", f"hydra.sweep.dir={tmp_path}"],
        cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-2000:]
    logs = sorted(tmp_path.glob("*/log.mcap"))
    assert [p.parent.name for p in logs] == ["primitive.qpmp.n_basis=30", "primitive.qpmp.n_basis=60"]
    for path in logs:
        assert LogReader(path).config()["primitive"]["qpmp"]["n_basis"] in (30, 60)
