"""The gallery page: one command draws every kind of picture from the shipped scenarios,
each a real picture (not blank), and the page shows them all."""

from __future__ import annotations

import re

import numpy as np
import pytest

pytest.importorskip("pygame")

from arena.gallery import build_gallery  # noqa: E402


@pytest.mark.slow
def test_gallery_draws_every_kind_of_picture(tmp_path):
    from PIL import Image
    page = build_gallery(tmp_path, quick=True, workers=2)
    text = page.read_text()
    images = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    kinds = {"run_demo.png", "run_crossing.png", "run_wavefront.png", "view_lidar.png", "view_help.png",
             "crossing.gif", "batch/success.png", "batch/success_map.png", "batch/path_length.png",
             "batch/time_to_goal.png", "batch/path_length_vs_teeth.png", "batch/trajectories.png",
             "sweep/path_length_vs_robots_0__goal.png", "sweep/trajectories.png"}
    assert kinds <= {i.split("gallery/", 1)[1] for i in images}
    for image in images:
        with Image.open(tmp_path / image) as im:
            pixels = np.asarray(im.convert("RGB")).reshape(-1, 3)
        assert len(np.unique(pixels, axis=0)) > 50, image          # a picture, not a blank page
    for table in ("summary.csv", "summary.tex", "report.md"):
        assert (tmp_path / "gallery" / "batch" / table).stat().st_size > 500
    assert "reference (r1" not in text and "deviation" in text    # the caption explains, the plot shows
