"""The live view's window: watch, steer and record any scenario (``arena view``).

:class:`ViewApp` runs the window: key and mouse controls (:data:`KEY_BINDINGS`), time warp,
following a robot, teleoperation, reset and screenshots; the frames come from
:class:`~arena.view.renderer.Renderer`.

The view only *reads* the simulation: the same seed gives the same trajectory with and
without it. Only teleoperation (``sim.teleop``), reset and pause/step change what runs.
The simulation keeps its own fixed step ``dt``; each frame advances it by the real time
elapsed times the time warp (as many steps as fit, within a wall-time budget per frame).
"""

from __future__ import annotations

import math
import time
from collections import deque
from pathlib import Path
from typing import Any

from ..controller import Twist
from ..draw import Layers, hud_lines
from ..errors import ConfigError
from ..sim import Simulation
from .canvas import ViewUnavailable, display_problem, pygame_module
from .renderer import Renderer

__all__ = ["ViewApp", "KEY_BINDINGS", "LAYER_KEYS", "WARPS"]

# Shown by `h` and in the README.
KEY_BINDINGS: tuple[tuple[str, str], ...] = (
    ("space", "pause / resume"),
    (".", "single physics step (pauses)"),
    ("+ / -", "time warp x0.25 ... max"),
    ("wheel", "zoom about the cursor"),
    ("drag", "pan"),
    ("f", "follow the selected robot"),
    ("Tab", "select the next robot (Shift: previous)"),
    ("arrows / WASD", "drive the selected robot while held"),
    ("r", "reset (same seed)"),
    ("s", "screenshot (with a drive key held: back)"),
    ("h", "this help and the key"),
    ("t b e z", "trails, beams, events, zones on/off"),
    ("g k l i m", "grid, scale bar, labels, HUD, map on/off"),
    ("o x p u", "movable objects, goals, starts, robots on/off"),
    ("Esc", "quit"),
)

#: key -> the layer it switches on and off (:class:`arena.draw.Layers`)
LAYER_KEYS: dict[str, str] = {"t": "trails", "b": "sensors", "e": "events", "z": "zones", "g": "grid",
                              "k": "scale", "l": "labels", "i": "hud", "m": "map", "o": "movables", "x": "goals",
                              "p": "starts", "u": "robots"}

WARPS: tuple[float, ...] = (0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0, math.inf)
TELEOP_TURN_RATE = 1.5     # [rad/s] yaw rate while an arrow key is held
TELEOP_SPEED_FRACTION = 0.5  # of the drive's top speed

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
        layers: what to draw (:class:`arena.draw.Layers`; keys :data:`LAYER_KEYS` toggle them).
    """

    def __init__(self, sim: Simulation, *, size: tuple[int, int] = (960, 720), speed: float = 1.0,
                 follow: str | None = None, screenshot_dir: str | Path = ".", close_at_end: bool = False,
                 max_step_wall: float = 0.05, layers: Layers | None = None) -> None:
        self.pg = pygame_module()
        if not speed > 0:
            raise ConfigError(f"expected a time warp > 0, found {speed}", key="--speed")
        if follow is not None and follow not in sim.robot_by_name:
            raise ConfigError(f"no robot named {follow!r} (robots: {', '.join(sim.robot_by_name)})",
                              key="--follow")
        self.sim = sim
        self.renderer = Renderer(sim, size, layers=layers,
                                 selected=follow or (sim.robots[0].name if sim.robots else None))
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
        elif name in LAYER_KEYS:
            layer = LAYER_KEYS[name]
            state = self.renderer.layers.toggle(layer)
            self._say(f"{layer} {'on' if state else 'off'}")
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
        self.sim = Simulation(self.sim.scenario, seed=self.sim.seed)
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
        self.renderer.render(surface, hud=self._hud(), overlay=overlay, key=self.show_help)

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
