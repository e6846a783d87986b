"""Which figure is drawn from which runs, and how to make those runs."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from importlib import import_module
from pathlib import Path

from matplotlib.figure import Figure

from rskills.logs import LogReader

RUNS = Path("results/runs")


class MissingRunError(FileNotFoundError):
    """A figure's run logs do not exist yet."""


@dataclass(frozen=True)
class FigureSpec:
    """A thesis figure.

    Attributes
    ----------
    name : str
        ``figN``; also its module in ``rskills.figures`` and its make target.
    experiment : str
        The experiment whose runs it is drawn from (``conf/experiment/<experiment>.yaml``).
    sweep : bool
        Drawn from every run of the experiment's sweep (``results/runs/<experiment>/sweep/*``).
    job : str, optional
        Drawn from this one job of the sweep (``results/runs/<experiment>/sweep/<job>``).
    """

    name: str
    experiment: str
    sweep: bool = False
    job: str | None = None

    @property
    def draw(self) -> Callable[[list[LogReader]], Figure]:
        """The module's ``draw(readers) -> Figure``."""
        return import_module(f"rskills.figures.{self.name}").draw

    def default_runs(self, root: Path = RUNS) -> list[Path]:
        """The run directories ``make <name>`` writes."""
        if self.job is not None:
            return [root / self.experiment / "sweep" / self.job]
        if self.sweep:
            return sorted(path.parent for path in (root / self.experiment / "sweep").glob("*/log.mcap")) or [
                root / self.experiment / "sweep" / "<none>"]
        return [root / self.experiment / "default"]

    def open_runs(self, runs: list[Path]) -> list[LogReader]:
        """Readers for ``runs`` (run directories or ``.mcap`` files).

        Raises
        ------
        MissingRunError
            Naming the missing log and the command that makes it.
        """
        readers = []
        for run in runs:
            path = run / "log.mcap" if run.suffix != ".mcap" else run
            if not path.is_file():
                command = "make sweep" if self.sweep or self.job \
                    else f"python -m experiments.run experiment={self.experiment}"
                raise MissingRunError(
                    f"{self.name}: no log at {path}. Run the experiment first: `make {self.name}` (or `{command}`)")
            readers.append(LogReader(path))
        return readers


FIGURES = {name: FigureSpec(name, name)
           for name in ("fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8", "fig11", "sparsification",
                        "tracking")}
FIGURES["fig1"] = FigureSpec("fig1", "play")
# λ = 1's first seed on the launch state (the policy's input is then the launch box the figure sweeps)
FIGURES["policy"] = FigureSpec("policy", "fig9", job="experiment.state_source=launch,learner.lam=1.0,seed=0")
FIGURES["lambda_sweep"] = FigureSpec("lambda_sweep", "lambda_sweep", sweep=True)
FIGURES["fig9"] = FigureSpec("fig9", "fig9", sweep=True)
FIGURES["beyond"] = FigureSpec("beyond", "beyond", sweep=True)
