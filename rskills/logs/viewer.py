"""Starting the Rerun viewer: the venv's ``rerun`` executable, listening on a chosen address (127.0.0.1 by default).

Rerun's own ``spawn()`` looks for ``rerun`` on ``PATH`` (which a venv that is not activated does not put there) and
its viewer listens on 0.0.0.0, where anyone on the network may send to it or read from it. Here the viewer is the
one beside the running Python (``.venv/bin/rerun``), started with ``--bind HOST --port PORT`` from an address
``"host:port"`` (``logging.rerun_addr``, default :data:`DEFAULT_ADDRESS`), and a recording is connected to it by
gRPC. A viewer already listening at that address is reused. On Linux without ``DISPLAY`` or ``WAYLAND_DISPLAY``
no window can open, and :func:`spawn` says so instead of starting a viewer that would exit at once.
"""

from __future__ import annotations

import contextlib
import ipaddress
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

DEFAULT_ADDRESS = "127.0.0.1:9876"
"""Where the viewer listens unless told otherwise: this machine only, Rerun's usual port."""
START_TIMEOUT = 20.0
"""Seconds to wait for a started viewer to listen."""
SETTLE = 1.0
"""Seconds a started viewer must stay up after it listens: one that cannot open its window binds the port first."""


class ViewerUnavailable(RuntimeError):
    """No viewer can be started here (no executable, no display, or it exited); the message says what to do."""


def parse_address(address: str) -> tuple[str, int]:
    """``(host, port)`` of ``"host:port"`` (an IPv6 host in brackets, ``"[::1]:9876"``).

    Raises
    ------
    ValueError
        If the address has no host, or its port is not an integer in 1–65535.
    """
    host, sep, port = str(address).rpartition(":")
    host = host[1:-1] if host.startswith("[") and host.endswith("]") else host
    if not sep or not host or not port.isdigit() or not 1 <= int(port) <= 65535:
        raise ValueError(f"a viewer address must be host:port with a port in 1-65535 (e.g. {DEFAULT_ADDRESS}), "
                         f"got {address!r}")
    return host, int(port)


def grpc_url(address: str) -> str:
    """The URL a recording connects to for a viewer at ``address``: ``rerun+http://host:port/proxy``."""
    host, port = parse_address(address)
    return f"rerun+http://{f'[{host}]' if ':' in host else host}:{port}/proxy"


def executable() -> Path:
    """The ``rerun`` executable: the one installed beside this Python (the venv's), else the one on ``PATH``.

    Raises
    ------
    ViewerUnavailable
        If there is neither (``pip install rerun-sdk`` into this environment installs it).
    """
    name = "rerun.exe" if os.name == "nt" else "rerun"
    beside = Path(sys.executable).parent / name
    if beside.is_file():
        return beside
    found = shutil.which(name)
    if found is None:
        raise ViewerUnavailable(f"no Rerun viewer executable beside {sys.executable} or on PATH; install it with "
                                f"`{sys.executable} -m pip install rerun-sdk`")
    return Path(found)


def has_display() -> bool:
    """Whether a viewer window can open: always on macOS and Windows, with ``DISPLAY``/``WAYLAND_DISPLAY`` else."""
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def is_private(address: str) -> bool:
    """Whether ``address`` listens on this machine only (a loopback IP, or ``localhost``)."""
    host, _ = parse_address(address)
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:  # a host name: whatever it resolves to may be reachable from the network
        return False


def command(address: str, *, window: bool = True) -> list[str]:
    """The command line of a viewer (``window``) or of a headless gRPC server listening at ``address``."""
    host, port = parse_address(address)
    args = [str(executable()), "--bind", host, "--port", str(port)]
    return args + (["--expect-data-soon"] if window else ["--serve-grpc"])


def listening(address: str, timeout: float = 0.2) -> bool:
    """Whether something accepts TCP connections at ``address``."""
    try:
        with socket.create_connection(parse_address(address), timeout=timeout):
            return True
    except OSError:
        return False


def start(address: str = DEFAULT_ADDRESS, *, window: bool = True, timeout: float = START_TIMEOUT) -> subprocess.Popen:
    """Start a viewer (or, ``window=False``, a headless gRPC server) at ``address``; return once it listens.

    The process is detached (its own session): it outlives the run that started it, and Ctrl-C on the run does not
    close it.

    Raises
    ------
    ViewerUnavailable
        If it exits before listening (its last output is in the message) or does not listen within ``timeout`` s.
    """
    args = command(address, window=window)
    if not is_private(address):
        warnings.warn(f"the Rerun viewer will listen on {address}: anyone who can reach this machine there can send "
                      f"to it and read from it", RuntimeWarning, stacklevel=2)
    with tempfile.TemporaryFile() as output:
        process = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=output, stderr=output,
                                   start_new_session=True)
        deadline, settled = time.monotonic() + timeout, None
        while settled is None or time.monotonic() < settled:
            if process.poll() is not None:
                output.seek(0)
                tail = output.read().decode(errors="replace").strip().splitlines()[-1:]
                raise ViewerUnavailable(f"the viewer ({' '.join(args)}) exited with code {process.returncode}"
                                        f"{': ' + tail[0] if tail else ''}")
            if settled is None and listening(address):
                settled = time.monotonic() + (SETTLE if window else 0.0)
            elif settled is None and time.monotonic() > deadline:
                stop(process)
                raise ViewerUnavailable(f"the viewer ({' '.join(args)}) did not listen at {address} within "
                                        f"{timeout:g} s")
            time.sleep(0.05)
    return process


def stop(process: subprocess.Popen, timeout: float = 10.0) -> None:
    """Stop a process :func:`start` started, and its children (the venv's ``rerun`` is a wrapper that runs the
    binary as a child): the whole session it leads."""
    if process.poll() is None:
        with contextlib.suppress(ProcessLookupError):
            if os.name == "posix":
                os.killpg(process.pid, signal.SIGTERM)
            else:
                process.terminate()
    deadline = time.monotonic() + timeout
    process.wait(timeout=timeout)
    # The wrapper can exit before the binary it runs: wait until no process of its session is left.
    while os.name == "posix" and time.monotonic() < deadline:
        try:
            os.killpg(process.pid, 0)
        except (ProcessLookupError, PermissionError):
            return
        time.sleep(0.05)


def spawn(recording, address: str = DEFAULT_ADDRESS) -> None:
    """Connect ``recording`` (a ``rerun.RecordingStream``) to a viewer at ``address``, starting one if none listens.

    Raises
    ------
    ViewerUnavailable
        If no viewer listens there and none can be started (no display, no executable, it exited).
    """
    if not listening(address):
        if not has_display():
            raise ViewerUnavailable("no display here (neither DISPLAY nor WAYLAND_DISPLAY is set) for a viewer "
                                    "window")
        start(address)
    recording.connect_grpc(grpc_url(address))


def seek(address: str, timeline: str, seconds: float) -> bool:
    """Pause the viewer at ``address`` with its time cursor at ``seconds`` [s] on the duration ``timeline``, through
    Rerun's viewer control (``rerun.experimental.ViewerClient``, experimental in 0.41). Returns whether the viewer
    did so: a viewer that cannot be driven (an older one, or not a viewer) leaves its cursor where it is."""
    from rerun.experimental import ViewerClient  # here: only a replay sent to a viewer drives one

    try:
        ViewerClient.connect(grpc_url(address)).set_time(timeline, duration=float(seconds), play_state="paused")
    except (ConnectionError, RuntimeError, ValueError):
        return False
    return True


def executable_hint() -> str:
    """How to run the viewer, for a message: the executable's path, or ``rerun`` if there is none here."""
    try:
        return str(executable())
    except ViewerUnavailable:
        return "rerun"
