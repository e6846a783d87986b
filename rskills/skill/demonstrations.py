"""The learning loop's first samples: successful scripted strikes on throws spread over the launch box (or drawn at
random), each deciding on the state the policy will see and starting its swing after that decision."""

from __future__ import annotations

import logging

import numpy as np

from rskills.sim.scripted import start_time
from rskills.sim.thrower import Thrower
from rskills.skill.strike import T_HIT, Striker, spread_order

log = logging.getLogger(__name__)

SELECTIONS = ("spread", "random")
"""How demonstrated throws are chosen: farthest-point order over a pool (:func:`spread_order`), or as drawn."""
ATTEMPTS = 10
"""At most this many throws per demonstration wanted (the scripted striker succeeds on most throws)."""
STREAM = 0
"""First key of the motion capture's noise streams of demonstrations: (STREAM, attempt)."""


def demonstrations(striker: Striker, state_source, thrower: Thrower, rng: np.random.Generator, count: int,
                   bounds: np.ndarray, selection: str = "spread", pool: int = 200) -> tuple[list, list, list]:
    """(states, goals, costs) of ``count`` successful scripted strikes within ``bounds`` (13, 2).

    Each swing must start after the decision on its throw (``state_source(sim, throw, key)``), whose state is the
    sample's. Throws are tried in ``selection``'s order (``"spread"``: of ``pool`` drawn), at most
    :data:`ATTEMPTS` × ``count`` of them.

    Raises
    ------
    ValueError
        For an unknown ``selection``.
    RuntimeError
        If fewer than ``count`` demonstrations succeeded.
    """
    states, goals, costs = [], [], []
    if selection == "spread":
        drawn = [thrower.sample(rng) for _ in range(pool)]
        candidates = iter([drawn[i] for i in spread_order(drawn)])
    elif selection == "random":
        candidates = iter(lambda: thrower.sample(rng), None)
    else:
        raise ValueError(f"demo_selection must be one of {list(SELECTIONS)}, got {selection!r}")
    for attempt, throw in zip(range(ATTEMPTS * count), candidates):
        if len(states) == count:
            break
        decision = state_source(striker.sim, throw, (STREAM, attempt))
        if not decision.known:
            log.info("demonstration skipped: the tracker had no estimate at %.3f s", decision.time)
            continue
        try:
            _, goal, outcome = striker.demonstrate(throw)
        except ValueError as error:  # the scripted striker cannot reach this throw in time
            log.info("demonstration skipped: %s", error)
            continue
        if start_time(goal[T_HIT], striker.duration) < decision.time:
            log.info("demonstration skipped: its swing starts before the decision at %.3f s", decision.time)
            continue
        if outcome.success and np.all((goal >= bounds[:, 0]) & (goal <= bounds[:, 1])):
            states.append(decision.state)
            goals.append(goal)
            costs.append(outcome.cost)
    if len(states) < count:
        raise RuntimeError(f"only {len(states)} of {count} demonstrations succeeded")
    return states, goals, costs
