"""Fig. 9: the test success rate per epoch of the learning loop, mean and spread over seeds, for each λ.

Panels: success (the thesis's rule: hit, next bounce on the table moving away), returns (successes on the far half;
logs from before this rule was recorded leave the panel empty) and hits. Only finished runs are drawn; the figure
names the sweep's runs left out, unfinished or missing (:func:`~rskills.figures.sweep_summary.left_out`).
"""

from __future__ import annotations

from collections import defaultdict

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from rskills.figures.sweep_summary import left_out
from rskills.logs import LogReader


def draw(readers: list[LogReader]) -> Figure:
    readers, excluded = left_out(readers)
    runs: dict[float, list] = defaultdict(list)
    for reader in readers:
        runs[reader.config()["learner"]["lam"]].append([m.values for m in reader.read("/epoch")])
    fig, (success, returns, hits) = plt.subplots(1, 3, figsize=(16, 4.5), sharey=True)
    panels = ((success, "test_success_rate"), (returns, "test_return_rate"), (hits, "test_hit_rate"))
    for lam in sorted(runs):
        length = min(len(epochs) for epochs in runs[lam])
        epoch = np.array([e["epoch"] for e in runs[lam][0][:length]])
        for ax, key in panels:
            if not all(key in e for epochs in runs[lam] for e in epochs[:length]):
                continue
            rates = np.array([[e[key] for e in epochs[:length]] for epochs in runs[lam]])
            mean, spread = rates.mean(axis=0), rates.std(axis=0)
            line, = ax.plot(epoch, mean, marker="o", ms=3, label=f"λ = {lam:g} ({len(rates)} runs)")
            ax.fill_between(epoch, mean - spread, mean + spread, color=line.get_color(), alpha=0.15, lw=0)
    titles = ("test success rate (on the table, moving away)", "test return rate (on the far half)", "test hit rate")
    for ax, title in zip((success, returns, hits), titles, strict=True):
        ax.set_title(title)
        ax.set_xlabel("epoch (50 exploration throws each; 0 = the demonstrations only)")
        ax.grid(alpha=0.3)
        ax.set_ylim(0.0, 1.0)
    success.axhline(0.78, color="k", ls="--", lw=0.8, label="thesis: 78 %")
    success.set_ylabel("fraction of the 50 test throws")
    success.legend(frameon=False, fontsize=8)
    fig.suptitle("Fig. 9 — learning to return thrown balls: CrKR + QPMP in the simulator (mean ± std over seeds"
                 f" of the {len(readers)} finished runs)")
    fig.tight_layout()
    if excluded:
        fig.subplots_adjust(bottom=0.2)
        fig.text(0.01, 0.01, f"not drawn, {len(excluded)} runs: " + "; ".join(excluded), fontsize=7, wrap=True)
    return fig
