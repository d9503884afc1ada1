"""Recording runs as videos: animated GIF (Pillow), MP4 and friends (ffmpeg) or PNG frames.

The frames come from :class:`arena.view.Renderer`, so a video shows exactly what the live
view shows; recording only reads the simulation, so results are unchanged.
"""

from __future__ import annotations

import io
import shutil
import subprocess
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from PIL import Image

from .draw import (PALETTE, ROBOT_COLORS, Layers, beam_color, hud_lines, legible_on, resolve_color, robot_color,
                   shade)
from .errors import ArenaError, ConfigError
from .sensors.readings import Scan
from .view import Renderer, frame_size

if TYPE_CHECKING:  # pragma: no cover
    from .sim import Simulation

__all__ = ["VideoRecorder", "video_max_rays", "VIDEO_RAY_BUDGET"]


class _GifWriter:
    """Streams an animated GIF frame by frame (constant memory) with one palette.

    The palette is built as the video goes: the picture's own colours first (the palette,
    robot colours, their beam and HUD blends), then the colours of the first frame by how
    many pixels have them, then any new colour of a later frame while an entry is free; a
    colour seen when the table is full is drawn with its nearest entry. The table is written
    into the header when the file is closed. A frame stores only the rectangle that changed
    since the previous one, its unchanged pixels transparent (runs the LZW code packs into
    almost nothing), over the previous frame (disposal "keep"); an unchanged frame lengthens
    the previous one. Pillow encodes each rectangle; its image block is copied here.
    """

    TRANSPARENT = 255          # the palette index of "unchanged": never a colour
    FIRST_FRAME_COLORS = 224   # entries the first frame may take; the rest wait for new colours

    def __init__(self, path: Path, fps: float, seed_colors: list[tuple[int, int, int]] | None = None) -> None:
        self.path = path
        self.duration_cs = max(2, int(round(100.0 / fps)))
        self._colors: list[tuple[int, int, int]] = []
        self._lut = np.zeros(1 << 24, dtype=np.uint8)
        self._known = np.zeros(1 << 24, dtype=bool)
        for c in dict.fromkeys(seed_colors or []):
            if len(self._colors) < self.FIRST_FRAME_COLORS:
                self._add(c)
        self._file = open(path, "wb")
        self._prev: np.ndarray | None = None
        self._pending: tuple[np.ndarray, tuple[int, int], int] | None = None
        self._frames = 0

    def _add(self, rgb: tuple[int, int, int]) -> None:
        key = int(rgb[0]) | (int(rgb[1]) << 8) | (int(rgb[2]) << 16)
        if not self._known[key]:
            self._lut[key] = len(self._colors)
            self._known[key] = True
            self._colors.append((int(rgb[0]), int(rgb[1]), int(rgb[2])))

    def _indices(self, rgb: np.ndarray) -> np.ndarray:
        key = (rgb[..., 0].astype(np.uint32) | (rgb[..., 1].astype(np.uint32) << 8)
               | (rgb[..., 2].astype(np.uint32) << 16))
        new = ~self._known[key]
        if new.any():
            keys, counts = np.unique(key[new], return_counts=True)
            keys = keys[np.argsort(-counts, kind="stable")].astype(np.int64)   # most pixels first
            limit = self.FIRST_FRAME_COLORS if self._prev is None else self.TRANSPARENT
            free = max(0, limit - len(self._colors))
            for k in keys[:free].tolist():
                self._add((k & 255, (k >> 8) & 255, (k >> 16) & 255))
            rest = keys[free:]
            if len(rest):
                u = np.column_stack((rest & 255, (rest >> 8) & 255, (rest >> 16) & 255))
                table = np.array(self._colors, dtype=np.int64)
                for i in range(0, len(u), 4096):   # bounded memory for the distance matrix
                    chunk = u[i:i + 4096]
                    dist = ((chunk[:, None, :] - table[None, :, :]) ** 2).sum(axis=2)
                    self._lut[rest[i:i + 4096]] = dist.argmin(axis=1)
                self._known[rest] = True
        return self._lut[key]

    def write(self, rgb: np.ndarray) -> None:
        idx = self._indices(rgb)
        if self._prev is None:
            self._pending = (idx, (0, 0), self.duration_cs)
        else:
            diff = idx != self._prev
            if not diff.any():
                crop, offset, duration = self._pending  # type: ignore[misc]
                self._pending = (crop, offset, duration + self.duration_cs)
            else:
                rows, cols = np.flatnonzero(diff.any(axis=1)), np.flatnonzero(diff.any(axis=0))
                r0, r1, c0, c1 = rows[0], rows[-1] + 1, cols[0], cols[-1] + 1
                crop = idx[r0:r1, c0:c1].copy()
                crop[~diff[r0:r1, c0:c1]] = self.TRANSPARENT
                self._flush()
                self._pending = (crop, (int(c0), int(r0)), self.duration_cs)
        self._prev = idx

    @staticmethod
    def _image_block(indices: np.ndarray, left: int, top: int) -> bytes:
        """Image descriptor and LZW data of ``indices`` placed at (left, top), from Pillow."""
        frame = Image.fromarray(np.ascontiguousarray(indices, dtype=np.uint8))   # "L"; the palette makes it "P"
        frame.putpalette(list(range(256)) * 3)   # any full table: only the indices are kept
        buf = io.BytesIO()
        frame.save(buf, "GIF", optimize=False)
        data = buf.getvalue()
        packed = data[10]
        pos = 13 + (3 * 2 ** ((packed & 7) + 1) if packed & 0x80 else 0)
        while data[pos] == 0x21:   # skip any extension block Pillow wrote
            pos += 2
            while data[pos]:
                pos += data[pos] + 1
            pos += 1
        block = bytearray(data[pos:-1])   # image descriptor and data, without the trailer
        if block[9] & 0x80:   # a local colour table: drop it (the global one is ours)
            size = 3 * 2 ** ((block[9] & 7) + 1)
            del block[10:10 + size]
            block[9] &= 0x7F
        block[1:5] = left.to_bytes(2, "little") + top.to_bytes(2, "little")
        return bytes(block)

    def _flush(self) -> None:
        if self._pending is None:
            return
        crop, (left, top), duration = self._pending
        self._pending = None
        if self._frames == 0:   # the header: screen size, a 256-entry table (filled at close), loop
            h, w = crop.shape
            self._file.write(b"GIF89a" + w.to_bytes(2, "little") + h.to_bytes(2, "little") + b"\xf7\x00\x00")
            self._table_at = self._file.tell()
            self._file.write(bytes(768))
            self._file.write(b"!\xff\x0bNETSCAPE2.0\x03\x01\x00\x00\x00")  # loop forever
        # graphic control extension: disposal 1 (keep the picture), duration in 1/100 s,
        # and (after the first frame) the transparent index of unchanged pixels
        flags = 0x04 | (0x01 if self._frames else 0x00)
        self._file.write(b"!\xf9\x04" + bytes([flags]) + min(duration, 65535).to_bytes(2, "little")
                         + bytes([self.TRANSPARENT]) + b"\x00")
        self._file.write(self._image_block(crop, left, top))
        self._frames += 1

    def close(self) -> None:
        if not self._file.closed:
            self._flush()
            self._file.write(b";")
            table = bytearray(768)
            for i, (r, g, b) in enumerate(self._colors):
                table[3 * i:3 * i + 3] = bytes((r, g, b))
            if self._frames:
                self._file.seek(self._table_at)
                self._file.write(bytes(table))
            self._file.close()


def _seed_colors(sim: "Simulation") -> list[tuple[int, int, int]]:
    """The colours a frame of ``sim`` is drawn with: the palette, each robot's colour, its
    hit dots, its beams over the floor and the obstacles, its HUD text."""
    colors = [PALETTE[k][:3] for k in PALETTE]
    robot_colors = [robot_color(r) for r in sim.robots[:32]] or list(ROBOT_COLORS)
    for c in dict.fromkeys(robot_colors):
        colors += [resolve_color(c)[:3], resolve_color(shade(c, 0.8))[:3], resolve_color(shade(c, 1.5))[:3],
                   resolve_color(legible_on(c, "hud_bg"))[:3]]
        r, g, b, a = resolve_color(beam_color(c))
        for under in ("free", "obstacle", "zone_edge"):
            base = resolve_color(under)
            colors.append(tuple(int(round((a * v + (255 - a) * u) / 255)) for v, u in zip((r, g, b), base[:3])))
    alpha = PALETTE["hud_bg"][3]
    for under in ("free", "background", "obstacle"):   # the HUD's and scale bar's panel
        colors.append(tuple(int(round((alpha * v + (255 - alpha) * u) / 255))
                            for v, u in zip(PALETTE["hud_bg"][:3], PALETTE[under][:3])))
    return colors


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


def _encoder_options(path: Path) -> list[str]:
    """Encoder settings: H.264 tuned for flat-coloured drawings (MP4, MKV, MOV, AVI), VP9
    for WebM; 4:2:0 colour, which every player plays."""
    if path.suffix.lower() == ".webm":
        return ["-c:v", "libvpx-vp9", "-b:v", "0", "-crf", "36", "-pix_fmt", "yuv420p"]
    return ["-c:v", "libx264", "-preset", "medium", "-tune", "animation", "-crf", "26", "-pix_fmt", "yuv420p",
            "-movflags", "+faststart"]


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
             "-r", f"{fps:g}", "-i", "-", *_encoder_options(path), str(path)],
            stdin=subprocess.PIPE)

    def write(self, rgb: np.ndarray) -> None:
        assert self.proc.stdin is not None
        self.proc.stdin.write(np.ascontiguousarray(rgb).tobytes())

    def close(self) -> None:
        if self.proc.stdin is not None and not self.proc.stdin.closed:
            self.proc.stdin.close()
            if self.proc.wait() != 0:
                raise ArenaError(f"ffmpeg failed with exit code {self.proc.returncode}")


#: rays a video frame draws at most, over all its lidar scans (every hit dot is drawn): a
#: ray moves with its robot, so ray pixels change in every frame and dominate the file size
VIDEO_RAY_BUDGET = 60
#: rays per scan a video draws at least, however many scans share the budget
VIDEO_MIN_RAYS = 8


def video_max_rays(sim: "Simulation", budget: int = VIDEO_RAY_BUDGET) -> int:
    """Rays per scan for a video of ``sim``: :data:`VIDEO_RAY_BUDGET` shared by its lidars."""
    scans = sum(1 for r in sim.robots for s in r.sensors if isinstance(s.reading, Scan))
    return max(VIDEO_MIN_RAYS, budget // max(1, scans))


class VideoRecorder:
    """Records a run: a frame every ``1/fps`` simulated seconds, through a step callback.

    ``path`` ending in ``.gif`` gives an animated GIF (Pillow, streamed: constant memory;
    each frame keeps only what changed); ``.mp4``, ``.webm``, ``.mkv``, ``.avi`` or ``.mov``
    a video through ffmpeg (imageio-ffmpeg or ``ffmpeg`` on PATH; H.264, or VP9 for WebM); a
    path without a suffix a folder of PNG frames. The GIF plays back at real time.
    Recording only reads the simulation, so results are unchanged.

    Args:
        sim: the simulation; register before ``sim.run()``, call :meth:`close` after.
        path: output file or folder.
        fps: frames per simulated second (rounded to a whole number of physics steps).
        size: frame size [px]; default 640 px on the long side with the world's aspect.
        hud: draw the head-up display (also the ``hud`` layer).
        layers: what to draw (:class:`arena.draw.Layers`; default: the live view's layers).
        max_rays: lidar rays drawn per scan (0: every beam; default :func:`video_max_rays`:
            :data:`VIDEO_RAY_BUDGET` rays a frame shared by the scans).
        follow: a robot to keep in the middle, the picture zoomed in twice.
    """

    VIDEO_SUFFIXES = (".mp4", ".webm", ".mkv", ".avi", ".mov")

    def __init__(self, sim: "Simulation", path: str | Path, fps: float = 20.0,
                 size: tuple[int, int] | None = None, hud: bool = True, *, layers: Layers | None = None,
                 max_rays: int | None = None, follow: str | None = None) -> None:
        if not fps > 0:
            raise ConfigError(f"expected fps > 0, found {fps}", key="--fps")
        if max_rays is not None and max_rays < 0:
            raise ConfigError(f"expected a number of rays >= 0, found {max_rays}", key="--max-rays")
        if follow is not None and follow not in sim.robot_by_name:
            raise ConfigError(f"no robot named {follow!r} (robots: {', '.join(sim.robot_by_name)})", key="--follow")
        self.sim = sim
        self.path = Path(path)
        self.fps = float(fps)
        self.hud = hud
        self.follow = follow
        self.size = size or frame_size(sim.world.size, 640)
        suffix = self.path.suffix.lower()
        # frames fall on whole physics steps: the frame rate actually recorded
        self._period_steps = max(1, int(round(1.0 / (self.fps * sim.dt))))
        rate = 1.0 / (self._period_steps * sim.dt)
        if suffix == ".gif":
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._writer: Any = _GifWriter(self.path, rate, _seed_colors(sim))
        elif suffix in self.VIDEO_SUFFIXES:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._writer = _FfmpegWriter(self.path, rate, self.size)
        elif suffix == "":
            self._writer = _PngWriter(self.path, rate)
        else:
            raise ConfigError(f"unsupported video format {suffix!r}: use .gif, "
                              f"{', '.join(self.VIDEO_SUFFIXES)} or a folder name", key="--video")
        layers = replace(layers) if layers is not None else Layers()
        layers.max_rays = video_max_rays(sim) if max_rays is None else int(max_rays)
        self.renderer = Renderer(sim, self.size, layers=layers, selected=follow)
        if follow is not None:
            self.renderer.camera.zoom_at(2.0, self.size[0] / 2, self.size[1] / 2)
        self.frames = 0
        self._last_step = -1
        self._closed = False
        self._capture()
        sim.on_step(self._on_step)

    def _capture(self) -> None:
        if self.follow is not None:
            x, y, _ = self.sim.robot_by_name[self.follow].pose
            self.renderer.camera.center = (x, y)
        self.renderer.render(hud=hud_lines(self.sim, selected=self.follow) if self.hud else None)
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
