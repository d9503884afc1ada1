"""Recording runs as videos: animated GIF (Pillow), MP4 and friends (ffmpeg) or PNG frames.

The frames come from :class:`arena.view.Renderer`, so a video shows exactly what the live
view shows; recording only reads the simulation, so results are unchanged.
"""

from __future__ import annotations

import io
import shutil
import subprocess
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from PIL import Image

from .draw import PALETTE, ROBOT_COLORS, shade, hud_lines, resolve_color
from .errors import ArenaError, ConfigError
from .view import Renderer, frame_size

if TYPE_CHECKING:  # pragma: no cover
    from .sim import Simulation

__all__ = ["VideoRecorder"]


class _GifWriter:
    """Streams an animated GIF frame by frame (constant memory) with one fixed palette.

    Pixels map to palette indices through a lookup table over all 2^24 colours, filled on
    first sight (exact for the view's palette colours, nearest entry for anti-aliased text).
    A frame stores only the rectangle that changed since the previous one (disposal "keep"),
    and an unchanged frame lengthens the previous one, so files stay small. Pillow encodes
    each rectangle as a one-frame GIF whose image block is appended here.
    """

    def __init__(self, path: Path, fps: float) -> None:
        self.path = path
        self.duration_cs = max(2, int(round(100.0 / fps)))
        colors = [PALETTE[k][:3] for k in PALETTE]
        for c in ROBOT_COLORS:
            colors += [resolve_color(c)[:3], resolve_color(shade(c, 1.45))[:3], resolve_color(shade(c, 1.35))[:3],
                       resolve_color(shade(c, 1.5))[:3]]
        levels = (0, 51, 102, 153, 204, 255)
        colors += [(r, g, b) for r in levels for g in levels for b in levels]
        colors += [(v, v, v) for v in range(8, 256, 16)]
        colors = list(dict.fromkeys(colors))[:256]
        self._colors = np.array(colors, dtype=np.int64)
        self._flat = [int(v) for c in colors for v in c] + [0] * (768 - 3 * len(colors))
        self._lut = np.zeros(1 << 24, dtype=np.uint8)
        self._known = np.zeros(1 << 24, dtype=bool)
        self._file = open(path, "wb")
        self._prev: np.ndarray | None = None
        self._pending: tuple[np.ndarray, tuple[int, int], int] | None = None

    def _indices(self, rgb: np.ndarray) -> np.ndarray:
        key = (rgb[..., 0].astype(np.uint32) | (rgb[..., 1].astype(np.uint32) << 8)
               | (rgb[..., 2].astype(np.uint32) << 16))
        new = ~self._known[key]
        if new.any():
            keys = np.unique(key[new]).astype(np.int64)
            u = np.column_stack((keys & 255, (keys >> 8) & 255, (keys >> 16) & 255))
            dist = ((u[:, None, :] - self._colors[None, :, :]) ** 2).sum(axis=2)
            self._lut[keys] = dist.argmin(axis=1)
            self._known[keys] = True
        return self._lut[key]

    def write(self, rgb: np.ndarray) -> None:
        idx = self._indices(rgb)
        if self._prev is None:
            self._flush()
            self._pending = (idx, (0, 0), self.duration_cs)
        else:
            diff = idx != self._prev
            if not diff.any():
                crop, offset, duration = self._pending  # type: ignore[misc]
                self._pending = (crop, offset, duration + self.duration_cs)
            else:
                rows, cols = np.flatnonzero(diff.any(axis=1)), np.flatnonzero(diff.any(axis=0))
                self._flush()
                self._pending = (idx[rows[0]:rows[-1] + 1, cols[0]:cols[-1] + 1], (int(cols[0]), int(rows[0])),
                                 self.duration_cs)
        self._prev = idx

    def _encode(self, indices: np.ndarray) -> tuple[bytes, int]:
        frame = Image.fromarray(np.ascontiguousarray(indices), "P")
        frame.putpalette(self._flat)
        buf = io.BytesIO()
        frame.save(buf, "GIF", optimize=False)
        data = buf.getvalue()
        packed = data[10]
        start = 13 + (3 * 2 ** ((packed & 7) + 1) if packed & 0x80 else 0)
        return data, start

    def _flush(self) -> None:
        if self._pending is None:
            return
        crop, (left, top), duration = self._pending
        self._pending = None
        data, pos = self._encode(crop)
        if self._file.tell() == 0:   # the first frame is the whole picture: its header is the file's
            self._file.write(b"GIF89a" + data[6:pos])
            self._file.write(b"!\xff\x0bNETSCAPE2.0\x03\x01\x00\x00\x00")  # loop forever
        while data[pos] == 0x21:   # skip any extension block Pillow wrote
            pos += 2
            while data[pos]:
                pos += data[pos] + 1
            pos += 1
        block = bytearray(data[pos:-1])   # image descriptor and data, without the trailer
        block[1:5] = left.to_bytes(2, "little") + top.to_bytes(2, "little")
        # graphic control extension: disposal 1 (keep the picture), duration in 1/100 s
        self._file.write(b"!\xf9\x04\x04" + min(duration, 65535).to_bytes(2, "little") + b"\x00\x00")
        self._file.write(bytes(block))

    def close(self) -> None:
        if not self._file.closed:
            self._flush()
            self._file.write(b";")
            self._file.close()


class _PngWriter:
    """A folder of ``frame_00000.png``..."""

    def __init__(self, path: Path, fps: float) -> None:
        self.path = path
        path.mkdir(parents=True, exist_ok=True)
        self.n = 0

    def write(self, rgb: np.ndarray) -> None:
        Image.fromarray(rgb, "RGB").save(self.path / f"frame_{self.n:05d}.png")
        self.n += 1

    def close(self) -> None:
        pass


def _ffmpeg() -> str | None:
    try:
        import imageio_ffmpeg
        return imageio_ffmpeg.get_ffmpeg_exe()
    except Exception:   # not installed, or its binary is missing
        return shutil.which("ffmpeg")


class _FfmpegWriter:
    """MP4 (or any container ffmpeg knows) through an ffmpeg pipe of raw RGB frames."""

    def __init__(self, path: Path, fps: float, size: tuple[int, int]) -> None:
        exe = _ffmpeg()
        if exe is None:
            raise ConfigError(f"writing {path.suffix} needs ffmpeg (pip install imageio-ffmpeg, or put ffmpeg "
                              "on PATH); use a .gif path or a folder name without a suffix instead",
                              key="--video")
        w, h = size
        self.proc = subprocess.Popen(
            [exe, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{w}x{h}",
             "-r", f"{fps:g}", "-i", "-", "-pix_fmt", "yuv420p", str(path)],
            stdin=subprocess.PIPE)

    def write(self, rgb: np.ndarray) -> None:
        assert self.proc.stdin is not None
        self.proc.stdin.write(np.ascontiguousarray(rgb).tobytes())

    def close(self) -> None:
        if self.proc.stdin is not None and not self.proc.stdin.closed:
            self.proc.stdin.close()
            if self.proc.wait() != 0:
                raise ArenaError(f"ffmpeg failed with exit code {self.proc.returncode}")


class VideoRecorder:
    """Records a run: a frame every ``1/fps`` simulated seconds, through a step callback.

    ``path`` ending in ``.gif`` gives an animated GIF (Pillow, streamed: constant memory);
    ``.mp4``, ``.webm``, ``.mkv``, ``.avi`` or ``.mov`` a video through ffmpeg (imageio-ffmpeg or
    ``ffmpeg`` on PATH); a path without a suffix a folder of PNG frames. The GIF plays back
    at real time. Recording only reads the simulation, so results are unchanged.

    Args:
        sim: the simulation; register before ``sim.run()``, call :meth:`close` after.
        path: output file or folder.
        fps: frames per simulated second (rounded to a whole number of physics steps).
        size: frame size [px]; default 640 px on the long side with the world's aspect.
    """

    VIDEO_SUFFIXES = (".mp4", ".webm", ".mkv", ".avi", ".mov")

    def __init__(self, sim: "Simulation", path: str | Path, fps: float = 20.0,
                 size: tuple[int, int] | None = None, hud: bool = True) -> None:
        if not fps > 0:
            raise ConfigError(f"expected fps > 0, found {fps}", key="--fps")
        self.sim = sim
        self.path = Path(path)
        self.fps = float(fps)
        self.hud = hud
        self.size = size or frame_size(sim.world.size, 640)
        suffix = self.path.suffix.lower()
        # frames fall on whole physics steps: the frame rate actually recorded
        self._period_steps = max(1, int(round(1.0 / (self.fps * sim.dt))))
        rate = 1.0 / (self._period_steps * sim.dt)
        if suffix == ".gif":
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._writer: Any = _GifWriter(self.path, rate)
        elif suffix in self.VIDEO_SUFFIXES:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._writer = _FfmpegWriter(self.path, rate, self.size)
        elif suffix == "":
            self._writer = _PngWriter(self.path, rate)
        else:
            raise ConfigError(f"unsupported video format {suffix!r}: use .gif, "
                              f"{', '.join(self.VIDEO_SUFFIXES)} or a folder name", key="--video")
        self.renderer = Renderer(sim, self.size)
        self.frames = 0
        self._last_step = -1
        self._closed = False
        self._capture()
        sim.on_step(self._on_step)

    def _capture(self) -> None:
        self.renderer.render(hud=hud_lines(self.sim) if self.hud else None)
        self._writer.write(self.renderer.rgb())
        self.frames += 1
        self._last_step = self.sim.steps

    def _on_step(self, sim: "Simulation") -> None:
        if not self._closed and sim.steps % self._period_steps == 0:
            self._capture()

    def close(self) -> None:
        """Add the final frame (if not just taken) and finish the file; safe to call twice."""
        if self._closed:
            return
        if self.sim.steps != self._last_step:
            self._capture()
        self._closed = True
        self._writer.close()


