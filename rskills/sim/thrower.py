"""The ball thrower: uniform launch states, and the three fixed evaluation sets (thesis Section VII;
docs/reference-values.md §1; issue 13's protocol).

The evaluation sets are the one place that says which throws judge a policy (:data:`THROW_SETS`):

* ``validation`` — 100 throws, for every choice of method and parameter;
* ``test`` — the thesis's 50 throws, played by the mean policy after every epoch;
* ``final`` — 200 throws, played once by a run's final policy.

Each is drawn from ``default_rng(seed)`` of its own seed. The seeds differ from each other and from the run seeds a
sweep uses for its training throws (0–4), so no set's generator is another's; the sets are disjoint (a test checks
it). Training throws come from the run's own generator.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

LAUNCH_LOW = np.array([-0.75, -2.0, 1.55, -0.25, 2.75, 2.25])
"""Lower bounds of the launch state (x, y, z [m], ẋ, ẏ, ż [m/s]) in the world frame (thesis code)."""
LAUNCH_HIGH = np.array([-0.25, -2.0, 2.05, 0.25, 3.25, 2.75])
"""Upper bounds of the launch state (thesis code); ``y`` is fixed at -2 m."""


@dataclass(frozen=True)
class ThrowSet:
    """A fixed set of throws: ``size`` draws of the default :class:`Thrower` from ``default_rng(seed)``."""

    name: str
    size: int
    seed: int


THROW_SETS = {
    "validation": ThrowSet("validation", 100, 20261301),
    # The thesis code seeds its test-set generator with 1234 (our generator differs, so the throws do too).
    "test": ThrowSet("test", 50, 1234),
    "final": ThrowSet("final", 200, 20261302),
}
"""The evaluation sets by name (module docstring)."""
TEST_SET_SIZE = THROW_SETS["test"].size
TEST_SET_SEED = THROW_SETS["test"].seed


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


def throw_set(name: str, n: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The first ``n`` (default all) throws of the evaluation set ``name`` (:data:`THROW_SETS`): positions (n, 3)
    [m], velocities (n, 3) [m/s].

    Raises
    ------
    ValueError
        For an unknown set, or an ``n`` outside ``[0, size]``.
    """
    if name not in THROW_SETS:
        raise ValueError(f"the throw set must be one of {list(THROW_SETS)}, got {name!r}")
    chosen = THROW_SETS[name]
    n = chosen.size if n is None else n
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or not 0 <= n <= chosen.size:
        raise ValueError(f"the {name} set has {chosen.size} throws: n must be an integer in [0, {chosen.size}], "
                         f"got {n!r}")
    positions, velocities = Thrower().sample_many(np.random.default_rng(chosen.seed), chosen.size)
    return positions[:n], velocities[:n]
