"""A striker run's world drawn by MuJoCo offscreen, posed by logged joints and ball (no simulation).

The world is rebuilt from the log's resolved config (``robot.name`` and its limit overrides →
:func:`rskills.sim.entities.compile_world`, the MJCF the run used), each frame is a pose: the arm's joints and the
ball's centre as logged, then ``mj_forward`` (kinematics only; nothing is stepped). Rendering needs an OpenGL context
without a display: ``MUJOCO_GL=egl`` (Mesa's EGL on a CPU) or ``osmesa``; :func:`renderer` says what to install if
it cannot make one.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import mujoco
import numpy as np

from rskills.sim import world
from rskills.sim.entities import compile_world
from rskills.sim.index import WorldIndex, arm_element
from rskills.sim.robots import RobotSpec, get_robot

PATH_RGBA = (1.0, 0.55, 0.1, 1.0)
"""The ball's logged path up to the frame's time (orange)."""
FUTURE_RGBA = (1.0, 0.55, 0.1, 0.25)
"""... and after it (faint)."""
PATH_WIDTH = 0.006
"""Radius [m] of the drawn path's segments."""
HALO_RADIUS, HALO_RGBA = 0.045, (1.0, 0.85, 0.2, 0.35)
"""The translucent halo [m] that marks the ball (radius 0.02 m) in a frame."""


class RenderError(RuntimeError):
    """MuJoCo could not render offscreen (no usable OpenGL context)."""


@dataclass(frozen=True)
class View:
    """A free camera: it looks at ``lookat`` [m] from ``distance`` [m], ``azimuth`` and ``elevation`` [deg]."""

    lookat: tuple[float, float, float] = (-0.2, -0.55, 1.05)
    distance: float = 2.2
    azimuth: float = 200.0
    elevation: float = -10.0

    def camera(self) -> mujoco.MjvCamera:
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.lookat[:] = self.lookat
        cam.distance, cam.azimuth, cam.elevation = self.distance, self.azimuth, self.elevation
        return cam


SIDE = View()
"""The default view: from the robot's right, a little behind it, over its half of the table to the net."""


def robot_from_config(config: dict) -> RobotSpec:
    """The robot a run used: ``config["robot"]["name"]`` with its ``q_min``, ``q_max``, ``qd_max`` overrides.

    Raises
    ------
    ValueError
        If the config names no robot, or one without a simulated body (an imitation run's ``one_dof``).
    """
    robot_cfg = config.get("robot") or {}
    if "name" not in robot_cfg:
        raise ValueError("the log's config has no robot.name: not a striker or tracking run")
    spec = get_robot(robot_cfg["name"])
    spec = spec.with_limits(**{k: robot_cfg[k] for k in ("q_min", "q_max", "qd_max") if robot_cfg.get(k)})
    if not spec.simulated:
        raise ValueError(f"robot {spec.name} has no simulated body to draw")
    return spec


class Scene:
    """The run's world with a pose setter: ``scene.pose(q, ball)``, then render or read link poses.

    Parameters
    ----------
    robot : RobotSpec
        The run's robot (:func:`robot_from_config`).
    """

    def __init__(self, robot: RobotSpec) -> None:
        self.robot = robot
        self.model = compile_world(robot)
        self.data = mujoco.MjData(self.model)
        self.index = WorldIndex.of(self.model, robot)
        self._qadr, self._dofs, self._ball = self.index.qadr, self.index.vadr, self.index.ball_qadr

    @classmethod
    def from_config(cls, config: dict) -> Scene:
        """The scene of a run from its log's resolved config (:meth:`rskills.logs.LogReader.config`)."""
        return cls(robot_from_config(config))

    def pose(self, q: np.ndarray, ball: np.ndarray | None = None) -> None:
        """Set the arm's joints ``q`` (6,) [rad] and the ball's centre ``ball`` (3,) [m] (None: parked), then
        compute the kinematics."""
        d = self.data
        d.qpos[self._qadr] = np.asarray(q, dtype=float)
        d.qpos[self._ball:self._ball + 3] = world.BALL_PARK if ball is None else np.asarray(ball, dtype=float)
        d.qpos[self._ball + 3:self._ball + 7] = (1.0, 0.0, 0.0, 0.0)
        mujoco.mj_forward(self.model, d)

    def site(self, name: str) -> np.ndarray:
        """An arm site's position (3,) [m] in the current pose (e.g. ``"paddle_centre"``)."""
        return self.data.site(arm_element(name)).xpos.copy()

    def site_jacobian(self, name: str) -> np.ndarray:
        """∂(an arm site's position)/∂q (3, 6) [m/rad] of the arm's joints in the current pose."""
        jacp = np.zeros((3, self.model.nv))
        mujoco.mj_jacSite(self.model, self.data, jacp, None, self.model.site(arm_element(name)).id)
        return jacp[:, self._dofs]


def renderer(model: mujoco.MjModel, height: int, width: int) -> mujoco.Renderer:
    """``mujoco.Renderer`` of ``height`` × ``width`` pixels, the offscreen buffer enlarged as needed.

    Raises
    ------
    RenderError
        If no OpenGL context can be made, naming ``MUJOCO_GL`` and what to install.
    """
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, height)
    try:
        return mujoco.Renderer(model, height, width)
    except Exception as error:  # PyOpenGL and MuJoCo raise several kinds for a missing or broken GL
        backend = os.environ.get("MUJOCO_GL", "<unset>")
        raise RenderError(
            f"MuJoCo cannot render offscreen with MUJOCO_GL={backend} ({type(error).__name__}: {error}). "
            "Set MUJOCO_GL=egl and install Mesa's EGL (Debian/Ubuntu: apt-get install libegl1 libegl-mesa0 "
            "libgl1-mesa-dri), or MUJOCO_GL=osmesa with libosmesa6.") from error


class Camera:
    """Renders a :class:`Scene` from a :class:`View`, with an optional ball path drawn in.

    Parameters
    ----------
    scene : Scene
    height, width : int
        Image size [px].
    view : View
    shadows : bool
        Shadows and reflections (five times the cost of a frame on a CPU; off for long streams).
    """

    def __init__(self, scene: Scene, height: int = 360, width: int = 480, view: View = SIDE,
                 shadows: bool = True) -> None:
        self.scene = scene
        self.view = view
        self._renderer = renderer(scene.model, height, width)
        self._camera = view.camera()
        for flag in (mujoco.mjtRndFlag.mjRND_SHADOW, mujoco.mjtRndFlag.mjRND_REFLECTION):
            self._renderer.scene.flags[flag] = shadows

    def render(self, path: np.ndarray | None = None, upto: int | None = None, mark: np.ndarray | None = None
               ) -> np.ndarray:
        """The current pose as an RGB image (height, width, 3) uint8; ``path`` (K, 3) [m] is drawn as a tube,
        solid for its first ``upto`` points and faint after (all solid if None); ``mark`` (3,) [m] gets a
        translucent halo (the ball, a few pixels wide otherwise)."""
        r = self._renderer
        r.update_scene(self.scene.data, camera=self._camera)
        if path is not None and len(path) > 1:
            upto = len(path) if upto is None else upto
            _add_path(r.scene, np.asarray(path, dtype=float), upto)
        if mark is not None and r.scene.ngeom < r.scene.maxgeom:
            mujoco.mjv_initGeom(r.scene.geoms[r.scene.ngeom], mujoco.mjtGeom.mjGEOM_SPHERE, np.full(3, HALO_RADIUS),
                                np.asarray(mark, dtype=float), np.eye(3).ravel(), np.array(HALO_RGBA, np.float32))
            r.scene.ngeom += 1
        return r.render().copy()

    def close(self) -> None:
        self._renderer.close()

    def __enter__(self) -> Camera:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _add_path(scn: mujoco.MjvScene, path: np.ndarray, upto: int) -> None:
    """Append the path's segments to the scene as capsules (as many as the scene has room for)."""
    for k in range(len(path) - 1):
        if scn.ngeom >= scn.maxgeom:
            return
        geom = scn.geoms[scn.ngeom]
        rgba = np.array(PATH_RGBA if k + 1 < upto else FUTURE_RGBA, dtype=np.float32)
        mujoco.mjv_initGeom(geom, mujoco.mjtGeom.mjGEOM_CAPSULE, np.zeros(3), np.zeros(3), np.eye(3).ravel(), rgba)
        mujoco.mjv_connector(geom, mujoco.mjtGeom.mjGEOM_CAPSULE, PATH_WIDTH, path[k], path[k + 1])
        scn.ngeom += 1


def trial_frames(scene: Scene, camera: Camera, trial, times: np.ndarray) -> list[np.ndarray]:
    """Rendered frames of a :class:`~rskills.figures.trials.RecordedTrial` at ``times`` (N,) [s since the throw]:
    the arm at its executed joints, the ball where it was (with a halo), its logged path solid up to that time."""
    qs, balls = trial.joints_at(times), trial.ball_at(times)
    frames = []
    for t, q, ball in zip(times, qs, balls):
        upto = int(np.searchsorted(trial.ball_t, t, side="right"))
        scene.pose(q, ball)
        frames.append(camera.render(np.vstack([trial.ball[:upto], ball, trial.ball[upto:]]), upto + 1, mark=ball))
    return frames
