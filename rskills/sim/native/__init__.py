"""A trial's MuJoCo loops compiled against MuJoCo (``block_loop.cc``), loaded with ctypes.

:class:`rskills.sim.control.ArmController` steps its control blocks through :class:`BlockRunner` and evaluates its
inverse dynamics through :func:`inverse_dynamics`, and :class:`rskills.sim.collision.CollisionChecker` searches a
swing's poses through :func:`first_pose_in_contact`, when the library is built for the installed mujoco (``make
venv`` builds it: :mod:`rskills.sim.native.build`), else through their own Python loops: the same writes and MuJoCo
calls, so the same numbers bit for bit (tests hold the two equal). ``RSKILLS_NATIVE=0`` selects the Python loops
although the library is built.
"""

from __future__ import annotations

import ctypes
import functools
import os
from pathlib import Path

import mujoco
import numpy as np

SOURCE = Path(__file__).with_name("block_loop.cc")
"""The C++ source."""


class BlockRun(ctypes.Structure):
    """``block_loop.cc``'s ``BlockRun``, field for field (the loader checks the two sizes agree)."""

    _fields_ = [("m", ctypes.c_void_p), ("d", ctypes.c_void_p), ("steps", ctypes.c_void_p),
                ("bias", ctypes.c_void_p), ("ref", ctypes.c_void_p), ("act0", ctypes.c_int), ("nu", ctypes.c_int),
                ("watch", ctypes.c_int), ("had_contacts", ctypes.c_int), ("watch_due", ctypes.c_int),
                ("states", ctypes.c_void_p), ("state_spec", ctypes.c_int), ("paddle", ctypes.c_void_p),
                ("paddle_site", ctypes.c_int), ("qs", ctypes.c_void_p), ("qds", ctypes.c_void_p),
                ("qadr", ctypes.c_int), ("vadr", ctypes.c_int), ("dofs", ctypes.c_int)]


def library_path() -> Path:
    """Where the library built for the installed mujoco lies (the version in its name)."""
    return SOURCE.with_name(f"_block_loop-mujoco{mujoco.__version__}.so")


@functools.cache
def library() -> ctypes.CDLL | None:
    """The loaded library, or None: not built for this mujoco, disabled by ``RSKILLS_NATIVE=0``, or built against
    other MuJoCo headers than the loaded ``libmujoco`` (its structs' layout would differ)."""
    path = library_path()
    if os.environ.get("RSKILLS_NATIVE", "1") == "0" or not path.exists():
        return None
    lib = ctypes.CDLL(str(path))
    if lib.rskills_header_version() != mujoco.mj_version() or lib.rskills_block_run_size() != ctypes.sizeof(BlockRun):
        return None
    lib.rskills_last_error.restype = ctypes.c_char_p
    lib.rskills_run_blocks.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int]
    lib.rskills_run_blocks.restype = ctypes.c_int
    lib.rskills_inverse_dynamics.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int] + [ctypes.c_void_p] * 4 \
        + [ctypes.c_int] * 3
    lib.rskills_inverse_dynamics.restype = ctypes.c_int
    lib.rskills_first_pose_in_contact.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int, ctypes.c_int,
                                                  ctypes.c_void_p, ctypes.c_int, ctypes.c_int]
    lib.rskills_first_pose_in_contact.restype = ctypes.c_int
    return lib


def inverse_dynamics(lib: ctypes.CDLL, model: mujoco.MjModel, data: mujoco.MjData, q: np.ndarray, qd: np.ndarray,
                     qdd: np.ndarray, qadr: int, vadr: int) -> np.ndarray:
    """``mj_inverse`` at each row of ``q``, ``qd``, ``qdd`` (K, dofs) written at the arm's addresses ``qadr``,
    ``vadr`` of ``data``; the arm's ``qfrc_inverse`` rows (K, dofs) [N·m]."""
    q, qd, qdd = (np.ascontiguousarray(x, dtype=np.float64) for x in (q, qd, qdd))
    if not q.shape == qd.shape == qdd.shape or q.ndim != 2:
        raise ValueError(f"q {q.shape}, qd {qd.shape} and qdd {qdd.shape} must be one (K, dofs) shape")
    _joints_inside(model, qadr, vadr, q.shape[1])
    out = np.empty(q.shape)
    if lib.rskills_inverse_dynamics(model._address, data._address, len(q), _address(q), _address(qd), _address(qdd),
                                    _address(out), qadr, vadr, q.shape[1]):
        raise RuntimeError(f"MuJoCo raised an error in the native inverse dynamics: {_last_error(lib)}")
    return out


def first_pose_in_contact(lib: ctypes.CDLL, model: mujoco.MjModel, data: mujoco.MjData, q: np.ndarray, start: int,
                          qadr: int) -> int:
    """The first row ``k >= start`` of the poses ``q`` (K, dofs), C-contiguous float64, at which MuJoCo finds
    contacts (``mj_kinematics`` + ``mj_collision`` with the joints at ``qadr`` of ``data``; ``data`` left at that
    pose), or K if none."""
    if q.dtype != np.float64 or not q.flags.c_contiguous or q.ndim != 2:
        raise ValueError(f"q must be a C-contiguous float64 (K, dofs) array, got {q.dtype} {q.shape}")
    _joints_inside(model, qadr, 0, q.shape[1])
    k = lib.rskills_first_pose_in_contact(model._address, data._address, start, len(q), _address(q), qadr,
                                          q.shape[1])
    if k < 0:
        raise RuntimeError(f"MuJoCo raised an error in the native collision search: {_last_error(lib)}")
    return k


def _joints_inside(model: mujoco.MjModel, qadr: int, vadr: int, dofs: int) -> None:
    if not (0 <= qadr <= model.nq - dofs and 0 <= vadr <= model.nv - dofs):
        raise ValueError(f"joints at qpos {qadr} and qvel {vadr}, {dofs} each, outside the model's "
                         f"{model.nq} and {model.nv}")


def _last_error(lib: ctypes.CDLL) -> str:
    return lib.rskills_last_error().decode(errors="replace")


def _address(array: np.ndarray | None) -> int | None:
    """The address of a C-contiguous array's first element (None for None).

    ``ctypes.c_char.from_buffer`` takes a writable buffer's address for a third of ``array.ctypes.data``'s cost
    (about 1 µs against 3 µs: ~40 addresses a trial); a read-only or empty array takes the slower way."""
    if array is None:
        return None
    try:
        return _addressof(_from_buffer(array))
    except (TypeError, ValueError):
        return array.ctypes.data


_addressof, _from_buffer = ctypes.addressof, ctypes.c_char.from_buffer


class BlockRunner:
    """One run's blocks stepped by the library (see ``block_loop.cc`` for what a call does).

    Parameters
    ----------
    model, data : MjModel, MjData
    steps : (K,) int array
        Physics steps per block.
    bias, ref : (K, nu) float arrays, C-contiguous
        Per block, the arm actuators' ``biasprm[:, 0]`` and ``ctrl``.
    act0 : int
        The first arm actuator (the arm's actuators are contiguous).
    watch : bool
        Whether to return to the caller when a block's contacts call for the watch.
    states : (K + 1, nstate) float array, optional
        ``mj_getState(state_spec)`` at each block's end, into row k + 1; with ``paddle`` (K, 3), the paddle site's
        position (row k).
    qs, qds : (K + 1, dofs) float arrays, optional
        Without ``states``: the arm's qpos from ``qadr`` and qvel from ``vadr`` into row k + 1.
    """

    def __init__(self, lib: ctypes.CDLL, model: mujoco.MjModel, data: mujoco.MjData, steps: np.ndarray,
                 bias: np.ndarray, ref: np.ndarray, act0: int, watch: bool, states: np.ndarray | None = None,
                 state_spec: int = 0, paddle: np.ndarray | None = None, paddle_site: int = 0,
                 qs: np.ndarray | None = None, qds: np.ndarray | None = None, qadr: int = 0, vadr: int = 0) -> None:
        for name, a in (("bias", bias), ("ref", ref), ("states", states), ("paddle", paddle), ("qs", qs),
                        ("qds", qds)):
            if a is not None and (a.dtype != np.float64 or not a.flags.c_contiguous):
                raise ValueError(f"{name} must be a C-contiguous float64 array")
        k, nu = len(steps), bias.shape[-1]
        if bias.shape != ref.shape or bias.ndim != 2 or len(bias) != k:
            raise ValueError(f"bias {bias.shape} and ref {ref.shape} must be (len(steps) = {k}, nu)")
        if not 0 <= act0 <= model.nu - nu:
            raise ValueError(f"actuators {act0} .. {act0 + nu - 1} outside the model's {model.nu}")
        if states is not None and (states.shape != (k + 1, mujoco.mj_stateSize(model, state_spec))
                                   or paddle is None or paddle.shape != (k, 3)):
            raise ValueError(f"states must be (K + 1, its state size) and paddle (K, 3) for K = {k} blocks")
        if qs is not None:
            dofs = qs.shape[-1]
            if qds is None or qs.shape != qds.shape or qs.shape != (k + 1, dofs):
                raise ValueError(f"qs and qds must be (K + 1 = {k + 1}, dofs)")
            _joints_inside(model, qadr, vadr, dofs)
        self._steps = np.ascontiguousarray(steps, dtype=np.intc)
        self._keep = (bias, ref, states, paddle, qs, qds)  # alive while the library writes into them
        self._run = run = BlockRun(model._address, data._address, _address(self._steps), _address(bias),
                                   _address(ref), act0, bias.shape[1], int(watch), 1, 0, _address(states),
                                   state_spec, _address(paddle), paddle_site, _address(qs), _address(qds), qadr, vadr,
                                   0 if qs is None else qs.shape[1])
        self._lib, self._call = lib, functools.partial(lib.rskills_run_blocks, ctypes.addressof(run))

    def __call__(self, start: int, stop: int) -> tuple[int, bool]:
        """Run blocks ``[start, stop)``; return the index after the last block run and whether the watch is due
        after it. Raises RuntimeError if MuJoCo raised an error inside."""
        k = self._call(start, stop)
        if k < 0:
            raise RuntimeError(f"MuJoCo raised an error in the native block loop (blocks {start} to {stop}): "
                               f"{_last_error(self._lib)}")
        return k, bool(self._run.watch_due)
