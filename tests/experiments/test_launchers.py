"""Every launcher gives the same logs, and a job killed on any launcher resumes when the sweep is rerun.

Ray's tests are marked ``ray`` (``make test-ray`` installs the ray extra and runs them; ``make test`` leaves them
out): see ``test_ray_launcher.py``.
"""

import csv
import shutil

import pytest
from sweeps import JOBS, logs, sweep
from test_striker_resume import content

from rskills.figures import sweep_summary
from rskills.figures.registry import FIGURES
from rskills.figures.sweep_summary import FINISHED, INTERRUPTED, MISSING, summarize

pytestmark = pytest.mark.slow  # subprocess sweeps


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The small sweep's logs with the basic launcher (one job after the other, in this process's child)."""
    out = tmp_path_factory.mktemp("basic")
    result = sweep(out, "basic")
    assert result.returncode == 0, result.output[-3000:]
    found = {job: content(reader) for job, reader in logs(out).items()}
    assert len(found) == JOBS
    return found


def same_logs(out, reference) -> None:
    found = logs(out)
    assert found.keys() == reference.keys()
    for job, reader in found.items():
        assert content(reader) == reference[job], f"{job}: its log differs from the basic launcher's"


def check_same_results(tmp_path, launcher, reference) -> None:
    result = sweep(tmp_path, launcher)
    assert result.returncode == 0, result.output[-3000:]
    same_logs(tmp_path, reference)
    assert [row.status for row in summarize(tmp_path)] == [FINISHED] * JOBS


def check_resume(tmp_path, launcher, reference, others_finish: bool, inspect=None) -> None:
    """Kill one job's process after its first epoch; the rerun of the sweep resumes it to the same logs.

    ``inspect(sweep_dir, killed)``, if given, looks at the sweep directory before the rerun.
    """
    first = sweep(tmp_path, launcher, kill=True)
    assert first.killed is not None, "no job was caught between its first checkpoint and its end"
    assert first.returncode != 0, first.output[-3000:]
    rows = {row.job: row.status for row in summarize(tmp_path)}
    assert rows.get(first.killed) == INTERRUPTED
    if others_finish:  # the killed job did not stop the others
        assert sorted(rows.values()) == sorted([FINISHED] * (JOBS - 1) + [INTERRUPTED])
    if inspect is not None:
        inspect(tmp_path, first.killed)
    again = sweep(tmp_path, launcher)
    assert again.returncode == 0, again.output[-3000:]
    same_logs(tmp_path, reference)
    assert "resumed after epoch" in (tmp_path / first.killed / "run.log").read_text()
    assert all(status == FINISHED for status in (row.status for row in summarize(tmp_path)))


@pytest.mark.parametrize("launcher", ["joblib", "submitit_local"])
def test_a_launcher_gives_the_basic_launchers_logs(tmp_path, launcher, reference):
    check_same_results(tmp_path, launcher, reference)


@pytest.mark.parametrize("launcher", ["basic", "joblib"])
def test_a_killed_job_resumes_when_the_sweep_is_rerun(tmp_path, launcher, reference):
    check_resume(tmp_path, launcher, reference, others_finish=False)  # their job processes run more than one job


def test_a_killed_submitit_job_resumes_and_the_summary_and_figure_name_the_runs_left_out(tmp_path, reference):
    def inspect(sweep_dir, killed):
        copy = tmp_path.parent / f"{tmp_path.name}-copy"
        shutil.copytree(sweep_dir, copy)
        lost = next(d for d in sorted(copy.iterdir()) if (d / "done").exists())
        shutil.rmtree(lost)  # as if this job had died before it started
        check_summary_and_figure(copy)

    check_resume(tmp_path, "submitit_local", reference, others_finish=True, inspect=inspect)


def check_summary_and_figure(sweep_dir) -> None:
    """Of 4 jobs, 2 finished, 1 interrupted and 1 missing: the summary lists them, the figure draws 2."""
    assert sweep_summary.main([str(sweep_dir)]) == 0
    with open(sweep_dir / "summary.csv") as f:
        rows = list(csv.DictReader(f))
    assert sorted(row["status"] for row in rows) == sorted([FINISHED] * 2 + [INTERRUPTED, MISSING])
    for row in rows:
        assert float(row["lam"]) in (0.1, 1.0) and int(row["seed"]) in (0, 1)
        if row["status"] == FINISHED:
            assert row["epochs"] == "2" and int(row["trials"]) == 3 * 5 + 2 * 5 and float(row["wall_time_s"]) > 0
            assert 0.0 <= float(row["test_success_rate"]) <= float(row["test_hit_rate"]) <= 1.0
    spec = FIGURES["fig9"]
    with pytest.warns(UserWarning, match="truncated"):  # the killed job's log
        readers = spec.open_runs(sorted(path.parent for path in sweep_dir.glob("*/log.mcap")))
    figure = spec.draw(readers)
    note = " ".join(text.get_text() for text in figure.texts)
    assert "not drawn, 2 runs" in note and note.count("(missing)") == 1 and note.count("(interrupted)") == 1
    assert "the 2 finished runs" in figure.get_suptitle()
    drawn = {float(row["lam"]) for row in rows if row["status"] == FINISHED}
    assert len(figure.axes[1].lines) == len(drawn)  # a curve per λ of the finished runs only
