"""Fig. 2: CrKR after a demonstration and five exploration iterations on the 1-D toy.

As in the thesis, each sample's cost is drawn as an error bar around it (± cost, in the units of γ). A bad
sample's cost is many times the axis, so a bar is clipped at the axis: it ends in an arrowhead and its cost is
written beside it.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from rskills.logs import LogReader

COLOR, BAR_COLOR = "tab:red", "tab:orange"


def cost_bars(ax, states: np.ndarray, outputs: np.ndarray, costs: np.ndarray, span: float) -> None:
    """Samples (N,) at (``states``, ``outputs``) with ± ``costs`` error bars, clipped to ``[-span, span]``.

    A clipped end gets an arrowhead at the axis and the sample's cost written beside the bar.
    """
    low, high = outputs - costs, outputs + costs
    lo, hi = np.maximum(low, -span), np.minimum(high, span)
    ax.vlines(states, lo, hi, color=BAR_COLOR, lw=1.0, alpha=0.7, zorder=2)
    inside = (low >= -span) & (high <= span)
    ax.plot(np.r_[states[inside], states[inside]], np.r_[lo[inside], hi[inside]], "_", color=BAR_COLOR, ms=8,
            zorder=2)
    inset = 0.04 * span
    for s, up, down, cost in zip(states[~inside], high[~inside] > span, low[~inside] < -span, costs[~inside]):
        if up:
            ax.plot(s, span - inset, "^", color=BAR_COLOR, ms=6, zorder=3)
        if down:
            ax.plot(s, -span + inset, "v", color=BAR_COLOR, ms=6, zorder=3)
        ax.annotate(f"cost {cost:.1f}", (s, span - 3 * inset), xytext=(3, 0), textcoords="offset points",
                    rotation=90, va="top", ha="left", fontsize=7, color="0.25")
    ax.plot(states, outputs, "o", color=COLOR, zorder=4, label="samples (bar: ± cost, arrow: clipped)")


def draw(readers: list[LogReader]) -> Figure:
    reader = readers[0]
    posterior = reader.read("/crkr/posterior")[-1].arrays
    samples = reader.read("/learner/sample")
    states = np.array([s.state[0] for s in samples])
    outputs = np.array([s.goal[0] for s in samples])
    costs = np.array([s.cost for s in samples])
    x = posterior["x"]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6, 6), sharex=True)
    top.plot(x, posterior["target"], color="0.2", label="original function")
    bottom.plot(x, posterior["mean"], color="tab:blue", label="CrKR mean")
    half = 1.96 * np.sqrt(np.clip(posterior["variance"], 0.0, None))
    bottom.fill_between(x, posterior["mean"] - half, posterior["mean"] + half, color="tab:pink", alpha=0.35,
                        lw=0, label="CrKR 95 % interval")
    span = np.abs(posterior["target"]).max() + 0.5
    for ax in (top, bottom):
        cost_bars(ax, states, outputs, costs, span)
        ax.set_ylabel("γ")
        ax.set_ylim(-span, span)
        ax.grid(alpha=0.3)
        ax.legend(frameon=False, fontsize=8, loc="lower left")
    bottom.set_xlabel("state s")
    bottom.set_xlim(0.0, 1.0)
    fig.suptitle(f"Fig. 2 — CrKR after a demonstration and {len(samples) - 1} exploration iterations")
    fig.tight_layout()
    return fig
