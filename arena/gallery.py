"""The gallery: every kind of picture arena makes, from the shipped scenarios, as
``docs/gallery.md`` and its images in ``docs/gallery/`` (``arena gallery``, ``make gallery``,
``python -m arena.gallery``).

The page is regenerated whole: run plots (with a reference curve, several robots, a planned
path), live-view frames (beams, HUD, scale bar, grid, the key), a GIF, and the report of two
small batches (success, success map, path length and time to goal, a metric against a
numeric and against a categorical swept parameter, trajectories with swept goals, the
tables). Every picture is drawn by the code the commands use, so the page shows what a user
gets.
"""

from __future__ import annotations

import math
import shutil
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from .batch import load_experiment, run_batch
from .report import load_reference, save_run_plot, write_report
from .sim import load
from .video import VideoRecorder
from .view import ViewApp, frame_size

__all__ = ["build_gallery", "GalleryItem", "main"]

#: the checkout the gallery draws from (its worlds/ and robots/) and writes to (docs/)
REPO = Path(__file__).resolve().parents[1]


@dataclass
class GalleryItem:
    """One picture of the page: its file (relative to the page), caption and the command."""

    file: str
    caption: str
    command: str


def _demo_reference(path: Path) -> Path:
    """The demo's figure-8 in closed form (McGough §22.4): x = 5 + 3.5 sin(2πt/28),
    y = 4 + 1.05 sin(4πt/28) over one period, as t, x, y."""
    w = 2.0 * math.pi / 28.0
    lines = ["t,x,y"]
    for i in range(561):
        t = 0.05 * i
        lines.append(f"{t:.2f},{5.0 + 3.5 * math.sin(w * t):.6f},{4.0 + 1.05 * math.sin(2 * w * t):.6f}")
    path.write_text("\n".join(lines) + "\n")
    return path


def _run_plots(img: Path) -> list[GalleryItem]:
    items = []
    ref = _demo_reference(img / "demo_figure8.csv")
    sim = load(REPO / "worlds/demo.yaml")
    save_run_plot(sim, sim.run(), img / "run_demo.png", reference=load_reference(ref))
    items.append(GalleryItem("gallery/run_demo.png", "The demo: the figure-8 by inverse kinematics, then Bug 2 to "
                             "the goal; the closed-form figure-8 dotted, with the run's deviation from it; hit and "
                             "leave points, mode switches and collisions marked; the movable box and the goal zone "
                             "in the legend.",
                             "arena run worlds/demo.yaml --plot run_demo.png --reference docs/gallery/demo_figure8.csv"))
    sim = load(REPO / "worlds/lidar_crossing.yaml")
    save_run_plot(sim, sim.run(), img / "run_crossing.png")
    items.append(GalleryItem("gallery/run_crossing.png", "Four tangent-bug robots cross the room: a colour per robot "
                             "(Okabe-Ito), each goal a star in its robot's colour, discontinuities and leave points.",
                             "arena run worlds/lidar_crossing.yaml --plot run_crossing.png"))
    sim = load(REPO / "worlds/nav/maze.yaml",
               overrides={"robots[0].controller": {"class": "controllers.wavefront:Wavefront"}})
    save_run_plot(sim, sim.run(), img / "run_wavefront.png")
    items.append(GalleryItem("gallery/run_wavefront.png", "The wave-front planner's path (dashed, from its `path` "
                             "event) and the track that follows it.",
                             "arena run worlds/nav/maze.yaml --set 'robots[0].controller={class: "
                             "\"controllers.wavefront:Wavefront\"}' --plot run_wavefront.png"))
    sim = load(REPO / "worlds/nav/bug2_fails.yaml")
    save_run_plot(sim, sim.run(), img / "run_bug2_fails.png")
    items.append(GalleryItem("gallery/run_bug2_fails.png", "McGough Fig. 4.20 with the scenario's own controller.",
                             "arena run worlds/nav/bug2_fails.yaml --plot run_bug2_fails.png"))
    return items


def _view_frames(img: Path) -> list[GalleryItem]:
    sim = load(REPO / "worlds/lidar_crossing.yaml")
    while sim.running and sim.t < 12.0 - 1e-9:
        sim.step()
    app = ViewApp(sim, size=(960, 640))
    app.tick(0.0)
    app.renderer.save(img / "view_lidar.png", app.renderer.surface)
    app.renderer.layers.grid = True
    app.show_help = True
    app.tick(0.0)
    app.renderer.save(img / "view_help.png", app.renderer.surface)
    return [GalleryItem("gallery/view_lidar.png", "The live view at t = 12 s: each robot's lidar beams thin and "
                        "translucent in its colour, hits as dots, trails over the beams, the HUD (16 px DejaVu "
                        "Sans) and the scale bar.", "arena view worlds/lidar_crossing.yaml"),
            GalleryItem("gallery/view_help.png", "`h`: the keys and the key of every marker; `g`: the metric grid.",
                        "arena view worlds/lidar_crossing.yaml, then h and g")]


def _video(img: Path, quick: bool) -> list[GalleryItem]:
    sim = load(REPO / "worlds/lidar_crossing.yaml", overrides={"max_time": 8.0 if quick else 20.0})
    rec = VideoRecorder(sim, img / "crossing.gif", fps=5, size=frame_size(sim.world.size, 480))
    sim.run()
    rec.close()
    kb = (img / "crossing.gif").stat().st_size / 1e3
    return [GalleryItem("gallery/crossing.gif", f"A GIF of the first {sim.t:.0f} s ({rec.frames} frames at 5 fps, "
                        f"480 px, {kb:.0f} kB): each frame stores only what changed; videos draw at most 60 "
                        "lidar rays a frame (every hit dot).",
                        f"arena run worlds/lidar_crossing.yaml --max-time {sim.t:.0f} --video crossing.gif "
                        "--fps 5 --size 480x320")]


_BUGS = """name: gallery-bugs
description: Bug 1, Bug 2 (and Bug 2 leaving wherever the m-line is met), Bug 3 and Tangent Bug on the combs,
  the world where Bug 2 fails, and open fields (McGough §4.3-4.4).
scenarios:
  - {{file: "{w}/nav/comb_[{combs}].yaml", params_from_name: 'comb_(?P<teeth>\\d+)', group: combs}}
  - {{file: {w}/nav/bug2_fails.yaml, group: bug2_fails}}
  - {{file: "{w}/nav/open_0[{opens}].yaml", group: open fields}}
controllers:
  bug1: {{class: "controllers.bug1:Bug1"}}
  bug2: {{class: "controllers.bug2:Bug2"}}
  bug2_any: {{class: "controllers.bug2:Bug2", params: {{leave_rule: any}}}}
  bug3: {{class: "controllers.bug3:Bug3"}}
  tangent_bug: {{class: "controllers.tangent_bug:TangentBug", model: {r}/nav_lidar.yaml}}
seeds: {seeds}
trajectories: first_seed
"""

_SWEEP = """name: gallery-goals
description: Bug 1 and Bug 2 on the easy world, turning left or right, towards three goals.
scenarios: [{w}/nav/easy.yaml]
controllers:
  bug1: {{class: "controllers.bug1:Bug1"}}
  bug2: {{class: "controllers.bug2:Bug2"}}
seeds: [1]
sweep:
  controller.params.turn: [left, right]
  robots[0].goal: [[11, 4], [11, 6.5], [8, 1.5]]
"""


def _batches(docs: Path, quick: bool, workers: int | None) -> list[GalleryItem]:
    items = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp_path = Path(tmp)
        bugs = tmp_path / "bugs.yaml"
        bugs.write_text(_BUGS.format(w=REPO / "worlds", r=REPO / "robots", combs="1-2" if quick else "1-8",
                                     opens="1" if quick else "1-5", seeds="[1]" if quick else "1-2"))
        sweep = tmp_path / "sweep.yaml"
        sweep.write_text(_SWEEP.format(w=REPO / "worlds"))
        for name, exp_file in (("batch", bugs), ("sweep", sweep)):
            dest = docs / "gallery" / name
            if dest.exists():
                shutil.rmtree(dest)
            run_batch(load_experiment(exp_file), tmp_path / name, workers=workers, quiet=True)
            write_report(tmp_path / name, dest=dest, quiet=True, announce=False)
    figures = [
        ("batch/success.png", "Success rate per scenario and controller, in %: dots with 95 % Wilson whiskers, "
                              "none here since the noise-free seeds repeat one run (the legend says so)."),
        ("batch/success_map.png", "The same as a map (cividis), each number black or white by its cell's luminance."),
        ("batch/path_length.png", "Path length of the successful runs: a box per scenario x controller, every run a "
                                  "dot."),
        ("batch/time_to_goal.png", "Time to goal, the same way."),
        ("batch/path_length_vs_teeth.png", "Path length against a numeric parameter (the comb's teeth): Bug 2 and "
                                           "Bug 2 with the prose rule coincide, and the legend says so."),
        ("batch/trajectories.png", "Every controller's paths on each world."),
        ("sweep/path_length_vs_robots_0__goal.png", "Against a categorical swept parameter (the goal), pooled over "
                                                   "the other (the turn direction)."),
        ("sweep/trajectories.png", "Every swept goal drawn."),
    ]
    for file, caption in figures:
        if (docs / "gallery" / file).exists():
            items.append(GalleryItem("gallery/" + file, caption, "arena batch EXPERIMENT.yaml (see below)"))
    return items


def build_gallery(docs: str | Path = REPO / "docs", *, quick: bool = False, workers: int | None = None) -> Path:
    """Regenerate ``docs/gallery.md`` and ``docs/gallery/``; returns the page's path.

    ``quick``: fewer batch runs and a shorter video (for tests; the pictures are the same kinds).
    """
    docs = Path(docs)
    img = docs / "gallery"
    img.mkdir(parents=True, exist_ok=True)
    items = _run_plots(img) + _view_frames(img) + _video(img, quick) + _batches(docs, quick, workers)
    lines = ["# Gallery", "",
             "Every kind of picture arena makes, drawn from the shipped scenarios by the code the commands use "
             "(regenerate: `make gallery`, or `arena gallery`). One visual language throughout: a colour per robot "
             "and per controller from the colour-blind-safe Okabe-Ito palette, one marker per event kind "
             "(`arena/draw/style.py`), metres and seconds on every axis, legends outside the data. Figures of "
             "reports are written as PNG and SVG; tables as CSV (numbers), Markdown and LaTeX (booktabs).", ""]
    sections = {"run_": "Run plots (`arena run --plot`)", "view_": "The live view (`arena view`)",
                "crossing": "Videos (`--video`)", "batch/": "Batch reports (`arena batch`, `arena report`)",
                "sweep/": "Batch reports (`arena batch`, `arena report`)"}
    current = None
    for item in items:
        name = item.file.split("gallery/", 1)[1]
        section = next(v for k, v in sections.items() if name.startswith(k))
        if section != current:
            lines += [f"## {section}", ""]
            current = section
        alt = Path(item.file).stem.replace("_", " ")
        lines += [f"![{alt}]({item.file})", "", item.caption, "", f"`{item.command}`", ""]
    lines += ["The batch reports' tables: [numbers](gallery/batch/summary.csv), [LaTeX](gallery/batch/summary.tex), "
              "[Markdown](gallery/batch/report.md). The experiments (paths shortened):", "", "```yaml",
              _BUGS.format(w="worlds", r="robots", combs="1-8", opens="1-5", seeds="1-2").strip(), "```", "",
              "```yaml", _SWEEP.format(w="worlds").strip(), "```", ""]
    page = docs / "gallery.md"
    page.write_text("\n".join(lines))
    return page


def main(argv: list[str] | None = None) -> int:
    """``python -m arena.gallery [DOCS]``: the same as ``arena gallery``."""
    args = sys.argv[1:] if argv is None else argv
    print(f"gallery: {build_gallery(args[0] if args else REPO / 'docs')}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
