"""Beyond the thesis (issue 13): Fig. 9's loop with CrKR's prior mean from the ball model (``experiment=beyond``,
:mod:`rskills.skill.prior`), λ = 1 on both state sources, drawn as Fig. 9 is (:mod:`rskills.figures.fig9`: test rates
per epoch, the final set beside the last epoch), with the issue's goal of 85 % beside the thesis's 78 %.
"""

from __future__ import annotations

from matplotlib.figure import Figure

from rskills.figures import fig9
from rskills.logs import LogReader

GOAL = 0.85
"""The final-set success rate issue 13 asks of λ = 1 on the EKF's estimate."""


def draw(readers: list[LogReader]) -> Figure:
    return fig9.draw(readers, title="Beyond the thesis — CrKR with a prior mean from the ball model", goal=GOAL)
