"""The game layer (arena/game.py): triggers, scores, timers, end conditions, teams, penalties.

Every scenario here is hand-made with a known outcome: a scripted robot moves at a constant
speed v from a known start, so its centre crosses a zone edge at x at t = (x − x0)/v (plus
the control body's short acceleration ramp, v / max_accel = 0.025 s, hence the tolerances).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import arena
from arena.controller import FunctionController
from arena.errors import ConfigError

MODEL = """{shape: {type: circle, radius: 0.1}, mass: 1.0,
             drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1, max_wheel_speed: 40}}"""


def scenario(game: str, *, robots: str | None = None, zones: str = "", obstacles: str = "",
             max_time: float = 20, size: str = "[6, 4]") -> str:
    robots = robots or f"""
  - name: r1
    pose: [1, 2, 0]
    model: {MODEL}
"""
    return f"""
max_time: {max_time}
world:
  size: {size}
  zones: [{zones}]
  obstacles: [{obstacles}]
robots:{robots}
game:
{game}
"""


def events(result_or_sim, kind: str) -> list[dict]:
    evs = result_or_sim.events
    return [e for e in evs if e["type"] == kind]


def shuttle(period: float, v: float):
    """A controller driving +v for half of each period, then −v (back and forth)."""
    def step(obs):
        return arena.Twist(v if (obs.t % period) < period / 2 - 1e-9 else -v)
    return FunctionController(step)


# triggers -----------------------------------------------------------------------------------------

def test_enter_and_exit_fire_exactly_once_per_crossing():
    """Shuttle at 0.5 m/s between x = 1 and 3 across the zone x ∈ [2, 2.4]: in 16 s the
    centre enters four times, at t ≈ 2.0, 5.2, 10.0, 13.2 s (x = 2 going out, x = 2.4 back)."""
    sim = arena.load_text(scenario("""
  triggers:
    - {name: in, on_enter: strip, score: 1}
    - {name: out, on_exit: strip, score: 10}
""", zones="{name: strip, type: rect, center: [2.2, 2], size: [0.4, 4]}", max_time=16))
    sim.attach_controller(sim.robots[0], shuttle(8.0, 0.5))
    result = sim.run()
    fired = events(result, "trigger")
    enters = [e["t"] for e in fired if e["name"] == "in"]
    exits = [e["t"] for e in fired if e["name"] == "out"]
    assert enters == pytest.approx([2.0, 5.2, 10.0, 13.2], abs=0.06)
    assert exits == pytest.approx([2.8, 6.0, 10.8, 14.0], abs=0.06)
    assert result.scores == {"r1": 4 * 1 + 4 * 10}
    # the game's crossings are the simulation's own zone events, step for step
    assert enters == [e["t"] for e in events(result, "zone_enter")]
    assert exits == [e["t"] for e in events(result, "zone_exit")]


def test_once_fires_only_the_first_entry():
    sim = arena.load_text(scenario("  triggers: [{on_enter: strip, score: 1, once: true}]",
                                   zones="{name: strip, type: rect, center: [2.2, 2], size: [0.4, 4]}",
                                   max_time=16))
    sim.attach_controller(sim.robots[0], shuttle(8.0, 0.5))
    result = sim.run()
    assert len(events(result, "trigger")) == 1
    assert result.scores["r1"] == 1


def test_on_stay_fires_every_period_while_inside():
    """A robot standing in a zone for 3 s with every = 0.5 s fires at 0.5, 1.0, ..., 3.0 s."""
    sim = arena.load_text(scenario("  triggers: [{on_stay: pad, every: 0.5, score: 2}]",
                                   zones="{name: pad, type: circle, center: [1, 2], radius: 0.5}", max_time=3))
    result = sim.run()
    times = [e["t"] for e in events(result, "trigger")]
    assert times == pytest.approx([0.5, 1.0, 1.5, 2.0, 2.5, 3.0], abs=1e-9)
    assert result.scores["r1"] == 12


def test_trigger_for_one_robot_only_and_team_scoring():
    """Two robots of team red and one of blue drive through the same strip; the trigger
    counts only robots of team red, so red scores 2 and blue 0."""
    robots = "".join(f"""
  - name: {name}
    team: {team}
    pose: [1, {y}, 0]
    model: {MODEL}
    controller: {{class: "controllers.basic_motion:Constant", params: {{v: 0.5}}}}
""" for name, team, y in (("a", "red", 1), ("b", "red", 2), ("c", "blue", 3)))
    sim = arena.load_text(scenario("  triggers: [{on_enter: strip, team: red, score: 1}]", robots=robots,
                                   zones="{name: strip, type: rect, center: [3, 2], size: [0.4, 4]}", max_time=6))
    result = sim.run()
    assert result.scores == {"red": 2.0, "blue": 0.0}
    assert {e["robot"] for e in events(result, "trigger")} == {"a", "b"}
    assert result.ranking == ["red", "blue"]


# end conditions --------------------------------------------------------------------------------------

def test_reach_zone_ends_the_match_at_the_known_time():
    """From x = 1 at 0.5 m/s the centre enters the zone (x ≥ 3) at t ≈ 4 s; the match ends there."""
    robots = f"""
  - name: fast
    pose: [1, 1, 0]
    model: {MODEL}
    controller: {{class: "controllers.basic_motion:Constant", params: {{v: 0.5}}}}
  - name: slow
    pose: [1, 3, 0]
    model: {MODEL}
    controller: {{class: "controllers.basic_motion:Constant", params: {{v: 0.4}}}}
"""
    sim = arena.load_text(scenario("  end: [{type: reach_zone, zone: goal}]", robots=robots,
                                   zones="{name: goal, type: rect, center: [3.5, 2], size: [1, 4]}"))
    result = sim.run()
    assert result.sim_time == pytest.approx(4.0, abs=0.05)
    assert result.robots["fast"].status == "reached_goal"
    assert result.robots["fast"].time_to_goal == pytest.approx(4.0, abs=0.05)
    assert result.robots["slow"].status == "done"
    assert result.ranking == ["fast", "slow"]
    (end,) = events(result, "match_end")
    assert end["winner"] == "fast" and sim.sections["game"].winner == "fast" and not sim.sections["game"].truncated
    assert result.robots["slow"].final_pose[0] == pytest.approx(1 + 0.4 * 4.0, abs=0.05)


def test_all_in_zone_and_score_threshold():
    """Score threshold: on_stay every 0.5 s, +1 each: 3 points at t = 1.5 s ends the match."""
    sim = arena.load_text(scenario("""
  triggers: [{on_stay: pad, every: 0.5, score: 1}]
  end: [{type: score, threshold: 3}]
""", zones="{name: pad, type: circle, center: [1, 2], radius: 0.5}"))
    result = sim.run()
    assert result.sim_time == pytest.approx(1.5, abs=1e-9)
    assert sim.sections["game"].winner == "r1" and "3 points" in sim.sections["game"].reason


def test_time_limit_is_a_truncation_and_a_draw_on_equal_scores():
    robots = "".join(f"""
  - name: {n}
    pose: [{x}, 2, 0]
    model: {MODEL}
""" for n, x in (("a", 1), ("b", 3)))
    sim = arena.load_text(scenario("  end: [{type: time_limit, time: 2.5}]", robots=robots))
    result = sim.run()
    assert result.sim_time == pytest.approx(2.5)
    assert sim.sections["game"].truncated and sim.sections["game"].winner is None
    assert {r.status for r in result.robots.values()} == {"timeout"}


def test_timers_award_points_at_known_times():
    sim = arena.load_text(scenario("""
  timers:
    - {every: 1.0, score: 1, to: all}
    - {at: 2.5, score: 5, to: r1}
  end: [{type: time_limit, time: 3.0}]
"""))
    result = sim.run()
    times = sorted(e["t"] for e in events(result, "timer"))
    assert times == pytest.approx([1.0, 2.0, 2.5, 3.0])
    assert result.scores["r1"] == 3 + 5


def test_collision_penalty_and_leaving_the_arena():
    """r1 drives into a wall (one contact begin: −1); r2 drives out of the arena zone at
    x = 4 (t ≈ (4 − 3)/0.5 = 2 s): it is out, loses 2 points and the match ends."""
    robots = f"""
  - name: r1
    pose: [1, 1, 180]
    model: {MODEL}
    controller: {{class: "controllers.basic_motion:Constant", params: {{v: 0.5}}}}
  - name: r2
    pose: [3, 3, 0]
    model: {MODEL}
    controller: {{class: "controllers.basic_motion:Constant", params: {{v: 0.5}}}}
"""
    sim = arena.load_text(scenario("""
  arena: field
  penalties: {collision: 1, leave_arena: 2}
  end: [{type: leaves_arena}]
""", robots=robots, zones="{name: field, type: rect, center: [2, 2], size: [4, 4]}"))
    result = sim.run()
    assert result.robots["r1"].collisions == 1
    assert result.scores == {"r1": -1.0, "r2": -2.0}
    (out,) = events(result, "out")
    assert out["robot"] == "r2" and out["t"] == pytest.approx(2.0, abs=0.05)
    assert result.robots["r2"].status == "done" and result.robots["r2"].reason == "left the arena"
    assert result.sim_time == pytest.approx(2.0, abs=0.05)
    assert sim.sections["game"].winner == "r1" and result.ranking == ["r1", "r2"]


def test_events_scores_and_ranking_reach_the_json(tmp_path):
    sim = arena.load_text(scenario("  triggers: [{on_stay: pad, every: 1, score: 1}]\n  end: [{type: time_limit, time: 2}]",
                                   zones="{name: pad, type: circle, center: [1, 2], radius: 0.5}"))
    path = sim.run().to_json(tmp_path / "r.json", trajectories=False)
    data = json.loads(path.read_text())
    assert data["scores"] == {"r1": 2.0} and data["ranking"] == ["r1"]
    assert [e["type"] for e in data["events"] if e["type"] in ("trigger", "match_end")] == \
        ["trigger", "trigger", "match_end"]


# pushing: pucks and sumo -------------------------------------------------------------------------------

def test_scripted_pusher_scores_a_puck():
    """A robot at x = 1 drives straight at 0.4 m/s into a puck at x = 1.5 and pushes it into
    the home zone (x ≥ 2.5); the point goes to the robot that last touched the puck."""
    sim = arena.load_text(scenario("""
  triggers: [{on_enter: home, tag: puck, score: 1}]
  end: [{type: all_in_zone, tag: puck, zone: home}]
""", zones="{name: home, type: rect, center: [3.0, 2], size: [1.0, 4]}",
        obstacles="{type: circle, center: [1.5, 2], radius: 0.1, movable: true, mass: 0.2, tag: puck, name: p1}",
        robots=f"""
  - name: r1
    pose: [1, 2, 0]
    model: {MODEL}
    controller: {{class: "controllers.basic_motion:Constant", params: {{v: 0.4}}}}
"""))
    result = sim.run()
    (enter,) = events(result, "object_enter")
    assert enter["object"] == "p1" and enter["zone"] == "home"
    # the puck's centre is 0.2 m ahead of the robot's: it reaches 2.5 when the robot is at 2.3
    assert enter["t"] == pytest.approx((2.3 - 1.0) / 0.4, abs=0.15)
    assert result.scores == {"r1": 1.0}
    assert sim.sections["game"].over and "every puck" in sim.sections["game"].reason


def test_scripted_sumo_push_out_ends_the_match():
    """A heavy robot (4 kg, force 80 N) pushes a light idle one (1 kg, 20 N) out of a ring
    of radius 1 m: the light one is out, the match ends, the pusher wins."""
    robots = """
  - name: pusher
    pose: [1.6, 2.5, 0]
    model: {shape: {type: circle, radius: 0.2}, mass: 4.0,
            drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.15}}
    controller: {class: "controllers.basic_motion:Constant", params: {v: 0.5}}
  - name: idle
    pose: [2.1, 2.5, 0]
    model: {shape: {type: circle, radius: 0.2}, mass: 1.0,
            drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.15}}
"""
    sim = arena.load_text(scenario("""
  arena: ring
  end: [{type: leaves_arena}, {type: time_limit, time: 20}]
""", robots=robots, zones="{name: ring, type: circle, center: [2.5, 2.5], radius: 1.0}", size="[5, 5]"))
    result = sim.run()
    (out,) = events(result, "out")
    assert out["robot"] == "idle"
    assert sim.sections["game"].over and not sim.sections["game"].truncated and sim.sections["game"].winner == "pusher"
    assert result.robots["idle"].final_pose[0] > 3.5 - 0.05   # its centre crossed the ring at x = 3.5
    assert result.sim_time < 10


# the example games ---------------------------------------------------------------------------------------

def test_example_games_end_decisively():
    race = arena.load("worlds/games/race.yaml").run()
    assert race.ranking[0] == "r1" and race.robots["r1"].status == "reached_goal"
    sumo = arena.load("worlds/games/sumo.yaml")
    sumo.run()
    assert sumo.sections["game"].over and "left the arena" in sumo.sections["game"].reason and sumo.sections["game"].winner is not None


@pytest.mark.slow
def test_puck_game_pusher_collects_pucks():
    sim = arena.load("worlds/games/pucks.yaml")
    result = sim.run()
    assert result.scores["red"] >= 4 and sim.sections["game"].winner == "red"
    assert len({e["object"] for e in events(result, "object_enter") if e["zone"] == "home_red"}) >= 4


# tournaments -------------------------------------------------------------------------------------------

def test_tournament_plays_both_sides_and_tabulates():
    from arena.batch import tournament
    from arena.report import tournament_table
    rows = tournament("worlds/games/sumo.yaml", None, seeds=[1], workers=2)
    assert [(r["a"], r["b"], r["a_side"]) for r in rows] == [
        ("SumoCharger", "SumoDodger", "east"), ("SumoDodger", "SumoCharger", "east")]
    assert all(r["winner"] in ("SumoCharger", "SumoDodger", "draw") for r in rows)
    header, table = tournament_table(rows)
    by_name = {row[0]: row for row in table}
    assert set(by_name) == {"SumoCharger", "SumoDodger"}
    for row in table:
        matches, wins, draws, losses = map(int, row[1:5])
        assert matches == 2 and wins + draws + losses == 2
    assert sum(int(r[2]) for r in table) == sum(r["winner"] != "draw" for r in rows)


def test_tournament_cli(capsys, tmp_path):
    from arena.cli import main
    code = main(["tournament", "worlds/games/race.yaml", "--seeds", "1", "--no-swap", "--matches", "--quiet",
                 "--out", str(tmp_path / "t"),
                 "-c", "planner=controllers.games:Racer",
                 "-c", "route={class: controllers.games:WaypointRacer, params: {waypoints: [[1.25, 5], [3.75, 5], [3.75, 1], [6.25, 1], [7.2, 5]]}}"])
    out = capsys.readouterr().out
    assert code == 0
    assert "planner" in out and "route" in out and "win_rate" in out
    rows = [json.loads(line) for line in (tmp_path / "t" / "results.jsonl").read_text().splitlines()]
    assert [(r["a"], r["b"]) for r in rows] == [("planner", "route")]    # --no-swap: one side order
    assert (tmp_path / "t" / "report.md").exists()


def test_tournament_cli_reads_contestants_with_the_strict_yaml_reader(capsys, tmp_path):
    from arena.cli import main
    code = main(["tournament", "worlds/games/race.yaml", "--out", str(tmp_path / "t"),
                 "-c", "a=controllers.games:Racer", "-c", "b={class: controllers.games:Racer, class: x}"])
    assert code == 2
    assert "duplicate key 'class'" in capsys.readouterr().err


# bad rules fail at load time with the key path -----------------------------------------------------------

BAD = {
    "unknown_trigger": ("  triggers: [{on_entr: pad}]", r"game\.triggers\[0\]\.on_entr: unknown key 'on_entr' \(did you mean 'on_enter'\?\)"),
    "no_zone_kind": ("  triggers: [{score: 1}]", r"game\.triggers\[0\]: a trigger needs exactly one of on_enter"),
    "two_zone_kinds": ("  triggers: [{on_enter: pad, on_exit: pad}]", r"game\.triggers\[0\]: .*found on_enter, on_exit"),
    "missing_zone": ("  triggers: [{on_enter: pda}]", r"game\.triggers\[0\]\.on_enter: no zone named 'pda' \(did you mean 'pad'\?\)"),
    "missing_robot": ("  triggers: [{on_enter: pad, robot: r9}]", r"game\.triggers\[0\]\.robot: no robot named 'r9'"),
    "missing_tag": ("  triggers: [{on_enter: pad, tag: puck}]", r"game\.triggers\[0\]\.tag: no movable-object tag named 'puck'"),
    "missing_to": ("  triggers: [{on_enter: pad, score: 1, to: blu}]", r"game\.triggers\[0\]\.to: no robot, team or keyword named 'blu'"),
    "unknown_end": ("  end: [{type: reach_zon, zone: pad}]", r"game\.end\[0\]\.type: unknown end condition 'reach_zon' \(did you mean 'reach_zone'\?\)"),
    "end_missing_zone": ("  end: [{type: reach_zone, zone: nowhere}]", r"game\.end\[0\]\.zone: no zone named 'nowhere'"),
    "end_time_after_max_time": ("  end: [{type: time_limit, time: 100}]", r"game\.end\[0\]\.time: can never be met: the scenario's max_time \(20 s\)"),
    "end_score_without_points": ("  end: [{type: score, threshold: 3}]", r"game\.end\[0\]\.threshold: can never be met: no trigger or timer awards"),
    "end_score_met_at_start": ("  end: [{type: score, threshold: 0}]", r"game\.end\[0\]\.threshold: met before the match starts"),
    "end_leave_with_border": ("  end: [{type: leaves_arena}]", r"game\.end\[0\]\.type: can never be met: the world has a border"),
    "end_zone_in_obstacle": ("  end: [{type: reach_zone, zone: buried}]", r"game\.end\[0\]\.zone: can never be met: zone 'buried' lies entirely inside obstacles"),
    "end_met_at_start": ("  end: [{type: reach_zone, zone: start}]", r"game\.end\[0\]\.zone: met before the match starts: robot 'r1' starts inside zone 'start'"),
    "bad_arena": ("  arena: ring", r"game\.arena: no zone named 'ring'"),
    "start_outside_arena": ("  arena: pad", r"game\.arena: robot 'r1' starts outside the arena zone 'pad'"),
    "timer_without_to": ("  timers: [{every: 1, score: 1}]", r"game\.timers\[0\]: a timer that scores needs 'to'"),
    "bad_collision_kind": ("  penalties: {collision: 1, collision_with: [wal]}", r"game\.penalties\.collision_with\[0\]: expected one of 'wall'"),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_rules_fail_at_load_time_with_the_key_path(name, tmp_path):
    game, pattern = BAD[name]
    text = scenario(game, zones="{name: pad, type: circle, center: [3, 2], radius: 0.3}, "
                                "{name: buried, type: circle, center: [5, 1], radius: 0.2}, "
                                "{name: start, type: circle, center: [1, 2], radius: 0.3}",
                    obstacles="{type: rect, center: [5, 1], size: [1, 1]}")
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=pattern) as info:
        arena.load(path)
    assert info.value.file == str(path)
    assert info.value.line is not None and info.value.line > 0   # points at the rule's line


# multi-robot sensing -------------------------------------------------------------------------------------

def two_robots(sensors: str) -> str:
    return f"""
world: {{size: [6, 4], obstacles: [{{type: circle, center: [2, 3], radius: 0.1, movable: true, tag: puck, name: p1}},
                                  {{type: circle, center: [4, 3], radius: 0.1, movable: true, tag: ball, name: b1}}]}}
robots:
  - name: r1
    pose: [1, 2, 0]
    model: {{shape: {{type: circle, radius: 0.1}}, sensors: {sensors},
             drive: {{type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}}
  - name: r2
    pose: [3, 2, 90]
    model: {{shape: {{type: circle, radius: 0.1}},
             drive: {{type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}}
"""


def test_objects_sensor_reports_exact_poses_of_tagged_objects_and_other_robots():
    sim = arena.load_text(two_robots("[{type: objects, tags: [puck]}]"))
    reading = sim.robots[0].sensors[0].reading
    assert reading.names == ("p1", "r2") and reading.kinds == ("object", "robot")
    np.testing.assert_allclose(reading.poses, [[2, 3, 0], [3, 2, math.pi / 2]], atol=1e-12)
    assert reading.of_kind("robot") == [1] and reading.of_kind("object", "puck") == [0]


def test_robots_see_each_other_with_their_lidar():
    """r1 at (1, 2) facing +x, r2 (radius 0.1) centred at (3, 2): the forward beam hits r2's
    near side at 3 − 0.1 − 1 = 1.9 m."""
    from arena.sensors import SENSORS
    if "lidar" not in SENSORS.names():
        pytest.skip("the lidar sensor type is not registered")
    sim = arena.load_text(two_robots("[{type: lidar, beams: 4, fov_deg: 360, range: [0.05, 5]}]"))
    scan = sim.robots[0].sensors[0].reading
    forward = int(np.argmin(np.abs(np.angle(np.exp(1j * scan.angles)))))
    assert scan.ranges[forward] == pytest.approx(1.9, abs=1e-6)


def test_last_standing_by_elimination_triggers():
    """Two robots drive into a 'pit' strip at x ∈ [2, 2.4] at 0.5 and 0.25 m/s: the faster
    is eliminated at t ≈ 2 s, leaving the slower one standing as the winner."""
    robots = "".join(f"""
  - name: {n}
    pose: [1, {y}, 0]
    model: {MODEL}
    controller: {{class: "controllers.basic_motion:Constant", params: {{v: {v}}}}}
""" for n, y, v in (("quick", 1, 0.5), ("steady", 3, 0.25)))
    sim = arena.load_text(scenario("""
  triggers: [{on_enter: pit, eliminate: true}]
  end: [{type: last_standing}]
""", robots=robots, zones="{name: pit, type: rect, center: [2.2, 2], size: [0.4, 4]}"))
    result = sim.run()
    assert result.sim_time == pytest.approx(2.0, abs=0.05)
    assert sim.sections["game"].winner == "steady" and result.ranking == ["steady", "quick"]
    assert result.robots["quick"].reason == "eliminated by trigger0"


def test_without_a_border_or_arena_zone_the_world_rectangle_bounds_play():
    """No border and no `arena` zone: a robot whose centre leaves the world rectangle is out."""
    sim = arena.load_text("""
max_time: 10
world: {size: [4, 2], border: false}
robots:
  - {name: runner, pose: [1, 1, 0], controller: {class: "controllers.basic_motion:Constant", params: {v: 0.5}},
     model: {shape: {type: circle, radius: 0.1},
             drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}
  - {name: stayer, pose: [1, 0.5, 180], controller: {class: "controllers.basic_motion:Constant", params: {v: 0.0}},
     model: {shape: {type: circle, radius: 0.1},
             drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}
game:
  end: [{type: leaves_arena}]
""")
    result = sim.run()
    out = [e for e in result.events if e["type"] == "out"]
    assert [e["robot"] for e in out] == ["runner"] and out[0]["t"] == pytest.approx(6.0, abs=0.05)
    assert sim.sections["game"].winner == "stayer"
