"""Scenario tests of the navigation controllers (McGough §4.1-4.7, §10.1, §17.1).

Each test runs a world of worlds/nav/ headless (dt 0.02 s) with a given controller and
robot model and checks the outcome the book predicts.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import arena
from arena.drives import DRIVES

REPO = Path(__file__).resolve().parent.parent
NAV = REPO / "worlds" / "nav"
ROBOTS = REPO / "robots"


def run(world: str, controller: str, model: str | None = None, params: dict | None = None,
        max_time: float | None = None, **overrides):
    """Run ``worlds/nav/<world>.yaml`` with ``controllers.<controller>``; return (robot result, events)."""
    over = {"robots[0].controller": {"class": f"controllers.{controller}", "params": params or {}}}
    if model is not None:
        over["robots[0].model"] = (ROBOTS / model).read_text()
    if max_time is not None:
        over["max_time"] = max_time
    over.update(overrides)
    sim = arena.load(NAV / f"{world}.yaml", overrides=over)
    result = sim.run()
    return result.robots["r1"], [e for e in result.events if e.get("robot") == "r1"]


def _drive_model(kind: str) -> str:
    if kind not in DRIVES.names():
        pytest.skip(f"drive type {kind!r} is not registered in arena.drives.DRIVES")
    return {"differential": "nav_lidar.yaml", "mecanum": "nav_mecanum.yaml",
            "ackermann": "nav_ackermann.yaml"}[kind]


SENSING = ["bug1:Bug1", "bug2:Bug2", "bug3:Bug3", "tangent_bug:TangentBug", "basic_motion:BasicMotion",
           "wavefront:Wavefront"]
BLIND = ["goto_pid:GotoPID", "spline_follow:SplineFollow", "potential_field:PotentialField"]


@pytest.mark.parametrize("drive", ["differential", "mecanum", "ackermann"])
@pytest.mark.parametrize("controller", SENSING)
def test_sensing_controllers_reach_the_goal_past_a_box(controller, drive):
    """§4.3: one box between start and goal; every drive through Twist."""
    r, _ = run("easy", controller, _drive_model(drive), max_time=200)
    assert r.status == "reached_goal", (r.status, r.reason)
    assert r.path_length < 30.0


@pytest.mark.parametrize("drive", ["differential", "mecanum", "ackermann"])
@pytest.mark.parametrize("controller", BLIND)
def test_free_space_controllers_reach_the_goal(controller, drive):
    """§10.1 go-to-goal, §4.7 spline, §17.1 potential field in an empty room: the path is
    the straight 10 m (less the 0.1 m goal tolerance) within 5 %."""
    r, _ = run("free", controller, _drive_model(drive), max_time=100)
    assert r.status == "reached_goal", (r.status, r.reason)
    assert 9.9 <= r.path_length < 9.9 * 1.05


def test_spline_follow_tracks_waypoints_round_the_box():
    """§4.7: a spline through a waypoint above the box takes the robot past it untouched."""
    r, events = run("easy", "spline_follow:SplineFollow", params={"waypoints": [[3.5, 6.6], [8.5, 6.6]]},
                    max_time=200)
    assert r.status == "reached_goal" and r.collisions == 0
    path = [e for e in events if e["type"] == "path"][0]["points"]
    assert max(p[1] for p in path) > 6.4


def test_teleop_script_drives_to_the_goal():
    """Open loop (§4.1.1): 0.4 m/s straight for 25 s covers the 10 m."""
    r, _ = run("free", "teleop:Teleop", params={"script": [[0, 0.4, 0.0], [30, 0.0, 0.0]]}, max_time=60)
    assert r.status == "reached_goal"


@pytest.mark.parametrize("controller", ["bug1:Bug1", "bug2:Bug2", "bug3:Bug3"])
def test_bugs_report_an_unreachable_goal(controller):
    """§4.3.1-4.3.3, Fig. 4.9/4.12: the goal inside a closed ring is reported unreachable,
    after about one circumnavigation (the ring's grown perimeter is about 14 m)."""
    r, events = run("unreachable", controller, max_time=400)
    assert r.status == "unreachable", (r.status, r.reason)
    assert r.path_length < 5.5 + 2 * 14.5
    kinds = {e["type"] for e in events}
    assert {"hit_point", "mode"} <= kinds


def test_wavefront_reports_unreachable_at_once():
    """§4.6: the goal cell is not connected on the map: no motion at all."""
    r, _ = run("unreachable", "wavefront:Wavefront")
    assert r.status == "unreachable" and r.path_length == 0.0


def test_comb_bug2_grows_with_teeth_bug1_does_not(capsys):
    """§4.4, Fig. 4.13-4.17: Bug 1's path is about constant in the number of teeth n; Bug 2's
    grows linearly with n, much faster, and is longer than Bug 1's beyond a small n."""
    rows = []
    for n in range(1, 9):
        b1, _ = run(f"comb_{n}", "bug1:Bug1")
        b2, _ = run(f"comb_{n}", "bug2:Bug2")
        assert b1.status == b2.status == "reached_goal", (n, b1.reason, b2.reason)
        rows.append((n, b1.path_length, b2.path_length))
    with capsys.disabled():
        print("\n  n   Bug 1 [m]   Bug 2 [m]")
        for n, l1, l2 in rows:
            print(f"  {n}   {l1:8.2f}   {l2:8.2f}")
    l1 = [r[1] for r in rows]
    l2 = [r[2] for r in rows]
    assert max(l1) - min(l1) < 0.05 * min(l1)                      # Bug 1: constant
    slope2 = (l2[-1] - l2[0]) / 7
    assert slope2 > 1.5 and slope2 > 10 * abs(l1[-1] - l1[0]) / 7    # Bug 2: grows, much faster
    assert all(b > a for a, b in zip(l2, l2[1:]))
    assert l2[0] < l1[0] and l2[-1] > l1[-1]                         # Bug 2 wins small n, loses large
    crossover = next(n for n, a, b in rows if b > a)
    assert 2 <= crossover <= 5        # the book: Bug 1 wins beyond n = 3


def test_fig_4_20_bug2_fails_bug1_and_bug3_succeed():
    """Fig. 4.20: the §4.3.2 Bug 2 (leave wherever the m-line is met) cycles in the cup;
    Bug 1 and Bug 3 reach the goal (and so does Bug 2 with Lumelsky's closer-than-hit rule)."""
    b2, events = run("bug2_fails", "bug2:Bug2", params={"leave_rule": "any"})
    assert b2.status == "gave_up" and "cycle" in b2.reason
    assert sum(e["type"] == "hit_point" for e in events) >= 3
    for controller in ("bug1:Bug1", "bug3:Bug3", "bug2:Bug2"):
        r, _ = run("bug2_fails", controller)
        assert r.status == "reached_goal", (controller, r.reason)


def test_events_mark_hit_leave_and_mode_switches():
    """Hit points, leave points and the mode switches of a Bug 2 run (for plots)."""
    _, events = run("easy", "bug2:Bug2")
    kinds = [e["type"] for e in events]
    assert "hit_point" in kinds and "leave_point" in kinds
    modes = [e["mode"] for e in events if e["type"] == "mode"]
    assert modes[:3] == ["motion_to_goal", "boundary_following", "motion_to_goal"]
    hit = next(e for e in events if e["type"] == "hit_point")
    assert math.isclose(hit["y"], 4.0, abs_tol=0.05) and 4.7 < hit["x"] < 4.85   # box face x=5, R=0.18


def test_tangent_bug_records_discontinuities():
    _, events = run("easy", "tangent_bug:TangentBug", "nav_lidar.yaml")
    points = [e for e in events if e["type"] == "discontinuity"]
    assert points and all(4.9 <= p["x"] <= 7.1 for p in points)     # the box's corners


def test_wavefront_path_event():
    _, events = run("easy", "wavefront:Wavefront")
    path = [e for e in events if e["type"] == "path"][0]
    assert path["points"][0] == [1.0, 4.0] and path["points"][-1] == [11.0, 4.0]


def test_potential_field_reports_a_local_minimum():
    """§17.1: in the cup attraction and repulsion cancel; bugs still get out."""
    r, events = run("trap", "potential_field:PotentialField", "nav_lidar.yaml")
    assert r.status == "gave_up" and "local minimum" in r.reason
    lm = [e for e in events if e["type"] == "local_minimum"]
    assert lm and 5.5 < lm[0]["x"] < 7.7
    b2, _ = run("trap", "bug2:Bug2", "nav_lidar.yaml")
    assert b2.status == "reached_goal"


def test_pledge_escapes_where_wall_following_circles_an_island():
    """§4.5, Fig. 4.50/4.51: right-hand wall following circles the island next to the start
    (and says so); Pledge leaves it when its turn sum is zero and escapes the maze."""
    wall, _ = run("maze", "wall_follow:WallFollow")
    assert wall.status == "gave_up" and "loop" in wall.reason
    pledge, events = run("maze", "pledge:Pledge")
    assert pledge.status == "reached_goal", pledge.reason
    assert any(e["type"] == "leave_point" and abs(e["turn_sum"]) < 0.2 for e in events)


def test_missing_sensor_fails_at_load_time():
    """A bug robot without a bump ring: ConfigError at robots[0].controller naming it."""
    over = {"robots[0].controller": {"class": "controllers.bug2:Bug2"}}
    model = (ROBOTS / "nav_bump.yaml").read_text().replace("- {name: bump, type: bump_ring, count: 8, start_deg: 0, end_deg: 315}\n", "")
    over["robots[0].model"] = model
    with pytest.raises(arena.ConfigError, match=r"robots\[0\]\.controller.*bump_ring"):
        arena.load(NAV / "easy.yaml", overrides=over)
    over["robots[0].controller"] = {"class": "controllers.tangent_bug:TangentBug"}
    with pytest.raises(arena.ConfigError, match=r"robots\[0\]\.controller.*lidar"):
        arena.load(NAV / "easy.yaml", overrides=over)


@pytest.mark.parametrize("radius", [0.15, 0.2])
@pytest.mark.parametrize("controller", ["bug1:Bug1", "bug2:Bug2", "tangent_bug:TangentBug", "wavefront:Wavefront"])
def test_defaults_work_for_robot_sizes(controller, radius):
    """The defaults need no tuning for robots of radius 0.15-0.2 m."""
    model = (ROBOTS / "nav_lidar.yaml").read_text().replace("radius: 0.18", f"radius: {radius}")
    over = {"robots[0].controller": {"class": f"controllers.{controller}"}, "robots[0].model": model}
    r = arena.load(NAV / "easy.yaml", overrides=over).run().robots["r1"]
    assert r.status == "reached_goal", r.reason


def test_sequence_checks_every_step_at_load_time():
    """A later step that needs a bump ring fails when the scenario loads."""
    model = (ROBOTS / "nav_bump.yaml").read_text().replace(
        "- {name: bump, type: bump_ring, count: 8, start_deg: 0, end_deg: 315}\n", "")
    over = {"robots[0].model": model, "robots[0].controller": {
        "class": "controllers.sequence:Sequence",
        "params": {"steps": [{"class": "controllers.goto_pid:GotoPID"}, {"class": "controllers.bug2:Bug2"}]}}}
    with pytest.raises(arena.ConfigError, match=r"robots\[0\]\.controller.*bump_ring"):
        arena.load(NAV / "easy.yaml", overrides=over)


def test_controllers_give_up_within_their_bound():
    """No robot spins for ever: a bug whose max_time is short reports gave_up."""
    r, _ = run("comb_8", "bug1:Bug1", params={"max_time": 20})
    assert r.status == "gave_up" and "max_time" in r.reason


def test_tangent_bug_cycles_on_fig_4_39():
    """Fig. 4.39: Bug 1 and Bug 2 reach the goal; tangent bug as the book's algorithm box
    reads (after leaving the boundary, straight back to the heuristic) does not: it notes
    that it starts boundary following again where it did before (a cycle) and gives up.
    With Choset's leave rule (head for the d_reach point first) it arrives."""
    for controller in ("bug1:Bug1", "bug2:Bug2"):
        r, _ = run("tangent_cycle", controller, "nav_lidar.yaml")
        assert r.status == "reached_goal", (controller, r.reason)
    tb, events = run("tangent_cycle", "tangent_bug:TangentBug", "nav_lidar.yaml", params={"leave_to": "heuristic"})
    assert tb.status == "gave_up" and "cycle" in tb.reason
    modes = [e["mode"] for e in events if e["type"] == "mode"]
    assert modes.count("boundary_following") >= 2
    reach, _ = run("tangent_cycle", "tangent_bug:TangentBug", "nav_lidar.yaml")
    assert reach.status == "reached_goal", reach.reason


@pytest.mark.parametrize("world", ["trap", "g_shape", "bug2_fails"])
def test_tangent_bug_gets_out_of_concave_obstacles(world):
    """§4.3.4 with Choset's leave rule: the cup, the G and the Fig. 4.20 cup."""
    r, _ = run(world, "tangent_bug:TangentBug", "nav_lidar.yaml", max_time=300)
    assert r.status == "reached_goal", r.reason


def test_tangent_bug_reports_a_full_cycle_as_unreachable():
    """§4.3.4: a full cycle round the obstacle (the closed ring) means unreachable."""
    r, _ = run("unreachable", "tangent_bug:TangentBug", "nav_lidar.yaml", max_time=300)
    assert r.status == "unreachable" and "full cycle" in r.reason


@pytest.mark.parametrize("controller", ["bug1:Bug1", "bug2:Bug2", "bug3:Bug3"])
def test_bugs_get_into_the_g(controller):
    """§4.3.2: the G-shaped (spiral) domain; every tactile bug reaches the goal in its curl."""
    r, _ = run("g_shape", controller, params={"max_time": 1200})
    assert r.status == "reached_goal", r.reason


def test_tremaux_escapes_the_maze():
    """§4.5: Trémaux walks the maze cell by cell, marking passages, and reaches the exit;
    no passage is walked more than twice."""
    r, events = run("maze", "tremaux:Tremaux")
    assert r.status == "reached_goal", r.reason
    marks = [e["marks"] for e in events if e["type"] == "mark"]
    walls = [e for e in events if e["type"] == "wall"]
    assert marks and max(marks) <= 2 and walls


def test_tremaux_reports_a_maze_without_exit(tmp_path):
    """§4.5: "If there is no exit, this method will take you back to the start where all
    paths are marked twice": a closed room of 2 x 2 cells."""
    text = f"""
dt: 0.02
max_time: 300
world: {{size: [1.2, 1.2]}}
robots:
  - name: r1
    model: {ROBOTS / 'nav_bump.yaml'}
    pose: [0.3, 0.3, 0]
    goal: [5, 5]
    controller: {{class: "controllers.tremaux:Tremaux"}}
"""
    sim = arena.load_text(text)
    r = sim.run().robots["r1"]
    assert r.status == "unreachable", r.reason
    marks = [e for e in sim.events if e["type"] == "mark"]
    assert len(marks) == 8          # 4 passages of the 2 x 2 cycle, each walked twice


@pytest.mark.slow
def test_open_fields_tangent_bug_shorter_than_bug2_shorter_than_bug1(capsys):
    """§4.3.5 over 20 seeded fields of convex obstacles: mean path tangent bug < Bug 2 <
    Bug 1; wave-front's driven path is within 5 % of the grid's shortest path."""
    from arena.controllers.wavefront import path_length, plan_on_grid
    lengths = {"bug1:Bug1": [], "bug2:Bug2": [], "tangent_bug:TangentBug": []}
    for seed in range(1, 21):
        world = f"open_{seed:02d}"
        for controller in lengths:
            r, _ = run(world, controller, "nav_lidar.yaml")
            assert r.status == "reached_goal", (world, controller, r.reason)
            lengths[controller].append(r.path_length)
        sim = arena.load(NAV / f"{world}.yaml")
        robot = sim.robots[0]
        plan = plan_on_grid(sim.world.occupancy(), (1.0, 5.0), robot.goal, robot.radius + 0.05)
        grid = path_length(plan)
        wf, _ = run(world, "wavefront:Wavefront")
        assert wf.status == "reached_goal"
        assert abs((wf.path_length + 0.1) - grid) <= 0.05 * grid, (world, wf.path_length, grid)
    mean = {k: sum(v) / len(v) for k, v in lengths.items()}
    with capsys.disabled():
        print("\n  mean path over 20 open fields: " + ", ".join(f"{k.split(':')[1]} {v:.2f} m" for k, v in mean.items()))
    assert mean["tangent_bug:TangentBug"] < mean["bug2:Bug2"] < mean["bug1:Bug1"]


# Open fields where Bug 3 used to conclude "unreachable": open_04 ... open_20 because the
# tangent was taken from the follower's steering direction (off the boundary tangent round a
# corner, so the tangent and free-direction tests never held on the same step), open_02,
# open_03, open_11 because only the forward tangent counted (see the next test).
BUG3_FORMER_FAILURES = ["open_02", "open_03", "open_04", "open_05", "open_07", "open_08",
                        "open_11", "open_17", "open_20"]


@pytest.mark.parametrize("world", BUG3_FORMER_FAILURES)
def test_bug3_leaves_where_the_tangent_line_meets_the_goal_on_open_fields(world):
    """§4.3.3: on convex obstacles Bug 3 leaves where the tangent line of the followed curve
    points at the goal, closer than the hit point, and so reaches the goal."""
    r, events = run(world, "bug3:Bug3")
    assert r.status == "reached_goal", (world, r.status, r.reason)
    goal = (13.0, 5.0)
    marks = [e for e in events if e["type"] in ("hit_point", "leave_point")]
    assert [e["type"] for e in marks] == ["hit_point", "leave_point"] * (len(marks) // 2)
    for hit, leave in zip(marks[::2], marks[1::2]):      # "d(m, q_goal) < d(q_H, q_goal)"
        assert math.dist((leave["x"], leave["y"]), goal) < math.dist((hit["x"], hit["y"]), goal)
    assert r.path_length < 1.7 * 12.0                    # start and goal are 12 m apart


def test_bug3_forward_tangent_only_misses_the_leave_point_of_a_convex_obstacle():
    """§4.3.3 read as "the tangent in the direction of travel points at the goal" is
    incomplete even on a convex obstacle. open_02: the robot hits the thin triangle near its
    lower corner and, turning left, follows it the long way round. Of the two tangent lines
    from the goal to the grown triangle, the one touching where the goal comes into view (the
    forward tangent) touches farther from the goal than the hit point, the other (where the
    goal goes out of view again, the tangent pointing backwards) nearer. So the forward
    reading has no valid leave point: the book's Bug 3 would call the reachable goal
    unreachable. Without the fallback it stops back at the hit point with "gave_up" (not
    proven); with it (the default) it goes on by Bug 1's rule and arrives. The tangent-line
    reading leaves at the nearer tangent point, next to that lower corner."""
    fwd, fwd_events = run("open_02", "bug3:Bug3", params={"tangent": "forward", "fallback": False})
    assert fwd.status == "gave_up" and "not proven" in fwd.reason, (fwd.status, fwd.reason)
    hits = [e for e in fwd_events if e["type"] == "hit_point"]
    assert len(hits) == 1 and not any(e["type"] == "leave_point" for e in fwd_events)
    hit = (hits[0]["x"], hits[0]["y"])
    saved, saved_events = run("open_02", "bug3:Bug3", params={"tangent": "forward"})
    assert saved.status == "reached_goal", (saved.status, saved.reason)
    assert [e["type"] for e in saved_events if e["type"] in ("fallback", "leave_point")][:2] == \
        ["fallback", "leave_point"]

    from shapely.geometry import Point
    sim = arena.load(NAV / "open_02.yaml")
    goal, radius = sim.robots[0].goal, sim.robots[0].radius
    obstacle = min(sim.world.static_polygons, key=lambda p: p.distance(Point(hit)))
    grown = obstacle.buffer(radius, quad_segs=64)
    base = math.atan2(hit[1] - goal[1], hit[0] - goal[0])
    bearing = [(math.remainder(math.atan2(y - goal[1], x - goal[0]) - base, math.tau), (x, y))
               for x, y in grown.exterior.coords]
    tangents = [min(bearing)[1], max(bearing)[1]]     # the extreme bearings seen from the goal
    near, far = sorted(tangents, key=lambda q: math.dist(q, goal))
    assert math.dist(near, goal) < math.dist(hit, goal) - 0.1 < math.dist(far, goal) - 0.2

    line, line_events = run("open_02", "bug3:Bug3")
    assert line.status == "reached_goal", line.reason
    leave = next(e for e in line_events if e["type"] == "leave_point")
    # the follower orbits a corner up to ~0.1 m wider than R, and the tangent may be 10° off
    assert math.dist((leave["x"], leave["y"]), near) < 0.3 < 1.0 < math.dist(near, far)


def test_bug3_rejects_an_unknown_tangent_reading():
    """A bad ``tangent`` is a ConfigError naming the scenario file and the controller key."""
    with pytest.raises(arena.ConfigError, match=r"free.yaml.*robots\[0\].controller.*tangent must be"):
        run("free", "bug3:Bug3", params={"tangent": "both"}, max_time=1)


@pytest.mark.slow
def test_bug3_reaches_the_goal_on_every_open_field(capsys):
    """§4.3.3 on the 20 fields of convex obstacles: Bug 3 always arrives."""
    lengths = []
    for seed in range(1, 21):
        r, _ = run(f"open_{seed:02d}", "bug3:Bug3")
        assert r.status == "reached_goal", (seed, r.status, r.reason)
        lengths.append(r.path_length)
    with capsys.disabled():
        print(f"\n  Bug 3 mean path over 20 open fields: {sum(lengths) / 20:.2f} m")
