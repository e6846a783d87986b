"""``python -m rskills.bench --quick``: the files, and numbers consistent with one another (never the times'
values: a shared machine's wall clock decides no test)."""

import json

import pytest

from rskills.bench.__main__ import main
from rskills.bench.report import render_markdown
from rskills.sim import native

pytestmark = pytest.mark.slow  # the module's fixture runs every benchmark once

TABLE_CASES = ("qpmp_equality", "qpmp_limits", "qpmp_limits_hard",
               "logging_table_tennis", "crkr_add", "gp_fit", "anms", "ekf_update",
               "sim_trial", "learning_trial", "learning_trial_ekf")
"""Cases with a speed goal from the issues; the others (hitting_dmp, crkr_add_per_output, anms_incremental, the
imitation-trial logging rows) are
reported without one."""


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench")
    main(["--quick", "--out", str(out)])
    return json.loads((out / "bench.json").read_text(encoding="utf-8")), (out / "bench.md").read_text(
        encoding="utf-8")


def test_json_has_machine_and_every_case(quick_run):
    results, _ = quick_run
    assert results["settings"]["quick"] is True
    machine = results["machine"]
    assert {"platform", "cpu_count", "package_versions"} <= machine.keys()
    assert {"numpy", "scipy", "piqp", "cvxopt", "movement-primitives"} <= machine["package_versions"].keys()
    assert set(TABLE_CASES) | {"hitting_dmp", "crkr_add_per_output", "anms_incremental", "logging_trial",
                               "logging_trial_equality_plan"} <= results["cases"].keys()
    for name in TABLE_CASES:
        case = results["cases"][name]
        assert {"seconds_median", "seconds_min", "repeats"} <= case["ours"].keys(), name
        assert case["baselines"] and case["targets"], name
        for baseline in case["baselines"].values():
            assert baseline.get("available", True) is False or "seconds_median" in baseline, name
        assert all(isinstance(target["met"], bool) for target in case["targets"]), name


def test_times_ratios_and_verdicts_agree_with_one_another(quick_run):
    """Every time is a positive duration with min <= median; every speed-up is baseline / ours; every target's
    verdict is its comparison of the measured value with the threshold it states."""
    results, _ = quick_run
    for name in TABLE_CASES:
        case = results["cases"][name]
        ours = case["ours"]
        difference = any(b.get("ratio_kind") == "fraction" for b in case["baselines"].values())
        if not difference:  # logging's cost is a difference of two timings: the machine's noise can make it < 0
            assert 0 < ours["seconds_min"] <= ours["seconds_median"] and ours["repeats"] >= 1, name
        for baseline in case["baselines"].values():
            if "speedup_median" in baseline and "seconds_median" in baseline:
                assert baseline["speedup_median"] == pytest.approx(baseline["seconds_median"] / ours["seconds_median"])
        for target in case["targets"]:
            if "seconds_max" in target:
                assert target["met"] == (ours["seconds_median"] <= target["seconds_max"]), name
            if "fraction_max" in target:  # a difference of two timings: its sign is the machine's, not checked
                fraction = case["baselines"][target["baseline"]]["logging_fraction_of_compute"]
                assert target["met"] == (fraction < target["fraction_max"]), name


def test_baselines_and_ratios_are_recorded(quick_run):
    results, _ = quick_run
    cases = results["cases"]
    assert {"piqp_direct", "cvxopt_thesis"} <= cases["qpmp_equality"]["baselines"].keys()
    assert {"piqp_full", "cvxopt_thesis"} <= cases["qpmp_limits"]["baselines"].keys()
    assert "speedup_median" in cases["qpmp_limits"]["baselines"]["piqp_full"]
    assert "logging_fraction_of_compute" in cases["logging_trial"]["baselines"]["compute"]


def test_lazy_and_full_solutions_agree(quick_run):
    results, _ = quick_run
    limits = results["cases"]["qpmp_limits"]
    assert limits["agreement"]["lazy_vs_full_max_abs_dq_rad"] < 1e-6
    assert all(rounds >= 1 for rounds in limits["problem"]["lazy_rounds_per_dof"])  # active for every DOF
    assert results["cases"]["qpmp_equality"]["baselines"]["piqp_direct"]["max_abs_dw_vs_ours"] < 1e-6
    hard = results["cases"]["qpmp_limits_hard"]
    assert hard["agreement"]["lazy_vs_full_max_abs_dq_rad"] < 1e-6
    assert hard["problem"]["same_outcome_as_full"] == "3 of 3"


def test_markdown_has_the_table(quick_run):
    results, markdown = quick_run
    assert "| case | ours | baseline | ratio | target | met? |" in markdown
    for name in TABLE_CASES:
        assert results["cases"][name]["title"] in markdown


def test_markdown_lists_cases_of_another_shape():
    results = {"cases": {"hitting_dmp": {"seconds_median": 0.5, "nested": {"n": 3}},
                         "other": {"available": False, "reason": "no module"}}}
    markdown = render_markdown(results)
    assert "`seconds_median`: 0.5" in markdown and "`nested.n`: 3" in markdown
    assert "not available: no module" in markdown


def test_learning_trial_floor_replays_the_trial_and_the_breakdown_adds_up(quick_run):
    """The floor's open-loop replay ends where the trial's ball did, every physics step of the trials is replayed,
    and the breakdown's exclusive times add up to the loop's trial (each moment counted once)."""
    results, _ = quick_run
    for name in ("learning_trial", "learning_trial_ekf"):
        problem = results["cases"][name]["problem"]
        assert problem["floor_replay_ball_difference_m"] < 1e-9, name
        assert problem["physics_steps_per_trial"] > 100, name  # an executed trial steps ~1 s at 1800 Hz
        breakdown = problem["breakdown_ms_per_trial"]
        assert sum(breakdown.values()) == pytest.approx(problem["loop_trial_ms"], rel=1e-9), name
        assert (breakdown["state_flight"] > 0) == (name == "learning_trial_ekf"), name
        assert problem["native_loops"] == (native.library() is not None), name
        floor = results["cases"][name]["baselines"]["floor"]
        assert floor["trial_over_floor"] == pytest.approx(1 / floor["speedup_median"])
