"""Simulated 120 FPS motion capture (OptiTrack, thesis Section VIII): noisy, gappy, with false detections,
and the camera→robot transform fitted from three markers on the robot's base."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from rskills.perception.transform import RigidTransform, fit_rigid_transform

BASE_MARKERS = np.array([[0.15, 0.0, 0.0], [-0.075, 0.13, 0.0], [-0.075, -0.13, 0.02]])
"""Three markers on the robot's base, in the robot frame [m] (an equilateral-ish triangle, 15 cm radius)."""
DEFAULT_CAMERA = RigidTransform.from_rotvec([-np.pi / 2, 0.0, 0.0], [0.4, -1.1, 2.6])
"""World → camera frame of the simulated mocap: y up (as OptiTrack's), origin away from the world's."""
OUTLIER_BOX = ((-1.5, -2.5, 0.76), (1.5, 2.5, 2.5))
"""World-frame box [m] in which false detections appear uniformly (around and above a table at the
origin; set it to the simulator's table)."""


@dataclass(frozen=True)
class MocapRecording:
    """What the motion capture delivered, in the robot frame, plus the ground truth for evaluation.

    Attributes
    ----------
    times : ndarray, shape (K,)
        Time stamp of each frame [s]: capture time + latency.
    positions : ndarray, shape (K, 3)
        Measured ball position in the robot frame [m]; NaN rows where the ball was not detected.
    is_outlier : ndarray of bool, shape (K,)
        Ground truth (evaluation only): the frame holds a false detection instead of the ball.
    is_dropout : ndarray of bool, shape (K,)
        The frame has no detection (its ``positions`` row is NaN).
    camera_to_robot : RigidTransform
        The transform fitted from the base markers, used for ``positions``.
    camera_to_robot_true : RigidTransform
        The exact transform (evaluation only).
    positions_camera : ndarray, shape (K, 3)
        The same measurements in the camera frame [m].
    true_positions : ndarray, shape (K, 3)
        The ball's true position at each capture time, in the robot frame [m] (evaluation only).
    marker_positions_camera : ndarray, shape (M, 3)
        The base markers as measured (averaged over the frames), camera frame [m].
    """

    times: np.ndarray
    positions: np.ndarray
    is_outlier: np.ndarray
    is_dropout: np.ndarray
    camera_to_robot: RigidTransform
    camera_to_robot_true: RigidTransform
    positions_camera: np.ndarray
    true_positions: np.ndarray
    marker_positions_camera: np.ndarray


@dataclass(frozen=True)
class MotionCapture:
    """A simulated motion-capture system that sees a ball and three markers on the robot's base.

    Attributes
    ----------
    world_to_camera : RigidTransform
        Pose of the camera frame: maps world points to camera points.
    robot_to_world : RigidTransform
        Pose of the robot's base in the world (maps robot-frame points to world points).
    markers : ndarray, shape (M, 3)
        Base markers in the robot frame [m], M ≥ 3, not collinear.
    noise_std : float
        Standard deviation of the ball's position noise, per axis [m] (default 2 mm).
    marker_noise_std : float
        Same for each marker in each frame [m]; the markers are averaged over the recording (static base).
    dropout_probability : float
        Probability that a frame has no detection (NaN row).
    outlier_probability : float
        Probability that a frame holds a false detection instead of the ball (default 3 %).
    outlier_mode : {"box", "offset"}
        ``"box"``: uniform in ``outlier_box`` (world frame); ``"offset"``: the ball's measurement moved by
        ``outlier_offset`` (a magnitude range [m]) in a uniformly random direction.
    latency : float
        Delay between capture and time stamp [s], ≥ 0.
    """

    world_to_camera: RigidTransform = DEFAULT_CAMERA
    robot_to_world: RigidTransform = field(default_factory=RigidTransform.identity)
    markers: np.ndarray = field(default_factory=BASE_MARKERS.copy)
    noise_std: float = 0.002
    marker_noise_std: float = 0.002
    dropout_probability: float = 0.0
    outlier_probability: float = 0.03
    outlier_mode: str = "box"
    outlier_box: tuple = OUTLIER_BOX
    outlier_offset: tuple[float, float] = (0.1, 1.0)
    latency: float = 0.0

    def __post_init__(self):
        for name in ("dropout_probability", "outlier_probability"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"{name} must be in [0, 1], got {getattr(self, name)}")
        for name in ("noise_std", "marker_noise_std", "latency"):
            if not getattr(self, name) >= 0.0:
                raise ValueError(f"{name} must be >= 0, got {getattr(self, name)}")
        if self.outlier_mode not in ("box", "offset"):
            raise ValueError(f"outlier_mode must be 'box' or 'offset', got {self.outlier_mode!r}")
        markers = np.asarray(self.markers, dtype=float)
        if markers.ndim != 2 or markers.shape[1] != 3 or markers.shape[0] < 3:
            raise ValueError(f"markers must be (M, 3) with M >= 3, got {markers.shape}")

    @cached_property
    def _robot_to_camera(self) -> RigidTransform:
        """Robot → camera frame (fixed by the fields: composed once, not per recording)."""
        return self.world_to_camera.compose(self.robot_to_world)

    @cached_property
    def _camera_to_robot(self) -> RigidTransform:
        return self._robot_to_camera.inverse()

    def camera_to_robot_true(self) -> RigidTransform:
        """The exact camera → robot transform."""
        return self._camera_to_robot

    def observe(self, times: np.ndarray, positions: np.ndarray, rng: np.random.Generator) -> MocapRecording:
        """Measure a ball trajectory.

        Parameters
        ----------
        times : array_like, shape (K,)
            Capture times [s], strictly increasing (120 Hz for the thesis's system).
        positions : array_like, shape (K, 3)
            The ball's true position in the world frame at ``times`` [m] (e.g. the simulator's ball).
        rng : numpy.random.Generator
            Source of every random draw.

        Returns
        -------
        MocapRecording
        """
        t = np.asarray(times, dtype=float)
        world = np.asarray(positions, dtype=float)
        if t.ndim != 1 or world.shape != (t.size, 3):
            raise ValueError(f"times must be (K,) and positions (K, 3), got {t.shape} and {world.shape}")
        if not (np.isfinite(t).all() and np.isfinite(world).all()):
            raise ValueError("times and positions must be finite")
        if t.size > 1 and not (np.diff(t) > 0).all():
            k = int(np.argmin(np.diff(t) > 0))
            raise ValueError(f"times must be strictly increasing: t[{k}] = {t[k]} s, t[{k + 1}] = {t[k + 1]} s")
        k_frames = t.size
        camera = self.world_to_camera.apply(world) + rng.normal(0.0, self.noise_std, (k_frames, 3))
        is_outlier = rng.random(k_frames) < self.outlier_probability
        n_out = int(is_outlier.sum())
        if self.outlier_mode == "box":
            low, high = (np.asarray(corner, dtype=float) for corner in self.outlier_box)
            camera[is_outlier] = self.world_to_camera.apply(rng.uniform(low, high, (n_out, 3)))
        else:
            direction = rng.normal(size=(n_out, 3))
            direction /= np.linalg.norm(direction, axis=1, keepdims=True)
            camera[is_outlier] += direction * rng.uniform(*self.outlier_offset, (n_out, 1))
        is_dropout = rng.random(k_frames) < self.dropout_probability
        camera[is_dropout] = np.nan
        is_outlier &= ~is_dropout

        markers = np.asarray(self.markers, dtype=float)
        markers_camera = self._robot_to_camera.apply(markers)
        frames = max(k_frames, 1)
        seen = markers_camera + rng.normal(0.0, self.marker_noise_std, (frames, *markers.shape))
        marker_mean = seen.mean(axis=0)
        camera_to_robot = fit_rigid_transform(marker_mean, markers)
        truth = self.camera_to_robot_true()
        return MocapRecording(
            times=t + self.latency, positions=camera_to_robot.apply(camera), is_outlier=is_outlier,
            is_dropout=is_dropout, camera_to_robot=camera_to_robot, camera_to_robot_true=truth,
            positions_camera=camera, true_positions=truth.apply(self.world_to_camera.apply(world)),
            marker_positions_camera=marker_mean)
