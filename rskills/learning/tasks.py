"""Contextual learning problems for CrKR: a state distribution, the best output per state, and a cost.

``ToyTask`` is the thesis code's 1-D problem (Fig. 2); ``SyntheticTask`` is shaped like table tennis (a 6-D ball
launch state, several joint-like outputs, the saturating cost of eq. 8) but cheap, so that sparsification can be
studied up to 10,000 samples and more.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rskills.learning.cost import saturating_cost

LAUNCH_LOW = np.array([-0.75, -2.0, 1.55, -0.25, 2.75, 2.25])
LAUNCH_HIGH = np.array([-0.25, -2.0, 2.05, 0.25, 3.25, 2.75])
"""The thesis code's launch distribution: x, y, z [m], ẋ, ẏ, ż [m/s] (docs/reference-values.md §1; y is fixed)."""


@dataclass(frozen=True)
class ToyTask:
    """γ*(s) = tri(ω s) = asin(sin(ω s)) for s ~ U[0, 1], cost ``scale (γ*(s) - γ)²`` (the thesis code's toy).

    With ω = 2π, s ∈ [0, 1] (the axis of Fig. 2) spans one period of the triangle, x = ω s ∈ [0, 2π], on which
    the thesis code's kernel (unit variance, squared length-scale 0.5 in x) acts.
    """

    frequency: float = 2 * np.pi
    cost_scale: float = 10.0
    squared_lengthscale: float = 0.5
    name: str = "toy1d"

    @property
    def state_dim(self) -> int:
        return 1

    @property
    def output_dim(self) -> int:
        return 1

    def sample_states(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` states, shape (n, 1)."""
        return rng.uniform(0.0, 1.0, (n, 1))

    def target(self, states: np.ndarray) -> np.ndarray:
        """The best output per state, shape (n, 1)."""
        return np.arcsin(np.sin(self.frequency * states))

    def cost(self, states: np.ndarray, outputs: np.ndarray) -> np.ndarray:
        """Cost of playing ``outputs`` (n, 1) in ``states`` (n, 1), shape (n,)."""
        return self.cost_scale * np.sum((self.target(states) - outputs) ** 2, axis=-1)

    def lengthscales(self) -> np.ndarray:
        """Kernel length-scale in s: the thesis code's squared length-scale in x = ω s, divided by ω."""
        return np.array([np.sqrt(self.squared_lengthscale) / self.frequency])

    @property
    def signal_variance(self) -> float:
        """Kernel variance of the thesis code."""
        return 1.0


@dataclass(frozen=True)
class SyntheticTask:
    """A 6-D launch state mapped to ``outputs`` smooth joint-like outputs [rad], with the saturating cost (eq. 8).

    The best output is a fixed random sum of sinusoids of the normalised state (seeded by ``seed``; amplitudes
    of standard deviation ``amplitude``), so that each output varies by about ±0.4 rad over the launch
    distribution; the cost of an output is ``saturating_cost(γ, γ*(s), a=cost_width)``.
    """

    outputs: int = 4
    cost_width: float = 0.2
    seed: int = 0
    amplitude: float = 0.075
    name: str = "synthetic6d"
    _coefficients: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        rng = np.random.default_rng(self.seed)
        shape = (3, 6, self.outputs)  # three sinusoids per state dimension and output
        amplitude = rng.normal(0.0, self.amplitude, shape)
        frequency = rng.uniform(0.5, 2.0, shape) * np.pi
        phase = rng.uniform(0.0, 2 * np.pi, shape)
        object.__setattr__(self, "_coefficients", (amplitude, frequency, phase))

    @property
    def state_dim(self) -> int:
        return 6

    @property
    def output_dim(self) -> int:
        return self.outputs

    def sample_states(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` launch states, shape (n, 6)."""
        return rng.uniform(LAUNCH_LOW, LAUNCH_HIGH, (n, 6))

    def target(self, states: np.ndarray) -> np.ndarray:
        """The best output per state, shape (n, outputs) [rad]."""
        span = np.where(LAUNCH_HIGH > LAUNCH_LOW, LAUNCH_HIGH - LAUNCH_LOW, 1.0)
        unit = (np.asarray(states) - LAUNCH_LOW) / span  # (n, 6) in [0, 1]
        amplitude, frequency, phase = self._coefficients
        waves = amplitude * np.sin(frequency * unit[:, None, :, None] + phase)  # (n, 3, 6, G)
        return waves.sum(axis=(1, 2))

    def cost(self, states: np.ndarray, outputs: np.ndarray) -> np.ndarray:
        """Cost of playing ``outputs`` (n, G) in ``states`` (n, 6), shape (n,)."""
        return saturating_cost(outputs, self.target(states), a=self.cost_width)

    def lengthscales(self) -> np.ndarray:
        """Kernel length-scales: half of each state dimension's range (1 where the dimension is fixed)."""
        span = LAUNCH_HIGH - LAUNCH_LOW
        return np.where(span > 0, span / 2.0, 1.0)

    @property
    def signal_variance(self) -> float:
        """Kernel variance: the variance of the best outputs over the launch distribution (about 0.05 rad²)."""
        return float(6 * 3 * self.amplitude**2 / 2)
