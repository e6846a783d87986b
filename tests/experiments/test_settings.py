"""The library's settings built from config nodes by their fields: the schema's defaults are the library's, a
nested node is its dataclass, and a key on one side only is refused by name."""

import pytest
from omegaconf import DictConfig, OmegaConf
from paths import compose

from experiments import schema
from experiments.imitation import primitive_settings
from experiments.settings import SCHEMA_KEYS, build
from experiments.tracking import tracker_settings
from rskills.primitives import AccelerationStep, ViaPoint
from rskills.skill.exploration import SparsificationStudy, ToyStudy
from rskills.skill.imitation import ImitationStudy, PrimitiveSettings, QPMPSettings
from rskills.skill.state import TrackerSettings
from rskills.skill.tracking import TrackingStudy


def node(config) -> DictConfig:
    return OmegaConf.structured(config)


def test_the_schemas_defaults_build_the_librarys_defaults():
    assert primitive_settings(node(schema.PrimitiveConfig())) == PrimitiveSettings()
    assert tracker_settings(node(schema.TrackerConfig())) == TrackerSettings()
    assert build(ToyStudy, node(schema.CrKRToyExperiment(name=ToyStudy.name)), "experiment", lam=ToyStudy.lam,
                 variance=ToyStudy.variance) == ToyStudy()
    assert build(ImitationStudy, node(schema.ImitationExperiment(name=ImitationStudy.name)), "experiment",
                 primitive=PrimitiveSettings()) == ImitationStudy(PrimitiveSettings())
    assert build(TrackingStudy, node(schema.TrackingExperiment(name=TrackingStudy.name)), "experiment",
                 tracker=TrackerSettings(), seed=0) == TrackingStudy(TrackerSettings())
    study = build(SparsificationStudy, node(schema.SparsificationExperiment(name="s")), "experiment",
                  ignore=(*SCHEMA_KEYS, "name"), lam=SparsificationStudy.lam, variance=SparsificationStudy.variance,
                  budget=SparsificationStudy.budget, seed=0)
    assert study == SparsificationStudy() and isinstance(study.tasks, tuple)  # a list where the default is a tuple


def test_a_run_configs_nodes_become_the_studys_settings_nested_and_optional_ones_included():
    cfg = compose("experiment=fig7", "primitive.qpmp.n_basis=40", "primitive.smoothing.window=null")
    prim = primitive_settings(cfg.primitive)
    assert prim.qpmp == QPMPSettings(n_basis=40) and prim.smoothing.window is None
    study = build(ImitationStudy, cfg.experiment, "experiment", primitive=prim)
    assert isinstance(study.disturbance, AccelerationStep) and study.via is None
    assert study.disturbance == AccelerationStep(cfg.experiment.disturbance.start, cfg.experiment.disturbance.end,
                                                 cfg.experiment.disturbance.acceleration)
    via = compose("experiment=fig6").experiment
    assert build(ImitationStudy, via, "experiment", primitive=prim).via == ViaPoint(via.via.time, via.via.position,
                                                                                     via.via.velocity)
    assert tracker_settings(compose("experiment=fig9_ekf").tracker).restitution == tuple(
        compose("experiment=fig9_ekf").tracker.restitution)


def test_a_key_the_library_has_no_field_for_or_a_field_the_node_lacks_is_refused_by_name():
    toy = OmegaConf.to_container(node(schema.CrKRToyExperiment(name="fig2")))
    with pytest.raises(ValueError, match=r"experiment\.extra: ToyStudy has no field 'extra'"):
        build(ToyStudy, OmegaConf.create({**toy, "extra": 1}), "experiment", lam=1.0, variance="thesis")
    del toy["grid"]
    with pytest.raises(ValueError, match=r"experiment\.grid: missing, and ToyStudy needs it"):
        build(ToyStudy, OmegaConf.create(toy), "experiment", lam=1.0, variance="thesis")
    with pytest.raises(ValueError, match=r"tracker\.name: TrackerSettings has no field 'name'"):
        build(TrackerSettings, node(schema.TrackerConfig()), "tracker")  # the tracker's name is not a setting
