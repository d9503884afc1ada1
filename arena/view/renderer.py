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

from ..draw import PALETTE, Camera, Layers, Scene, hud_lines
from ..sim import Simulation
from .canvas import PygameCanvas, pygame_module

__all__ = ["Renderer", "render_screenshot", "frame_size"]


class Renderer:
    """Draws a Simulation into a pygame Surface; works off-screen (no display needed).

    The static map is drawn once per camera position and reused; everything else is drawn
    every frame. ``renderer.camera`` zooms and pans; ``renderer.scene`` picks the layers.
    """

    def __init__(self, sim: Simulation, size: tuple[int, int] = (800, 800), *,
                 layers: Layers | None = None, selected: str | None = None, camera: Camera | None = None) -> None:
        self.pg = pygame_module()
        self.scene = Scene(sim, layers, selected)
        self.camera = camera or Camera.fit(sim.world.size, *size)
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

    def render(self, target: Any = None, hud: Sequence[tuple[str, str]] | None = None,
               overlay: Sequence[tuple[str, str]] | None = None) -> Any:
        """Draw a frame on ``target`` (default: the renderer's own surface) and return it."""
        target = target if target is not None else self.surface
        if tuple(target.get_size()) != (self.camera.width, self.camera.height):
            self.camera.resize(*target.get_size())
        key = (self.camera.key(), id(self.scene.sim))
        if key != self._static_key or self._static is None:
            if self._static is None or self._static.get_size() != target.get_size():
                self._static = self.pg.Surface(target.get_size(), 0, 32)
            self._static.fill(PALETTE["background"])
            self.scene.draw_static(PygameCanvas(self._static, self.camera, self.cache))
            self._static_key = key
        target.blit(self._static, (0, 0))
        canvas = PygameCanvas(target, self.camera, self.cache)
        self.scene.draw_dynamic(canvas)
        if hud:
            self._panel(canvas, hud, (8, 8))
        if overlay:
            self._table(canvas, overlay)
        return target

    def _table(self, canvas: PygameCanvas, rows: Sequence[tuple[str, str]]) -> None:
        """A centred two-column panel (the help: key, what it does)."""
        pg = self.pg
        left = [canvas.text_surface(k, "bump_lit", 15) for k, _ in rows]
        right = [canvas.text_surface(v, "hud_text", 15) for _, v in rows]
        col = max(i.get_width() for i in left) + 16
        w = col + max(i.get_width() for i in right) + 24
        line_h = max(i.get_height() for i in left + right) + 3
        h = line_h * len(rows) + 16
        sw, sh = canvas.surface.get_size()
        x0, y0 = max(8, (sw - w) // 2), max(8, (sh - h) // 2)
        panel = pg.Surface((w, h), pg.SRCALPHA)
        panel.fill((20, 22, 28, 225))
        canvas.surface.blit(panel, (x0, y0))
        for i, (a, b) in enumerate(zip(left, right)):
            y = y0 + 8 + i * line_h
            canvas.surface.blit(a, (x0 + 12, y))
            canvas.surface.blit(b, (x0 + 12 + col, y))

    def _panel_size(self, canvas: PygameCanvas, lines: Sequence[tuple[str, str]]) -> tuple[int, int]:
        imgs = [canvas.text_surface(t, c, 14) for t, c in lines]
        return (max(i.get_width() for i in imgs) + 12, sum(i.get_height() + 2 for i in imgs) + 10)

    def _panel(self, canvas: PygameCanvas, lines: Sequence[tuple[str, str]], at: tuple[int, int]) -> None:
        pg = self.pg
        imgs = [canvas.text_surface(t, c, 14) for t, c in lines]
        w, h = self._panel_size(canvas, lines)
        panel = pg.Surface((w, h), pg.SRCALPHA)
        panel.fill(PALETTE["hud_bg"])
        canvas.surface.blit(panel, at)
        y = at[1] + 5
        for img in imgs:
            canvas.surface.blit(img, (at[0] + 6, y))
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
                      size: tuple[int, int] | None = None, hud: bool = True) -> Path:
    """Run ``sim`` headless to ``at`` simulated seconds (or its end) and save a PNG of it."""
    while sim.running and sim.t < at - 1e-9:
        sim.step()
    renderer = Renderer(sim, size or frame_size(sim.world.size, 800))
    renderer.render(hud=hud_lines(sim) if hud else None)
    return renderer.save(path)
