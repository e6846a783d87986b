"""The saturating cost of a strike (eq. 8)."""

from __future__ import annotations

import numpy as np

from rskills.learning._validation import positive


def saturating_cost(x, x_target, a: float = 0.2):
    """Saturating cost ``c(x) = 1 - exp(-‖x - x_target‖² / (2a²))`` (eq. 8).

    Locally quadratic (``≈ ‖x - x_target‖² / (2a²)`` near the target), saturating at 1 far from it.

    Parameters
    ----------
    x : array_like, shape (..., 3)
        Positions [m] (in the table-tennis task the ball at ``t_hit``).
    x_target : array_like, shape (..., 3)
        Target positions [m] (the paddle at ``t_hit``); broadcast against ``x`` over the leading axes.
    a : float
        Width a > 0 of the cost [m]; 0.2 m in the thesis's code.

    Returns
    -------
    float or ndarray, shape (...)
        Cost in [0, 1); a float when the leading shape is ().

    Raises
    ------
    ValueError
        If the last axes differ, the leading axes do not broadcast, ``a`` is not > 0, or a position is not
        finite (the index of the first bad one is named).
    """
    a = positive("a", a)
    x = np.asarray(x, dtype=float)
    x_target = np.asarray(x_target, dtype=float)
    if x.ndim == 0 or x_target.ndim == 0 or x.shape[-1] != x_target.shape[-1]:
        raise ValueError(f"x and x_target must have the same last axis (..., 3), got {x.shape} and "
                         f"{x_target.shape}")
    for name, array in (("x", x), ("x_target", x_target)):
        if not np.isfinite(array).all():
            index = tuple(int(i) for i in np.argwhere(~np.isfinite(array))[0])
            raise ValueError(f"{name} is not finite at index {index}: {array[index]}")
    try:
        squared = np.add.reduce((x - x_target) ** 2, axis=-1)  # np.sum's own reduction, without its wrapper
    except ValueError as error:
        raise ValueError(f"x {x.shape} and x_target {x_target.shape} do not broadcast") from error
    cost = -np.expm1(-0.5 * squared / a**2)
    return float(cost) if cost.ndim == 0 else cost
