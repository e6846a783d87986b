"""Screenshots of Rerun replays as a user sees them: Rerun's web viewer in headless Chromium.

``python -m rskills.figures shots RUN OUT.jpg [--layout striker|tracking|imitation] [--trial N|pick]``
(``make replay-shots``: fig4, fig11 and a Fig. 9 run, the latter also on one trial's own timeline) replays the run
(:mod:`rskills.figures.replay`; or takes an ``.rrd``), compacts the recording (``rerun rrd optimize``: a few hundred
chunks rather than thousands, which the web viewer loads far faster), serves it with ``rerun --serve-web --bind
127.0.0.1``, opens the viewer in headless Chromium (a system package, :data:`INSTALL`; WebGL through SwiftShader on
the CPU) with a fresh profile, waits until the viewer has drawn the recording (:func:`has_content` in each of the
layout's regions: its 3D view, and a striker run's joint curves; and shots alike), and saves a screenshot. Chromium
is driven through its DevTools protocol (``--remote-debugging-port``, the ``websockets`` client). ``--check`` only
checks that Chromium is installed.
"""

from __future__ import annotations

import argparse
import base64
import io
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from contextlib import contextmanager
from pathlib import Path
from urllib.parse import quote

import numpy as np

from rskills.figures.replay import replay
from rskills.figures.trials import pick_trial
from rskills.logs import LogReader
from rskills.logs.replay import resolve_log

CHROMIUM_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
                  "--enable-unsafe-swiftshader", "--disable-background-networking", "--disable-component-update",
                  "--disable-sync", "--no-first-run", "--hide-scrollbars")
WINDOW = (1440, 900)
"""Browser window [px], width and height."""
JOINT_PLOT = (0.10, 0.08, 0.40, 0.32)
"""The angle panel's plot area in a striker run's layout (right of its legend, which a loading viewer draws too)."""
LAYOUTS = {"striker": ((0.42, 0.06, 0.76, 0.45), JOINT_PLOT), "trial": ((0.42, 0.06, 0.76, 0.95), JOINT_PLOT),
           "tracking": ((0.05, 0.06, 0.95, 0.9),), "imitation": ((0.0, 0.05, 1.0, 0.95),)}
"""The regions of a replay's layout that must each show a drawing, as (left, top, right, bottom) fractions of the
window: a striker run's 3D view (left of the camera, above the learning curve) and its angle panel's curves, one
trial's on its own timeline (no learning curve: the 3D view is as tall as the window), a tracked throw's 3D view
(alone); an imitation run has no 3D view, so the whole page."""
VIEW_3D = LAYOUTS["striker"][0]
TIMEOUT = 480.0
"""Seconds to wait for the viewer to draw the recording (minutes for a Fig. 9 run on 2 busy cores)."""
STABLE = 2
"""Consecutive unchanged shots that say the viewer has finished loading."""
TIME_FIELD = (0.93, 0.983)
"""The time field of a replay's collapsed time panel (x, y fractions of the window): a click edits it."""
SELECTION = "TimePanelBlueprint:time_selection"


BROWSERS = ("chromium", "chromium-browser", "google-chrome")
"""The executables looked for on ``PATH``, in this order."""
INSTALL = ("no Chromium found (looked for chromium, chromium-browser and google-chrome on PATH): install it, e.g. "
           "`sudo apt-get install -y chromium` on Debian (`chromium-browser` on Ubuntu), then rerun")
"""What to do without a browser (``make replay-shots`` and the browser test say it)."""


def find_chromium() -> str | None:
    """The Chromium executable (None if none of :data:`BROWSERS` is on ``PATH``)."""
    return next((path for path in map(shutil.which, BROWSERS) if path), None)


def require_chromium() -> str:
    """The Chromium executable.

    Raises
    ------
    FileNotFoundError
        If none is installed, saying how to install one (:data:`INSTALL`).
    """
    path = find_chromium()
    if path is None:
        raise FileNotFoundError(INSTALL)
    return path


def has_content(image: np.ndarray, region: tuple[float, float, float, float] = VIEW_3D,
                fraction: float = 0.01) -> bool:
    """Whether ``region`` (left, top, right, bottom fractions) of an RGB ``image`` (H, W, 3) uint8 shows a
    drawing, not the loading screen: more than ``fraction`` of its pixels are coloured (max − min channel > 40;
    the viewer's chrome and its loading screen are grey)."""
    h, w = image.shape[:2]
    left, top, right, bottom = region
    crop = image[int(top * h):int(bottom * h), int(left * w):int(right * w), :3].astype(int)
    coloured = crop.max(axis=2) - crop.min(axis=2) > 40
    return bool(coloured.size and coloured.mean() > fraction)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_http(url: str, timeout: float) -> str:
    deadline = time.monotonic() + timeout
    while True:
        try:
            with urllib.request.urlopen(url, timeout=2) as response:
                return response.read().decode()
        except OSError:
            if time.monotonic() > deadline:
                raise TimeoutError(f"nothing answered at {url} within {timeout:.0f} s") from None
            time.sleep(0.3)


@contextmanager
def _process(args: list[str]):
    """Run ``args`` for the block's duration, in a session of its own, ended with all its children (``rerun`` is a
    Python wrapper around the viewer's binary; Chromium starts helpers)."""
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        yield proc
    finally:
        for sig, wait in ((signal.SIGTERM, 10), (signal.SIGKILL, 5)):
            try:
                os.killpg(proc.pid, sig)
            except ProcessLookupError:
                break
            try:
                proc.wait(wait)
                break
            except subprocess.TimeoutExpired:
                continue


class _DevTools:
    """A minimal DevTools-protocol client for one page, over an open websocket."""

    def __init__(self, ws) -> None:
        self.ws = ws
        self.next_id = 0

    def call(self, method: str, **params) -> dict:
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            message = json.loads(self.ws.recv())
            if message.get("id") == self.next_id:
                if "error" in message:
                    raise RuntimeError(f"DevTools {method}: {message['error']}")
                return message.get("result", {})


def opening_time(rrd: Path) -> float | None:
    """The middle [s] of the time panel's selection in ``rrd``'s blueprint: where a striker run's whole replay opens
    (:attr:`rskills.logs.rerun_view.RerunView.opening_time`, its last recorded swing's hit); None without one."""
    from rerun.chunk import RrdReader

    reader = RrdReader(rrd)
    found = None
    for store in reader.blueprints():
        for chunk in reader.stream(store=store):
            batch = chunk.to_record_batch()
            if SELECTION in batch.schema.names:
                rows = [row for row in batch.column(SELECTION).to_pylist() if row]
                found = rows[-1][0] if rows else found
    return None if found is None else (found["min"] + found["max"]) / 2e9


def _seek(tools: _DevTools, seconds: float) -> None:
    """Type ``seconds`` into the time panel's time field (a click edits it; the replay opens paused): Rerun 0.41's
    blueprint has no time cursor, and its viewer control does not reach the web viewer through ``--serve-web``."""
    x, y = TIME_FIELD[0] * WINDOW[0], TIME_FIELD[1] * WINDOW[1]
    for kind in ("mousePressed", "mouseReleased"):
        tools.call("Input.dispatchMouseEvent", type=kind, x=x, y=y, button="left", clickCount=1)
    time.sleep(1.0)
    for kind in ("keyDown", "keyUp"):  # select what the field holds
        tools.call("Input.dispatchKeyEvent", type=kind, key="a", code="KeyA", modifiers=2, windowsVirtualKeyCode=65)
    tools.call("Input.insertText", text=f"+{seconds:.3f}s")
    for kind in ("keyDown", "keyUp"):
        tools.call("Input.dispatchKeyEvent", type=kind, key="Enter", code="Enter", windowsVirtualKeyCode=13,
                   **({"text": "\r"} if kind == "keyDown" else {}))
    tools.call("Input.dispatchMouseEvent", type="mouseMoved", x=0.25 * WINDOW[0], y=0.02 * WINDOW[1])  # no tooltip


def _decode(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def screenshot(rrd: Path, out: Path, rerun: str | None = None, regions=(VIEW_3D,), timeout: float = TIMEOUT,
               settle: float = 8.0) -> bool:
    """Serve ``rrd``, load it in headless Chromium, save a screenshot to ``out`` (PNG, or JPEG by suffix).

    Once the first of ``regions`` shows a drawing, the time cursor is moved to the recording's
    :func:`opening_time` if it has one. Waits until :func:`has_content` holds in each of ``regions`` (None:
    anywhere) and :data:`STABLE` + 1 shots ``settle`` s apart are alike (a viewer still loading changes between
    shots), or ``timeout`` s. Returns whether the content check held.
    """
    cursor = opening_time(rrd)
    rerun = rerun or str(Path(sys.executable).with_name("rerun"))
    web, grpc, debug = _free_port(), _free_port(), _free_port()
    whole = (0.0, 0.0, 1.0, 1.0)
    with tempfile.TemporaryDirectory(prefix="rskills-chromium-") as profile, \
            _process([rerun, "--serve-web", "--bind", "127.0.0.1", "--web-viewer-port", str(web), "--port",
                      str(grpc), str(rrd)]), \
            _process([require_chromium(), *CHROMIUM_FLAGS, f"--user-data-dir={profile}",
                      f"--remote-debugging-port={debug}", f"--window-size={WINDOW[0]},{WINDOW[1]}", "about:blank"]):
        _wait_http(f"http://127.0.0.1:{web}/", 30)
        pages = json.loads(_wait_http(f"http://127.0.0.1:{debug}/json", 30))
        page = next(p for p in pages if p.get("type") == "page")
        from websockets.sync.client import connect

        with connect(page["webSocketDebuggerUrl"], max_size=None) as ws:
            tools = _DevTools(ws)
            tools.call("Emulation.setDeviceMetricsOverride", width=WINDOW[0], height=WINDOW[1],
                       deviceScaleFactor=1, mobile=False)
            source = quote(f"rerun+http://127.0.0.1:{grpc}/proxy", safe="")
            tools.call("Page.navigate", url=f"http://127.0.0.1:{web}/?url={source}")
            deadline = time.monotonic() + timeout
            previous, ok, alike = None, False, 0
            while True:
                time.sleep(settle)
                png = base64.b64decode(tools.call("Page.captureScreenshot", format="png")["data"])
                image = _decode(png)
                if cursor is not None and has_content(image, (regions or (whole,))[0]):
                    _seek(tools, cursor)
                    cursor, previous = None, None
                    continue
                ok = all(has_content(image, region) for region in regions or (whole,))
                same = previous is not None and np.mean(np.abs(image.astype(int) - previous)) < 1.0
                alike = alike + 1 if ok and same else 0
                if alike >= STABLE or time.monotonic() > deadline:
                    break
                previous = image.astype(int)
    out.parent.mkdir(parents=True, exist_ok=True)
    from PIL import Image

    Image.fromarray(image).save(out, **({"quality": 85} if out.suffix.lower() in (".jpg", ".jpeg") else {}))
    return ok


def recording(run: Path, out: Path, trial: str | int | None = None) -> Path:
    """The compacted Rerun recording of ``run`` (run directory, ``.mcap`` or ``.rrd``) written to ``out``, opening
    on ``trial``'s own timeline if given (``"pick"``: the trial Fig. 1 shows, :func:`~.trials.pick_trial`)."""
    rerun = str(Path(sys.executable).with_name("rerun"))
    with tempfile.TemporaryDirectory(prefix="rskills-replay-") as tmp:
        raw = run
        if run.suffix != ".rrd":
            if trial == "pick":
                trial = pick_trial(LogReader(resolve_log(run)))
            raw = replay(run, Path(tmp) / "raw.rrd", trial=None if trial is None else int(trial))
        subprocess.run([rerun, "rrd", "optimize", str(raw), "-o", str(out)], check=True, capture_output=True)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m rskills.figures shots", description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path, nargs="?", help="run directory, .mcap log or .rrd recording")
    parser.add_argument("out", type=Path, nargs="?", help="screenshot (.png or .jpg)")
    parser.add_argument("--check", action="store_true",
                        help="only check that Chromium is installed (exit 2 and say how to install it if not)")
    parser.add_argument("--layout", choices=sorted(LAYOUTS), default="striker",
                        help="the replay's layout: where to look for the 3D view's content")
    parser.add_argument("--trial", default=None, metavar="N|pick",
                        help="open the replay on recorded trial N's own timeline (pick: the one Fig. 1 shows)")
    args = parser.parse_args(argv)
    if not args.check and (args.run is None or args.out is None):
        parser.error("RUN and OUT are required (or --check)")
    try:
        browser = require_chromium()  # before the replay, which takes a while
        if args.check:
            print(f"Chromium: {browser}")
            return 0
        with tempfile.TemporaryDirectory(prefix="rskills-shots-") as tmp:
            rrd = recording(args.run, Path(tmp) / "replay.rrd", args.trial)
            ok = screenshot(rrd, args.out, regions=LAYOUTS[args.layout])
    except (FileNotFoundError, LookupError, ValueError, TimeoutError, subprocess.CalledProcessError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    print(f"wrote {args.out}" + ("" if ok else " (WARNING: the viewer had drawn nothing there yet)"))
    return 0 if ok else 1
