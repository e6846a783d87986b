"""MuJoCo's offscreen rendering of the run's world: deterministic, close to a reference, and a clear GL error."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rskills.figures import scene as sc
from rskills.sim.robots import BIOROB

REFERENCE = Path(__file__).with_name("data") / "home_96x128.png"
BALL = np.array([-0.2, -0.6, 1.2])
PATH = np.array([[-0.3, -1.6, 1.4], [-0.25, -1.1, 1.35], [-0.2, -0.6, 1.2]])


def render_home(shadows: bool = True) -> np.ndarray:
    scene = sc.Scene(BIOROB)
    scene.pose(np.array(BIOROB.home), BALL)
    with sc.Camera(scene, 96, 128, shadows=shadows) as camera:
        return camera.render(PATH, upto=2)


def test_a_small_render_has_its_shape_is_deterministic_and_matches_the_reference():
    """The tolerance: the same machine kind gives the same pixels (asserted exactly between two renders); against
    the committed reference (rendered here with Mesa's llvmpipe) a mean absolute difference below 1 grey level and
    fewer than 1 % of the pixels off by more than 24, so that another Mesa's antialiasing does not fail it."""
    from PIL import Image

    first, second = render_home(), render_home()
    assert first.shape == (96, 128, 3) and first.dtype == np.uint8
    assert np.array_equal(first, second)
    reference = np.asarray(Image.open(REFERENCE).convert("RGB")).astype(int)
    diff = np.abs(first.astype(int) - reference)
    assert diff.mean() < 1.0 and (diff.max(axis=2) > 24).mean() < 0.01
    assert not np.array_equal(render_home(shadows=False), first)  # the option does something


def test_the_pose_moves_the_arm_and_the_ball():
    scene = sc.Scene(BIOROB)
    scene.pose(np.array(BIOROB.home), BALL)
    np.testing.assert_allclose(scene.data.geom_xpos[scene.index.ball_geom], BALL)
    paddle = scene.site("paddle_centre")
    q = np.array(BIOROB.home) + 0.3
    scene.pose(q)
    moved = scene.site("paddle_centre")
    assert np.linalg.norm(moved - paddle) > 0.05
    jac = scene.site_jacobian("paddle_centre")  # against a finite difference of the forward kinematics
    dq = np.zeros(6)
    dq[1] = 1e-6
    scene.pose(q + dq)
    np.testing.assert_allclose((scene.site("paddle_centre") - moved) / 1e-6, jac[:, 1], atol=1e-4)


def test_a_missing_gl_names_mujoco_gl_and_the_package(monkeypatch):
    import mujoco

    def no_egl(*args, **kwargs):
        raise ImportError("Cannot initialize a EGL device display")

    monkeypatch.setattr(mujoco, "Renderer", no_egl)
    with pytest.raises(sc.RenderError, match=r"MUJOCO_GL=.*libegl1"):
        sc.Camera(sc.Scene(BIOROB), 48, 64)


@pytest.mark.parametrize(("config", "message"), [({}, "no robot.name"),
                                                 ({"robot": {"name": "one_dof"}}, "no simulated body"),
                                                 ({"robot": {"name": "nao"}}, "unknown robot")])
def test_a_run_without_a_simulated_robot_is_refused(config, message):
    with pytest.raises(ValueError, match=message):
        sc.robot_from_config(config)
