"""A sweep's runs at a glance: ``python -m rskills.figures.sweep_summary results/runs/fig9/sweep`` writes
``summary.csv`` in the sweep directory, one row per job: λ, seed, state source, evaluation set, status, the last
epoch's rates (on the test set, or a validation run's on the validation set), the final set's rates, trials, wall
time; and prints the mean ± std over seeds of the last epoch's and the final set's success per state source and λ.

A job's status comes from its run directory's ``status`` file (:mod:`rskills.logs.status`):

- ``finished`` — ``complete``: its run ended cleanly;
- ``interrupted`` — ``interrupted: SIGINT|SIGTERM`` (stopped, its log finished), or ``running`` when the sweep is
  over (killed without a chance to write: SIGKILL, out of memory, a lost node; or still running): rerunning the
  sweep resumes it from its last epoch (``experiment.resume``);
- ``failed`` — ``failed: <error>``: it raised; rerunning the sweep resumes it too, and likely fails the same way;
- ``missing`` — the sweep asked for it (``multirun.yaml``) but it left neither a log nor a status: it died before
  it started, or the sweep was stopped first.

A run directory without a status file (written before there was one) is ``finished`` if its log was closed as
complete and no checkpoint is left (or the striker's ``done`` marker is there), else ``interrupted``. The
``reason`` column holds the status line of a run that did not finish.

The jobs the sweep asked for are the product of its comma-separated overrides (``learner.lam=0.01,0.1 seed=0,1``)
as ``multirun.yaml`` records them; a run is matched to a job by the values of those keys in its resolved config.
Sweeps written with other sweep syntax (``range(...)``, ``choice(...)``) list only the runs found.
"""

from __future__ import annotations

import argparse
import csv
import datetime as dt
import itertools
import math
import sys
import warnings
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import yaml

from rskills.logs import LogError, LogReader
from rskills.logs import status as run_status

FINISHED, INTERRUPTED, FAILED, MISSING = "finished", "interrupted", "failed", "missing"
STATUSES = (FINISHED, INTERRUPTED, FAILED, MISSING)
RATES = ("test_success_rate", "test_return_rate", "test_hit_rate")
"""The final epoch's rates listed (``/epoch`` of a striker run)."""
FINAL_RATES = ("final_success_rate", "final_return_rate", "final_hit_rate")
"""The final set's rates listed (``/final``; NaN for a run that played none)."""
FILENAME = "summary.csv"


@dataclass(frozen=True)
class RunSummary:
    """One job of a sweep.

    Attributes
    ----------
    job : str
        The job's directory name (its overrides), or for a missing job its swept overrides.
    lam, seed : float, int or None
        ``learner.lam`` and ``seed`` (None if unknown).
    state_source, evaluation : str or None
        ``experiment.state_source`` and ``experiment.evaluation`` (None if the config has none).
    status : str
        ``finished``, ``interrupted``, ``failed`` or ``missing`` (module docstring).
    epochs : int
        The last epoch logged (-1: none).
    test_success_rate, test_return_rate, test_hit_rate : float
        That epoch's rates (NaN if none): on the evaluation set.
    final_success_rate, final_return_rate, final_hit_rate : float
        The final policy's rates on the final set (NaN if it played none).
    test_throws, final_throws : int
        Throws of the evaluation set per epoch, and of the final set (0: none).
    trials : int
        Trials logged (``/trials``).
    wall_time_s : float
        Wall-clock seconds of the run's log, from its start to its end (a resumed run: since its last start;
        NaN if unfinished).
    reason : str
        The status file's line of a run that did not finish (``interrupted: SIGTERM``, ``failed: ...``,
        ``running``); empty otherwise.
    """

    job: str
    lam: float | None
    seed: int | None
    status: str
    state_source: str | None = None
    evaluation: str | None = None
    epochs: int = -1
    test_success_rate: float = math.nan
    test_return_rate: float = math.nan
    test_hit_rate: float = math.nan
    final_success_rate: float = math.nan
    final_return_rate: float = math.nan
    final_hit_rate: float = math.nan
    test_throws: int = 0
    final_throws: int = 0
    trials: int = 0
    wall_time_s: float = math.nan
    reason: str = ""


@dataclass(frozen=True)
class Run:
    """One run directory, its log read once: its summary, its resolved config, and the values of its records.

    Attributes
    ----------
    summary : RunSummary
    config : dict
        The resolved config (the log's; ``config.yaml``'s for a run that stopped before its log was readable).
    epochs : list of dict
        The values of each ``/epoch`` record, in order (empty if none).
    final : dict
        The values of the last ``/final`` record (empty for a run that played no final set).
    """

    summary: RunSummary
    config: dict[str, Any]
    epochs: list[dict[str, Any]] = field(default_factory=list)
    final: dict[str, Any] = field(default_factory=dict)


def _scalar(text: str) -> Any:
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError:
        return text


def _lookup(config: dict[str, Any], dotted: str) -> Any:
    node: Any = config
    for key in dotted.split("."):
        if not isinstance(node, dict) or key not in node:
            return None
        node = node[key]
    return node


def requested_jobs(sweep_dir: Path) -> list[dict[str, Any]] | None:
    """The swept values of every job ``multirun.yaml`` asked for, ``[{key: value}]``; None if not known."""
    path = Path(sweep_dir) / "multirun.yaml"
    if not path.is_file():
        return None
    task = (yaml.safe_load(path.read_text()) or {}).get("hydra", {}).get("overrides", {}).get("task", [])
    swept: dict[str, list[Any]] = {}
    for override in task:
        key, _, value = str(override).partition("=")
        if "(" in value:  # range(), choice(), glob(): not expanded here
            return None
        if "," in value and value[:1] not in "[{'\"":  # a list or a quoted string is one value
            swept[key.lstrip("+~")] = [_scalar(v) for v in value.split(",")]
    return [dict(zip(swept, values, strict=True)) for values in itertools.product(*swept.values())]


def _wall_time(metadata: dict[str, dict[str, str]]) -> float:
    try:
        start = dt.datetime.fromisoformat(metadata["rskills"]["wall_clock_start"])
        end = dt.datetime.fromisoformat(metadata["run_end"]["wall_clock_end"])
    except (KeyError, ValueError):
        return math.nan
    return (end - start).total_seconds()


def _status(line: str | None, finished_by_log: bool) -> str:
    """A job's status from its status file's ``line`` (None: no file, ``finished_by_log`` decides)."""
    if line is None:
        return FINISHED if finished_by_log else INTERRUPTED
    if line == run_status.COMPLETE:
        return FINISHED
    return FAILED if line.startswith(run_status.FAILED) else INTERRUPTED


def _read(run_dir: Path) -> Run | None:
    """One run directory, its log read once (None if it holds neither a readable log nor a status file)."""
    run_dir = Path(run_dir)
    line = run_status.read(run_dir)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # an unfinished log is expected here
            reader = LogReader(run_dir / "log.mcap")
            epochs = [r.values for r in reader.read("/epoch")] if "/epoch" in reader.topics() else []
            trials = len(reader.read("/trials")) if "/trials" in reader.topics() else 0
            finals = reader.read("/final") if "/final" in reader.topics() else []
            final = finals[-1].values if finals else {}
    except (FileNotFoundError, LogError):
        if line is None:
            return None
        # it stopped before its log was readable: its config is in config.yaml, written before the log
        path = run_dir / "config.yaml"
        config = (yaml.safe_load(path.read_text()) or {}) if path.is_file() else {}
        status = _status(line, finished_by_log=False)
        return Run(RunSummary(job=run_dir.name, lam=_lookup(config, "learner.lam"), seed=_lookup(config, "seed"),
                              state_source=_lookup(config, "experiment.state_source"),
                              evaluation=_lookup(config, "experiment.evaluation"), status=status,
                              reason="" if status == FINISHED else line), config)
    config, metadata = reader.config(), reader.metadata()
    closed = metadata.get("run_end", {}).get("status") == "complete"
    status = _status(line, (run_dir / "done").exists() or (closed and not (run_dir / "checkpoint.npz").exists()))
    last = epochs[-1] if epochs else {}
    summary = RunSummary(
        job=run_dir.name, lam=_lookup(config, "learner.lam"), seed=_lookup(config, "seed"),
        status=status, state_source=_lookup(config, "experiment.state_source"),
        evaluation=_lookup(config, "experiment.evaluation"), epochs=int(last.get("epoch", -1)),
        **{rate: float(last.get(rate, math.nan)) for rate in RATES},
        **{rate: float(final.get(rate, math.nan)) for rate in FINAL_RATES},
        test_throws=int(_lookup(config, "experiment.test_throws") or 0), final_throws=int(final.get("final_throws", 0)),
        trials=trials,
        wall_time_s=_wall_time(metadata) if status == FINISHED else math.nan,
        reason="" if status == FINISHED else (line or ""))
    return Run(summary, config, epochs, final)


def read_sweep(sweep_dir: Path) -> tuple[list[Run], list[RunSummary]]:
    """The runs of the sweep in ``sweep_dir`` (each log read once), and the requested jobs without one
    (``missing``)."""
    sweep_dir = Path(sweep_dir)
    found = [_read(d) for d in sorted(sweep_dir.iterdir()) if d.is_dir()] if sweep_dir.is_dir() else []
    runs = [run for run in found if run is not None]
    missing = []
    for job in requested_jobs(sweep_dir) or []:
        if not any(all(_lookup(run.config, k) == v for k, v in job.items()) for run in runs):
            name = " ".join(f"{k}={v}" for k, v in job.items())
            missing.append(RunSummary(job=name, lam=job.get("learner.lam"), seed=job.get("seed"), status=MISSING))
    return runs, missing


def summarize(sweep_dir: Path) -> list[RunSummary]:
    """Every job of the sweep in ``sweep_dir``: its runs, then the requested jobs without one (``missing``)."""
    runs, missing = read_sweep(sweep_dir)
    return [run.summary for run in runs] + missing


def write_csv(rows: Iterable[RunSummary], path: Path) -> Path:
    """Write ``rows`` to ``path`` (CSV with a header of :class:`RunSummary`'s fields); returns ``path``."""
    rows = list(rows)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(RunSummary.__dataclass_fields__))
        writer.writeheader()
        writer.writerows(asdict(row) for row in rows)
    return path


def left_out(readers: Sequence[LogReader]) -> tuple[list[Run], list[str]]:
    """The finished runs among the readers', read once (:class:`Run`, in the readers' order), and the names of the
    sweep's jobs that are not among them.

    A figure drawn from a sweep draws the first and names the second: the readers' unfinished runs, and the
    requested jobs of their sweep directories (``multirun.yaml``) that have no run.
    """
    sweeps = {sweep: read_sweep(sweep) for sweep in sorted({reader.path.parent.parent for reader in readers})}
    runs = {(sweep_dir, run.summary.job): run for sweep_dir, (found, _) in sweeps.items() for run in found}
    finished, others = [], []
    for reader in readers:
        run = runs.get((reader.path.parent.parent, reader.path.parent.name))
        if run is not None and run.summary.status == FINISHED:
            finished.append(run)
        else:
            status = run.summary.status if run is not None else INTERRUPTED
            source = _lookup(reader.config(), "experiment.state_source")
            others.append(f"learner.lam={_lookup(reader.config(), 'learner.lam')} seed={reader.seed}"
                          + (f" experiment.state_source={source}" if source is not None else "") + f" ({status})")
    for _, missing in sweeps.values():
        others += [f"{row.job} (missing)" for row in missing]
    return finished, others


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m rskills.figures.sweep_summary", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("sweep_dir", type=Path, help="a sweep directory, e.g. results/runs/fig9/sweep")
    parser.add_argument("--epochs", type=lambda text: [int(e) for e in text.split(",")], default=[],
                        help="also print the success at these epochs (e.g. 0,5,10,15,20,25), mean ± std over seeds")
    args = parser.parse_args(argv)
    rows = summarize(args.sweep_dir)
    path = write_csv(rows, args.sweep_dir / FILENAME)
    counts = {status: sum(row.status == status for row in rows) for status in STATUSES}
    print(f"wrote {path}: " + ", ".join(f"{n} {status}" for status, n in counts.items()))
    for line in grouped(rows):
        print(line)
    if args.epochs:
        for line in per_epoch(args.sweep_dir, args.epochs):
            print(line)
    return 0


def per_epoch(sweep_dir: Path, epochs: Sequence[int]) -> list[str]:
    """Per state source and λ, over the finished runs: the evaluation set's success at ``epochs``, mean ± std over
    seeds, as the rows of a Markdown table."""
    groups: dict[tuple, list[dict[int, float]]] = {}
    for run in read_sweep(sweep_dir)[0]:
        if run.summary.status == FINISHED:
            rates = {int(values["epoch"]): values["test_success_rate"] for values in run.epochs}
            groups.setdefault((str(run.summary.state_source), run.summary.lam), []).append(rates)
    lines = ["| state | λ | runs | " + " | ".join(f"epoch {e}" for e in epochs) + " |",
             "|---|---|---|" + "---|" * len(epochs)]
    for (source, lam), runs in sorted(groups.items(), key=lambda item: (item[0][0], item[0][1] or 0)):
        cells = [_mean_std([r[e] for r in runs]) if all(e in r for r in runs) else "–" for e in epochs]
        lines.append(f"| {source} | {lam:g} | {len(runs)} | " + " | ".join(cells) + " |")
    return lines


def grouped(rows: Sequence[RunSummary]) -> list[str]:
    """Per state source and λ, over the finished runs: the last epoch's success (on the evaluation set) and the
    final set's, mean ± std over seeds, and their difference against its binomial standard error (the two sets'
    sampling noise, independent sets of the same policies), as lines of text."""
    groups: dict[tuple, list[RunSummary]] = {}
    for row in rows:
        if row.status == FINISHED:
            groups.setdefault((str(row.state_source), str(row.evaluation), row.lam), []).append(row)
    lines = []
    for (source, evaluation, lam), runs in sorted(groups.items(), key=lambda item: (item[0][:2], item[0][2] or 0)):
        last = [r.test_success_rate for r in runs]
        final = [r.final_success_rate for r in runs if math.isfinite(r.final_success_rate)]
        line = (f"{source} λ={lam}: {evaluation} success at epoch {runs[0].epochs} {_mean_std(last)} "
                f"(runs {min(last):.2f}–{max(last):.2f}, seeds {sorted(r.seed for r in runs)})")
        if final and len(final) == len(runs):
            line += f"; final set {_mean_std(final)} (runs {min(final):.2f}–{max(final):.2f})"
            noise = sum(r.test_success_rate * (1 - r.test_success_rate) / max(r.test_throws, 1)
                        + r.final_success_rate * (1 - r.final_success_rate) / r.final_throws for r in runs)
            difference = (sum(final) - sum(last)) / len(runs)
            line += f"; final − last epoch {difference:+.3f} (binomial s.e. {math.sqrt(noise) / len(runs):.3f})"
        lines.append(line)
    return lines


def _mean_std(values: Sequence[float]) -> str:
    mean = sum(values) / len(values)
    std = math.sqrt(sum((v - mean) ** 2 for v in values) / len(values))
    return f"{mean:.3f} ± {std:.3f}"


if __name__ == "__main__":
    sys.exit(main())
