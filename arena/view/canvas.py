"""pygame for the view: importing it quietly, finding a display, and the draw protocol's
canvas on a pygame Surface (:class:`PygameCanvas`).

pygame is an optional extra (``pip install -e '.[view]'``): it is imported when a canvas or
a window is made, so this module imports without it.
"""

from __future__ import annotations

import math
import os
import sys
from typing import Any

import numpy as np

from ..draw import Camera, Canvas, resolve_color
from ..errors import ArenaError

__all__ = ["PygameCanvas", "ViewUnavailable", "PygameMissing", "display_problem", "pygame_module"]

_INSTALL_HINT = "pygame is not installed: pip install -e '.[view]'"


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
        raise PygameMissing(_INSTALL_HINT) from None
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


class PygameCanvas(Canvas):
    """Implements the :class:`arena.draw.Canvas` protocol on a pygame Surface."""

    def __init__(self, surface: Any, camera: Camera, cache: dict | None = None) -> None:
        self.pg = pygame_module()
        self.surface = surface
        self.camera = camera
        self.cache = cache if cache is not None else {}

    def _rgba(self, color: str) -> tuple[int, int, int, int]:
        return resolve_color(color)

    def _screen(self, points: Any) -> list:
        return self.camera.to_screen_array(points).tolist()

    def polygon(self, points, *, fill, outline=None, width=1):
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
        a = self.camera.to_screen_array(segs[:, :2]).tolist()
        b = self.camera.to_screen_array(segs[:, 2:]).tolist()
        rgba = self._rgba(color)
        for p, q in zip(a, b):
            self.pg.draw.line(self.surface, rgba, p, q, width)

    def fan(self, origin, ends, *, color, width=1):
        # One draw.line per ray is faster than a single zig-zag draw.lines (which draws every
        # ray twice): pixels, not calls, dominate.
        o = self.camera.to_screen(*origin)
        rgba = self._rgba(color)
        line, surface = self.pg.draw.line, self.surface
        for end in self.camera.to_screen_array(ends).tolist():
            line(surface, rgba, o, end, width)

    def polyline(self, points, *, color, width=1, closed=False):
        pts = np.rint(self.camera.to_screen_array(points))
        if len(pts) > 2:   # drop points that land on the same pixel as their predecessor
            keep = np.ones(len(pts), dtype=bool)
            keep[1:] = np.any(pts[1:] != pts[:-1], axis=1)
            keep[-1] = True
            pts = pts[keep]
        if len(pts) >= 2:
            self.pg.draw.lines(self.surface, self._rgba(color), closed, pts.tolist(), width)

    def points(self, pts, *, color, size=2):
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
        sx, sy = self.camera.to_screen(x, y)
        rgba = self._rgba(color)
        d = size / 2
        line = self.pg.draw.line
        if kind == "x":
            line(self.surface, rgba, (sx - d, sy - d), (sx + d, sy + d), 2)
            line(self.surface, rgba, (sx - d, sy + d), (sx + d, sy - d), 2)
        elif kind == "+":
            line(self.surface, rgba, (sx - d, sy), (sx + d, sy), 2)
            line(self.surface, rgba, (sx, sy - d), (sx, sy + d), 2)
        elif kind == "v":
            self.pg.draw.polygon(self.surface, rgba, [(sx - d, sy - d), (sx + d, sy - d), (sx, sy + d)])
        else:
            self.pg.draw.circle(self.surface, rgba, (sx, sy), max(1.0, d))

    def text(self, x, y, text, *, color="text", size=14):
        img = self.text_surface(text, color, size)
        sx, sy = self.camera.to_screen(x, y)
        self.surface.blit(img, (round(sx - img.get_width() / 2), round(sy - img.get_height() / 2)))

    def text_surface(self, text: str, color: str, size: int):
        texts = self.cache.setdefault("texts", {})
        key = (text, color, size)
        img = texts.get(key)
        if img is None:
            fonts = self.cache.setdefault("fonts", {})
            font = fonts.get(size)
            if font is None:
                font = fonts[size] = self.pg.font.Font(None, size + 4)
            img = font.render(text, True, self._rgba(color)[:3])
            if len(texts) >= 512:   # labels repeat; the HUD's clock changes every frame
                texts.clear()
            texts[key] = img
        return img

    def grid(self, cells, origin, resolution, *, color):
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
