"""pygame live view and off-screen rendering: watch, steer and record any scenario.

The picture comes from :class:`arena.draw.Scene`; this module only implements its canvas
with pygame (:class:`PygameCanvas`), renders frames (:class:`Renderer`), runs the window
(:class:`ViewApp`); :mod:`arena.video` records videos with the same renderer and
``arena view`` (:mod:`arena.cli`) opens the window. pygame is imported lazily, so
``import arena.view`` works without pygame or a display; off-screen rendering needs no
display at all (SDL's dummy video driver).

The view only *reads* the simulation: the same seed gives the same trajectory with and
without it. Only teleoperation (``sim.teleop``), reset and pause/step change what runs.
The simulation keeps its own fixed step ``dt``; each frame advances it by the real time
elapsed times the time warp (as many steps as fit, within a wall-time budget per frame).

>>> import arena, arena.view
>>> sim = arena.load_text('''
... world: {size: [4, 3]}
... robots:
...   - {name: r1, pose: [1, 1.5, 0], model: {shape: {type: circle, radius: 0.2},
...      drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.15}}}
... ''')
>>> r = arena.view.Renderer(sim, size=(200, 150))
>>> r.render().get_size()
(200, 150)
"""

from __future__ import annotations

import math
import os
import sys
import time
from collections import deque
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .controller import Twist
from .draw import PALETTE, Camera, Canvas, Layers, Scene, hud_lines, resolve_color
from .errors import ArenaError, ConfigError
from .sim import Simulation

__all__ = ["Renderer", "PygameCanvas", "ViewApp", "render_screenshot", "KEY_BINDINGS",
           "WARPS", "ViewUnavailable", "PygameMissing", "display_problem"]

# Shown by `h` and in the README.
KEY_BINDINGS: tuple[tuple[str, str], ...] = (
    ("space", "pause / resume"),
    (".", "single physics step (pauses)"),
    ("+ / -", "time warp x0.25 ... max"),
    ("wheel", "zoom about the cursor"),
    ("drag", "pan"),
    ("f", "follow the selected robot"),
    ("Tab", "select the next robot (Shift: previous)"),
    ("arrows / WASD", "teleoperate the selected robot while held"),
    ("r", "reset (same seed)"),
    ("s", "save a screenshot (S drives backwards while teleoperating)"),
    ("h", "this help"),
    ("Esc", "quit"),
)

WARPS: tuple[float, ...] = (0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0, math.inf)
TELEOP_TURN_RATE = 1.5     # [rad/s] yaw rate while an arrow key is held
TELEOP_SPEED_FRACTION = 0.5  # of the drive's top speed

_INSTALL_HINT = "pygame is not installed: pip install -e '.[view]'"


class ViewUnavailable(ArenaError):
    """No display for a window; the CLI prints the message and exits 2."""


class PygameMissing(ViewUnavailable):
    """pygame is not installed; the CLI prints how to install it and exits 2."""


def _pygame():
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
    pg = _pygame()
    try:
        pg.display.init()
    except pg.error as exc:
        return f"no display available ({exc})"
    return None


# the pygame canvas ------------------------------------------------------------------------------
class PygameCanvas(Canvas):
    """Implements the :class:`arena.draw.Canvas` protocol on a pygame Surface."""

    def __init__(self, surface: Any, camera: Camera, cache: dict | None = None) -> None:
        self.pg = _pygame()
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


# frames ------------------------------------------------------------------------------------------
class Renderer:
    """Draws a Simulation into a pygame Surface; works off-screen (no display needed).

    The static map is drawn once per camera position and reused; everything else is drawn
    every frame. ``renderer.camera`` zooms and pans; ``renderer.scene`` picks the layers.
    """

    def __init__(self, sim: Simulation, size: tuple[int, int] = (800, 800), *,
                 layers: Layers | None = None, selected: str | None = None, camera: Camera | None = None) -> None:
        self.pg = _pygame()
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


def _frame_size(world_size: tuple[float, float], long_side: int) -> tuple[int, int]:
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
    renderer = Renderer(sim, size or _frame_size(sim.world.size, 800))
    renderer.render(hud=hud_lines(sim) if hud else None)
    return renderer.save(path)


# the window ---------------------------------------------------------------------------------------
class ViewApp:
    """The live view: a resizable window, key and mouse controls, the simulation loop.

    Drive it with :meth:`run`, or from a script or test with :meth:`handle_event` and
    :meth:`tick` (which takes the real time elapsed, so stepping is reproducible).

    Args:
        sim: the simulation to show.
        size: initial window size [px].
        speed: initial time warp (simulated seconds per real second; ``inf``: as fast as possible).
        follow: name of a robot to select and follow.
        screenshot_dir: where ``s`` saves PNGs.
        close_at_end: leave the loop when the run has finished.
    """

    def __init__(self, sim: Simulation, *, size: tuple[int, int] = (960, 720), speed: float = 1.0,
                 follow: str | None = None, screenshot_dir: str | Path = ".", close_at_end: bool = False,
                 max_step_wall: float = 0.05) -> None:
        self.pg = _pygame()
        if not speed > 0:
            raise ConfigError(f"expected a time warp > 0, found {speed}", key="--speed")
        if follow is not None and follow not in sim.robot_by_name:
            raise ConfigError(f"no robot named {follow!r} (robots: {', '.join(sim.robot_by_name)})",
                              key="--follow")
        self.sim = sim
        self.renderer = Renderer(sim, size, selected=follow or (sim.robots[0].name if sim.robots else None))
        self.warp = float(speed)
        self.paused = False
        self.following = follow is not None
        self.show_help = False
        self.quit = False
        self.close_at_end = close_at_end
        self.max_step_wall = max_step_wall
        self.screenshot_dir = Path(screenshot_dir)
        self.screenshots: list[Path] = []
        self.held: set[str] = set()
        self.message = ("", 0.0)
        self.screen = None
        self._budget = 0.0
        self._dragging = False
        self._history: deque[tuple[float, float]] = deque(maxlen=90)
        self._fps: deque[float] = deque(maxlen=30)

    # selection ---------------------------------------------------------------------------------
    @property
    def selected(self) -> str | None:
        return self.renderer.scene.selected

    @selected.setter
    def selected(self, name: str | None) -> None:
        self.renderer.scene.selected = name

    # window ------------------------------------------------------------------------------------
    def open(self) -> None:
        """Open the window (raises ViewUnavailable without a display)."""
        problem = display_problem()
        if problem is not None:
            raise ViewUnavailable(problem)
        pg = self.pg
        self.screen = pg.display.set_mode((self.renderer.camera.width, self.renderer.camera.height), pg.RESIZABLE)
        pg.display.set_caption(f"arena - {self.sim.name} (seed {self.sim.seed})  h: help")

    def run(self) -> None:
        """The event loop, until Esc, closing the window, or the end with ``close_at_end``."""
        if self.screen is None:
            self.open()
        pg = self.pg
        clock = pg.time.Clock()
        clock.tick()
        try:
            while not self.quit:
                real_dt = clock.tick(120) / 1000.0
                for event in pg.event.get():
                    self.handle_event(event)
                self.tick(real_dt)
                pg.display.flip()
                if self.close_at_end and not self.sim.running:
                    self.quit = True
        finally:
            pg.display.quit()

    # input ----------------------------------------------------------------------------------------
    _TELEOP_KEYS = {"up": "fwd", "w": "fwd", "down": "back", "left": "left", "a": "left",
                    "right": "right", "d": "right"}

    def handle_event(self, event: Any) -> None:
        """Apply one pygame event (key, mouse, resize, quit)."""
        pg = self.pg
        if event.type == pg.QUIT:
            self.quit = True
        elif event.type == pg.KEYDOWN:
            self._key_down(event)
        elif event.type == pg.KEYUP:
            name = pg.key.name(event.key)
            if name in self._TELEOP_KEYS or (name == "s" and "s" in self.held):
                self.held.discard(name)
                self._update_teleop()
        elif event.type == pg.MOUSEWHEEL:
            pos = getattr(event, "pos", None) or pg.mouse.get_pos()
            self.renderer.camera.zoom_at(1.2 ** event.y, *pos)
        elif event.type == pg.MOUSEBUTTONDOWN and event.button == 1:
            self._dragging = True
        elif event.type == pg.MOUSEBUTTONUP and event.button == 1:
            self._dragging = False
        elif event.type == pg.MOUSEMOTION and self._dragging:
            self.following = False
            self.renderer.camera.pan(*event.rel)
        elif event.type in (pg.VIDEORESIZE, getattr(pg, "WINDOWSIZECHANGED", -1)):
            size = getattr(event, "size", None) or (event.x, event.y)
            self.renderer.camera.resize(*size)
            if self.screen is not None:
                self.screen = pg.display.get_surface() or self.screen

    def _key_down(self, event: Any) -> None:
        pg = self.pg
        key, name = event.key, pg.key.name(event.key)
        if key == pg.K_ESCAPE:
            self.quit = True
        elif key == pg.K_SPACE:
            self.paused = not self.paused
        elif key in (pg.K_PERIOD, pg.K_KP_PERIOD):
            self.paused = True
            if self.sim.running:
                self.sim.step()
        elif key in (pg.K_PLUS, pg.K_EQUALS, pg.K_KP_PLUS):
            self.warp = next((w for w in WARPS if w > self.warp), WARPS[-1])
        elif key in (pg.K_MINUS, pg.K_KP_MINUS):
            self.warp = next((w for w in reversed(WARPS) if w < self.warp), WARPS[0])
        elif key == pg.K_TAB:
            self._select_next(-1 if event.mod & pg.KMOD_SHIFT else 1)
        elif key == pg.K_f:
            self.following = not self.following
        elif key == pg.K_h:
            self.show_help = not self.show_help
        elif key == pg.K_r:
            self.reset()
        elif name in self._TELEOP_KEYS or (name == "s" and self.held):
            self.held.add(name)   # S reverses only while another teleop key is held
            self._update_teleop()
        elif key == pg.K_s:
            self.screenshot()

    def _select_next(self, direction: int) -> None:
        names = [r.name for r in self.sim.robots]
        if not names:
            return
        self._release_teleop()
        i = names.index(self.selected) if self.selected in names else -direction
        self.selected = names[(i + direction) % len(names)]

    def _release_teleop(self) -> None:
        if self.selected is not None:
            self.sim.teleop.pop(self.selected, None)
        self.held.clear()

    def teleop_twist(self) -> Any:
        """The Twist the held keys ask for, or None when no teleop key is held."""
        actions = {self._TELEOP_KEYS.get(k, "back" if k == "s" else "") for k in self.held}
        if not actions - {""}:
            return None
        robot = self.sim.robot_by_name[self.selected]
        try:
            v_max = TELEOP_SPEED_FRACTION * robot.drive.max_speed()
        except NotImplementedError:
            v_max = 0.5
        fwd = ("fwd" in actions) - ("back" in actions)
        turn = ("left" in actions) - ("right" in actions)
        return Twist(v=fwd * v_max, omega=turn * TELEOP_TURN_RATE)

    def _update_teleop(self) -> None:
        if self.selected is None:
            return
        twist = self.teleop_twist()
        if twist is None:
            self.sim.teleop.pop(self.selected, None)
        else:
            self.sim.teleop[self.selected] = twist

    # actions -------------------------------------------------------------------------------------
    def reset(self) -> None:
        """Reload the scenario with the same seed (camera and selection are kept)."""
        self.held.clear()
        self.sim = Simulation(self.sim.cfg, seed=self.sim.seed)
        selected = self.selected
        self.renderer.sim = self.sim
        self.selected = selected if selected in self.sim.robot_by_name else None
        self._budget = 0.0
        self._history.clear()
        self._say("reset")

    def screenshot(self, path: str | Path | None = None) -> Path:
        """Save the current frame as PNG (default: ``<scenario>-t<time>.png`` in screenshot_dir)."""
        if path is None:
            stem = f"{self.sim.name}-t{self.sim.t:08.2f}".replace(" ", "_")
            path = self.screenshot_dir / f"{stem}.png"
            n = 1
            while path.exists():
                path = self.screenshot_dir / f"{stem}-{n}.png"
                n += 1
        surface = self.screen if self.screen is not None else self.renderer.surface
        self.renderer.render(surface, hud=self._hud())
        saved = self.renderer.save(path, surface)
        self.screenshots.append(saved)
        self._say(f"saved {saved}")
        return saved

    def _say(self, text: str, seconds: float = 2.5) -> None:
        self.message = (text, time.perf_counter() + seconds)

    # simulation and frames --------------------------------------------------------------------------
    def advance(self, real_dt: float) -> int:
        """Step the simulation for ``real_dt`` real seconds at the current warp; returns the steps."""
        sim = self.sim
        if self.paused or not sim.running:
            self._budget = 0.0
            return 0
        start = time.perf_counter()
        steps = 0
        if math.isinf(self.warp):
            while sim.running and time.perf_counter() - start < self.max_step_wall:
                sim.step()
                steps += 1
        else:
            self._budget += real_dt * self.warp
            want = int(self._budget / sim.dt + 1e-9)
            while steps < want and sim.running:
                sim.step()
                steps += 1
                if time.perf_counter() - start > self.max_step_wall:
                    break   # the machine cannot keep up: drop the backlog, show the real rate
            self._budget = 0.0 if steps < want else self._budget - steps * sim.dt
        return steps

    def tick(self, real_dt: float) -> None:
        """One frame: advance the simulation, follow the robot, draw."""
        self.advance(real_dt)
        now = time.perf_counter()
        self._history.append((now, self.sim.t))
        if real_dt > 0:
            self._fps.append(real_dt)
        if self.following and self.selected in self.sim.robot_by_name:
            x, y, _ = self.sim.robot_by_name[self.selected].pose
            self.renderer.camera.center = (x, y)
        surface = self.screen if self.screen is not None else self.renderer.surface
        overlay = None
        if self.show_help:
            overlay = [("key", "action")] + list(KEY_BINDINGS)
        self.renderer.render(surface, hud=self._hud(), overlay=overlay)

    def real_time_factor(self) -> float | None:
        if len(self._history) < 2:
            return None
        (w0, t0), (w1, t1) = self._history[0], self._history[-1]
        return (t1 - t0) / (w1 - w0) if w1 > w0 else None

    def _hud(self) -> list[tuple[str, str]]:
        fps = len(self._fps) / sum(self._fps) if self._fps and sum(self._fps) > 0 else None
        lines = hud_lines(self.sim, rtf=self.real_time_factor(), warp=self.warp, paused=self.paused,
                          selected=self.selected, fps=fps)
        if self.following and self.selected:
            lines[0] = (lines[0][0] + f"  following {self.selected}", lines[0][1])
        text, until = self.message
        if text and time.perf_counter() < until:
            lines.append((text, "hud_text"))
        return lines
