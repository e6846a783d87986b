"""A λ schedule for the learning loop: CrKR's λ (Algorithm 1's exploration/exploitation trade-off) per epoch.

The thesis keeps λ fixed. :func:`lam_at` moves it geometrically from ``lam`` in the first training epoch to
``lam_final`` in the last, e.g. exploring widely early and less at the end (a schedule of our own, no equation of
the thesis).
"""

from __future__ import annotations

import math


def lam_at(epoch: int, epochs: int, lam: float, lam_final: float | None = None) -> float:
    """λ for training epoch ``epoch`` of ``epochs`` (1 … epochs; epoch 0 has no training and gets ``lam``).

    ``λ_e = lam · (lam_final / lam)^((e − 1) / (epochs − 1))``: ``lam`` in epoch 1, ``lam_final`` in epoch
    ``epochs`` (with one epoch, ``lam_final``); ``lam_final`` None keeps ``lam`` throughout.

    Raises
    ------
    ValueError
        For λ's that are not finite and > 0, or an epoch outside 0 … epochs.
    """
    for name, value in (("lam", lam), ("lam_final", lam if lam_final is None else lam_final)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be finite and > 0, got {value}")
    if not 0 <= epoch <= epochs:
        raise ValueError(f"epoch must be in [0, {epochs}], got {epoch}")
    if lam_final is None or epoch == 0:
        return float(lam)
    if epochs == 1:
        return float(lam_final)
    return float(lam * (lam_final / lam) ** ((epoch - 1) / (epochs - 1)))
