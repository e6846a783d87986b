"""``python -m rskills.bench.sweep_bench [--launchers joblib,ray,submitit_local] [--sizes short,long] [--workers 2]
[--out DIR]``: the launchers' own overhead on one sweep, and the cost of a Fig. 9 trial (``make bench-sweep``).

Each launcher runs the same 20-job Fig. 9 sweep (4 λ × 5 seeds) into a fresh directory, through the CLI
(``python -m experiments.run -m``), on ``--workers`` workers, with jobs of each size in ``--sizes``
(:data:`JOB_SIZES`): ``short`` jobs (2 epochs of 10 + 10 throws, ~1 s each on a quiet machine), whose sweep a fixed
start-up of a few seconds dominates, and ``long`` ones (5 epochs of 50 + 50 throws, 550 trials, a fifth of a Fig. 9
job), the launchers of ``--long-launchers`` only. Rounds alternate the launchers (joblib, ray, …, joblib, ray, …), so
that a change of the machine's load falls on all of them; each sweep is compared with joblib's of the same round and
size.

Measured: the sweep's wall time W around the CLI call, and each job's own time T_i (its log's wall clock from start
to end, :mod:`rskills.figures.sweep_summary`). The launcher's overhead is W − ΣT_i / workers: starting the driver,
the workers and the jobs' processes, importing, passing configs and results, idle workers. Ray's own fixed cost is
measured apart as well (:func:`measure_ray_startup`: starting a local instance as the launcher does, one trivial
task per worker, and stopping it), against the 10 % of joblib's wall time that the issue's goal allows. Then one
whole Fig. 9 job (25 epochs of 50 + 50 throws, λ = 1, seed 0) gives the cost of a trial, from which the wall time of
a larger sweep is estimated (:func:`estimate`).

Writes ``sweep.json`` (every number) and ``sweep.md`` (the tables) to ``DIR`` (default ``results/bench``). Wall
times on a shared machine are noisy; the overhead is a difference of two of them.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from hydra_plugins.rskills_launchers.config import RayLocalConf
from rskills.figures.sweep_summary import FINISHED, summarize

REPO_ROOT = Path(__file__).resolve().parents[2]
DEFAULT_OUT = REPO_ROOT / "results" / "bench"
JOB = ("experiment=fig9", "experiment.final_throws=0", "logging.progress=false")
JOB_SIZES = {
    "short": ("experiment.epochs=2", "experiment.train_throws=10", "experiment.test_throws=10"),
    "long": ("experiment.epochs=5", "experiment.train_throws=50", "experiment.test_throws=50"),
}
"""Each sweep job's size: epochs of exploration + test throws (a Fig. 9 job is 25 epochs of 50 + 50)."""
SWEEP = ("learner.lam=0.01,0.1,1.0,2.0", "seed=0,1,2,3,4")
LAUNCHERS = {
    "joblib": lambda workers: ("hydra/launcher=joblib", f"hydra.launcher.n_jobs={workers}"),
    "ray": lambda workers: ("hydra/launcher=ray", f"hydra.launcher.local.num_cpus={workers}"),
    "submitit_local": lambda workers: ("hydra/launcher=submitit_local",
                                       f"hydra.launcher.array_parallelism={workers}"),
}
FULL_JOB = ("experiment=fig9", "learner.lam=1.0", "seed=0", "logging.progress=false")
"""A whole Fig. 9 job (its config's 25 epochs of 50 exploration and 50 test throws, recording as in the sweep)."""
SCALES = (1, 8, 64)
"""Core counts of the estimate."""


def run_sweep(out: Path, overrides: tuple[str, ...]) -> float:
    """Run ``python -m experiments.run -m OVERRIDES`` into ``out``; returns its wall time [s]."""
    command = [sys.executable, "-m", "experiments.run", "-m", *overrides, f"hydra.sweep.dir={out}"]
    start = time.perf_counter()
    result = subprocess.run(command, cwd=REPO_ROOT, capture_output=True, text=True, check=False)
    elapsed = time.perf_counter() - start
    if result.returncode != 0:
        raise RuntimeError(f"sweep {' '.join(overrides)} failed:\n{result.stderr[-3000:]}")
    return elapsed


def measure_launcher(launcher: str, workers: int, root: Path, size: str = "short") -> dict[str, Any]:
    """The 20-job sweep of ``size`` jobs on ``launcher``: wall time, the jobs' summed time, the overhead (module
    docstring)."""
    out = root / f"{size}-{launcher}"
    load = os.getloadavg()[0]
    wall = run_sweep(out, (*JOB, *JOB_SIZES[size], *SWEEP, *LAUNCHERS[launcher](workers)))
    rows = summarize(out)
    if not rows or any(row.status != FINISHED for row in rows):
        raise RuntimeError(f"{launcher}: not every job finished: {[(row.job, row.status) for row in rows]}")
    jobs = sum(row.wall_time_s for row in rows)
    overhead = wall - jobs / workers
    return {"launcher": launcher, "size": size, "workers": workers, "jobs": len(rows),
            "trials": sum(row.trials for row in rows),
            "wall_s": wall, "job_seconds": jobs, "overhead_s": overhead, "overhead_per_job_s": overhead / len(rows),
            "load_before": load, "load_after": os.getloadavg()[0]}


RAY_STARTUP = """
import json, sys, time
t0 = time.perf_counter()
from hydra.utils import instantiate
from omegaconf import OmegaConf
from hydra_plugins.rskills_launchers.config import RayConf
launcher = instantiate(OmegaConf.structured(RayConf), local={"num_cpus": int(sys.argv[1])})
t1 = time.perf_counter()
assert launcher.start()  # imports Ray, after setting its switches
t2 = time.perf_counter()
import ray
ready = ray.remote(num_cpus=1)(lambda: None)
ray.get([ready.remote() for _ in range(int(sys.argv[1]))])
t3 = time.perf_counter()
ray.shutdown()
t4 = time.perf_counter()
print(json.dumps({"import_s": t1 - t0, "start_s": t2 - t1, "first_tasks_s": t3 - t2, "shutdown_s": t4 - t3}))
"""
"""Ray's fixed cost in a fresh interpreter: importing it, starting a local instance with the launcher's options,
one trivial task per worker (the instance's first workers ready), stopping it."""


def measure_ray_startup(workers: int) -> dict[str, Any]:
    """Ray's fixed cost per sweep (:data:`RAY_STARTUP`), by phase [s], and their total."""
    start = time.perf_counter()
    result = subprocess.run([sys.executable, "-c", RAY_STARTUP, str(workers)], cwd=REPO_ROOT, capture_output=True,
                            text=True, check=False)
    wall = time.perf_counter() - start
    if result.returncode != 0:
        raise RuntimeError(f"Ray's start-up failed:\n{result.stderr[-3000:]}")
    phases = json.loads(result.stdout.strip().splitlines()[-1])
    return {**phases, "total_s": sum(phases.values()), "process_wall_s": wall, "load_before": os.getloadavg()[0]}


def measure_trial(root: Path) -> dict[str, Any]:
    """One whole Fig. 9 job with the basic launcher: its time, trials and seconds per trial."""
    out = root / "full"
    wall = run_sweep(out, FULL_JOB)
    (row,) = summarize(out)
    return {"job_wall_s": wall, "job_seconds": row.wall_time_s, "trials": row.trials,
            "seconds_per_trial": row.wall_time_s / row.trials}


def estimate(seconds_per_trial: float, trials_per_job: int, jobs: int, cores: int,
             overhead_per_job_s: float) -> float:
    """Wall time [s] of ``jobs`` equal jobs on ``cores`` single-threaded workers: ⌈jobs / cores⌉ rounds of a
    job's time (its trials and the launcher's overhead per job)."""
    return math.ceil(jobs / cores) * (trials_per_job * seconds_per_trial + overhead_per_job_s)


def vs_joblib(launchers: list[dict[str, Any]], m: dict[str, Any]) -> float | None:
    """``m``'s wall time over joblib's in the same round and size, or None (no such joblib sweep)."""
    base = next((b["wall_s"] for b in launchers
                 if b["launcher"] == "joblib" and b["round"] == m["round"] and b.get("size") == m.get("size")), None)
    return m["wall_s"] / base if base else None


def report(launchers: list[dict[str, Any]], trial: dict[str, Any] | None, jobs: int,
           ray_startup: list[dict[str, Any]] | None = None, ray_settings: dict[str, Any] | None = None,
           ray_env: dict[str, str] | None = None) -> str:
    first = launchers[0]
    lines = ["# Sweep launchers: overhead on 2 cores", "",
             f"The same {first['jobs']}-job Fig. 9 sweep ({' '.join(SWEEP)}) on {first['workers']} workers, with "
             "jobs of each size: " + "; ".join(f"{size} `{' '.join(JOB_SIZES[size])}`" for size in JOB_SIZES) +
             ". Overhead = wall − Σ job time / workers (module `rskills.bench.sweep_bench`). Wall times on a "
             "shared machine: noisy.", ""]
    if ray_settings is not None:
        lines += [f"Ray's local instance: `_system_config` {json.dumps(ray_settings)}"
                  + (f"; its processes' environment {json.dumps(ray_env)}" if ray_env else "") + ".", ""]
    lines += ["| round | size | launcher | wall [s] | Σ job time [s] | overhead [s] | overhead per job [s] | wall vs "
              "joblib (same round) | load average (1 min) before, after |",
              "|---:|---|---|---:|---:|---:|---:|---:|---|"]
    for m in launchers:
        ratio = vs_joblib(launchers, m)
        lines.append(f"| {m['round']} | {m.get('size', 'short')} | {m['launcher']} | {m['wall_s']:.1f} | "
                     f"{m['job_seconds']:.1f} | {m['overhead_s']:.1f} | {m['overhead_per_job_s']:.2f} | "
                     f"{f'{ratio - 1:+.0%}' if ratio else '–'} | {m['load_before']:.1f}, {m['load_after']:.1f} |")
    summary = []
    for size in JOB_SIZES:
        for name in LAUNCHERS:
            sweeps = [m for m in launchers if m["launcher"] == name and m.get("size") == size]
            if not sweeps:
                continue
            overhead = statistics.median([m["overhead_per_job_s"] for m in sweeps])
            ratios = [r for r in (vs_joblib(launchers, m) for m in sweeps) if r is not None]
            middle = statistics.median(ratios) if ratios else None
            ratio = (f"{middle - 1:+.1%} | {'yes' if abs(middle - 1) <= 0.1 else 'no'}"
                     if middle is not None and name != "joblib" else "– | –")
            summary.append(f"| {size} | {name} | {len(sweeps)} | {overhead:.2f} | {ratio} |")
    if summary:
        lines += ["", "| size | launcher | rounds | overhead per job, median [s] (goal < 2) | wall vs joblib, median "
                  "| within 10 % |", "|---|---|---:|---:|---:|---|", *summary]
    joblib_walls = sorted(m["wall_s"] for m in launchers if m["launcher"] == "joblib" and m.get("size") == "short")
    if ray_startup:
        lines += ["", "# Ray's fixed cost per sweep", "",
                  "A fresh interpreter imports Ray, starts a local instance with the launcher's options, runs one "
                  "trivial task per worker and stops it (module `rskills.bench.sweep_bench`, `RAY_STARTUP`).", "",
                  "| import the launcher [s] | import Ray, start [s] | first tasks [s] | shutdown [s] | total [s] "
                  "| load before |",
                  "|---:|---:|---:|---:|---:|---:|"]
        lines += [f"| {r['import_s']:.2f} | {r['start_s']:.2f} | {r['first_tasks_s']:.2f} | {r['shutdown_s']:.2f} | "
                  f"{r['total_s']:.2f} | {r['load_before']:.1f} |" for r in ray_startup]
        if joblib_walls:
            median = statistics.median(joblib_walls)
            lines += ["", f"10 % of joblib's wall time on the short jobs (median {median:.1f} s) is "
                      f"{0.1 * median:.1f} s."]
    if trial is not None:
        joblib = [m["overhead_per_job_s"] for m in launchers if m["launcher"] == "joblib"]
        overhead = max(statistics.median(joblib), 0.0) if joblib else 0.0
        lines += ["", f"# A Fig. 9 trial: {trial['seconds_per_trial'] * 1e3:.1f} ms",
                  "", f"One whole Fig. 9 job (`{' '.join(FULL_JOB[1:3])}`): {trial['trials']} trials in "
                  f"{trial['job_seconds']:.1f} s of its own time ({trial['job_wall_s']:.1f} s with the process's "
                  "start-up).", "",
                  f"Estimated wall time of a 10× larger sweep ({jobs} jobs of {trial['trials']} trials; "
                  f"+{overhead:.2f} s per job, joblib's measured overhead (median)):", "",
                  "| cores | estimate |", "|---:|---:|"]
        for cores in SCALES:
            seconds = estimate(trial["seconds_per_trial"], trial["trials"], jobs, cores, overhead)
            lines.append(f"| {cores} | {seconds / 60:.1f} min |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m rskills.bench.sweep_bench", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--launchers", default=",".join(LAUNCHERS), help="comma-separated, of " + ", ".join(LAUNCHERS))
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--sizes", default="short", help="comma-separated job sizes, of " + ", ".join(JOB_SIZES))
    parser.add_argument("--long-launchers", default="joblib,ray",
                        help="the launchers that also run the long jobs (of --launchers)")
    parser.add_argument("--repeats", type=int, default=1, help="rounds over the launchers (each round in turn, "
                        "so that a change of the machine's load falls on all of them)")
    parser.add_argument("--no-trial", action="store_true", help="skip the whole Fig. 9 job")
    parser.add_argument("--ray-startup", type=int, default=2, metavar="N",
                        help="times to measure Ray's fixed cost alone (0: not; needs the ray extra)")
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT)
    args = parser.parse_args(argv)
    names, sizes, long_names = args.launchers.split(","), args.sizes.split(","), args.long_launchers.split(",")
    for given, known, what in ((names + long_names, LAUNCHERS, "launchers"),
                               (sizes, JOB_SIZES, "sizes")):
        unknown = sorted(set(given) - set(known))
        if unknown:
            parser.error(f"unknown {what} {unknown}; known: {list(known)}")
    plan = [(size, name) for size in sizes for name in names if size == "short" or name in long_names]
    root = Path(tempfile.mkdtemp(prefix="sweep-bench-"))
    try:
        launchers = []
        for round_ in range(args.repeats):
            for size, name in plan:
                launchers.append({"round": round_, **measure_launcher(name, args.workers, root / str(round_), size)})
                print(f"{name}: {launchers[-1]}", flush=True)
        ray_startup = [measure_ray_startup(args.workers) for _ in range(args.ray_startup)] if "ray" in names else []
        for measured in ray_startup:
            print(f"ray start-up: {measured}", flush=True)
        trial = None if args.no_trial else measure_trial(root)
    finally:
        shutil.rmtree(root, ignore_errors=True)
    jobs = 10 * 20
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "sweep.json").write_text(json.dumps(
        {"launchers": launchers, "ray_startup": ray_startup, "trial": trial,
         "ray_system_config": RayLocalConf().system_config, "ray_env": RayLocalConf().env,
         "machine": {"platform": platform.platform(), "python": sys.version.split()[0]}}, indent=2))
    (args.out / "sweep.md").write_text(report(launchers, trial, jobs, ray_startup, RayLocalConf().system_config,
                                              RayLocalConf().env))
    print(f"wrote {args.out / 'sweep.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
