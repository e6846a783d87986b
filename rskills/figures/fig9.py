"""Fig. 9: the test success rate per epoch of the learning loop, mean and spread over seeds, for each λ and each
state source (a row each: the exact launch state, as the thesis; the EKF's estimate at the decision time).

Panels: success (the thesis's rule: hit, next bounce on the table moving away), returns (successes on the far half;
logs from before this rule was recorded leave the panel empty) and hits. Beside the last epoch, the final policy's
rates on the 200-throw final set (``/final``; :data:`rskills.sim.thrower.THROW_SETS`), mean ± std over the seeds, in
the λ's colour. Only finished runs are drawn; the figure names the sweep's runs left out, unfinished or missing
(:func:`~rskills.figures.sweep_summary.left_out`).
"""

from __future__ import annotations

from collections import defaultdict

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from rskills.figures.sweep_summary import left_out
from rskills.logs import LogReader

PANELS = (("success", "test success rate (on the table, moving away)"),
          ("return", "test return rate (on the far half)"), ("hit", "test hit rate"))
"""The rates drawn, a panel each: ``/epoch`` ``test_<rate>_rate`` and ``/final`` ``final_<rate>_rate``."""
SOURCE_NAMES = {"launch": "launch state (exact, t = 0)", "ekf": "EKF estimate at the decision time"}


def state_source(config: dict) -> str:
    """The run's ``experiment.state_source`` (logs from before it existed decided on the launch state)."""
    return config["experiment"].get("state_source", "launch")


TITLE = "Fig. 9 — learning to return thrown balls: CrKR + QPMP in the simulator"


def draw(readers: list[LogReader], title: str = TITLE, goal: float | None = None) -> Figure:
    """The figure (module docstring) of ``readers``' runs, under ``title``; ``goal`` draws a success rate to reach."""
    finished, excluded = left_out(readers)
    runs: dict[tuple[str, float], list] = defaultdict(list)
    finals: dict[tuple[str, float], list] = defaultdict(list)
    for run in finished:
        key = (state_source(run.config), run.config["learner"]["lam"])
        runs[key].append(run.epochs)
        finals[key].append(run.final)
    sources = [s for s in SOURCE_NAMES if any(key[0] == s for key in runs)] or ["launch"]
    height = 4.5 * len(sources)
    fig, axes = plt.subplots(len(sources), 3, figsize=(16, height), sharey=True, squeeze=False)
    for row, source in zip(axes, sources, strict=True):
        for lam in sorted(lam for s, lam in runs if s == source):
            draw_lambda(row, runs[source, lam], finals[source, lam], lam)
        for ax, (_, panel) in zip(row, PANELS, strict=True):
            ax.set_title(f"{panel}\n{SOURCE_NAMES[source]}", fontsize=10)
            ax.set_xlabel("epoch (50 exploration throws each; 0: demonstrations only)")
            ax.grid(alpha=0.3)
            ax.set_ylim(0.0, 1.0)
        row[0].axhline(0.78, color="k", ls="--", lw=0.8, label="thesis: 78 %")
        if goal is not None:
            row[0].axhline(goal, color="tab:red", ls=":", lw=1.0, label=f"goal: {goal:.0%}")
        row[0].set_ylabel("fraction of the 50 test throws")
        row[0].legend(frameon=False, fontsize=8, loc="lower right")
    fig.suptitle(f"{title} (mean ± std over seeds of the {len(finished)} finished runs; F: the final policy on the"
                 " 200-throw final set)")
    fig.tight_layout()
    if excluded:
        fig.subplots_adjust(bottom=1.2 / height)  # room for the note's lines below the x labels
        fig.text(0.01, 0.01, f"not drawn, {len(excluded)} runs: " + "; ".join(excluded), fontsize=7, wrap=True)
    return fig


def draw_lambda(row, runs: list, finals: list, lam: float) -> None:
    """One λ's curves (mean ± std over its runs) in a row of panels, and its final-set rates beside the last epoch."""
    length = min(len(epochs) for epochs in runs)
    epoch = np.array([e["epoch"] for e in runs[0][:length]])
    for ax, (rate, _) in zip(row, PANELS, strict=True):
        key = f"test_{rate}_rate"
        if not all(key in e for epochs in runs for e in epochs[:length]):
            continue
        rates = np.array([[e[key] for e in epochs[:length]] for epochs in runs])
        mean, spread = rates.mean(axis=0), rates.std(axis=0)
        line, = ax.plot(epoch, mean, marker="o", ms=3, label=f"λ = {lam:g} ({len(rates)} runs)")
        ax.fill_between(epoch, mean - spread, mean + spread, color=line.get_color(), alpha=0.15, lw=0)
        final = [f[f"final_{rate}_rate"] for f in finals if f"final_{rate}_rate" in f]
        if final and len(epoch):
            ax.errorbar(epoch[-1] + 1.5, np.mean(final), yerr=np.std(final), color=line.get_color(), marker="s",
                        ms=5, capsize=3)
    for ax in row:
        if len(epoch):
            ticks = [t for t in ax.get_xticks() if epoch[0] <= t <= epoch[-1]]
            ax.set_xticks([*ticks, epoch[-1] + 1.5], [f"{t:g}" for t in ticks] + ["F"])
