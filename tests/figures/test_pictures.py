"""Screenshots and thumbnails: the loading-screen check, the committed gallery, a browser shot when Chromium is
installed (skipped otherwise, saying how to install it)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rskills.figures import shots, thumbnails

IMG = Path(__file__).resolve().parents[2] / "docs" / "img"


def loading_screen() -> np.ndarray:
    """Rerun's loading screen: grey chrome, a dark page, a line of white text in the middle."""
    image = np.full((900, 1440, 3), (13, 16, 18), dtype=np.uint8)
    image[:30] = 22
    image[440:455, 620:820] = 255
    return image


def test_the_loading_screen_has_no_content_and_a_drawn_3d_view_has():
    image = loading_screen()
    assert not shots.has_content(image)
    left, top, right, bottom = shots.VIEW_3D
    row, col = int((top + bottom) / 2 * 900), int((left + right) / 2 * 1440)
    image[row:row + 60, col:col + 200] = (25, 50, 130)  # the table, in the 3D view
    assert shots.has_content(image)
    assert not shots.has_content(image, region=(0.0, 0.6, 0.3, 1.0))  # ... but not in the empty region


@pytest.mark.skipif(not sorted(IMG.glob("replay-*.jpg")), reason="no replay screenshots committed")
def test_the_committed_replay_screenshots_are_not_loading_screens():
    from PIL import Image

    layouts = {"replay-fig4.jpg": "imitation", "replay-fig11.jpg": "tracking", "replay-fig9.jpg": "striker",
               "replay-fig9-trial.jpg": "trial"}
    for path in sorted(IMG.glob("replay-*.jpg")):
        image = np.asarray(Image.open(path).convert("RGB"))
        for region in shots.LAYOUTS[layouts[path.name]]:
            assert shots.has_content(image, region), (path, region)


def test_the_gallery_stays_small():
    files = [p for p in IMG.glob("*") if p.suffix in (".png", ".jpg")]
    assert sum(p.stat().st_size for p in files) <= 2_000_000


def test_a_thumbnail_is_narrow_and_keeps_the_aspect(tmp_path):
    from PIL import Image

    source = tmp_path / "big.png"
    Image.fromarray(np.tile(np.linspace(0, 255, 1800, dtype=np.uint8), (900, 1))).convert("RGB").save(source)
    out = thumbnails.thumbnail(source, tmp_path / "small" / "big.png")
    small = Image.open(out)
    assert small.size == (thumbnails.WIDTH, thumbnails.WIDTH // 2)


@pytest.mark.slow
@pytest.mark.skipif(shots.find_chromium() is None, reason=shots.INSTALL)
def test_a_replay_screenshot_in_a_real_browser_shows_the_3d_view(play_run, tmp_path):
    """Slow (a minute or more on 2 shared cores): the web viewer runs on SwiftShader, on the CPU."""
    rrd = shots.recording(play_run.path, tmp_path / "play.rrd")
    assert shots.screenshot(rrd, tmp_path / "shot.png")


def test_without_chromium_the_shots_say_how_to_install_it(monkeypatch, capsys):
    monkeypatch.setattr(shots.shutil, "which", lambda name: None)
    assert shots.main(["--check"]) == 2
    assert "apt-get install -y chromium" in capsys.readouterr().err
    assert shots.main(["run-that-is-never-read", "out.jpg"]) == 2  # checked before the (long) replay
