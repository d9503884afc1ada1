"""``arena gallery``: regenerate docs/gallery.md and its pictures (:mod:`arena.gallery`)."""

from __future__ import annotations

import argparse

from ..gallery import REPO, build_gallery
from .options import add_workers
from .registry import COMMANDS, Command

__all__ = ["Gallery"]


@COMMANDS.register("gallery")
class Gallery(Command):
    help = "regenerate the picture gallery (docs/gallery.md, docs/gallery/) from the shipped scenarios"
    description = ("Draw every kind of picture (run plots, view frames, a GIF, batch figures and tables) from the "
                   "shipped scenarios into DOCS/gallery/ and write DOCS/gallery.md.")

    def arguments(self, p: argparse.ArgumentParser) -> None:
        p.add_argument("--docs", default=str(REPO / "docs"), metavar="DIR", help="the docs folder (default: docs/)")
        p.add_argument("--quick", action="store_true", help="fewer batch runs and a shorter video")
        add_workers(p)

    def run(self, args: argparse.Namespace) -> int:
        print(f"gallery: {build_gallery(args.docs, quick=args.quick, workers=args.workers)}")
        return 0
