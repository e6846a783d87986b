"""Simulated motion capture and the camera→robot transform from the base markers."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from rskills.perception import MotionCapture, RigidTransform, fit_rigid_transform
from rskills.perception.mocap import BASE_MARKERS

ROBOT_TO_WORLD = RigidTransform.from_rotvec([0.0, 0.0, 0.3], [0.1, 1.4, 0.76])


def flight(k=600):
    t = np.arange(k) / 120
    return t, np.stack([0.5 * np.sin(t), 1.2 * np.cos(0.7 * t), 1.2 + 0.3 * np.sin(2 * t)], axis=1)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(-3, 3), min_size=3, max_size=3), st.lists(st.floats(-5, 5), min_size=3, max_size=3))
def test_kabsch_recovers_a_known_transform(rotvec, translation):
    truth = RigidTransform.from_rotvec(rotvec, translation)
    points = np.random.default_rng(1).normal(size=(5, 3))
    fitted = fit_rigid_transform(points, truth.apply(points))
    np.testing.assert_allclose(fitted.rotation, truth.rotation, atol=1e-9)
    np.testing.assert_allclose(fitted.translation, truth.translation, atol=1e-9)


def test_kabsch_three_markers_and_bad_input():
    truth = RigidTransform(Rotation.from_euler("xyz", [10, -20, 70], degrees=True).as_matrix(), [1, 2, 3])
    fitted = fit_rigid_transform(BASE_MARKERS, truth.apply(BASE_MARKERS))
    np.testing.assert_allclose(fitted.apply(np.eye(3)), truth.apply(np.eye(3)), atol=1e-12)
    with pytest.raises(ValueError, match="collinear"):
        fit_rigid_transform(np.outer(np.arange(3), [1, 0, 0]), np.outer(np.arange(3), [0, 1, 0]))
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        fit_rigid_transform(np.zeros((3, 2)), np.zeros((3, 2)))
    with pytest.raises(ValueError, match="rotation"):
        RigidTransform(np.diag([1.0, 1.0, -1.0]), np.zeros(3))


def test_transform_inverse_and_compose():
    a = RigidTransform.from_rotvec([0.1, 0.2, 0.3], [1, 0, 0])
    b = RigidTransform.from_rotvec([-0.4, 0.0, 0.2], [0, 2, 0])
    p = np.array([[0.3, -0.2, 1.0]])
    np.testing.assert_allclose(a.inverse().apply(a.apply(p)), p)
    np.testing.assert_allclose(a.compose(b).apply(p), a.apply(b.apply(p)))


def test_the_true_transform_is_composed_once_and_equals_its_definition():
    mocap = MotionCapture(robot_to_world=ROBOT_TO_WORLD)
    truth = mocap.world_to_camera.compose(ROBOT_TO_WORLD).inverse()
    assert mocap.camera_to_robot_true() is mocap.camera_to_robot_true()  # cached: fixed by the frozen fields
    np.testing.assert_array_equal(mocap.camera_to_robot_true().rotation, truth.rotation)
    np.testing.assert_array_equal(mocap.camera_to_robot_true().translation, truth.translation)


def test_measurements_in_the_robot_frame():
    t, world = flight()
    mocap = MotionCapture(robot_to_world=ROBOT_TO_WORLD, outlier_probability=0.03, dropout_probability=0.05)
    rec = mocap.observe(t, world, np.random.default_rng(0))
    assert rec.positions.shape == (t.size, 3) and rec.is_outlier.dtype == bool
    np.testing.assert_array_equal(np.isnan(rec.positions).any(axis=1), rec.is_dropout)
    assert 0.01 < rec.is_outlier.mean() < 0.06 and 0.02 < rec.is_dropout.mean() < 0.09
    assert not (rec.is_outlier & rec.is_dropout).any()
    np.testing.assert_allclose(rec.true_positions, ROBOT_TO_WORLD.inverse().apply(world), atol=1e-12)
    good = ~rec.is_outlier & ~rec.is_dropout
    error = rec.positions[good] - rec.true_positions[good]
    assert np.std(error) == pytest.approx(0.002, rel=0.15)  # 2 mm noise (+ a tiny transform error)
    assert np.abs(error.mean(axis=0)).max() < 1e-3
    assert np.linalg.norm(error[~rec.is_outlier[good]], axis=1).max() < 0.02
    outlier_error = np.linalg.norm(rec.positions[rec.is_outlier] - rec.true_positions[rec.is_outlier], axis=1)
    assert np.median(outlier_error) > 0.3  # gross
    fitted, truth = rec.camera_to_robot, rec.camera_to_robot_true
    angle = Rotation.from_matrix(fitted.rotation @ truth.rotation.T).magnitude()
    assert angle < 2e-3 and np.linalg.norm(fitted.translation - truth.translation) < 5e-3


def test_offset_outliers_latency_and_reproducibility():
    t, world = flight(200)
    mocap = MotionCapture(outlier_mode="offset", outlier_offset=(0.2, 0.3), latency=0.01, outlier_probability=0.1)
    a = mocap.observe(t, world, np.random.default_rng(5))
    b = mocap.observe(t, world, np.random.default_rng(5))
    np.testing.assert_array_equal(a.positions, b.positions)
    np.testing.assert_allclose(a.times, t + 0.01)
    offsets = np.linalg.norm(a.positions[a.is_outlier] - a.true_positions[a.is_outlier], axis=1)
    assert offsets.size > 5 and offsets.min() > 0.18 and offsets.max() < 0.32


def test_mocap_input_errors():
    t, world = flight(10)
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match="strictly increasing"):
        MotionCapture().observe(t[::-1], world, rng)
    with pytest.raises(ValueError, match=r"\(K, 3\)"):
        MotionCapture().observe(t, world[:, :2], rng)
    with pytest.raises(ValueError, match="outlier_probability"):
        MotionCapture(outlier_probability=1.5)
    empty = MotionCapture().observe(np.zeros(0), np.zeros((0, 3)), rng)
    assert empty.positions.shape == (0, 3)
