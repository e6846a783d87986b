"""The README's gallery: small copies of the figures ``make figures`` wrote (``make thumbnails``).

``python -m rskills.figures thumbnails results/figures docs/img`` writes ``docs/img/<figure>.png``, each
:data:`WIDTH` px wide, with a fixed palette of :data:`COLORS` colours so that all of them stay small (the gallery
with the replay screenshots is kept under 2 MB).
"""

from __future__ import annotations

import sys
from pathlib import Path

WIDTH = 640
"""Thumbnail width [px]."""
WIDE = {"fig1": 1400}
"""Figures shown across the README's width (the filmstrip of Fig. 1), and their width [px]."""
COLORS = 128
"""Palette size of a thumbnail (adaptive, per image; 256 for a wide one, a rendering)."""


def thumbnail(source: Path, target: Path, width: int = WIDTH, colors: int = COLORS) -> Path:
    """Write ``source`` (PNG) scaled to ``width`` px wide (never enlarged), palette-quantised, to ``target``."""
    from PIL import Image

    image = Image.open(source).convert("RGB")
    width = min(width, image.width)
    height = round(image.height * width / image.width)
    small = image.resize((width, height), Image.Resampling.LANCZOS).quantize(colors, dither=Image.Dither.NONE)
    target.parent.mkdir(parents=True, exist_ok=True)
    small.save(target, optimize=True)
    return target


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 2:
        print("usage: python -m rskills.figures thumbnails FIGURE_DIR OUT_DIR", file=sys.stderr)
        return 2
    source, out = Path(argv[0]), Path(argv[1])
    figures = sorted(source.glob("*.png"))
    if not figures:
        print(f"error: no figures in {source}: run `make figures` first", file=sys.stderr)
        return 2
    for figure in figures:
        wide = figure.stem in WIDE
        path = thumbnail(figure, out / figure.name, WIDE.get(figure.stem, WIDTH), 256 if wide else COLORS)
        print(f"wrote {path}")
    return 0
