"""The sweep bench's tables: each sweep against joblib's of the same round and size, and the goals' verdicts
(from made-up numbers: a shared machine's wall clock decides no test)."""

import pytest

from rskills.bench.sweep_bench import main, report


def sweep(round_: int, size: str, launcher: str, wall: float, overhead_per_job: float = 0.5) -> dict:
    return {"round": round_, "size": size, "launcher": launcher, "jobs": 20, "workers": 2, "wall_s": wall,
            "job_seconds": 2 * wall - 20 * overhead_per_job, "overhead_s": 20 * overhead_per_job,
            "overhead_per_job_s": overhead_per_job, "load_before": 1.0, "load_after": 1.0}


def test_each_sweep_is_compared_with_joblibs_of_its_round_and_size():
    sweeps = [sweep(0, "short", "joblib", 20.0), sweep(0, "short", "ray", 25.0, 2.5),
              sweep(0, "long", "joblib", 100.0), sweep(0, "long", "ray", 104.0),
              sweep(1, "short", "joblib", 40.0), sweep(1, "short", "ray", 50.0, 2.5),
              sweep(1, "long", "joblib", 200.0), sweep(1, "long", "ray", 212.0)]
    lines = report(sweeps, None, 200).splitlines()
    assert "| 1 | long | ray | 212.0 | 414.0 | 10.0 | 0.50 | +6% | 1.0, 1.0 |" in lines
    assert "| short | ray | 2 | 2.50 | +25.0% | no |" in lines  # 25 % slower in both rounds
    assert "| long | ray | 2 | 0.50 | +5.0% | yes |" in lines  # 4 % and 6 %
    assert "| long | joblib | 2 | 0.50 | – | – |" in lines


def test_an_unknown_job_size_is_refused(capsys):
    with pytest.raises(SystemExit):
        main(["--sizes", "short,huge"])
    assert "unknown sizes ['huge']" in capsys.readouterr().err
