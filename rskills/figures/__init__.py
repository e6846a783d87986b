"""Thesis figures, each a pure function from run logs to a matplotlib figure (``python -m rskills.figures``).

The figures are in :data:`rskills.figures.registry.FIGURES`. The package itself imports nothing, so that a run
that only needs :mod:`rskills.figures.replay` (its live Rerun view) does not load matplotlib.
"""
