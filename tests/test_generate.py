"""Worlds generated per episode (arena/config/generate.py): same seed, same world; every
world valid (no robot inside an obstacle, obstacles inside the region and apart)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

import arena
from arena.config import load_scenario_text
from arena.errors import ConfigError

TEXT = """
world:
  size: [8, 6]
  obstacles: [{type: rect, center: [4, 0.5], size: [2, 0.4]}]
  generate: {count: 10, shapes: {rect: 2, circle: 1, polygon: 1, line: 1}, size: [0.3, 1.0],
             clearance: 0.3, gap: 0.1}
robots:
  - {name: a, pose: [1, 1, 0], goals: [[7, 5], [7, 1]], model: {shape: {type: circle, radius: 0.2},
     drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1},
     sensors: [{type: lidar, beams: 72, range: [0.05, 10]}]}}
  - {name: b, pose: [1, 5, 0], model: {shape: {type: circle, radius: 0.25},
     drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}
"""


@pytest.fixture(scope="module")
def spec():
    return load_scenario_text(TEXT)


def test_same_seed_same_world_other_seed_other_world(spec):
    one, n1 = spec.world.generated(spec.robots, 11)
    two, n2 = spec.world.generated(spec.robots, 11)
    other, _ = spec.world.generated(spec.robots, 12)
    assert one == two and n1 == n2 == 10
    assert one.to_dict() == two.to_dict()
    assert other != one
    assert one.obstacles[0] == spec.world.obstacles[0]    # the file's own come first
    assert [o.name for o in one.obstacles[1:]] == [f"generated{k}" for k in range(10)]


def test_a_thousand_generated_worlds_are_valid(spec):
    """Geometry only, no stepping: each robot's disc, at its start and at each goal, is clear
    of every generated obstacle by the clearance; obstacles lie in the world and apart."""
    gen = spec.world.generate
    kinds = set()
    room = shapely.box(0, 0, *spec.world.size)
    discs = [(x, y, robot.model.shape.bounding_radius + gen.clearance - 1e-9)
             for robot in spec.robots for x, y in [(robot.pose.x, robot.pose.y), *robot.goal_sequence]]
    points = shapely.points([(x, y) for x, y, _ in discs])
    reach = np.array([r for _, _, r in discs])
    for seed in range(1000):
        world, placed = spec.world.generated(spec.robots, seed)
        shapes = [o.shape for o in world.obstacles[1:]]
        assert placed == len(shapes) and placed >= 8, seed
        geoms = np.array([s.geometry() for s in shapes])
        kinds |= {s.type_name for s in shapes}
        assert (shapely.distance(geoms, points[:, None]) >= reach[:, None]).all(), seed
        assert shapely.contains(room, geoms).all(), seed
        apart = shapely.distance(geoms[:, None], geoms[None, :]) + np.eye(len(geoms)) * 1e9
        assert (apart >= gen.gap - 1e-9).all(), seed
    assert kinds == {"rect", "circle", "polygon", "line"}


def test_a_run_is_in_its_generated_world():
    sim = arena.load_text(TEXT, seed=5)
    again = arena.load_text(TEXT, seed=5)
    assert [o.to_dict() for o in sim.world_spec.obstacles] == [o.to_dict() for o in again.world_spec.obstacles]
    assert len(sim.world.static_shapes) == 11
    assert sim.events[0] == {"t": 0.0, "type": "generated", "obstacles": 10, "asked": 10}
    free = sim.world.occupancy(0.05)
    assert free.cells.sum() > 0
    scan = sim.robots[0].sensors[0].reading
    assert min(scan.ranges) < 10 and not math.isinf(min(scan.ranges))


def test_fixed_layout_and_a_crowded_world():
    fixed = load_scenario_text(TEXT.replace("gap: 0.1}", "gap: 0.1, seed: 3}"))
    assert fixed.world.generated(fixed.robots, 1)[0] == fixed.world.generated(fixed.robots, 2)[0]
    crowded = load_scenario_text(TEXT.replace("count: 10", "count: 100, attempts: 10").replace(
        "size: [0.3, 1.0]", "size: [0.8, 1.0]"))
    world, placed = crowded.world.generated(crowded.robots, 0)
    assert 10 < placed < 100                            # what fits, not more
    sim = arena.Simulation(crowded, seed=0)
    assert sim.events[0]["obstacles"] == placed and sim.events[0]["asked"] == 100


@pytest.mark.parametrize("change, message", [
    ("size: [0.3, 1.0]", "size: [2, 1]", ),
    ("{rect: 2, circle: 1, polygon: 1, line: 1}", "{hexagon: 1}"),
    ("{rect: 2, circle: 1, polygon: 1, line: 1}", "{rect: 0}"),
    ("clearance: 0.3", "clearance: -1"),
])
def test_generate_keys_are_checked(change, message):
    old, new = change, message
    with pytest.raises(ConfigError, match=r"world.generate"):
        load_scenario_text(TEXT.replace(old, new))
