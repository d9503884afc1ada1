"""The scene: what a picture of a Simulation shows, as calls of the canvas protocol.

Drawing stays out of the core: the simulation never imports a graphics library. A
:class:`Scene` reads a :class:`~arena.Simulation` and calls the methods of a
:class:`Canvas` -- polygons, circles, segments, ray fans, points, markers, text and
occupancy grids -- with geometry in world metres and *semantic* colours (``"obstacle"``,
``"robot"``, ``"bump_lit"``, or ``"#rrggbb"``; :mod:`arena.draw.style`). The live view
(:mod:`arena.view`) implements the canvas with pygame, the reports with matplotlib
(:mod:`arena.report.canvas`); :class:`~arena.draw.canvas.RecordingCanvas` keeps the calls.

What is drawn, and from where:

- map: the world rectangle in ``free``, bitmap cells and static obstacles in ``obstacle``;
- zones, movable objects and moving obstacles (``moving``), every goal of a robot (a star in
  its colour, numbered when there are several; the current one in a circle of the goal
  tolerance), trails (from the run's trajectories, in the robot's colour, above the beams);
- sensors of running robots (a finished robot draws none) by their *reading type* (:mod:`arena.sensors.readings`), so new sensors show up
  without changes here: ``Scan`` as thin translucent rays in the robot's colour and hit
  dots from the sensor's mount pose,
  ``Range`` as cones (params ``cone`` [rad], optional ``ring_radius``) out to the current
  range, ``Bump`` as switches at ``angles`` on the robot's perimeter, lit when pressed,
  ``GPSFix`` as a cross;
- robots: shape, heading, and wheels from the drive's general wheel model
  (``drive.wheel_model()``, McGough ch. 13) at the current steering and pod angles, so
  Ackermann steering, DDD pods and FWS axles turn on screen (a drive whose model uses
  virtual wheels may offer ``physical_wheels()`` instead; a free DDD pod keeps both wheels);
  wheels side by side with one heading are joined (an axle or pod); a selection ring and
  the name;
- controller events (``sim.events``): every event with ``x, y`` is the marker of its kind
  (:data:`~arena.draw.style.EVENT_STYLES`), every event with ``points`` a dashed line (the
  latest one per robot and type): a planned path in the robot's colour with its waypoints,
  an m-line in grey.

>>> import arena
>>> sim = arena.load_text('''
... world: {size: [4, 3], obstacles: [{type: circle, center: [3, 1.5], radius: 0.3}]}
... robots:
...   - {name: r1, pose: [1, 1.5, 0], model: {shape: {type: circle, radius: 0.2},
...      drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.15}}}
... ''')
>>> from arena.draw import RecordingCanvas
>>> canvas = RecordingCanvas()
>>> Scene(sim).draw(canvas)
>>> [c.args[0] for c in canvas.calls if c.kind == "circle" and c.kwargs["fill"] == "obstacle"]
[(3.0, 1.5)]
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..geometry import body_to_world_array, polygon_rings
from ..sensors.readings import Bump, GPSFix, Range, Scan
from .canvas import Canvas
from .layers import Layers
from .style import GOAL_MARK, LABEL_FONT_PX, WAYPOINT_MARK, beam_color, contrast_text, event_mark, robot_color, shade
from .wheels import wheel_layout, wheel_pairs

if TYPE_CHECKING:  # pragma: no cover
    from ..robot import Robot
    from ..sim import Simulation

__all__ = ["Layers", "Scene", "draw_path"]


#: a planned path with at most this many vertices shows them as waypoints
MAX_WAYPOINTS = 60


def _wedge(origin: tuple[float, float], heading: float, half: float, r: float, n: int = 10) -> np.ndarray:
    a = heading + np.linspace(-half, half, n)
    arc = np.column_stack((origin[0] + r * np.cos(a), origin[1] + r * np.sin(a)))
    return np.vstack(([origin], arc))


@dataclass
class _EventCache:
    seen: int = 0
    markers: list[tuple[float, float, str]] = field(default_factory=list)    # x, y, kind
    lines: dict[tuple[str, str], np.ndarray] = field(default_factory=dict)   # (robot, kind) -> points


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
        x0, y0, x1, y1 = world.bounds
        rect = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)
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
        """Zones, movables, goals, starts, sensors, trails, events and robots, in that order:
        trails and markers stay above the beams, robots above everything. Finished robots
        draw no sensors."""
        sim, layers = self.sim, self.layers
        if layers.zones:
            for zone in sim.world.zones:
                for ring in polygon_rings(zone.geometry):
                    canvas.polygon(np.asarray(ring)[:-1], fill="zone", outline="zone_edge")
                if layers.labels:   # under the zone: a goal marker often sits in its middle
                    c = zone.geometry.centroid
                    canvas.text(c.x, zone.geometry.bounds[1], zone.name, color="zone_edge", size=LABEL_FONT_PX,
                                anchor="below")
        if layers.movables:
            moving = {id(m) for m in getattr(sim.world, "moving", ())}
            for m in sim.world.movables:   # pushable objects, and obstacles a behaviour moves
                fill = "moving" if id(m) in moving else "movable"
                for ring in polygon_rings(m.polygon()):
                    canvas.polygon(np.asarray(ring)[:-1], fill=fill, outline=fill + "_edge")
        if layers.goals:
            for robot in sim.robots:
                self._draw_goals(canvas, robot)
        if layers.starts:
            for robot in sim.robots:
                canvas.marker(robot.start.x, robot.start.y, "o", color=robot_color(robot), size=6)
        if layers.sensors:
            hits: list[tuple[np.ndarray, str]] = []   # every robot's rays first, then the hit dots:
            for robot in sim.robots:                  # the translucent rays blend in one layer
                if robot.running:
                    self._draw_sensors(canvas, robot, hits)
            for ends, color in hits:
                canvas.points(ends, color=color, size=3)
        if layers.trails:
            for robot in sim.robots:
                pts = self._trail(robot)
                if len(pts) >= 2:
                    canvas.polyline(pts, color=robot_color(robot), width=2)
        if layers.events:
            self._draw_events(canvas)
        if layers.robots:
            for robot in sim.robots:
                self._draw_robot(canvas, robot)
        canvas.flush()

    def _draw_goals(self, canvas: Canvas, robot: "Robot") -> None:
        """Every goal of the robot as a star in its colour, the current one in a circle of the
        goal tolerance; several goals are numbered in the order they are reached."""
        goals = [tuple(g) for g in robot.goals]
        if robot.goal is not None and tuple(robot.goal) not in goals:   # a goal set by hand
            goals = [tuple(robot.goal)]
        color = robot_color(robot)
        if robot.goal is not None:
            canvas.circle(tuple(robot.goal), self.sim.goal_tolerance, fill=None, outline=color, width=2)
        for k, (gx, gy) in enumerate(goals):
            canvas.marker(gx, gy, GOAL_MARK.marker, color=color, size=GOAL_MARK.size)
            if len(goals) > 1 and self.layers.labels:   # beside the star, never on it
                canvas.text(gx + self.sim.goal_tolerance, gy, str(k + 1), color=color, size=LABEL_FONT_PX,
                            anchor="right")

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
    def _draw_sensors(self, canvas: Canvas, robot: "Robot", hits: list[tuple[np.ndarray, str]]) -> None:
        for sensor in robot.sensors:   # Bump switches are drawn with the body, on top of it
            reading = sensor.reading
            if isinstance(reading, Scan):
                self._draw_scan(canvas, sensor, reading, hits)
            elif isinstance(reading, Range):
                self._draw_range(canvas, sensor, reading)
            elif isinstance(reading, GPSFix) and reading.valid:
                canvas.marker(reading.x, reading.y, "x", color="gps", size=7)

    def _draw_scan(self, canvas: Canvas, sensor: Any, scan: Scan, hits: list[tuple[np.ndarray, str]]) -> None:
        ox, oy, _ = sensor.mount_pose()
        th = sensor.robot.pose[2]    # the reading's angles are in the body frame
        ranges = np.asarray(scan.ranges, dtype=float)
        hit = np.isfinite(ranges)
        if not hit.any():
            return
        a = th + scan.angles[hit]
        r = ranges[hit]
        ends = np.column_stack((ox + r * np.cos(a), oy + r * np.sin(a)))
        color = robot_color(sensor.robot)   # whose beams are whose: each robot's own colour
        if self.layers.scan_style in ("rays", "both"):
            rays = ends
            cap = self.layers.max_rays
            if cap and len(ends) > cap:
                rays = ends[np.linspace(0, len(ends) - 1, cap).round().astype(int)]
            canvas.fan((ox, oy), rays, color=beam_color(color), width=1)
        if self.layers.scan_style in ("points", "both"):
            hits.append((ends, shade(color, 0.8)))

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
        pts = body_to_world_array(robot.pose, local)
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
            if "points" in ev:
                pts = np.asarray(ev["points"], dtype=float).reshape(-1, 2)
                cache.lines[(str(ev.get("robot")), kind)] = pts
            elif "x" in ev and "y" in ev and event_mark(kind).marker:
                cache.markers.append((float(ev["x"]), float(ev["y"]), kind))
        cache.seen = len(events)
        if len(cache.markers) > self.layers.max_markers:
            del cache.markers[: len(cache.markers) - self.layers.max_markers]
        colors = {r.name: robot_color(r) for r in self.sim.robots}
        for (robot, kind), pts in cache.lines.items():
            if len(pts) >= 2:
                draw_path(canvas, pts, kind, colors.get(robot))
        # hit and leave points on top of the mode switches and collisions at the same spot
        for top in (False, True):
            for x, y, kind in cache.markers:
                mark = event_mark(kind)
                if mark.top == top:
                    canvas.marker(x, y, mark.marker, color=mark.color, size=mark.size)

    # robots -------------------------------------------------------------------------------------
    def _draw_robot(self, canvas: Canvas, robot: "Robot") -> None:
        pose = robot.pose
        color = robot_color(robot)
        if not robot.running:
            color = shade(color, 1.5)
        if robot.name == self.selected:
            canvas.circle(pose[:2], robot.radius * 1.35, fill=None, outline="selected", width=2)
        robot.outline.draw(canvas, pose, fill=color, outline="robot_edge", width=2)
        self._draw_wheels(canvas, robot)   # over the body, as seen from below: the drive is the point
        x, y, th = pose
        front = robot.outline.perimeter_point(0.0)[0]
        canvas.segments(np.array([[x, y, x + front * math.cos(th), y + front * math.sin(th)]]),
                        color="heading" if contrast_text(color) == "#000000" else "heading_light", width=3)
        for sensor in robot.sensors:
            if isinstance(sensor.reading, Bump):
                self._draw_bump(canvas, robot, sensor.reading)   # on top of the body
        if self.layers.labels:
            canvas.text(x, y + robot.radius * 1.15, robot.name, color="text", size=LABEL_FONT_PX, anchor="above")

    def _draw_wheels(self, canvas: Canvas, robot: "Robot") -> None:
        wheels = wheel_layout(robot.drive)
        if not wheels:
            return
        pose = robot.pose
        for a, b in wheel_pairs(wheels):    # axles, pods and steering beams under the wheels
            canvas.polyline(body_to_world_array(pose, np.array([a[:2], b[:2]])), color="axle", width=3)
        for x, y, heading, r, kind, gamma in wheels:
            half_w = max(0.3 * r, 0.008)
            box = np.array([[-r, -half_w], [r, -half_w], [r, half_w], [-r, half_w]])
            world = body_to_world_array(pose, body_to_world_array((x, y, heading), box))
            canvas.polygon(world, fill="wheel_steered" if kind in ("steered", "castor") else "wheel",
                           outline="wheel_edge")
            if kind == "swedish":   # the roller direction
                c, s = math.cos(gamma + math.pi / 2), math.sin(gamma + math.pi / 2)
                ends = np.array([[-0.8 * half_w * c, -0.8 * half_w * s], [0.8 * half_w * c, 0.8 * half_w * s]])
                canvas.polyline(body_to_world_array(pose, body_to_world_array((x, y, heading), ends)), color="wheel_edge")



def draw_path(canvas: Canvas, points: np.ndarray, kind: str, owner_color: str | None) -> None:
    """A line event: a planned path dashed in its robot's colour with its waypoints (when it
    has few vertices), an m-line dashed thin grey; other kinds in their mark's colour."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if kind in ("m_line", "mline"):
        canvas.polyline(pts, color=event_mark(kind).color, width=1, dashed=True)
        return
    color = owner_color if owner_color and kind == "path" else event_mark(kind).color
    canvas.polyline(pts, color=color, width=2, dashed=True)
    if len(pts) <= MAX_WAYPOINTS:
        for x, y in pts[1:]:
            canvas.marker(float(x), float(y), WAYPOINT_MARK.marker, color=color, size=WAYPOINT_MARK.size)
