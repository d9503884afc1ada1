"""Seeds that mean something: the ``randomize:`` section, in a scenario and in an experiment,
and reports that say when the seeds repeated one run (arena/config/randomize.py)."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import pytest

import arena
from arena.batch import load_experiment, run_batch
from arena.config import load_scenario_text
from arena.config.randomize import NOISE_PRESETS, randomized
from arena.errors import ConfigError
from arena.report import write_report

MODEL = """{shape: {type: circle, radius: 0.18}, mass: 4.0,
            drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.15, max_wheel_speed: 20},
            sensors: [{name: pose, type: pose}, {name: lidar, type: lidar, beams: 36, range: [0.05, 4]}]}"""


def scenario_text(randomize: str = "", obstacles: str = "[{type: rect, center: [3, 2], size: [0.6, 1.2]}]",
                  max_time: float = 12.0) -> str:
    return f"""
max_time: {max_time}
dt: 0.02
world: {{size: [6, 4], obstacles: {obstacles}}}
{randomize}
robots:
  - name: r1
    model: {MODEL}
    pose: [0.6, 2, 0]
    goal: [5.4, 2]
    controller: {{class: "controllers.goto_pid:GotoPID", params: {{speed: 0.5}}}}
"""


RANDOM = """randomize: {start: [0.3, 0.3, 1.8, 3.7], goal: [4.2, 0.3, 5.7, 3.7], min_distance: 2.5,
            jitter: 0.2, turn_deg: 15, noise: medium}"""


def test_each_seed_draws_its_own_starts_goals_and_obstacles():
    """Different seeds, different worlds and poses; the same seed, the same ones (a pure
    function of scenario and seed), all inside the regions, free and far enough apart."""
    spec = load_scenario_text(scenario_text(RANDOM))
    draws = [randomized(spec, seed) for seed in (1, 2, 1)]
    a, b, again = draws
    assert a.robots[0].pose != b.robots[0].pose and a.robots[0].goal != b.robots[0].goal
    assert a.world.obstacles[0].shape != b.world.obstacles[0].shape
    assert again.robots[0] == a.robots[0] and again.world == a.world
    for d in draws:
        r = d.robots[0]
        assert 0.3 <= r.pose.x <= 1.8 and 0.3 <= r.pose.y <= 3.7
        assert 4.2 <= r.goal[0] <= 5.7 and math.dist(r.goal, (r.pose.x, r.pose.y)) >= 2.5
        assert d.world.is_free(r.pose.x, r.pose.y, 0.18 + 0.1)
        cx, cy = d.world.obstacles[0].shape.center
        assert math.hypot(cx - 3.0, cy - 2.0) <= 0.2 + 1e-9
        assert abs(d.world.obstacles[0].shape.heading) <= math.radians(15) + 1e-9
        lidar = next(s for s in r.model.sensors if s.type == "lidar")
        assert dict(lidar.params["noise"]) == NOISE_PRESETS["medium"]
    assert spec.robots[0].pose.x == 0.6        # the file's scenario itself is left as it was


def test_a_simulation_draws_for_its_seed_and_repeats_bit_for_bit():
    """arena.load(..., seed) applies the draw before building: runs differ between seeds and
    are identical for one seed (the randomize stream is apart from the sensors' and the
    controllers', so adding it does not shift theirs)."""
    text = scenario_text(RANDOM)
    runs = {seed: arena.load_text(text, seed=seed).run() for seed in (3, 4)}
    again = arena.load_text(text, seed=3).run()
    assert runs[3].robots["r1"].final_pose != runs[4].robots["r1"].final_pose
    assert json.dumps(again.to_dict(wall_time=False)) == json.dumps(runs[3].to_dict(wall_time=False))
    start = arena.load_text(text, seed=3).robots[0].start
    assert 0.3 <= start.x <= 1.8


def test_free_starts_and_connected_goals_in_a_divided_world():
    """``start: free`` draws anywhere free; with ``connected`` the goal is in the piece of
    free space the robot starts in (a wall with no door splits this world in two)."""
    wall = "[{type: rect, center: [3, 2], size: [0.2, 4]}]"
    spec = load_scenario_text(scenario_text("randomize: {start: free, goal: free}", obstacles=wall))
    for seed in range(6):
        r = randomized(spec, seed).robots[0]
        assert (r.pose.x < 3.0) == (r.goal[0] < 3.0)


def test_a_drawn_goal_replaces_several_goals_and_the_file_goals_stay_otherwise():
    """A robot with ``goals`` (several, in order) gets the one drawn goal; with only
    ``start`` drawn it keeps its goals."""
    text = scenario_text("randomize: {start: [0.3, 0.3, 1.8, 3.7], goal: [4.2, 0.3, 5.7, 3.7]}").replace(
        "goal: [5.4, 2]", "goals: [[5.4, 2], [5.4, 3.5]]")
    r = randomized(load_scenario_text(text), 5).robots[0]
    assert r.goals is None and 4.2 <= r.goal[0] <= 5.7 and r.goal_sequence == (r.goal,)
    kept = randomized(load_scenario_text(text.replace(", goal: [4.2, 0.3, 5.7, 3.7]", "")), 5).robots[0]
    assert kept.goals == ((5.4, 2.0), (5.4, 3.5)) and 0.3 <= kept.pose.x <= 1.8


def test_draws_stay_inside_a_world_with_an_origin():
    """A world from its origin (here (-3, -2)) to origin + size: free starts and goals are
    drawn inside it, off its border, and a region that misses it is an error."""
    text = scenario_text("randomize: {start: free, goal: free, min_distance: 2}").replace(
        "size: [6, 4]", "origin: [-3, -2], size: [6, 4]").replace("center: [3, 2]", "center: [0, 0]").replace(
        "pose: [0.6, 2, 0]", "pose: [-2.4, 0, 0]").replace("goal: [5.4, 2]", "goal: [2.4, 0]")
    spec = load_scenario_text(text)
    for seed in range(8):
        r = randomized(spec, seed).robots[0]
        for x, y in ((r.pose.x, r.pose.y), r.goal):
            assert -3 + 0.28 <= x <= 3 - 0.28 and -2 + 0.28 <= y <= 2 - 0.28
    with pytest.raises(ConfigError, match=r"meets the world \(-3, -2\)-\(3, 2\)"):
        load_scenario_text(text.replace("start: free", "start: [4, 0, 5, 1]"))


@pytest.mark.parametrize("section, key, message", [
    ("randomize: {start: [7, 0, 9, 1]}", "randomize.start", "meets the world"),
    ("randomize: {start: free, robots: [r9]}", "randomize.robots", "no robot named 'r9'"),
    ("randomize: {goal: [0.2, 0.2, 0.4, 0.4], clearance: 0.5}", "randomize.goal", "no goal for robot 'r1'"),
    ("randomize: {noise: loud}", "randomize.noise", "expected one of"),
    ("randomize: {start: anywhere}", "randomize.start", "'free' or a region"),
])
def test_bad_randomize_sections_are_config_errors(section, key, message):
    with pytest.raises(ConfigError, match=message) as info:
        load_scenario_text(scenario_text(section), file="world.yaml")
    assert info.value.key == key and info.value.file == "world.yaml"


def _experiment(tmp_path: Path, randomize: str) -> Path:
    (tmp_path / "world.yaml").write_text(scenario_text(max_time=10.0))
    path = tmp_path / "exp.yaml"
    path.write_text(f"""
name: seeds
scenarios: [world.yaml]
controllers:
  pid: {{class: "controllers.goto_pid:GotoPID", params: {{speed: 0.5}}}}
seeds: 1-3
metrics: [status, path_length, final_pose]
{randomize}
""")
    return path


def _rows(out: Path) -> list[dict]:
    rows = [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines() if line.strip()]
    return sorted(rows, key=lambda r: r["seed"])


def test_an_experiment_randomizes_per_seed_and_repeats_per_seed(tmp_path):
    """An experiment's ``randomize:`` puts the section on every run: the three seeds give
    three different runs, and running the batch again gives the same three."""
    exp = _experiment(tmp_path, "randomize: {start: [0.3, 0.3, 1.5, 3.7], goal: [4.5, 0.3, 5.7, 3.7]}")
    run_batch(load_experiment(exp), tmp_path / "a", workers=1, quiet=True)
    run_batch(load_experiment(exp), tmp_path / "b", workers=1, quiet=True)
    a, b = _rows(tmp_path / "a"), _rows(tmp_path / "b")
    assert len({json.dumps(r["metrics"], sort_keys=True) for r in a}) == 3
    assert [r["metrics"] for r in a] == [r["metrics"] for r in b]
    md = write_report(tmp_path / "a", plots=False, quiet=True).read_text()
    row = next(line for line in md.splitlines() if line.startswith("| world | pid |"))
    assert "identical" not in md and "%" in row and "[" in row
    with open(tmp_path / "a" / "summary.csv", newline="") as fh:
        assert [row["seeds_identical"] for row in csv.DictReader(fh)] == ["False"]


def test_a_report_of_seeds_that_repeat_one_run_says_so(tmp_path):
    """Without randomness the three seeds are one run three times: the report marks the
    row identical and prints no interval for it."""
    exp = _experiment(tmp_path, "")
    run_batch(load_experiment(exp), tmp_path / "out", workers=1, quiet=True)
    assert len({json.dumps(r["metrics"], sort_keys=True) for r in _rows(tmp_path / "out")}) == 1
    md = write_report(tmp_path / "out", plots=False, quiet=True).read_text()
    row = next(line for line in md.splitlines() if line.startswith("| world | pid |"))
    assert "3 (identical)" in row and "(one run)" in row and "±" not in row and "[" not in row
    assert "one run repeated" in md
    with open(tmp_path / "out" / "summary.csv", newline="") as fh:
        assert [row["seeds_identical"] for row in csv.DictReader(fh)] == ["True"]


def test_an_experiment_with_a_bad_randomize_names_its_file(tmp_path):
    exp = _experiment(tmp_path, "randomize: {jitter: -1}")
    with pytest.raises(ConfigError, match=r"exp.yaml.*randomize.jitter"):
        load_experiment(exp)
