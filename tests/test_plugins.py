"""A new drive and a new obstacle shape are one module each: written outside the package,
registered by their decorators, they load from YAML, run, draw, and write back; the shape's
own ``generate_rank`` and ``random`` let ``world.generate`` draw it, and a world that does
not ask for it is generated as before.

The plugins live in a file of their own and run in a child process, so the registries of
this test session stay as they are.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

from arena.config import load_scenario_text
from arena.config.generate import place_obstacles

REPO = Path(__file__).resolve().parent.parent

PLUGINS = '''
"""A unicycle drive (one wheel speed and a yaw rate) and a regular-polygon shape."""
import math
from dataclasses import dataclass

import arena
from arena.config.registry import DRIVES, SHAPES
from arena.config.schema import Field, Mapping, Number, Vec
from arena.drives.base import Drive, common_fields
from arena.shapes.base import Shape
from shapely.geometry import Polygon


@DRIVES.register("unicycle", Mapping({"wheel_radius": Field(Number(gt=0)), **common_fields()}))
class Unicycle(Drive):
    wheel_names = ("wheel", "yaw")

    def __init__(self, params):
        super().__init__(params)
        self.r = params["wheel_radius"]

    def targets(self, command):
        if not isinstance(command, arena.Twist):
            return super().targets(command)
        self.twist_feasible = command.vy == 0.0
        return [command.v / self.r, command.omega]

    def twist(self, speeds):
        return (self.r * speeds[0], 0.0, speeds[1])

    def max_speed(self):
        return self.r * self.max_wheel_speed


@SHAPES.register("ngon", Mapping({"center": Field(Vec(2)), "radius": Field(Number(gt=0)),
                                  "sides": Field(Number(integer=True, ge=3), 6)}))
@dataclass(frozen=True)
class Ngon(Shape):
    center: tuple
    radius: float
    sides: int = 6

    @classmethod
    def from_config(cls, cfg):
        return cls(tuple(cfg.get("center", (0.0, 0.0))), cfg["radius"], cfg["sides"])

    def to_dict(self):
        return {"type": "ngon", "center": list(self.center), "radius": self.radius, "sides": self.sides}

    @property
    def points(self):
        cx, cy = self.center
        return tuple((cx + self.radius * math.cos(2 * math.pi * k / self.sides),
                      cy + self.radius * math.sin(2 * math.pi * k / self.sides)) for k in range(self.sides))

    def geometry(self, segments=64):
        return Polygon(self.points)

    def centred(self):
        return self.center, Ngon((0.0, 0.0), self.radius, self.sides)

    generate_rank = 10      # after the built-in kinds

    @classmethod
    def random(cls, draw):
        return cls(draw.center, draw.size / 2.0, int(draw.rng.integers(3, 9)))
'''

SCENARIO = """
max_time: 8
world:
  size: [6, 4]
  obstacles: [{type: ngon, center: [4, 2], radius: 0.5, sides: 5}]
  zones: [{name: pad, type: ngon, center: [1, 1], radius: 0.3}]
robots:
  - name: u
    pose: [1, 2, 0]
    model: {shape: {type: ngon, radius: 0.2, sides: 8}, drive: {type: unicycle, wheel_radius: 0.05},
            sensors: [{type: lidar, beams: 8}]}
    controller: {class: "controllers.basic_motion:Constant", params: {v: 0.5}}
"""

GENERATED = """
world:
  size: [6, 4]
  generate: {count: 8, shapes: SHAPES, size: [0.3, 0.8]}
robots:
  - {pose: [1, 1, 0], goal: [5, 3], model: {shape: {type: circle, radius: 0.2},
     drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}
"""
#: a mix of the built-in kinds only, generated in the child (with the plugin) and here (without)
BUILT_IN = GENERATED.replace("SHAPES", "{rect: 2, circle: 1, polygon: 1, line: 1}")
#: the new kind beside a built-in one
MIXED = GENERATED.replace("SHAPES", "{rect: 1, ngon: 2}")

CHECK = f"""
import sys
sys.path.insert(0, sys.argv[1])
import plugins  # noqa: F401  (registers the drive and the shape)
import arena
from arena.config import load_scenario, scenario_to_yaml, load_scenario_text
from arena.draw import RecordingCanvas, Scene

spec = load_scenario(sys.argv[2])
sim = arena.Simulation(spec)
result = sim.run()
robot = result.robots["u"]
hits = [e for e in result.events if e["type"] == "collision"]
assert hits and hits[0]["with_name"] == "obstacle0", hits
assert robot.final_pose[0] < 3.6, robot.final_pose           # stopped by the pentagon
assert min(sim.robots[0].sensors[0].reading.ranges) < 1.0     # the lidar sees it
canvas = RecordingCanvas()
Scene(sim).draw(canvas)
assert any(c.kind == "polygon" and len(c.args[0]) == 5 for c in canvas.calls)
assert load_scenario_text(scenario_to_yaml(spec)) == spec

from arena.config.generate import generated_kinds, place_obstacles
assert generated_kinds() == ("rect", "circle", "polygon", "line", "ngon"), generated_kinds()
mixed = load_scenario_text({MIXED!r})
kinds = {{s.type_name for seed in range(5) for s in place_obstacles(mixed.world, mixed.robots, seed)}}
assert kinds == {{"rect", "ngon"}}, kinds
built_in = load_scenario_text({BUILT_IN!r})
print("ok", round(robot.final_pose[0], 3))
print(repr([place_obstacles(built_in.world, built_in.robots, seed) for seed in range(5)]))
"""


def test_a_new_drive_and_a_new_shape_are_one_module_each(tmp_path):
    (tmp_path / "plugins.py").write_text(textwrap.dedent(PLUGINS))
    scenario = tmp_path / "s.yaml"
    scenario.write_text(SCENARIO)
    proc = subprocess.run([sys.executable, "-c", CHECK, str(tmp_path), str(scenario)], cwd=REPO,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("ok")
    built_in = load_scenario_text(BUILT_IN)
    same = repr([place_obstacles(built_in.world, built_in.robots, seed) for seed in range(5)])
    assert proc.stdout.splitlines()[1] == same      # the new kind changed no other world
