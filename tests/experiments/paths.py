"""Where the project's configs are, and running an experiment from them the way the CLI composes it."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CONF = ROOT / "conf"
EXPERIMENTS = sorted(p.stem for p in (CONF / "experiment").glob("*.yaml"))


def compose(*overrides: str, hydra: bool = False):
    """The config ``python -m experiments.run OVERRIDES`` would run (with Hydra's own node if ``hydra``)."""
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    from experiments import schema
    from hydra_plugins.rskills_launchers import config as launchers

    schema.register()
    launchers.register()
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
            return hydra_compose("config", overrides=list(overrides), return_hydra_config=hydra)
    finally:
        GlobalHydra.instance().clear()


def run(out_dir: Path, *overrides: str):
    """Run the composed experiment into ``out_dir``; returns a ``LogReader`` of its log."""
    from experiments.run import run_experiment
    from rskills.logs import LogReader

    return LogReader(run_experiment(compose(*overrides), out_dir))
