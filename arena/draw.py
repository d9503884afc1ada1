"""The draw protocol: a :class:`Scene` walks a Simulation and emits primitives to a canvas.

Drawing stays out of the core (STYLE.md): the simulation never imports a graphics
library. A :class:`Scene` reads a :class:`~arena.Simulation` and calls the methods of a
:class:`Canvas` -- polygons, circles, segments, ray fans, points, markers, text and
occupancy grids -- with geometry in world metres and *semantic* colours (``"obstacle"``,
``"robot"``, ``"bump_lit"``, or ``"#rrggbb"``). :mod:`arena.view` implements the canvas
with pygame; :class:`RecordingCanvas` keeps the calls for tests and other back ends.

What is drawn, and from where:

- map: the world rectangle in ``free``, bitmap cells and static obstacles in ``obstacle``;
- zones, movable objects, goals (a circle of the goal tolerance), trails (from the run's
  trajectories);
- sensors by their *reading type* (:mod:`arena.sensors.readings`), so new sensors show up
  without changes here: ``Scan`` as rays and hit points from the sensor's mount pose,
  ``Range`` as cones (params ``cone`` [rad], optional ``ring_radius``) out to the current
  range, ``Bump`` as switches at ``angles`` on the robot's perimeter, lit when pressed,
  ``GPSFix`` as a cross;
- robots: shape, heading, and wheels from the drive's general wheel model
  (``drive.wheel_model()``, McGough ch. 13) at the current steering and pod angles, so
  Ackermann steering, DDD pods and FWS axles turn on screen (a drive whose model uses
  virtual wheels may offer ``physical_wheels()`` instead; a free DDD pod keeps both wheels);
  wheels side by side with one heading are joined (an axle or pod); a selection ring and
  the name;
- controller events (``sim.events``): every event with ``x, y`` is a marker, every event
  with ``points`` a polyline (the latest one per robot and type: planned paths, m-lines).

>>> import arena
>>> sim = arena.load_text('''
... world: {size: [4, 3], obstacles: [{type: circle, center: [3, 1.5], radius: 0.3}]}
... robots:
...   - {name: r1, pose: [1, 1.5, 0], model: {shape: {type: circle, radius: 0.2},
...      drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.15}}}
... ''')
>>> canvas = RecordingCanvas()
>>> Scene(sim).draw(canvas)
>>> [c.args[0] for c in canvas.calls if c.kind == "circle" and c.kwargs["fill"] == "obstacle"]
[(3.0, 1.5)]
>>> Camera.fit((4, 3), 420, 320, margin=10).to_screen(0.0, 0.0)
(10.0, 310.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from .geometry import polygon_rings
from .sensors.readings import Bump, GPSFix, Range, Scan

if TYPE_CHECKING:  # pragma: no cover
    from .robot import Robot
    from .sim import Simulation

__all__ = ["PALETTE", "ROBOT_COLORS", "EVENT_STYLES", "Camera", "Canvas", "RecordingCanvas", "Call",
           "Layers", "Scene", "resolve_color", "robot_color", "hud_lines", "wheel_layout"]

RGBA = tuple[int, int, int, int]

# Semantic colours: the canvas resolves names through this table, so a theme is one dict.
PALETTE: dict[str, RGBA] = {
    "background": (46, 48, 56, 255),      # outside the world rectangle
    "free": (248, 248, 244, 255),
    "obstacle": (92, 94, 106, 255),
    "obstacle_edge": (52, 54, 64, 255),
    "border": (30, 32, 38, 255),
    "movable": (214, 176, 122, 255),
    "movable_edge": (140, 98, 52, 255),
    "zone": (70, 150, 255, 56),
    "zone_edge": (40, 110, 220, 255),
    "goal": (30, 160, 70, 255),
    "ray": (255, 150, 150, 255),
    "hit": (215, 30, 30, 255),
    "cone": (255, 170, 0, 70),
    "cone_edge": (220, 130, 0, 255),
    "cone_empty": (200, 170, 120, 255),
    "bump_off": (70, 70, 78, 255),
    "bump_lit": (255, 225, 0, 255),
    "contact": (255, 0, 200, 255),
    "wheel": (24, 24, 28, 255),
    "wheel_steered": (40, 40, 150, 255),
    "wheel_edge": (200, 200, 210, 255),
    "axle": (60, 60, 66, 255),
    "heading": (16, 16, 20, 255),
    "robot_edge": (20, 20, 24, 255),
    "selected": (255, 60, 160, 255),
    "gps": (0, 140, 140, 255),
    "event": (120, 120, 130, 255),
    "hit_point": (220, 20, 20, 255),
    "leave_point": (20, 160, 40, 255),
    "discontinuity": (255, 140, 0, 255),
    "local_minimum": (140, 60, 200, 255),
    "collision": (255, 110, 0, 255),
    "mode": (0, 120, 200, 255),
    "path": (0, 150, 150, 255),
    "m_line": (150, 80, 200, 255),
    "text": (20, 20, 24, 255),
    "hud_text": (240, 240, 240, 255),
    "hud_bg": (20, 22, 28, 190),
}

# Robot colours in order of the robots in the scenario (matplotlib's tab10, which the
# trajectory plots of arena.report use too, so pictures and the live view agree).
ROBOT_COLORS: tuple[str, ...] = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                                 "#e377c2", "#7f7f7f", "#bcbd22", "#17becf")

# event type -> (marker kind, colour); unknown types get ("o", "event").
EVENT_STYLES: dict[str, tuple[str, str]] = {
    "hit_point": ("x", "hit_point"),
    "leave_point": ("+", "leave_point"),
    "discontinuity": ("o", "discontinuity"),
    "local_minimum": ("v", "local_minimum"),
    "collision": ("o", "collision"),
    "mode": ("o", "mode"),
    "path": ("", "path"),
    "m_line": ("", "m_line"),
    "mline": ("", "m_line"),
}

_TOP_MARKERS = frozenset({"hit_point", "leave_point", "discontinuity", "local_minimum"})

_NAMED_CACHE: dict[str, RGBA] = {}


def resolve_color(color: str) -> RGBA:
    """RGBA of a palette name, ``#rrggbb[aa]`` or a matplotlib colour name.

    >>> resolve_color("obstacle"), resolve_color("#ff000080"), resolve_color("red")
    ((92, 94, 106, 255), (255, 0, 0, 128), (255, 0, 0, 255))
    """
    if color in PALETTE:
        return PALETTE[color]
    if color in _NAMED_CACHE:
        return _NAMED_CACHE[color]
    if color.startswith("#") and len(color) in (7, 9):
        vals = [int(color[i:i + 2], 16) for i in range(1, len(color), 2)]
        rgba = (vals[0], vals[1], vals[2], vals[3] if len(vals) == 4 else 255)
    else:
        from matplotlib.colors import to_rgba  # only for named colours given in YAML
        rgba = tuple(int(round(255 * c)) for c in to_rgba(color))  # type: ignore[assignment]
    _NAMED_CACHE[color] = rgba
    return rgba


def robot_color(robot: "Robot") -> str:
    """The robot's ``color`` from its YAML, else its place in :data:`ROBOT_COLORS`."""
    return robot.color or ROBOT_COLORS[robot.index % len(ROBOT_COLORS)]


def _shade(color: str, factor: float) -> str:
    """A lighter (factor > 1: towards white) or darker (factor < 1) hex colour."""
    r, g, b, _ = resolve_color(color)
    if factor >= 1.0:
        t = min(1.0, factor - 1.0)
        r, g, b = (int(c + (255 - c) * t) for c in (r, g, b))
    else:
        r, g, b = (int(c * factor) for c in (r, g, b))
    return f"#{r:02x}{g:02x}{b:02x}"


# camera ---------------------------------------------------------------------------------------
class Camera:
    """World metres <-> screen pixels: ``scale`` px/m about ``center``; y grows up in the world
    and down on the screen.

    >>> cam = Camera(200, 100, scale=10.0, center=(5.0, 5.0))
    >>> cam.to_screen(5.0, 5.0), cam.to_screen(6.0, 6.0)
    ((100.0, 50.0), (110.0, 40.0))
    >>> cam.zoom_at(2.0, 150, 50); cam.to_screen(10.0, 5.0)   # the point under the cursor stays
    (150.0, 50.0)
    >>> cam.pan(-20, 0); cam.to_screen(10.0, 5.0)
    (130.0, 50.0)
    """

    MIN_SCALE = 1e-3
    MAX_SCALE = 1e5

    def __init__(self, width: int, height: int, scale: float = 50.0,
                 center: tuple[float, float] = (0.0, 0.0)) -> None:
        self.width, self.height = int(width), int(height)
        self.scale = float(scale)
        self.center = (float(center[0]), float(center[1]))

    @classmethod
    def fit(cls, world_size: tuple[float, float], width: int, height: int, margin: float = 12.0) -> "Camera":
        """A camera showing the whole world rectangle with ``margin`` pixels around it."""
        w, h = float(world_size[0]), float(world_size[1])
        scale = min((width - 2 * margin) / max(w, 1e-9), (height - 2 * margin) / max(h, 1e-9))
        return cls(width, height, max(scale, cls.MIN_SCALE), (w / 2, h / 2))

    def key(self) -> tuple:
        """Hashable state: a cached drawing is valid while the key is unchanged."""
        return (self.width, self.height, self.scale, self.center)

    def to_screen(self, x: float, y: float) -> tuple[float, float]:
        return (self.width / 2 + (x - self.center[0]) * self.scale,
                self.height / 2 - (y - self.center[1]) * self.scale)

    def to_screen_array(self, pts: np.ndarray) -> np.ndarray:
        """``(N, 2)`` world points to ``(N, 2)`` screen points (floats)."""
        pts = np.asarray(pts, dtype=float).reshape(-1, 2)
        out = np.empty_like(pts)
        out[:, 0] = self.width / 2 + (pts[:, 0] - self.center[0]) * self.scale
        out[:, 1] = self.height / 2 - (pts[:, 1] - self.center[1]) * self.scale
        return out

    def to_world(self, sx: float, sy: float) -> tuple[float, float]:
        return (self.center[0] + (sx - self.width / 2) / self.scale,
                self.center[1] - (sy - self.height / 2) / self.scale)

    def zoom_at(self, factor: float, sx: float, sy: float) -> None:
        """Multiply the scale by ``factor`` keeping the world point under (sx, sy) fixed."""
        wx, wy = self.to_world(sx, sy)
        self.scale = min(self.MAX_SCALE, max(self.MIN_SCALE, self.scale * factor))
        self.center = (wx - (sx - self.width / 2) / self.scale, wy + (sy - self.height / 2) / self.scale)

    def pan(self, dx: float, dy: float) -> None:
        """Move the picture by (dx, dy) pixels (as a mouse drag does)."""
        self.center = (self.center[0] - dx / self.scale, self.center[1] + dy / self.scale)

    def resize(self, width: int, height: int) -> None:
        self.width, self.height = int(width), int(height)

    def visible_rect(self) -> tuple[float, float, float, float]:
        """World ``(xmin, ymin, xmax, ymax)`` on screen."""
        x0, y1 = self.to_world(0, 0)
        x1, y0 = self.to_world(self.width, self.height)
        return (x0, y0, x1, y1)


# canvas protocol --------------------------------------------------------------------------------
class Canvas:
    """What a Scene draws on. Geometry in world metres, widths and sizes in pixels.

    Every method does nothing here, so a back end implements only what it can show.
    """

    def polygon(self, points: Any, *, fill: str | None, outline: str | None = None, width: int = 1) -> None:
        """A closed polygon ``(N, 2)``."""

    def circle(self, center: tuple[float, float], radius: float, *, fill: str | None,
               outline: str | None = None, width: int = 1) -> None:
        """A disk of ``radius`` metres."""

    def segments(self, segs: np.ndarray, *, color: str, width: int = 1) -> None:
        """Independent segments ``(N, 4)``: x0, y0, x1, y1."""

    def fan(self, origin: tuple[float, float], ends: np.ndarray, *, color: str, width: int = 1) -> None:
        """Segments from one origin to each of ``ends`` ``(N, 2)`` (lidar rays)."""

    def polyline(self, points: np.ndarray, *, color: str, width: int = 1, closed: bool = False) -> None:
        """A connected line through ``points`` ``(N, 2)``."""

    def points(self, pts: np.ndarray, *, color: str, size: int = 2) -> None:
        """Square dots of ``size`` pixels at ``pts`` ``(N, 2)``."""

    def marker(self, x: float, y: float, kind: str, *, color: str, size: int = 6) -> None:
        """A screen-sized marker: ``"x"``, ``"+"``, ``"o"`` or ``"v"``."""

    def text(self, x: float, y: float, text: str, *, color: str = "text", size: int = 14) -> None:
        """Text centred at a world point."""

    def grid(self, cells: np.ndarray, origin: tuple[float, float], resolution: float, *,
             color: str) -> None:
        """Occupancy cells ``cells[iy, ix]`` (row 0 at the bottom) filled with ``color``."""


class Call(NamedTuple):
    """One recorded canvas call."""

    kind: str
    args: tuple
    kwargs: dict


class RecordingCanvas(Canvas):
    """A canvas that keeps every call (for tests and non-pygame back ends)."""

    def __init__(self) -> None:
        self.calls: list[Call] = []

    def of_kind(self, kind: str) -> list[Call]:
        return [c for c in self.calls if c.kind == kind]


def _recorder(name: str):
    def record(self: RecordingCanvas, *args: Any, **kwargs: Any) -> None:
        self.calls.append(Call(name, args, kwargs))
    record.__name__ = name
    return record


for _name in [n for n in vars(Canvas) if not n.startswith("_")]:
    setattr(RecordingCanvas, _name, _recorder(_name))


# geometry helpers -------------------------------------------------------------------------------
def _transform(points: np.ndarray, pose: tuple[float, float, float]) -> np.ndarray:
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    return np.column_stack((x + c * pts[:, 0] - s * pts[:, 1], y + s * pts[:, 0] + c * pts[:, 1]))


def _wedge(origin: tuple[float, float], heading: float, half: float, r: float, n: int = 10) -> np.ndarray:
    a = heading + np.linspace(-half, half, n)
    arc = np.column_stack((origin[0] + r * np.cos(a), origin[1] + r * np.sin(a)))
    return np.vstack(([origin], arc))


# the scene ----------------------------------------------------------------------------------------
@dataclass
class Layers:
    """Which parts of the picture to draw."""

    map: bool = True
    zones: bool = True
    movables: bool = True
    goals: bool = True
    trails: bool = True
    sensors: bool = True
    events: bool = True
    robots: bool = True
    labels: bool = True
    scan_style: str = "both"   # "rays", "points" or "both"
    max_markers: int = 2000    # newest event markers kept on screen


@dataclass
class _EventCache:
    seen: int = 0
    markers: list[tuple[float, float, str, str]] = field(default_factory=list)
    lines: dict[tuple[str, str], np.ndarray] = field(default_factory=dict)


class Scene:
    """Walks a Simulation and emits its picture to a :class:`Canvas`; reads, never writes.

    Args:
        sim: the simulation to draw (replace ``scene.sim`` after a reset).
        layers: what to draw (:class:`Layers`).
        selected: name of the highlighted robot.
    """

    def __init__(self, sim: "Simulation", layers: Layers | None = None, selected: str | None = None) -> None:
        self.sim = sim
        self.layers = layers or Layers()
        self.selected = selected
        self._events = _EventCache()
        self._events_of: int = id(sim)
        self._trails: dict[str, tuple[int, np.ndarray]] = {}
        self._perimeter: dict[tuple[str, tuple[float, ...]], np.ndarray] = {}

    def draw(self, canvas: Canvas) -> None:
        """The whole picture: the static map, then everything that moves."""
        self.draw_static(canvas)
        self.draw_dynamic(canvas)

    # static -----------------------------------------------------------------------------------
    def draw_static(self, canvas: Canvas) -> None:
        """The world rectangle, bitmap cells and static obstacles (unchanged during a run)."""
        world = self.sim.world
        w, h = world.size
        rect = np.array([[0, 0], [w, 0], [w, h], [0, h]], dtype=float)
        canvas.polygon(rect, fill="free")
        if not self.layers.map:
            return
        if world.bitmap is not None:
            grid = world.bitmap
            canvas.grid(grid.cells, grid.origin, grid.resolution, color="obstacle")
        for shape in world.static_shapes:
            shape.draw(canvas, fill="obstacle", outline="obstacle_edge")
        if world.border:
            canvas.polyline(rect, color="border", width=3, closed=True)

    # dynamic ----------------------------------------------------------------------------------
    def draw_dynamic(self, canvas: Canvas) -> None:
        """Zones, movables, goals, trails, sensors, events and robots, in that order."""
        sim, layers = self.sim, self.layers
        if layers.zones:
            for zone in sim.world.zones:
                for ring in polygon_rings(zone.geometry):
                    canvas.polygon(np.asarray(ring)[:-1], fill="zone", outline="zone_edge")
                if layers.labels:
                    c = zone.geometry.centroid
                    canvas.text(c.x, c.y, zone.name, color="zone_edge", size=13)
        if layers.movables:
            for m in sim.world.movables:
                for ring in polygon_rings(m.polygon()):
                    canvas.polygon(np.asarray(ring)[:-1], fill="movable", outline="movable_edge")
        if layers.goals:
            for robot in sim.robots:
                if robot.goal is not None:
                    color = robot_color(robot)
                    canvas.circle(tuple(robot.goal), sim.goal_tolerance, fill=None, outline=color, width=2)
                    canvas.marker(robot.goal[0], robot.goal[1], "+", color=color, size=8)
        if layers.trails:
            for robot in sim.robots:
                pts = self._trail(robot)
                if len(pts) >= 2:
                    canvas.polyline(pts, color=_shade(robot_color(robot), 1.45), width=2)
        if layers.sensors:
            for robot in sim.robots:
                self._draw_sensors(canvas, robot)
        if layers.events:
            self._draw_events(canvas)
        if layers.robots:
            for robot in sim.robots:
                self._draw_robot(canvas, robot)

    def _trail(self, robot: "Robot") -> np.ndarray:
        traj = self.sim.trajectories[robot.name]
        cached = self._trails.get(robot.name)
        if cached is None or cached[0] != len(traj) or len(traj) == traj.max_points:
            cached = (len(traj), traj.array()[:, 1:3])
            self._trails[robot.name] = cached
        pts = cached[1]
        x, y, _ = robot.pose
        return np.vstack((pts, [[x, y]])) if len(pts) else pts

    # sensors ------------------------------------------------------------------------------------
    def _draw_sensors(self, canvas: Canvas, robot: "Robot") -> None:
        for sensor in robot.sensors:   # Bump switches are drawn with the body, on top of it
            reading = sensor.reading
            if isinstance(reading, Scan):
                self._draw_scan(canvas, sensor, reading)
            elif isinstance(reading, Range):
                self._draw_range(canvas, sensor, reading)
            elif isinstance(reading, GPSFix) and reading.valid:
                canvas.marker(reading.x, reading.y, "x", color="gps", size=7)

    def _draw_scan(self, canvas: Canvas, sensor: Any, scan: Scan) -> None:
        ox, oy, _ = sensor.mount_pose()
        th = sensor.robot.pose[2]    # the reading's angles are in the body frame
        ranges = np.asarray(scan.ranges, dtype=float)
        hit = np.isfinite(ranges)
        if not hit.any():
            return
        a = th + scan.angles[hit]
        r = ranges[hit]
        ends = np.column_stack((ox + r * np.cos(a), oy + r * np.sin(a)))
        if self.layers.scan_style in ("rays", "both"):
            canvas.fan((ox, oy), ends, color="ray")
        if self.layers.scan_style in ("points", "both"):
            canvas.points(ends, color="hit", size=3)

    def _draw_range(self, canvas: Canvas, sensor: Any, reading: Range) -> None:
        ox, oy, _ = sensor.mount_pose()
        th = sensor.robot.pose[2]    # the reading's angles are in the body frame
        half = 0.5 * float(sensor.params.get("cone", 0.0) or 0.0)
        ring = float(sensor.params.get("ring_radius", 0.0) or 0.0)
        for angle, r in zip(np.asarray(reading.angles, dtype=float), np.asarray(reading.ranges, dtype=float)):
            a = th + angle
            start = (ox + ring * math.cos(a), oy + ring * math.sin(a))
            echo = bool(np.isfinite(r))
            reach = float(r) if echo else float(reading.range_max)
            if half > 0:
                wedge = _wedge(start, a, half, reach)
                canvas.polygon(wedge, fill="cone" if echo else None,
                               outline="cone_edge" if echo else "cone_empty")
            else:
                end = (start[0] + reach * math.cos(a), start[1] + reach * math.sin(a))
                canvas.segments(np.array([[*start, *end]]), color="cone_edge" if echo else "cone_empty", width=2)
            if echo:
                canvas.marker(start[0] + reach * math.cos(a), start[1] + reach * math.sin(a), "o",
                              color="cone_edge", size=4)

    def _draw_bump(self, canvas: Canvas, robot: "Robot", bump: Bump) -> None:
        key = (robot.name, tuple(bump.angles))
        local = self._perimeter.get(key)
        if local is None:
            local = np.array([robot.outline.perimeter_point(a) for a in bump.angles]).reshape(-1, 2)
            self._perimeter[key] = local
        pts = _transform(local, robot.pose)
        size = max(0.012, 0.16 * robot.radius)
        if bump.contact_point is not None:   # under the switches, which matter more
            canvas.marker(bump.contact_point[0], bump.contact_point[1], "x", color="contact", size=8)
        for (x, y), pressed in zip(pts, bump.pressed):
            canvas.circle((float(x), float(y)), size, fill="bump_lit" if pressed else "bump_off",
                          outline="robot_edge")

    # events -------------------------------------------------------------------------------------
    def _draw_events(self, canvas: Canvas) -> None:
        events = self.sim.events
        cache = self._events
        if self._events_of != id(self.sim) or len(events) < cache.seen:
            cache = self._events = _EventCache()
            self._events_of = id(self.sim)
        for ev in events[cache.seen:]:
            kind = str(ev.get("type", ""))
            marker, color = EVENT_STYLES.get(kind, ("o", "event"))
            if "points" in ev:
                pts = np.asarray(ev["points"], dtype=float).reshape(-1, 2)
                cache.lines[(str(ev.get("robot")), kind)] = pts
            elif "x" in ev and "y" in ev and marker:
                cache.markers.append((float(ev["x"]), float(ev["y"]), marker, color))
        cache.seen = len(events)
        if len(cache.markers) > self.layers.max_markers:
            del cache.markers[: len(cache.markers) - self.layers.max_markers]
        for (_, kind), pts in cache.lines.items():
            if len(pts) >= 2:
                canvas.polyline(pts, color=EVENT_STYLES.get(kind, ("", "path"))[1], width=2)
        # hit and leave points on top of the mode switches and collisions at the same spot
        for top in (False, True):
            for x, y, marker, color in cache.markers:
                if (color in _TOP_MARKERS) == top:
                    canvas.marker(x, y, marker, color=color, size=10 if top else 5)

    # robots -------------------------------------------------------------------------------------
    def _draw_robot(self, canvas: Canvas, robot: "Robot") -> None:
        pose = robot.pose
        color = robot_color(robot)
        if not robot.running:
            color = _shade(color, 1.5)
        if robot.name == self.selected:
            canvas.circle(pose[:2], robot.radius * 1.35, fill=None, outline="selected", width=2)
        robot.outline.draw(canvas, pose, fill=color, outline="robot_edge", width=2)
        self._draw_wheels(canvas, robot)   # over the body, as seen from below: the drive is the point
        x, y, th = pose
        front = robot.outline.perimeter_point(0.0)[0]
        canvas.segments(np.array([[x, y, x + front * math.cos(th), y + front * math.sin(th)]]),
                        color="heading", width=3)
        for sensor in robot.sensors:
            if isinstance(sensor.reading, Bump):
                self._draw_bump(canvas, robot, sensor.reading)   # on top of the body
        if self.layers.labels:
            canvas.text(x, y + robot.radius * 1.9, robot.name, color="text", size=13)

    def _draw_wheels(self, canvas: Canvas, robot: "Robot") -> None:
        wheels = wheel_layout(robot.drive)
        if not wheels:
            return
        pose = robot.pose
        for a, b in _wheel_pairs(wheels):    # axles, pods and steering beams under the wheels
            canvas.polyline(_transform(np.array([a[:2], b[:2]]), pose), color="axle", width=3)
        for x, y, heading, r, kind, gamma in wheels:
            half_w = max(0.3 * r, 0.008)
            box = np.array([[-r, -half_w], [r, -half_w], [r, half_w], [-r, half_w]])
            world = _transform(_transform(box, (x, y, heading)), pose)
            canvas.polygon(world, fill="wheel_steered" if kind in ("steered", "castor") else "wheel",
                           outline="wheel_edge")
            if kind == "swedish":   # the roller direction
                c, s = math.cos(gamma + math.pi / 2), math.sin(gamma + math.pi / 2)
                ends = np.array([[-0.8 * half_w * c, -0.8 * half_w * s], [0.8 * half_w * c, 0.8 * half_w * s]])
                canvas.polyline(_transform(_transform(ends, (x, y, heading)), pose), color="wheel_edge")


WheelPose = tuple[float, float, float, float, str, float]   # x, y, heading, radius, kind, gamma


def wheel_layout(drive: Any) -> list[WheelPose]:
    """Body-frame wheels of a drive: its general model (``wheel_model()``, McGough ch. 13) at the
    current steering and pod angles, else the fixed pair of a drive with ``axle_half_length``.

    >>> from arena.drives import DRIVES
    >>> d = DRIVES.get("differential")({"wheel_radius": 0.05, "axle_half_length": 0.15,
    ...                                 "max_wheel_speed": 20})
    >>> [(x, y) for x, y, *_ in wheel_layout(d)]
    [(0.0, -0.15), (0.0, 0.15)]
    """
    model = None
    physical = getattr(drive, "physical_wheels", None)   # a drive whose model has virtual wheels
    if callable(physical):
        model = (physical(),)
    else:
        hook = getattr(drive, "wheel_model", None)
        model = hook() if callable(hook) else None
    if model is not None:
        return [(float(w.x), float(w.y), float(w.heading), float(w.radius), str(w.kind), float(w.gamma))
                for w in model[0]]
    L = drive.params.get("axle_half_length")
    r = float(drive.params.get("wheel_radius", 0.05))
    if L is not None:
        return [(0.0, -float(L), 0.0, r, "fixed", 0.0), (0.0, float(L), 0.0, r, "fixed", 0.0)]
    return []


def _wheel_pairs(wheels: list[WheelPose]) -> list[tuple[WheelPose, WheelPose]]:
    """Wheels joined by a line: same heading side by side (an axle, a DDD pod, an FWS axle),
    or steered wheels abreast (an Ackermann beam)."""
    pairs = []
    for i, a in enumerate(wheels):
        for b in wheels[i + 1:]:
            dx, dy = b[0] - a[0], b[1] - a[1]
            same_heading = abs(math.remainder(a[2] - b[2], math.pi)) < 1e-6
            across = abs(dx * math.cos(a[2]) + dy * math.sin(a[2])) < 1e-6 * max(1.0, math.hypot(dx, dy))
            beam = a[4] == b[4] == "steered" and abs(dx) < 1e-9
            if (same_heading and across) or (beam and not same_heading):
                pairs.append((a, b))
    return pairs


# head-up display ------------------------------------------------------------------------------------
def hud_lines(sim: "Simulation", *, rtf: float | None = None, warp: float | None = None,
              paused: bool = False, selected: str | None = None, fps: float | None = None,
              teleop: bool = False) -> list[tuple[str, str]]:
    """The HUD as ``(text, colour)`` lines: time, speed, then one line per robot.

    >>> import arena
    >>> sim = arena.load_text('''
    ... world: {size: [4, 3]}
    ... robots:
    ...   - {name: r1, pose: [1, 1.5, 0], model: {shape: {type: circle, radius: 0.2},
    ...      drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.15}}}
    ... ''')
    >>> [text for text, _ in hud_lines(sim, warp=1.0, paused=True, selected="r1")]
    ['t = 0.00 s  x1  PAUSED', '> r1  running']
    """
    head = f"t = {sim.t:.2f} s"
    if warp is not None:
        head += "  x" + ("max" if math.isinf(warp) else f"{warp:g}")
    if rtf is not None:
        head += f"  (real {rtf:.2f}x)"
    if fps is not None:
        head += f"  {fps:.0f} fps"
    if paused:
        head += "  PAUSED"
    if not sim.running:
        head += "  FINISHED"
    lines = [(head, "hud_text")]
    for robot in sim.robots:
        mark = ">" if robot.name == selected else " "
        text = f"{mark} {robot.name}  {robot.status}"
        if robot.name in sim.scores:
            text += f"  score {sim.scores[robot.name]:g}"
        if robot.collisions:
            text += f"  hits {robot.collisions}"
        if robot.name in sim.teleop or (teleop and robot.name == selected):
            text += "  [teleop]"
        lines.append((text, _shade(robot_color(robot), 1.35)))
    others = {k: v for k, v in sim.scores.items() if k not in sim.robot_by_name}   # team scores
    if others:
        lines.append(("scores: " + ", ".join(f"{k} {v:g}" for k, v in others.items()), "hud_text"))
    if len(sim.ranking) > 1:
        lines.append(("ranking: " + " > ".join(sim.ranking), "hud_text"))
    return lines
