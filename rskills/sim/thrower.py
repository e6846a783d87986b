"""The ball thrower: uniform launch states, and the fixed test set (thesis Section VII; docs/reference-values.md §1)."""

from __future__ import annotations

import numpy as np

LAUNCH_LOW = np.array([-0.75, -2.0, 1.55, -0.25, 2.75, 2.25])
"""Lower bounds of the launch state (x, y, z [m], ẋ, ẏ, ż [m/s]) in the world frame (thesis code)."""
LAUNCH_HIGH = np.array([-0.25, -2.0, 2.05, 0.25, 3.25, 2.75])
"""Upper bounds of the launch state (thesis code); ``y`` is fixed at -2 m."""
TEST_SET_SIZE = 50
TEST_SET_SEED = 1234
"""The thesis code seeds its test-set generator with 1234 (our generator differs, so the throws do too)."""


class Thrower:
    """Launch states drawn uniformly, independently per coordinate, in ``[low, high]``.

    Parameters
    ----------
    low, high : (6,) array, optional
        Bounds of (x, y, z [m], ẋ, ẏ, ż [m/s]); default :data:`LAUNCH_LOW`, :data:`LAUNCH_HIGH`. ``low == high``
        fixes a coordinate.
    """

    def __init__(self, low=LAUNCH_LOW, high=LAUNCH_HIGH):
        low = np.asarray(low, dtype=float)
        high = np.asarray(high, dtype=float)
        for name, bound in (("low", low), ("high", high)):
            if bound.shape != (6,) or not np.all(np.isfinite(bound)):
                raise ValueError(f"{name} must be a finite (6,) array, got {bound!r}")
        if np.any(low > high):
            raise ValueError(f"low must not exceed high, got low={low}, high={high}")
        self.low, self.high = low.copy(), high.copy()

    def sample(self, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """One launch: position (3,) [m] and velocity (3,) [m/s]."""
        positions, velocities = self.sample_many(rng, 1)
        return positions[0], velocities[0]

    def sample_many(self, rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
        """``n`` launches: positions (n, 3) [m] and velocities (n, 3) [m/s]."""
        if not isinstance(rng, np.random.Generator):
            raise ValueError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 0:
            raise ValueError(f"n must be a non-negative integer, got {n!r}")
        states = rng.uniform(self.low, self.high, size=(int(n), 6))
        return states[:, :3], states[:, 3:]

    def test_set(self, n: int = TEST_SET_SIZE, seed: int = TEST_SET_SEED) -> tuple[np.ndarray, np.ndarray]:
        """The fixed test throws: positions (n, 3) [m], velocities (n, 3) [m/s], from ``default_rng(seed)``."""
        return self.sample_many(np.random.default_rng(seed), n)


def test_set(n: int = TEST_SET_SIZE, seed: int = TEST_SET_SEED) -> tuple[np.ndarray, np.ndarray]:
    """The fixed test throws of the default :class:`Thrower`: positions (n, 3), velocities (n, 3)."""
    return Thrower().test_set(n, seed)
