"""Video benchmark: file size and recording time of a 40 s run of the view benchmark's world
(10 robots, each a 360-beam lidar at 10 Hz) at 5 frames per simulated second, 640 px wide.

Prints, all measured in this run on this machine (no numbers are asserted):

1. the GIF as recorded by default (at most ``VIDEO_RAY_BUDGET`` rays a frame, every hit dot),
   and with every ray (``--max-rays 0``);
2. the same as MP4 (H.264) when an ffmpeg is available;
3. a baseline in the same process: the GIF of the same run without the sensor layer, and
   each size as a ratio of it (the cost of drawing the scans).

Usage: ``.venv/bin/python benchmarks/bench_video.py [--seconds 40] [--fps 5]``
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

import arena  # noqa: E402
from arena.draw import Layers  # noqa: E402
from arena.video import VideoRecorder, _ffmpeg  # noqa: E402
from bench_view import scenario  # noqa: E402


def record(path: Path, seconds: float, fps: float, layers: Layers | None = None,
           max_rays: int | None = None) -> tuple[float, int, float]:
    """(size [MB], frames, wall time [s]) of one recording."""
    sim = arena.load_text(scenario(), overrides={"max_time": seconds})
    start = time.perf_counter()
    rec = VideoRecorder(sim, path, fps=fps, layers=layers, max_rays=max_rays)
    sim.run()
    rec.close()
    return path.stat().st_size / 1e6, rec.frames, time.perf_counter() - start


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=40.0)
    parser.add_argument("--fps", type=float, default=5.0)
    args = parser.parse_args(argv)
    print(f"10 lidar robots, {args.seconds:g} s at {args.fps:g} fps, 640 px wide")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        base = record(out / "bare.gif", args.seconds, args.fps, layers=Layers(sensors=False))
        cases = [("GIF, default rays", out / "a.gif", None), ("GIF, every ray", out / "b.gif", 0)]
        if _ffmpeg() is not None:
            cases += [("MP4, default rays", out / "a.mp4", None), ("MP4, every ray", out / "b.mp4", 0)]
        else:
            print("  (no ffmpeg: MP4 skipped; pip install -e '.[video]')")
        print(f"  {'GIF, no sensor layer':22s} {base[0]:6.2f} MB  {base[1]} frames  {base[2]:6.1f} s   (baseline)")
        for label, path, rays in cases:
            size, frames, wall = record(path, args.seconds, args.fps, max_rays=rays)
            print(f"  {label:22s} {size:6.2f} MB  {frames} frames  {wall:6.1f} s   x{size / base[0]:.1f} the baseline")


if __name__ == "__main__":
    main()
