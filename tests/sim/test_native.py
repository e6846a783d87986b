"""A trial's compiled MuJoCo loops (rskills.sim.native) against their Python loops, and their bad input."""

import os
import shutil

import numpy as np
import pytest

from rskills.sim import HOME, native
from rskills.sim import test_set as throws
from rskills.sim.blocks import block_ends
from rskills.sim.control import ArmController, Feedforward

built = pytest.mark.skipif(native.library() is None, reason="the native block loop is not built (no C++ compiler)")


def test_the_library_is_built_where_a_compiler_is():
    """``make venv`` builds it wherever a C++ compiler is (a failed build would silently cost speed)."""
    if shutil.which("c++") is None:
        pytest.skip("no C++ compiler here")
    if os.environ.get("RSKILLS_NATIVE") == "0":
        pytest.skip("RSKILLS_NATIVE=0 chooses the Python loops")
    assert native.library() is not None, f"not built: {native.library_path()} (python -m rskills.sim.native.build)"


def _runs(sim, native_loop: bool):
    """A hold, then a moving reference with a lazy feedforward, the watch stopping in the first block after the
    ball's bounce (called there because the block before had contacts), in each recording mode: per mode the logs,
    whether it stopped, the simulator's final time and state, and the blocks with contacts."""
    p, v = throws(2)
    ctl = ArmController(sim, native=native_loop)
    out = []
    for record in (True, False, "joints"):
        sim.reset(p[1], v[1], q=HOME)
        contacts = []

        def watch(data, step, contacts=contacts):
            if data.ncon:
                contacts.append(step)
                return False
            return bool(contacts)

        hold_ends = block_ends(0, 90, ctl.substeps)
        held, _ = ctl.run(hold_ends, *ctl.hold_reference(HOME, len(hold_ends)), watch, record=record)
        ends = block_ends(90, 1800, ctl.substeps)
        t = np.linspace(0.0, 1.0, len(ends))[:, None]
        q = HOME + 0.3 * np.sin(3 * t) * np.array([1.0, -0.5, 0.5, 1.0, 1.0, 1.0])
        qd = np.gradient(q, axis=0) * 600.0
        qdd = np.gradient(qd, axis=0) * 600.0
        log, stopped = ctl.run(ends, q, qd, Feedforward(ctl, q, qd, qdd), watch, record=record)
        out.append((held, log, stopped, sim.time, sim.data.qpos.copy(), sim.data.qvel.copy(), contacts))
    return out


@built
def test_the_native_and_the_python_loops_step_the_same_physics_bit_for_bit(sim):
    """Same logs, same stops, same final states and the same watch calls in every recording mode."""
    for ours, python in zip(_runs(sim, True), _runs(sim, False)):
        for a, b in zip(ours[:2], python[:2]):
            assert (a is None) == (b is None)
            if a is not None:
                for name in ("step", "q", "qd", "ball_position", "ball_velocity", "paddle_position", "torque"):
                    np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
        assert ours[2] == python[2] and ours[3] == python[3] and ours[6] == python[6]
        np.testing.assert_array_equal(ours[4], python[4])
        np.testing.assert_array_equal(ours[5], python[5])
    assert ours[2] and ours[3] < 1.0 and len(ours[6]) > 1  # the watch stopped the runs, after contacts


def test_the_native_loop_can_be_switched_off(monkeypatch):
    monkeypatch.setenv("RSKILLS_NATIVE", "0")
    native.library.cache_clear()
    try:
        assert native.library() is None
    finally:
        monkeypatch.undo()
        native.library.cache_clear()


@built
def test_the_runner_refuses_arrays_it_cannot_write_through(sim):
    steps, good = np.full(4, 3), np.zeros((4, 6))
    lib = native.library()
    with pytest.raises(ValueError, match="ref must be a C-contiguous float64"):
        native.BlockRunner(lib, sim.model, sim.data, steps, good, np.zeros((6, 4)).T, 0, False)
    with pytest.raises(ValueError, match="bias must be a C-contiguous float64"):
        native.BlockRunner(lib, sim.model, sim.data, steps, good.astype(np.float32), good, 0, False)
    with pytest.raises(ValueError, match=r"must be \(len\(steps\) = 4, nu\)"):
        native.BlockRunner(lib, sim.model, sim.data, steps, good[:3], good[:3], 0, False)
    with pytest.raises(ValueError, match="actuators 1 .. 6 outside"):  # the library would write past ctrl's end
        native.BlockRunner(lib, sim.model, sim.data, steps, good, good, 1, False)
    with pytest.raises(ValueError, match="states must be"):
        native.BlockRunner(lib, sim.model, sim.data, steps, good, good, 0, False, np.zeros((4, 3)), 6, np.zeros((4, 3)))
    with pytest.raises(ValueError, match="qs and qds must be"):
        native.BlockRunner(lib, sim.model, sim.data, steps, good, good, 0, False, qs=np.zeros((4, 6)),
                           qds=np.zeros((4, 6)))
    with pytest.raises(ValueError, match="outside the model's"):
        native.inverse_dynamics(lib, sim.model, sim.data, good, good, good, sim.model.nq - 2, 0)


@built
def test_the_native_and_the_python_inverse_dynamics_agree_bit_for_bit(sim):
    rng = np.random.default_rng(5)
    q = HOME + rng.uniform(-0.3, 0.3, (30, 6))
    qd, qdd = rng.uniform(-2, 2, (30, 6)), rng.uniform(-30, 30, (30, 6))
    ours = ArmController(sim).inverse_dynamics(q, qd, qdd)
    np.testing.assert_array_equal(ours, ArmController(sim, native=False).inverse_dynamics(q, qd, qdd))
    with pytest.raises(ValueError, match="must be one"):
        native.inverse_dynamics(native.library(), sim.model, sim.data, q, qd[:3], qdd, 0, 0)


@built
def test_the_native_and_the_python_collision_searches_find_the_same_contacts(sim):
    """A swing from HOME into a pose with the paddle on link 1: the same contacts at the same times, the first only
    or all of them, with and without a margin (near misses count); and none along a free swing without one."""
    from rskills.sim.collision import CollisionChecker
    from tests.sim.test_trial import _quintic

    folded = np.array([1.46, -1.31, -1.88, 0.06, -1.53, 1.25])
    into, free = _quintic(HOME, folded), _quintic(HOME, HOME + 0.2)
    for margin in (0.0, 0.05):
        ours, python = CollisionChecker(sim.model, margin), CollisionChecker(sim.model, margin, native=False)
        for first_only in (True, False):
            found = ours.check(into, first_only=first_only)
            assert found and found == python.check(into, first_only=first_only)
        assert len(ours.check(into, first_only=False)) > len(ours.check(into))
        assert ours.check(free, first_only=False) == python.check(free, first_only=False)
    assert CollisionChecker(sim.model).check(free) == []


@built
def test_a_mujoco_error_in_the_native_loops_raises_with_mujocos_message():
    """MuJoCo's default error handler would end the process; the block loop raises instead, with MuJoCo's message
    (the inverse dynamics and the collision search share its handling)."""
    import mujoco

    xml = """<mujoco><size memory="2000"/><worldbody><geom type="plane" size="1 1 .1"/>
      <body pos="0 0 .09"><freejoint/><geom size=".1"/></body></worldbody></mujoco>"""  # too small for a contact
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    with pytest.raises(mujoco.FatalError):  # what the bindings raise for the same step
        mujoco.mj_step(m, d)
    lib = native.library()
    d = mujoco.MjData(m)
    runner = native.BlockRunner(lib, m, d, np.array([2]), np.zeros((1, 0)), np.zeros((1, 0)), 0, False)
    with pytest.raises(RuntimeError, match="block loop .*mj_stackAlloc: out of memory"):
        runner(0, 1)
    with pytest.raises(mujoco.FatalError):  # and afterwards the bindings' own handling as before
        mujoco.mj_step(m, mujoco.MjData(m))


def test_array_addresses_are_numpys_for_writable_read_only_and_empty_arrays():
    """The fast address (``ctypes.c_char.from_buffer``) is the array's own; a read-only or empty array, which it
    refuses, takes ``array.ctypes.data``."""
    writable = np.arange(12.0).reshape(4, 3)
    read_only = writable.copy()
    read_only.flags.writeable = False
    for array in (writable, writable[1:], read_only, np.empty((0, 6))):
        assert native._address(array) == array.ctypes.data
    assert native._address(None) is None


def test_a_trial_runner_checks_collisions_the_way_its_controller_steps(sim):
    """A runner built on a controller that steps through the Python loop also searches collisions through it (one
    choice per runner, not the library's wherever it is built)."""
    from rskills.sim.trial import TrialRunner

    for choice in (True, False):
        assert TrialRunner(sim, ArmController(sim, native=choice)).checker.native is choice
