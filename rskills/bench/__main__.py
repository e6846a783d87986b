"""``python -m rskills.bench [--quick] [--out DIR]``: measure rskills against its baselines in one run.

Writes ``bench.json`` (every number, plus the machine) and ``bench.md`` (the summary table) to ``DIR``
(default ``results/bench`` in the repository). Threads are not set here; set ``OMP_NUM_THREADS`` etc. outside
(``make bench`` does).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

from rskills.bench import (
    anms_bench,
    dmp_bench,
    ekf_bench,
    learning_bench,
    logging_bench,
    qpmp_bench,
    sim_bench,
    trial_bench,
)
from rskills.bench.report import table_rows, write_results
from rskills.logs.provenance import package_versions

REPO_ROOT = Path(__file__).resolve().parents[2]
DEFAULT_OUT = REPO_ROOT / "results" / "bench"
PACKAGES = ("numpy", "scipy", "piqp", "daqp", "proxsuite", "cvxopt", "movement-primitives", "mcap", "protobuf",
            "mujoco", "dm-control")
THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")

REPEATS = {
    "full": {"equality": {"repeats": 5000, "piqp_repeats": 500, "cvxopt_repeats": 50},
             "limits": {"repeats": 200, "full_repeats": 5, "cvxopt_repeats": 3},
             "limits_hard": {"goals": 50}, "working_sets": {"goals": 10, "repeats": 3},
             "logging": {"trials": 100, "warmup": 2}, "logging_tt": {"trials": 60, "warmup": 2},
             "crkr": {"repeats": 200, "refit_repeats": 10}, "gp": {"repeats": 3, "baseline_repeats": 1},
             "anms": {}, "anms_incremental": {}, "ekf": {}, "sim": {"repeats": 20, "composer_repeats": 5},
             "learning_trial": {"train_throws": 50, "test_throws": 50, "rounds": 3}},
    "quick": {"equality": {"repeats": 20, "piqp_repeats": 2, "cvxopt_repeats": 1},
              "limits": {"repeats": 2, "full_repeats": 1, "cvxopt_repeats": 1},
              "limits_hard": {"goals": 3}, "working_sets": {"goals": 2, "repeats": 1},
              "logging": {"trials": 3, "warmup": 1}, "logging_tt": {"trials": 2, "warmup": 1},
              "crkr": {"repeats": 5, "refit_repeats": 1}, "gp": {"repeats": 1, "baseline_repeats": 1, "n": 100},
              "anms": {"repeats": 1, "naive_sizes": (500, 1000, 2000), "naive_repeats": 1},
              "anms_incremental": {"n": 2000, "repeats": 50, "scratch_repeats": 1},
              "ekf": {"repeats": 200, "baseline_repeats": 200, "warmup": 20, "component_repeats": 200},
              "sim": {"repeats": 2, "composer_repeats": 1},
              "learning_trial": {"train_throws": 3, "test_throws": 3, "rounds": 1}},
}


def machine() -> dict:
    """Platform, CPUs, BLAS, thread variables and package versions (deterministic on one machine)."""
    versions = package_versions(PACKAGES)
    cpu_model = "unknown"
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as info:
            names = [line.split(":", 1)[1].strip() for line in info if line.startswith("model name")]
        cpu_model = names[0] if names else cpu_model
    except OSError:
        pass
    try:
        import numpy as np

        blas = np.show_config(mode="dicts")["Build Dependencies"]["blas"]
        blas = f"{blas.get('name', '?')} {blas.get('version', '?')}"
    except (KeyError, TypeError, ValueError, AttributeError):  # nice to have, never worth failing for
        blas = "unknown"
    return {
        "platform": platform.platform(), "machine": platform.machine(), "python": platform.python_version(),
        "cpu_model": cpu_model, "cpu_count": os.cpu_count(),
        "cpu_count_available": len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
        "numpy_blas": blas,
        "thread_variables": {name: os.environ.get(name, "unset") for name in THREAD_VARIABLES},
        "package_versions": versions,
    }


def hitting_dmp(quick: bool) -> dict:
    """``dmp_bench.bench_hitting_dmp()`` in the shape of the other cases."""
    return _as_table_case(dmp_bench.bench_hitting_dmp(**({"repeats": 2} if quick else {})))


def _as_table_case(result: dict) -> dict:
    """``dmp_bench``'s dict (``ours_s``, ``movement_primitives_s``) in the shape of the other cases, when it
    has those keys; its own numbers are kept under ``result``."""
    if not {"ours_s", "movement_primitives_s"} <= result.keys():
        return result
    repeats = result.get("repeats")
    return {
        "title": "Hitting DMP rollout (rskills.bench.dmp_bench)",
        "problem": {key: value for key, value in result.items()
                    if key not in ("ours_s", "movement_primitives_s")},
        "ours": {"label": "rskills HittingDMP.rollout", "seconds_median": result["ours_s"],
                 "repeats": repeats},
        "baselines": {"movement_primitives": {
            "label": "movement_primitives DMPWithFinalVelocity.open_loop",
            "seconds_median": result["movement_primitives_s"], "repeats": repeats,
            "speedup_median": result["movement_primitives_s"] / result["ours_s"]}},
        "targets": [],
        "result": result,
    }


def run(quick: bool = False) -> dict:
    """Run every case and return the results dict (see ``report.py`` for its shape)."""
    repeats = REPEATS["quick" if quick else "full"]
    cases = {}
    steps = (("qpmp_equality", lambda: qpmp_bench.bench_equality(**repeats["equality"])),
             ("qpmp_limits", lambda: qpmp_bench.bench_limits(**repeats["limits"])),
             ("qpmp_limits_hard", lambda: qpmp_bench.bench_limits_hard(**repeats["limits_hard"])),
             ("qpmp_working_sets", lambda: qpmp_bench.bench_working_set_solvers(**repeats["working_sets"])),
             ("hitting_dmp", lambda: hitting_dmp(quick)),
             ("logging_trial", lambda: logging_bench.bench_logging(**repeats["logging"], limited=True)),
             ("logging_trial_equality_plan", lambda: logging_bench.bench_logging(**repeats["logging"],
                                                                                 limited=False)),
             ("logging_table_tennis", lambda: logging_bench.bench_logging_table_tennis(**repeats["logging_tt"])),
             ("crkr_add", lambda: learning_bench.bench_crkr_add(**repeats["crkr"])),
             ("crkr_add_per_output", lambda: learning_bench.bench_crkr_add(**repeats["crkr"], per_output=True)),
             ("gp_fit", lambda: learning_bench.bench_gp_fit(**repeats["gp"])),
             ("anms", lambda: anms_bench.bench_anms(**repeats["anms"])),
             ("anms_incremental", lambda: anms_bench.bench_incremental_anms(**repeats["anms_incremental"])),
             ("ekf_update", lambda: ekf_bench.bench_ekf_update(**repeats["ekf"])),
             ("sim_trial", lambda: sim_bench.bench_sim(**repeats["sim"])),
             ("learning_trial", lambda: trial_bench.bench_learning_trial("launch", **repeats["learning_trial"])),
             ("learning_trial_ekf", lambda: trial_bench.bench_learning_trial("ekf", **repeats["learning_trial"])))
    for name, step in steps:
        start = time.perf_counter()
        cases[name] = step()
        print(f"{name}: {time.perf_counter() - start:.1f} s", file=sys.stderr)
    return {"schema": "rskills.bench/1", "settings": {"quick": quick, "repeats": repeats},
            "machine": machine(), "cases": cases}


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(prog="python -m rskills.bench", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT,
                        help="directory for bench.json and bench.md (default: results/bench in the repo)")
    parser.add_argument("--quick", action="store_true", help="tiny repeats (smoke test; numbers meaningless)")
    args = parser.parse_args(argv)
    results = run(quick=args.quick)
    json_path, md_path = write_results(results, args.out)
    header = "| case | ours | baseline | ratio | target | met? |\n|---|---|---|---|---|---|\n"
    print(header + "\n".join("| " + " | ".join(row) + " |" for row in table_rows(results)))
    print(f"wrote {json_path} and {md_path}", file=sys.stderr)
    return results


if __name__ == "__main__":
    failed = [name for name, case in main()["cases"].items() if isinstance(case, dict) and "error" in case]
    sys.exit(f"benchmark cases failed: {', '.join(failed)}" if failed else 0)
