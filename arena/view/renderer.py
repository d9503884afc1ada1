"""Frames of a Simulation on a pygame Surface, on screen or off it: :class:`Renderer` and
:func:`render_screenshot`. Off-screen rendering needs no display (SDL's dummy video driver).

>>> import arena
>>> sim = arena.load_text('''
... world: {size: [4, 3]}
... robots:
...   - {name: r1, pose: [1, 1.5, 0], model: {shape: {type: circle, radius: 0.2},
...      drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.15}}}
... ''')
>>> Renderer(sim, size=(200, 150)).render().get_size()
(200, 150)
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

import numpy as np

from ..draw import (HUD_FONT_PX, LABEL_FONT_PX, PALETTE, Camera, Layers, Scene, grid_ticks, hud_lines, key_entries,
                    length_label, nice_length, resolve_color)
from ..sim import Simulation
from .canvas import PygameCanvas, pygame_module

__all__ = ["Renderer", "render_screenshot", "frame_size", "GRID_PX", "SCALE_BAR_PX"]

#: grid lines about this many pixels apart (a round number of metres)
GRID_PX = 100
#: the scale bar's longest length [px] (a round number of metres)
SCALE_BAR_PX = 120


class Renderer:
    """Draws a Simulation into a pygame Surface; works off-screen (no display needed).

    The static map is drawn once per camera position and reused; everything else is drawn
    every frame. ``renderer.camera`` zooms and pans; ``renderer.scene`` picks the layers.
    """

    def __init__(self, sim: Simulation, size: tuple[int, int] = (800, 800), *,
                 layers: Layers | None = None, selected: str | None = None, camera: Camera | None = None) -> None:
        self.pg = pygame_module()
        self.scene = Scene(sim, layers, selected)
        self.camera = camera or Camera.fit(sim.world.size, *size, origin=sim.world.origin)
        self.surface = self.pg.Surface(size, 0, 32)
        self.cache: dict = {}
        self._static = None
        self._static_key: tuple | None = None

    @property
    def sim(self) -> Simulation:
        return self.scene.sim

    @sim.setter
    def sim(self, sim: Simulation) -> None:
        self.scene = Scene(sim, self.scene.layers, self.scene.selected)
        self._static_key = None

    def resize(self, size: tuple[int, int]) -> None:
        self.camera.resize(*size)
        if self.surface.get_size() != tuple(size):
            self.surface = self.pg.Surface(size, 0, 32)

    @property
    def layers(self) -> Layers:
        return self.scene.layers

    def render(self, target: Any = None, hud: Sequence[tuple[str, str]] | None = None,
               overlay: Sequence[tuple[str, str]] | None = None, key: bool = False) -> Any:
        """Draw a frame on ``target`` (default: the renderer's own surface) and return it.

        Args:
            target: the surface to draw on.
            hud: the head-up display's ``(text, colour)`` lines (drawn when the ``hud`` layer is on).
            overlay: a two-column table shown in the middle (the help: key, action).
            key: show the key of the markers and lines beside the overlay.
        """
        target = target if target is not None else self.surface
        if tuple(target.get_size()) != (self.camera.width, self.camera.height):
            self.camera.resize(*target.get_size())
        layers = self.scene.layers
        static_key = (self.camera.key(), id(self.scene.sim), layers.map)
        if static_key != self._static_key or self._static is None:
            if self._static is None or self._static.get_size() != target.get_size():
                self._static = self.pg.Surface(target.get_size(), 0, 32)
            self._static.fill(PALETTE["background"])
            self.scene.draw_static(PygameCanvas(self._static, self.camera, self.cache))
            self._static_key = static_key
        target.blit(self._static, (0, 0))
        canvas = PygameCanvas(target, self.camera, self.cache)
        if layers.grid:
            self._grid_lines(canvas)
        self.scene.draw_dynamic(canvas)
        if layers.grid:
            self._grid_labels(canvas)
        if layers.scale:
            self._scale_bar(canvas)
        if hud and layers.hud:
            self._panel(canvas, hud, (8, 8))
        if overlay or key:
            self._help(canvas, overlay or (), key)
        canvas.flush()
        return target

    # screen layers ----------------------------------------------------------------------------
    def _grid_step(self) -> float:
        return nice_length(GRID_PX / self.camera.scale)

    def _grid_span(self) -> tuple[float, float, float, float]:
        x0, y0, x1, y1 = self.camera.visible_rect()
        wx0, wy0, wx1, wy1 = self.scene.sim.world.bounds
        return max(x0, wx0), max(y0, wy0), min(x1, wx1), min(y1, wy1)

    def _grid_lines(self, canvas: PygameCanvas) -> None:
        """Lines every round number of metres over the world (translucent, under everything)."""
        step = self._grid_step()
        x0, y0, x1, y1 = self._grid_span()
        if x1 <= x0 or y1 <= y0:
            return
        segs = [[x, y0, x, y1] for x in grid_ticks(x0, x1, step)] + [[x0, y, x1, y] for y in grid_ticks(y0, y1, step)]
        if segs:
            canvas.segments(np.asarray(segs), color="grid_line", width=1)

    def _grid_labels(self, canvas: PygameCanvas) -> None:
        """The grid's coordinates [m] along the bottom and left of the world in view."""
        step = self._grid_step()
        x0, y0, x1, y1 = self._grid_span()
        if x1 <= x0 or y1 <= y0:
            return
        cam = self.camera
        size = LABEL_FONT_PX - 2
        _, bottom = cam.to_screen(0.0, y0)
        left, _ = cam.to_screen(x0, 0.0)
        for x in grid_ticks(x0, x1, step):
            img = canvas.text_surface(f"{x:g}", "text", size)
            sx, _ = cam.to_screen(x, 0.0)
            canvas.surface.blit(img, (round(sx + 3), round(bottom - img.get_height() - 2)))
        for y in grid_ticks(y0, y1, step):
            if y == grid_ticks(y0, y1, step)[0] and abs(y - y0) < 1e-9:
                continue   # the corner has its x label
            img = canvas.text_surface(f"{y:g}", "text", size)
            _, sy = cam.to_screen(0.0, y)
            canvas.surface.blit(img, (round(left + 3), round(sy - img.get_height() - 1)))
        unit = canvas.text_surface("[m]", "text", size)
        canvas.surface.blit(unit, (round(left + 3), round(cam.to_screen(0.0, y1)[1] + 2)))

    def _scale_bar(self, canvas: PygameCanvas) -> None:
        """A bar of a round length (at most :data:`SCALE_BAR_PX` pixels) at the bottom right."""
        pg, cam = self.pg, self.camera
        metres = nice_length(SCALE_BAR_PX / cam.scale)
        px = max(2, round(metres * cam.scale))
        label = canvas.text_surface(length_label(metres), "hud_text", HUD_FONT_PX - 2)
        w = max(px, label.get_width()) + 16
        h = label.get_height() + 18
        x0, y0 = cam.width - w - 8, cam.height - h - 8
        panel = pg.Surface((w, h), pg.SRCALPHA)
        panel.fill(PALETTE["hud_bg"])
        canvas.surface.blit(panel, (x0, y0))
        bar_y = y0 + h - 8
        white = resolve_color("hud_text")
        pg.draw.line(canvas.surface, white, (x0 + 8, bar_y), (x0 + 8 + px, bar_y), 3)
        for x in (x0 + 8, x0 + 8 + px):
            pg.draw.line(canvas.surface, white, (x, bar_y - 5), (x, bar_y + 1), 2)
        canvas.surface.blit(label, (x0 + 8 + (px - label.get_width()) // 2 if px > label.get_width() else x0 + 8,
                                    y0 + 3))

    def _help(self, canvas: PygameCanvas, rows: Sequence[tuple[str, str]], key: bool) -> None:
        """The help table and, beside it, the key of every marker and line."""
        panels = []
        if rows:
            panels.append(self._table_surface(canvas, rows))
        if key:
            panels.append(self._key_surface(canvas))
        gap = 12
        sw, sh = canvas.surface.get_size()
        total_w = sum(p.get_width() for p in panels) + gap * (len(panels) - 1)
        total_h = sum(p.get_height() for p in panels) + gap * (len(panels) - 1)
        if total_w <= sw - 16 or total_h > sh - 16:   # side by side (when they fit, or nothing else does)
            x = max(8, (sw - total_w) // 2)
            for p in panels:
                canvas.surface.blit(p, (x, max(8, (sh - p.get_height()) // 2)))
                x += p.get_width() + gap
        else:                                           # one above the other
            y = max(8, (sh - total_h) // 2)
            for p in panels:
                canvas.surface.blit(p, (max(8, (sw - p.get_width()) // 2), y))
                y += p.get_height() + gap

    def _table_surface(self, canvas: PygameCanvas, rows: Sequence[tuple[str, str]]) -> Any:
        pg = self.pg
        left = [canvas.text_surface(k, "bump_lit", HUD_FONT_PX) for k, _ in rows]
        right = [canvas.text_surface(v, "hud_text", HUD_FONT_PX) for _, v in rows]
        col = max(i.get_width() for i in left) + 16
        w = col + max(i.get_width() for i in right) + 24
        line_h = max(i.get_height() for i in left + right) + 3
        panel = pg.Surface((w, line_h * len(rows) + 16), pg.SRCALPHA)
        panel.fill((20, 22, 28, 225))
        for i, (a, b) in enumerate(zip(left, right)):
            y = 8 + i * line_h
            panel.blit(a, (12, y))
            panel.blit(b, (12 + col, y))
        return panel

    def _key_surface(self, canvas: PygameCanvas) -> Any:
        """The key: a glyph and a name per line kind and per event marker, on a light card
        (the markers' own background)."""
        pg = self.pg
        entries = key_entries(self.scene.sim)
        labels = [canvas.text_surface(label, "text", HUD_FONT_PX) for label, *_ in entries]
        title = canvas.text_surface("key", "text", HUD_FONT_PX)
        line_h = max(img.get_height() for img in labels + [title]) + 4
        glyph_w = 34
        w = glyph_w + max(img.get_width() for img in labels + [title]) + 28
        h = line_h * (len(entries) + 1) + 16
        card = pg.Surface((w, h), 0, 32)
        card.fill(PALETTE["free"])
        pg.draw.rect(card, PALETTE["border"], card.get_rect(), 2)
        card.blit(title, (12, 8))
        sub = PygameCanvas(card, self.camera, self.cache)
        for i, ((label, kind, color, size), img) in enumerate(zip(entries, labels)):
            y = 8 + (i + 1) * line_h
            cy = y + img.get_height() / 2
            gx = 12
            if kind in ("line", "dashed", "beam"):
                rgba = resolve_color(color)
                if kind == "dashed":
                    for a in range(0, glyph_w - 4, 10):
                        pg.draw.line(card, rgba, (gx + a, cy), (gx + min(a + 6, glyph_w - 4), cy), 2)
                else:
                    target = card if rgba[3] == 255 else None
                    if target is None:   # a translucent beam: blend it as the picture does
                        beam = pg.Surface((glyph_w - 4, 3), 0, 32)
                        beam.fill(rgba[:3])
                        beam.set_alpha(rgba[3])
                        card.blit(beam, (gx, cy - 1))
                    else:
                        pg.draw.line(card, rgba, (gx, cy), (gx + glyph_w - 4, cy), 2)
            else:
                sub.marker_px(gx + (glyph_w - 4) / 2, cy, kind, color=color, size=max(size, 9))
            card.blit(img, (12 + glyph_w, y))
        return card

    def _panel(self, canvas: PygameCanvas, lines: Sequence[tuple[str, str]], at: tuple[int, int]) -> None:
        """The HUD: its lines on a translucent dark panel."""
        pg = self.pg
        imgs = [canvas.text_surface(t, c, HUD_FONT_PX) for t, c in lines]
        w = max(i.get_width() for i in imgs) + 14
        h = sum(i.get_height() + 2 for i in imgs) + 10
        panel = pg.Surface((w, h), pg.SRCALPHA)
        panel.fill(PALETTE["hud_bg"])
        canvas.surface.blit(panel, at)
        y = at[1] + 5
        for img in imgs:
            canvas.surface.blit(img, (at[0] + 7, y))
            y += img.get_height() + 2

    def save(self, path: str | Path, surface: Any = None) -> Path:
        """Write the last frame (or ``surface``) as PNG; creates the folder."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        self.pg.image.save(surface if surface is not None else self.surface, str(path))
        return path

    def rgb(self, surface: Any = None) -> np.ndarray:
        """The frame as an ``(H, W, 3)`` uint8 array."""
        surf = surface if surface is not None else self.surface
        w, h = surf.get_size()
        return np.frombuffer(self.pg.image.tobytes(surf, "RGB"), dtype=np.uint8).reshape(h, w, 3)


def frame_size(world_size: tuple[float, float], long_side: int) -> tuple[int, int]:
    """An even-sized frame with the world's aspect ratio."""
    w, h = world_size
    if w >= h:
        size = (long_side, max(64, long_side * h / w))
    else:
        size = (max(64, long_side * w / h), long_side)
    return (int(round(size[0] / 2)) * 2, int(round(size[1] / 2)) * 2)


def render_screenshot(sim: Simulation, path: str | Path, at: float = 0.0,
                      size: tuple[int, int] | None = None, hud: bool = True, layers: Layers | None = None) -> Path:
    """Run ``sim`` headless to ``at`` simulated seconds (or its end) and save a PNG of it."""
    while sim.running and sim.t < at - 1e-9:
        sim.step()
    renderer = Renderer(sim, size or frame_size(sim.world.size, 800), layers=layers)
    renderer.render(hud=hud_lines(sim) if hud else None)
    return renderer.save(path)
