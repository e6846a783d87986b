"""The README's code examples run as written: a dm_control agent of one's own, and the learning loop without Hydra."""

import re
from pathlib import Path

import pytest

README = (Path(__file__).resolve().parents[1] / "README.md").read_text()


def example(heading: str) -> str:
    section = README.split(f"### {heading}\n", 1)[1]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_the_custom_agent_runs_an_episode_to_the_referees_decision(capsys):
    code = example("A dm_control agent of your own")
    assert len(code.strip().splitlines()) <= 12
    namespace = {}
    exec(compile(code, "README: custom agent", "exec"), namespace)
    env, time_step = namespace["env"], namespace["time_step"]
    assert time_step.last() and time_step.reward == 0.0 and env.task.outcome is not None
    assert env.physics.data.time < 1.5  # decided at the bounce, before the time limit
    assert capsys.readouterr().out.strip() == f"0.0 {env.task.outcome.bounce_surface}"


@pytest.mark.slow
def test_the_learning_loop_runs_without_hydra(tmp_path, monkeypatch):
    from rskills.logs import LogReader

    monkeypatch.chdir(tmp_path)
    exec(compile(example("The learning loop without Hydra"), "README: learning loop", "exec"), {})
    reader = LogReader(tmp_path / "loop.mcap")
    assert [m.values["epoch"] for m in reader.read("/epoch")] == [0, 1, 2]
    assert len(reader.read("/trials")) == 10 + 2 * (10 + 10)
