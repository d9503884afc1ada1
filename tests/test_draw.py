"""The draw protocol (arena.draw): what a Scene emits, checked against known geometry.

No pygame here: a RecordingCanvas keeps the calls, and each test compares their world
coordinates with an analytic answer.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import arena
from arena.draw import (Camera, Layers, RecordingCanvas, Scene, hud_lines, resolve_color, robot_color, wheel_layout,
                        wheel_pairs)
from arena.shapes import Polygon
from arena.kinematics import ackermann_wheel_angles

DIFF = ("{shape: {type: circle, radius: 0.2}, "
        "drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.15}, sensors: [%s]}")


def _sim(sensors: str = "", pose=(1.0, 1.5, 0.0), extra: str = "", controller: str = "") -> arena.Simulation:
    text = f"""
world: {{size: [4, 3]{extra}}}
robots:
  - name: r1
    pose: [{pose[0]}, {pose[1]}, {pose[2]}]
    model: {DIFF % sensors}
"""
    if controller:
        text += f"    controller: {controller}\n"
    return arena.load_text(text)


def _record(sim: arena.Simulation, **layers) -> RecordingCanvas:
    canvas = RecordingCanvas()
    Scene(sim, Layers(**layers)).draw(canvas)
    return canvas


def test_lidar_rays_end_on_the_walls_from_the_mount():
    """A 4-beam 360° lidar mounted 0.1 m ahead, turned 90°, in an empty 4 x 3 box: the beams
    (body-frame -90°, 0°, 90°, 180° after the mount turn) hit the walls at known points."""
    sim = _sim("{name: lidar, type: lidar, beams: 4, fov_deg: 360, range: [0.05, 10], mount: [0.1, 0, 90]}")
    fans = _record(sim).of_kind("fan")
    assert len(fans) == 1
    (origin, ends), kwargs = fans[0].args, fans[0].kwargs
    assert origin == pytest.approx((1.1, 1.5))
    expected = {(1.1, 0.0), (4.0, 1.5), (1.1, 3.0), (0.0, 1.5)}
    got = {tuple(np.round(p, 6)) for p in ends}
    assert got == expected
    # beams in the robot's own colour, translucent; hits as opaque dots of the same hue
    r, g, b, a = resolve_color(kwargs["color"])
    assert (r, g, b) == resolve_color(robot_color(sim.robots[0]))[:3] and 0 < a < 255
    points = _record(sim).of_kind("points")
    assert {tuple(np.round(p, 6)) for p in points[0].args[0]} == expected


def test_lidar_misses_are_not_drawn_and_scan_style_selects_primitives():
    """Beams beyond range_max (inf) draw nothing; ``scan_style`` picks rays or hit points."""
    sim = _sim("{name: lidar, type: lidar, beams: 4, fov_deg: 360, range: [0.05, 1.2]}")
    fans = _record(sim, scan_style="rays").of_kind("fan")
    # from (1, 1.5): west wall 1.0 m away (hit), the others 1.5 m and 3 m (beyond 1.2: inf)
    assert [tuple(np.round(p, 6)) for p in fans[0].args[1]] == [(0.0, 1.5)]
    assert _record(sim, scan_style="rays").of_kind("points") == []
    assert _record(sim, scan_style="points").of_kind("fan") == []


def test_sonar_cone_reaches_the_echo_range():
    """One sonar, 30° cone, on a 0.1 m ring, facing the east wall 2.9 m from the ring point:
    the wedge starts at the ring point and its arc lies at the echo range, within ±15°."""
    sim = _sim("{name: sonar, type: sonar, count: 1, cone_deg: 30, ring_radius: 0.1, range: [0.05, 5]}")
    polys = [c for c in _record(sim).of_kind("polygon") if c.kwargs.get("fill") == "cone"]
    assert len(polys) == 1
    wedge = np.asarray(polys[0].args[0])
    assert tuple(wedge[0]) == pytest.approx((1.1, 1.5))
    d = wedge[1:] - wedge[0]
    assert np.hypot(d[:, 0], d[:, 1]) == pytest.approx(np.full(len(d), 2.9), abs=1e-6)
    ang = np.degrees(np.arctan2(d[:, 1], d[:, 0]))
    assert ang.min() == pytest.approx(-15.0) and ang.max() == pytest.approx(15.0)


def test_sonar_without_echo_draws_an_empty_cone_to_range_max():
    sim = _sim("{name: sonar, type: sonar, count: 1, cone_deg: 20, range: [0.05, 1.0]}")
    polys = [c for c in _record(sim).of_kind("polygon") if c.kwargs.get("outline") == "cone_empty"]
    assert len(polys) == 1 and polys[0].kwargs["fill"] is None
    d = np.asarray(polys[0].args[0])[1:] - (1.0, 1.5)
    assert np.hypot(d[:, 0], d[:, 1]) == pytest.approx(np.full(len(d), 1.0))


def test_bump_switches_sit_on_the_perimeter_and_light_after_a_collision():
    """Eight switches at 0°, 45°, ... on a 0.2 m disk; driving into the east wall presses
    the front one (McGough §3.14 touch ring)."""
    sim = _sim("{name: bump, type: bump_ring, count: 8, start_deg: 0, end_deg: 315}", pose=(3.3, 1.5, 0),
               controller='{class: "controllers.basic_motion:Constant", params: {v: 0.4}}')
    circles = [c for c in _record(sim).of_kind("circle") if c.kwargs["fill"] in ("bump_off", "bump_lit")]
    centres = np.array([c.args[0] for c in circles])
    expected = np.array([(3.3 + 0.2 * math.cos(a), 1.5 + 0.2 * math.sin(a)) for a in np.radians(np.arange(0, 360, 45))])
    assert centres == pytest.approx(expected)
    assert all(c.kwargs["fill"] == "bump_off" for c in circles)
    sim.run(max_time=1.5)
    assert sim.robots[0].collisions > 0
    x, y, th = sim.robots[0].pose
    lit = [c.args[0] for c in _record(sim).of_kind("circle") if c.kwargs["fill"] == "bump_lit"]
    assert lit, "no switch lit after the collision"
    assert (x + 0.2 * math.cos(th), y + 0.2 * math.sin(th)) in [pytest.approx(p) for p in lit]


def test_obstacles_zones_movables_and_goal_are_emitted_in_world_metres():
    sim = arena.load_text("""
world:
  size: [4, 3]
  obstacles:
    - {type: rect, center: [2, 1], size: [0.4, 0.2]}
    - {type: circle, center: [3, 2], radius: 0.3}
    - {type: rect, center: [1, 2.5], size: [0.2, 0.2], movable: true}
  zones: [{name: home, type: circle, center: [0.5, 0.5], radius: 0.3}]
robots:
  - {name: r1, pose: [1, 1.5, 0], goal: [3.5, 0.5], model: %s}
""" % (DIFF % ""))
    canvas = _record(sim)
    obstacle = [c for c in canvas.of_kind("polygon") if c.kwargs["fill"] == "obstacle"]
    assert len(obstacle) == 1
    xs, ys = np.asarray(obstacle[0].args[0]).T
    assert (xs.min(), xs.max(), ys.min(), ys.max()) == pytest.approx((1.8, 2.2, 0.9, 1.1))
    assert [c.args for c in canvas.of_kind("circle") if c.kwargs["fill"] == "obstacle"] == [((3.0, 2.0), 0.3)]
    movable = [c for c in canvas.of_kind("polygon") if c.kwargs["fill"] == "movable"]
    assert np.asarray(movable[0].args[0]).mean(axis=0) == pytest.approx((1.0, 2.5))
    zone = [c for c in canvas.of_kind("polygon") if c.kwargs["fill"] == "zone"]
    assert np.hypot(*(np.asarray(zone[0].args[0]) - (0.5, 0.5)).T) == pytest.approx(0.3, abs=1e-9)
    goal = [c for c in canvas.of_kind("circle") if c.kwargs["fill"] is None and c.args[0] == (3.5, 0.5)]
    assert goal and goal[0].args[1] == sim.goal_tolerance
    assert canvas.calls[0].kind == "polygon" and canvas.calls[0].kwargs["fill"] == "free"


def test_bitmap_map_is_emitted_as_its_grid(write_png, write_yaml):
    pixels = np.full((20, 40), 255, dtype=np.uint8)
    pixels[5:10, 30:35] = 0
    write_png("m.png", pixels)
    path = write_yaml("w.yaml", {
        "world": {"size": [4, 2], "map": {"image": "m.png", "resolution": 0.1}},
        "robots": [{"name": "r1", "pose": [1, 1, 0], "model": {
            "shape": {"type": "circle", "radius": 0.2},
            "drive": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.15}}}]})
    sim = arena.load(path)
    grids = _record(sim).of_kind("grid")
    assert len(grids) == 1
    cells, origin, res = grids[0].args
    assert res == 0.1 and origin == (0.0, 0.0) and cells.sum() == 25


def test_events_markers_and_latest_polyline():
    """Any event with x, y is a marker; an event with points is a polyline, the newest per
    robot and type replacing the older one."""
    sim = _sim()
    sim.emit("hit_point", robot="r1", x=1.0, y=2.0)
    sim.emit("leave_point", robot="r1", x=2.0, y=2.5)
    sim.emit("whatever", robot="r1", x=0.5, y=0.25)
    sim.emit("path", robot="r1", points=[[0, 0], [1, 1]])
    sim.emit("path", robot="r1", points=[[0, 0], [1, 1], [2, 1]])
    canvas = _record(sim)
    markers = {(c.args[0], c.args[1]): (c.args[2], c.kwargs["color"]) for c in canvas.of_kind("marker")}
    assert markers[(1.0, 2.0)] == ("x", "hit_point")
    assert markers[(2.0, 2.5)] == ("+", "leave_point")
    assert markers[(0.5, 0.25)] == ("o", "event")
    paths = [c for c in canvas.of_kind("polyline") if c.kwargs.get("dashed")]
    assert len(paths) == 1 and np.asarray(paths[0].args[0]).tolist() == [[0, 0], [1, 1], [2, 1]]
    assert paths[0].kwargs["color"] == robot_color(sim.robots[0])    # a plan in its robot's colour
    waypoints = [(c.args[0], c.args[1]) for c in canvas.of_kind("marker") if c.kwargs["color"] == robot_color(sim.robots[0])]
    assert waypoints == [(1.0, 1.0), (2.0, 1.0)]


def test_robot_body_heading_and_differential_wheels():
    sim = _sim(pose=(2.0, 1.0, 90.0))
    canvas = _record(sim)
    color = robot_color(sim.robots[0])
    assert [c.args for c in canvas.of_kind("circle") if c.kwargs["fill"] == color] == [((2.0, 1.0), 0.2)]
    # the heading line contrasts with the body: light on the first robot's dark blue
    heading = [c for c in canvas.of_kind("segments") if c.kwargs["color"] in ("heading", "heading_light")][0]
    assert heading.kwargs["color"] == "heading_light"
    assert np.asarray(heading.args[0])[0] == pytest.approx([2.0, 1.0, 2.0, 1.2])
    wheels = [np.asarray(c.args[0]).mean(axis=0) for c in canvas.of_kind("polygon") if c.kwargs["fill"] == "wheel"]
    # body (0, ±L) turned by 90°: world (2 ∓ L, 1)
    assert sorted(map(tuple, np.round(wheels, 9))) == [(1.85, 1.0), (2.15, 1.0)]


def test_wheel_layout_follows_steering_pods_and_axles():
    """Ackermann front wheels take the §5.4.4 angles; mecanum wheels pair into two axles;
    a DDD's locked pods are two pairs at the pod angles (§13.5)."""
    from arena.config.schema import Ctx
    from arena.drives import DRIVES
    car = DRIVES.get("ackermann")(DRIVES.schemas()["ackermann"].check(
        {"wheel_radius": 0.05, "track": 0.3, "wheelbase": 0.4}, Ctx()))
    car.steer = 0.3
    layout = wheel_layout(car)
    left, right = ackermann_wheel_angles(0.3, 0.4, 0.3)
    assert [w[2] for w in layout[2:]] == pytest.approx([left, right])
    pairs = wheel_pairs(layout)
    assert len(pairs) == 2   # rear axle and the steering beam
    mec = DRIVES.get("mecanum")(DRIVES.schemas()["mecanum"].check(
        {"wheel_radius": 0.05, "half_wheelbase": 0.2, "half_track": 0.15}, Ctx()))
    assert sorted(round(a[0], 9) for a, _ in wheel_pairs(wheel_layout(mec))) == [-0.2, 0.2]
    ddd = DRIVES.get("ddd")(DRIVES.schemas()["ddd"].check(
        {"wheel_radius": 0.05, "pod_half_axle": 0.08, "pod_offset": 0.15}, Ctx()))
    ddd.alpha = 0.4
    pods = wheel_pairs(wheel_layout(ddd))
    assert len(pods) == 2
    front = [p for p in pods if p[0][0] > 0][0]
    mid = ((front[0][0] + front[1][0]) / 2, (front[0][1] + front[1][1]) / 2)
    assert mid == pytest.approx((0.15, 0.0)) and front[0][2] == pytest.approx(0.4)
    ddd.front = "free"     # the model now has one virtual wheel there; the picture keeps the pod
    assert len(ddd.wheel_model()[0]) == 3 and len(wheel_layout(ddd)) == 4


def test_perimeter_point_of_a_polygon_robot():
    rect = Polygon(((-0.3, -0.1), (0.3, -0.1), (0.3, 0.1), (-0.3, 0.1)))
    assert rect.perimeter_point(0.0) == pytest.approx((0.3, 0.0))
    assert rect.perimeter_point(math.pi / 2) == pytest.approx((0.0, 0.1))
    assert rect.perimeter_point(math.atan2(0.1, 0.3)) == pytest.approx((0.3, 0.1))


def test_camera_round_trip_zoom_and_pan():
    cam = Camera.fit((12, 8), 800, 600, margin=10)
    assert cam.scale == pytest.approx(min(780 / 12, 580 / 8))
    for p in [(0.0, 0.0), (12.0, 8.0), (3.3, 7.1)]:
        assert cam.to_world(*cam.to_screen(*p)) == pytest.approx(p)
    x0, y0, x1, y1 = cam.visible_rect()
    assert x0 <= 0 and y0 <= 0 and x1 >= 12 and y1 >= 8
    cursor = (200.0, 150.0)
    under = cam.to_world(*cursor)
    cam.zoom_at(3.0, *cursor)
    assert cam.to_screen(*under) == pytest.approx(cursor)
    before = cam.to_screen(5.0, 5.0)
    cam.pan(17, -9)
    assert cam.to_screen(5.0, 5.0) == pytest.approx((before[0] + 17, before[1] - 9))


def test_hud_lines_show_status_score_and_teleop():
    sim = _sim()
    sim.scores["r1"] = 3.0
    sim.teleop["r1"] = arena.Twist(0.1)
    lines = [t for t, _ in hud_lines(sim, rtf=0.98, warp=float("inf"), selected="r1", fps=60)]
    assert lines[0] == "t = 0.00 s  xmax  (real 0.98x)  60 fps"
    assert lines[1] == "> r1  running  score 3  [teleop]"
    sim.scores["blue team"] = 7.5
    assert hud_lines(sim)[-1][0] == "scores: blue team 7.5"


def test_layers_parse_exact_lists_changes_and_errors():
    from arena.draw import LAYER_NAMES
    exact = Layers.parse("trails,beams,events,zones,grid,hud")
    assert exact.on() == ["zones", "trails", "sensors", "events", "grid", "hud"]
    changed = Layers.parse("-trails,+grid,-scale")
    assert set(Layers().on()) - set(changed.on()) == {"trails", "scale"} and changed.grid
    assert Layers.parse(None) == Layers() and Layers.parse(" ") == Layers()
    with pytest.raises(arena.ConfigError, match="not both"):
        Layers.parse("trails,-grid")
    with pytest.raises(arena.ConfigError, match="did you mean 'sensors'"):
        Layers.parse("sensor")
    for name in LAYER_NAMES:        # every layer name is a switch of the dataclass
        assert Layers.parse(name).on() == [name]


def test_event_kinds_keep_their_marker_in_every_layer_of_the_scene():
    """One marker per event kind: the scene emits each kind with the table's marker and colour."""
    from arena.draw import EVENT_STYLES
    sim = _sim()
    kinds = [k for k, m in EVENT_STYLES.items() if m.marker]
    for i, kind in enumerate(kinds):
        sim.emit(kind, robot="r1", x=0.1 * (i + 1), y=0.5)
    markers = {(round(c.args[0], 6), c.args[2], c.kwargs["color"], c.kwargs["size"]) for c in _record(sim).of_kind("marker")}
    for i, kind in enumerate(kinds):
        m = EVENT_STYLES[kind]
        assert (round(0.1 * (i + 1), 6), m.marker, m.color, m.size) in markers, kind


def test_every_goal_of_a_robot_is_drawn_numbered_and_moving_obstacles_apart():
    """Several goals: a star each in the robot's colour, numbered in order beside it, the
    current goal in the tolerance circle; a behaviour's obstacle in ``moving``, a pushable
    one in ``movable``, each where its body is."""
    sim = arena.load_text("""
world:
  size: [6, 4]
  obstacles:
    - {type: rect, center: [1, 3.5], size: [0.2, 0.2], movable: true}
    - {type: circle, center: [5, 0.5], radius: 0.2, behavior: {type: waypoints, points: [[1, 0.5]], speed: 0.5}}
robots:
  - {name: r1, pose: [1, 1.5, 0], goals: [[2, 2], [4, 3], [5, 1]], model: %s}
""" % (DIFF % ""))
    for _ in range(100):     # 1 s: the disc moves 0.5 m west
        sim.step()
    canvas = _record(sim)
    color = robot_color(sim.robots[0])
    stars = [c.args[:2] for c in canvas.of_kind("marker") if c.args[2] == "*"]
    assert stars == [(2.0, 2.0), (4.0, 3.0), (5.0, 1.0)]
    assert all(c.kwargs["color"] == color for c in canvas.of_kind("marker") if c.args[2] == "*")
    numbers = [(c.args[2], c.args[0], c.kwargs["anchor"]) for c in canvas.of_kind("text") if c.args[2] in "123"]
    assert numbers == [(str(k + 1), g[0] + sim.goal_tolerance, "right") for k, g in enumerate(stars)]
    rings = [c.args[0] for c in canvas.of_kind("circle") if c.kwargs["fill"] is None]
    assert rings == [(2.0, 2.0)]                      # the current goal only
    assert not [c for c in _record(sim, labels=False).of_kind("text") if c.args[2] in "123"]
    moving = [np.asarray(c.args[0]) for c in canvas.of_kind("polygon") if c.kwargs["fill"] == "moving"]
    assert len(moving) == 1 and moving[0].mean(axis=0) == pytest.approx((5 - 0.5 * sim.t, 0.5), abs=0.02)
    assert [c.kwargs["outline"] for c in canvas.of_kind("polygon") if c.kwargs["fill"] == "moving"] == ["moving_edge"]
    assert len([c for c in canvas.of_kind("polygon") if c.kwargs["fill"] == "movable"]) == 1
    assert resolve_color("moving") != resolve_color("movable") != resolve_color("obstacle")
