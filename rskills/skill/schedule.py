"""A λ schedule for the learning loop: CrKR's λ (Algorithm 1's exploration/exploitation trade-off) per epoch.

The thesis keeps λ fixed. :func:`lam_at` moves it geometrically from ``lam`` in the first training epoch to
``lam · decay`` in the last, e.g. exploring widely early and less at the end (a schedule of our own, no equation of
the thesis). The decay is relative, so that a sweep over λ keeps its meaning: λ is where each run starts.
"""

from __future__ import annotations

import math


def lam_at(epoch: int, epochs: int, lam: float, decay: float | None = None) -> float:
    """λ for training epoch ``epoch`` of ``epochs`` (1 … epochs; epoch 0 has no training and gets ``lam``).

    ``λ_e = lam · decay^((e − 1) / (epochs − 1))``: ``lam`` in epoch 1, ``lam · decay`` in epoch ``epochs`` (with
    one epoch, ``lam · decay``); ``decay`` None keeps ``lam`` throughout.

    Raises
    ------
    ValueError
        For a ``lam`` or ``decay`` that is not finite and > 0, or an epoch outside 0 … epochs.
    """
    _check_positive("lam", lam)
    if decay is not None:
        check_decay(decay)
    if not 0 <= epoch <= epochs:
        raise ValueError(f"epoch must be in [0, {epochs}], got {epoch}")
    if decay is None or epoch == 0:
        return float(lam)
    if epochs == 1:
        return float(lam * decay)
    return float(lam * decay ** ((epoch - 1) / (epochs - 1)))


def check_decay(decay: float) -> None:
    """Raise ValueError unless the schedule's ``decay`` is finite and > 0."""
    _check_positive("decay", decay)


def _check_positive(name: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be finite and > 0, got {value}")
