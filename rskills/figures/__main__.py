"""``python -m rskills.figures figN [RUN ...] [--out results/figures]``: draw a thesis figure from run logs.

``python -m rskills.figures video RUN [--trial N]`` writes an MP4 of a logged trial (:mod:`rskills.figures.video`);
``python -m rskills.figures replay RUN [--save out.rrd]`` replays a run in Rerun (:mod:`rskills.figures.replay`);
``shots RUN OUT.jpg`` screenshots its replay in a browser (:mod:`rskills.figures.shots`); ``thumbnails FIGDIR OUT``
writes the README's gallery (:mod:`rskills.figures.thumbnails`).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

# No screen here: MuJoCo renders offscreen (Fig. 1, videos); chosen before anything imports mujoco.
os.environ.setdefault("MUJOCO_GL", "egl")

from rskills.figures.registry import FIGURES, MissingRunError
from rskills.figures.save import save
from rskills.figures.scene import RenderError


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["video"]:
        from rskills.figures.video import main as video

        return video(argv[1:])
    if argv[:1] == ["replay"]:
        from rskills.figures.replay import main as replay

        return replay(argv[1:])
    if argv[:1] == ["shots"]:
        from rskills.figures.shots import main as shots

        return shots(argv[1:])
    if argv[:1] == ["thumbnails"]:
        from rskills.figures.thumbnails import main as thumbnails

        return thumbnails(argv[1:])
    parser = argparse.ArgumentParser(prog="python -m rskills.figures", description=__doc__)
    parser.add_argument("figure", choices=sorted(FIGURES))
    parser.add_argument("runs", nargs="*", type=Path, help="run directories or .mcap files (default: the "
                        "figure's own run under results/runs)")
    parser.add_argument("--out", type=Path, default=Path("results/figures"))
    args = parser.parse_args(argv)
    spec = FIGURES[args.figure]
    try:
        readers = spec.open_runs(args.runs or spec.default_runs())
        figure = spec.draw(readers)
    except (MissingRunError, RenderError, LookupError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    for path in save(figure, args.out / spec.name):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
