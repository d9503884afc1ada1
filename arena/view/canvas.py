"""pygame for the view: importing it quietly, finding a display, and the draw protocol's
canvas on a pygame Surface (:class:`PygameCanvas`).

pygame is an optional extra (``pip install 'arena-robotics[view]'``): it is imported when a canvas or
a window is made, so this module imports without it.
"""

from __future__ import annotations

import math
import os
import sys
from pathlib import Path
from typing import Any

import numpy as np

from ..config.resources import install_command
from ..draw import FONT_FAMILIES, Camera, Canvas, resolve_color
from ..errors import ArenaError

__all__ = ["PygameCanvas", "ViewUnavailable", "PygameMissing", "display_problem", "pygame_module", "font", "font_path"]



class ViewUnavailable(ArenaError):
    """No display for a window; the CLI prints the message and exits 2."""


class PygameMissing(ViewUnavailable):
    """pygame is not installed; the CLI prints how to install it and exits 2."""


def pygame_module():
    """Import pygame quietly (no banner, no audio device)."""
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
    try:
        import pygame
    except ImportError:
        raise PygameMissing(f"pygame is not installed: {install_command('view')}") from None
    if not pygame.font.get_init():
        pygame.font.init()
    return pygame


def display_problem() -> str | None:
    """Why a window cannot open here (None when one can)."""
    driver = os.environ.get("SDL_VIDEODRIVER", "")
    if sys.platform.startswith("linux") and not driver:
        if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
            return "no display available (neither DISPLAY nor WAYLAND_DISPLAY is set)"
    pg = pygame_module()
    try:
        pg.display.init()
    except pg.error as exc:
        return f"no display available ({exc})"
    return None


_FONT_PATH: list[str | None] = []   # found once: the system's sans font, or pygame's own


def font_path() -> str | None:
    """The file of the pictures' sans font (:data:`~arena.draw.FONT_FAMILIES`) on this system,
    else None: pygame's bundled default font."""
    if not _FONT_PATH:
        pg = pygame_module()
        found = None
        for family in FONT_FAMILIES:
            try:
                found = pg.font.match_font(family.replace(" ", "").lower())
            except Exception:   # no fontconfig / registry to ask: use the bundled font
                found = None
            if found:
                # the family's regular face, not a condensed or light one the match may return
                regular = Path(found).with_name(family.replace(" ", "") + Path(found).suffix)
                found = str(regular) if regular.is_file() else found
                break
        _FONT_PATH.append(found)
    return _FONT_PATH[0]


def font(size: int, cache: dict | None = None) -> Any:
    """A ``pygame.font.Font`` of ``size`` pixels in the pictures' sans font (kept in ``cache``;
    a font lives as long as pygame's font module, so the cache belongs to a renderer)."""
    fonts = cache.setdefault("fonts", {}) if cache is not None else {}
    found = fonts.get(size)
    if found is None:
        pg = pygame_module()
        path = font_path()
        # pygame's bundled font draws smaller than its nominal size: make up for it
        found = fonts[size] = pg.font.Font(path, size if path else round(size * 1.3))
    return found

_DASH, _GAP = 9.0, 6.0     # dashed lines [px]


class PygameCanvas(Canvas):
    """Implements the :class:`arena.draw.Canvas` protocol on a pygame Surface.

    Translucent lines (lidar beams, grid lines) go to one per-pixel-alpha layer that is
    blended onto the surface in one blit when the next primitive comes (or at :meth:`flush`):
    a robot's beams overlap without darkening each other, and thousands of rays cost one blend.
    """

    def __init__(self, surface: Any, camera: Camera, cache: dict | None = None) -> None:
        self.pg = pygame_module()
        self.surface = surface
        self.camera = camera
        self.cache = cache if cache is not None else {}
        self._pending: Any = None   # the dirty rectangle of the lines layer

    def _rgba(self, color: str) -> tuple[int, int, int, int]:
        return resolve_color(color)

    def _screen(self, points: Any) -> list:
        return self.camera.to_screen_array(points).tolist()

    # the translucent-lines layer ------------------------------------------------------------
    def _layer(self) -> Any:
        layer = self.cache.get("lines_layer")
        if layer is None or layer.get_size() != self.surface.get_size():
            layer = self.pg.Surface(self.surface.get_size(), self.pg.SRCALPHA, 32)
            layer.fill((0, 0, 0, 0))
            self.cache["lines_layer"] = layer
        return layer

    def _dirty(self, rect: Any) -> None:
        if self._pending is None:
            self._pending = rect
        else:
            self._pending.union_ip(rect)

    def flush(self) -> None:
        if self._pending is None:
            return
        layer = self.cache["lines_layer"]
        dirty = self._pending.clip(layer.get_rect())
        self._pending = None
        self.surface.blit(layer, dirty.topleft, dirty)
        layer.fill((0, 0, 0, 0), dirty)

    def _lines(self, segs: np.ndarray, rgba: tuple[int, int, int, int], width: int) -> None:
        """Segments ``(N, 4)`` in screen pixels (x0, y0, x1, y1), opaque or through the layer."""
        if not len(segs):
            return
        line = self.pg.draw.line
        pts = segs.tolist()
        if rgba[3] == 255:
            self.flush()
            surface = self.surface
            for x0, y0, x1, y1 in pts:
                line(surface, rgba, (x0, y0), (x1, y1), width)
            return
        layer = self._layer()   # per-pixel alpha: a pixel keeps the last line's colour, no darkening
        for x0, y0, x1, y1 in pts:
            line(layer, rgba, (x0, y0), (x1, y1), width)
        lo = np.floor(np.minimum(segs[:, :2], segs[:, 2:]).min(axis=0)) - width - 1
        hi = np.ceil(np.maximum(segs[:, :2], segs[:, 2:]).max(axis=0)) + width + 1
        self._dirty(self.pg.Rect(int(lo[0]), int(lo[1]), int(hi[0] - lo[0]), int(hi[1] - lo[1])))

    # primitives -------------------------------------------------------------------------------
    def polygon(self, points, *, fill, outline=None, width=1):
        self.flush()
        pts = self._screen(points)
        if len(pts) < 3:
            return
        if fill is not None:
            rgba = self._rgba(fill)
            if rgba[3] == 255:
                self.pg.draw.polygon(self.surface, rgba, pts)
            else:
                from pygame import gfxdraw
                gfxdraw.filled_polygon(self.surface, [(round(x), round(y)) for x, y in pts], rgba)
        if outline is not None:
            self.pg.draw.polygon(self.surface, self._rgba(outline), pts, width)

    def circle(self, center, radius, *, fill, outline=None, width=1):
        self.flush()
        sx, sy = self.camera.to_screen(*center)
        r = max(1.0, radius * self.camera.scale)
        if fill is not None:
            rgba = self._rgba(fill)
            if rgba[3] == 255:
                self.pg.draw.circle(self.surface, rgba, (sx, sy), r)
            else:
                from pygame import gfxdraw
                gfxdraw.filled_circle(self.surface, round(sx), round(sy), round(r), rgba)
        if outline is not None:
            self.pg.draw.circle(self.surface, self._rgba(outline), (sx, sy), r, width)

    def segments(self, segs, *, color, width=1):
        segs = np.asarray(segs, dtype=float).reshape(-1, 4)
        screen = np.hstack((self.camera.to_screen_array(segs[:, :2]), self.camera.to_screen_array(segs[:, 2:])))
        self._lines(screen, self._rgba(color), width)

    def fan(self, origin, ends, *, color, width=1):
        # One draw.line per ray is faster than a single zig-zag draw.lines (which draws every
        # ray twice): pixels, not calls, dominate.
        ends = self.camera.to_screen_array(ends)
        o = np.broadcast_to(np.asarray(self.camera.to_screen(*origin)), ends.shape)
        self._lines(np.hstack((o, ends)), self._rgba(color), width)

    def polyline(self, points, *, color, width=1, closed=False, dashed=False):
        self.flush()
        pts = np.rint(self.camera.to_screen_array(points))
        if closed and len(pts):
            pts = np.vstack((pts, pts[:1]))
        if len(pts) > 2:   # drop points that land on the same pixel as their predecessor
            keep = np.ones(len(pts), dtype=bool)
            keep[1:] = np.any(pts[1:] != pts[:-1], axis=1)
            keep[-1] = True
            pts = pts[keep]
        if len(pts) < 2:
            return
        rgba = self._rgba(color)
        if dashed:
            for p, q in _dashes(pts):
                self.pg.draw.line(self.surface, rgba, p, q, width)
        else:
            self.pg.draw.lines(self.surface, rgba, False, pts.tolist(), width)

    def points(self, pts, *, color, size=2):
        self.flush()
        xy = np.rint(self.camera.to_screen_array(pts)).astype(np.int64)
        w, h = self.surface.get_size()
        off = np.arange(size) - size // 2
        dx, dy = np.meshgrid(off, off)
        xs = (xy[:, 0:1] + dx.ravel()[None, :]).ravel()
        ys = (xy[:, 1:2] + dy.ravel()[None, :]).ravel()
        ok = (xs >= 0) & (xs < w) & (ys >= 0) & (ys < h)
        try:
            pixels = self.pg.surfarray.pixels2d(self.surface)
        except (ValueError, self.pg.error):   # not a 32-bit surface: one rectangle per point
            rgba = self._rgba(color)
            for x, y in xy.tolist():
                self.surface.fill(rgba, (x - size // 2, y - size // 2, size, size))
            return
        pixels[xs[ok], ys[ok]] = self.surface.map_rgb(self._rgba(color))
        del pixels   # unlock the surface

    def marker(self, x, y, kind, *, color, size=6):
        self.flush()
        sx, sy = self.camera.to_screen(x, y)
        self.marker_px(sx, sy, kind, color=color, size=size)

    def marker_px(self, sx: float, sy: float, kind: str, *, color: str, size: int = 6) -> None:
        """A marker at screen pixel ``(sx, sy)`` (also the key's glyphs)."""
        rgba = self._rgba(color)
        draw, surface = self.pg.draw, self.surface
        d = size / 2
        stroke = 3 if size >= 10 else 2
        if kind == "x":
            draw.line(surface, rgba, (sx - d, sy - d), (sx + d, sy + d), stroke)
            draw.line(surface, rgba, (sx - d, sy + d), (sx + d, sy - d), stroke)
            return
        if kind == "+":
            draw.line(surface, rgba, (sx - d, sy), (sx + d, sy), stroke)
            draw.line(surface, rgba, (sx, sy - d), (sx, sy + d), stroke)
            return
        if kind == ".":
            draw.circle(surface, rgba, (sx, sy), max(1.0, d * 0.6))
            return
        edge = resolve_color("robot_edge")
        if kind in ("o", ""):
            draw.circle(surface, rgba, (sx, sy), max(1.0, d))
            draw.circle(surface, edge, (sx, sy), max(1.0, d), 1)
            return
        pts = _MARKER_SHAPES.get(kind, _MARKER_SHAPES["s"]) * d + (sx, sy)
        draw.polygon(surface, rgba, pts.tolist())
        draw.polygon(surface, edge, pts.tolist(), 1)

    def text(self, x, y, text, *, color="text", size=14, anchor="center"):
        self.flush()
        img = self.text_surface(text, color, size)
        sx, sy = self.camera.to_screen(x, y)
        top = {"above": sy - img.get_height() - 2, "below": sy + 2}.get(anchor, sy - img.get_height() / 2)
        left = sx + 3 if anchor == "right" else sx - img.get_width() / 2
        self.surface.blit(img, (round(left), round(top)))

    def text_surface(self, text: str, color: str, size: int):
        """The rendered text (anti-aliased, the pictures' font at ``size`` px), cached."""
        texts = self.cache.setdefault("texts", {})
        key = (text, color, size)
        img = texts.get(key)
        if img is None:
            img = font(size, self.cache).render(text, True, self._rgba(color)[:3])
            if len(texts) >= 512:   # labels repeat; the HUD's clock changes every frame
                texts.clear()
            texts[key] = img
        return img

    def grid(self, cells, origin, resolution, *, color):
        self.flush()
        pg, cam = self.pg, self.camera
        ny, nx = cells.shape
        base_key = ("grid", id(cells), color)
        base = self.cache.get(base_key)
        if base is None:
            key_rgb = (255, 0, 255)
            rgb = np.empty((nx, ny, 3), dtype=np.uint8)
            occ = cells.T[:, ::-1]   # surface column = ix, surface row 0 = the top cell row
            rgb[...] = key_rgb
            rgb[occ] = self._rgba(color)[:3]
            base = pg.surfarray.make_surface(rgb)
            base.set_colorkey(key_rgb)
            self.cache[base_key] = base
        ox, oy = origin
        x0, y0, x1, y1 = cam.visible_rect()
        ix0 = int(np.clip(math.floor((x0 - ox) / resolution), 0, nx))
        ix1 = int(np.clip(math.ceil((x1 - ox) / resolution), 0, nx))
        iy0 = int(np.clip(math.floor((y0 - oy) / resolution), 0, ny))
        iy1 = int(np.clip(math.ceil((y1 - oy) / resolution), 0, ny))
        if ix1 <= ix0 or iy1 <= iy0:
            return
        left, top = cam.to_screen(ox + ix0 * resolution, oy + iy1 * resolution)
        right, bottom = cam.to_screen(ox + ix1 * resolution, oy + iy0 * resolution)
        left, top, right, bottom = round(left), round(top), round(right), round(bottom)
        scaled_key = ("grid_scaled", id(cells), color, cam.key())
        scaled = self.cache.get(scaled_key)
        if scaled is None:
            for k in [k for k in self.cache if isinstance(k, tuple) and k[0] == "grid_scaled"]:
                del self.cache[k]
            sub = base.subsurface((ix0, ny - iy1, ix1 - ix0, iy1 - iy0))
            scaled = pg.transform.scale(sub, (max(1, right - left), max(1, bottom - top)))
            self.cache[scaled_key] = scaled
        self.surface.blit(scaled, (left, top))


def _star(points: int = 5, inner: float = 0.45) -> np.ndarray:
    a = np.pi / 2 + np.arange(2 * points) * np.pi / points
    r = np.where(np.arange(2 * points) % 2 == 0, 1.0, inner)
    return np.column_stack((r * np.cos(a), -r * np.sin(a)))


#: filled marker outlines, unit half-size, screen y down
_MARKER_SHAPES = {
    "v": np.array([[-1.0, -0.8], [1.0, -0.8], [0.0, 1.0]]),
    "^": np.array([[-1.0, 0.8], [1.0, 0.8], [0.0, -1.0]]),
    "s": np.array([[-0.85, -0.85], [0.85, -0.85], [0.85, 0.85], [-0.85, 0.85]]),
    "d": np.array([[0.0, -1.0], [0.8, 0.0], [0.0, 1.0], [-0.8, 0.0]]),
    "*": _star(),
}


def _dashes(pts: np.ndarray) -> list[tuple[list[float], list[float]]]:
    """Dashes along a screen polyline: (start, end) pairs, vertices kept (corners stay sharp)."""
    seg = np.diff(pts, axis=0)
    length = np.hypot(seg[:, 0], seg[:, 1])
    s = np.concatenate(([0.0], np.cumsum(length)))
    total = float(s[-1])
    if total <= 0:
        return []
    if total > 50_000:   # absurdly zoomed in: a solid line
        return [(p, q) for p, q in zip(pts[:-1].tolist(), pts[1:].tolist())]
    period = _DASH + _GAP
    bounds = np.concatenate((np.arange(0.0, total, period), np.arange(_DASH, total, period)))
    cuts = np.unique(np.concatenate((bounds, s, [total])))
    mids = 0.5 * (cuts[:-1] + cuts[1:])
    on = np.mod(mids, period) < _DASH
    xs, ys = np.interp(cuts, s, pts[:, 0]), np.interp(cuts, s, pts[:, 1])
    idx = np.flatnonzero(on)
    return [([xs[i], ys[i]], [xs[i + 1], ys[i + 1]]) for i in idx.tolist()]
