"""Golden hashes of whole runs: a speed-up of the step loop must not move a single bit.

Each case runs a scenario for a short time and hashes ``RunResult.to_dict(wall_time=False)``
(every event, score, final pose, path length, every sensor reading: ``record.sensors`` is
switched on), the raw bytes of every trajectory, and, for the self-contained cases, what a
probe controller saw in every observation (readings and ``obs.drive``).

The golden values were produced by running this file as a script on the code *before* the
per-step overhead work (``.venv/bin/python tests/test_bit_identical.py`` prints the table);
regenerate them the same way only for a change that is *meant* to alter trajectories.

Scenario files, robot models, maps and controllers belong to other areas and may change:
each file-based case also stores a fingerprint of its inputs and is skipped (with the
reason) when they no longer match, so the test only ever compares the engine.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

REPO = Path(__file__).resolve().parent.parent
# ARENA_BITID_ROOT: a frozen copy of worlds/, robots/, assets/ and controllers/ (for
# verifying while other work edits those trees); default: the repository itself.
ROOT = Path(os.environ.get("ARENA_BITID_ROOT", REPO))
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

import arena  # noqa: E402
from arena.controller import Controller, Twist  # noqa: E402
from arena.recording import _finite  # noqa: E402

# (scenario file relative to ROOT, max_time; None: the file's own, for games that end on time)
FILE_CASES: list[tuple[str, float | None]] = [
    ("worlds/demo.yaml", 10.0),
    ("worlds/bitmap_room.yaml", 10.0),
    ("worlds/drives/ackermann_figure8.yaml", 10.0),
    ("worlds/drives/ackermann_three_point.yaml", 10.0),
    ("worlds/drives/ddd_free_pivots.yaml", 8.0),
    ("worlds/drives/ddd_locked_pivots.yaml", 10.0),
    ("worlds/drives/fws_six_step.yaml", 10.0),
    ("worlds/drives/fws_spin.yaml", 10.0),
    ("worlds/drives/mecanum_square.yaml", 10.0),
    ("worlds/games/pucks.yaml", None),
    ("worlds/games/race.yaml", None),
    ("worlds/games/sumo.yaml", None),
    ("worlds/nav/maze.yaml", 10.0),
    ("worlds/nav/comb_1.yaml", 10.0),
    ("worlds/nav/open_01.yaml", 10.0),
]


# hashing -----------------------------------------------------------------------------------------
def _canon(obj: Any) -> Any:
    """A JSON-able, exact (floats as hex) form of a reading or drive state."""
    if isinstance(obj, float):
        return obj.hex() if math.isfinite(obj) else repr(obj)
    if isinstance(obj, (bool, int, str)) or obj is None:
        return obj
    if isinstance(obj, np.ndarray):
        return [str(obj.dtype), list(obj.shape), hashlib.sha256(np.ascontiguousarray(obj).tobytes()).hexdigest()]
    if isinstance(obj, np.generic):
        return _canon(obj.item())
    if isinstance(obj, dict):
        return {str(k): _canon(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [type(obj).__name__, [_canon(v) for v in obj]]
    return type(obj).__name__   # e.g. an IR servo handle: its identity is not a value


def result_hash(sim: "arena.Simulation", result: Any, extra: Any = None) -> str:
    h = hashlib.sha256()
    h.update(json.dumps(_finite(result.to_dict(wall_time=False)), sort_keys=True).encode())
    for name, r in result.robots.items():
        h.update(name.encode())
        h.update(np.ascontiguousarray(r.trajectory).tobytes())
        h.update(repr(r.trajectory_columns).encode())
    if extra is not None:
        h.update(json.dumps(extra, sort_keys=True).encode())
    return h.hexdigest()[:16]


def _inputs_fingerprint(path: Path) -> str:
    """Hash of a scenario file, the model/map files it names and its controllers' sources."""
    h = hashlib.sha256()
    seen: set[Path] = set()

    def add(p: Path) -> None:
        p = p.resolve()
        if p in seen or not p.is_file():
            return
        seen.add(p)
        data = p.read_bytes()
        h.update(p.name.encode() + data)
        text = data.decode(errors="replace")
        if p.suffix in (".yaml", ".yml"):
            for ref in re.findall(r"[\w./-]+\.(?:yaml|yml|png|pgm|py)", text):
                add(p.parent / ref)
        if p.suffix in (".yaml", ".yml", ".py"):   # controller modules and what they import
            for mod in re.findall(r"(?:controllers|from )\.(\w+)", text):
                add(ROOT / "controllers" / f"{mod}.py")
    add(path)
    return h.hexdigest()[:12]


# self-contained cases ----------------------------------------------------------------------------
class Probe(Controller):
    """Varies its commands (twists, ``None``, wheel-level) and digests every observation."""

    def __init__(self, phase: float = 0.0, wheel_cmd: Any = None) -> None:
        self.phase = phase
        self.wheel_cmd = wheel_cmd
        self.digest = hashlib.sha256()
        self.k = 0

    def step(self, obs):
        self.digest.update(json.dumps([_canon(obs.t), _canon(obs.readings), _canon(obs.drive)]).encode())
        self.k += 1
        t = obs.t + self.phase
        if self.k % 7 == 3:
            return None
        if self.wheel_cmd is not None and self.k % 50 >= 40:
            return self.wheel_cmd
        return Twist(0.4 + 0.2 * math.sin(t), 0.8 * math.cos(0.7 * t), 0.1 * math.sin(1.3 * t))


_SENSORS = [
    {"name": "pose", "type": "pose"},
    {"name": "lidar", "type": "lidar", "beams": 61, "fov_deg": 270, "range": [0.05, 6.0], "rate": 10,
     "noise": {"sigma": 0.01, "dropout": 0.02}},
    {"name": "bump", "type": "bump_ring", "count": 8, "start_deg": 0, "end_deg": 315},
    {"name": "sonar", "type": "sonar", "count": 4, "start_deg": 0, "end_deg": 270, "ring_radius": 0.2,
     "cone_deg": 30, "rays": 5, "range": [0.03, 4.0], "rate": 10, "noise": {"sigma": 0.01}},
    {"name": "ir", "type": "ir", "mount": [0.2, 0, 0], "range": [0.1, 0.8], "output": "voltage",
     "noise": {"sigma": 0.005}},
    {"name": "encoders", "type": "encoders", "ticks_per_rev": 360, "sigma": 0.02},
    {"name": "gps", "type": "gps", "rate": 5, "sigma": 0.5, "drift": 0.05, "probability": 0.9},
    {"name": "compass", "type": "compass", "rate": 20, "sigma_deg": 2.0},
    {"name": "imu", "type": "imu", "gyro": {"sigma": 0.01, "bias": 0.002}, "accel": {"sigma": 0.05}},
    {"name": "objects", "type": "objects", "robots": True, "tags": ["box"]},
]

_DRIVES = {
    "differential": ({"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.15,
                      "max_wheel_accel": 40}, arena.Wheels(6.0, 9.0)),
    "mecanum": ({"type": "mecanum", "wheel_radius": 0.05, "half_wheelbase": 0.1, "half_track": 0.12},
                ("MecanumWheels", (5.0, 4.0, 5.0, 4.0))),
    "ackermann": ({"type": "ackermann", "wheel_radius": 0.05, "track": 0.25, "wheelbase": 0.25,
                   "max_steer_deg": 35, "max_steer_rate_deg": 180}, ("AckermannCommand", (6.0, 0.3))),
    "ddd": ({"type": "ddd", "wheel_radius": 0.05, "pod_half_axle": 0.06, "pod_offset": 0.12,
             "pivots": "free"}, ("DDDCommand", (4.0, 5.0, 5.0, 4.0, "locked", "free"))),
    "fws": ({"type": "fws", "wheel_radius": 0.05, "half_wheelbase": 0.12, "half_track": 0.1,
             "axle_half_length": 0.04, "max_wheel_accel": 100}, ("FWSCommand", (5.0, 5.0, 5.0, 5.0, "locked"))),
}


def _wheel_command(spec: Any) -> Any:
    if not isinstance(spec, tuple) or not isinstance(spec[0], str):
        return spec
    import arena.drives as drives
    return getattr(drives, spec[0])(*spec[1])


def all_sensors_case() -> tuple["arena.Simulation", list[Probe]]:
    """Every drive, every sensor type, circle and polygon robots, movable boxes, zones and
    collisions, 0.02 s steps."""
    robots = []
    for i, (kind, (drive, _)) in enumerate(_DRIVES.items()):
        shape = ({"type": "polygon", "points": [[0.25, 0.18], [-0.2, 0.18], [-0.2, -0.18], [0.25, -0.18]]}
                 if i % 2 else {"type": "circle", "radius": 0.2})   # ray casts see both kinds
        robots.append({"name": f"{kind}", "pose": [1.5 + 2.2 * i, 2.0 + (i % 2) * 4.0, 40.0 * i],
                       "model": {"shape": shape, "mass": 2.0,
                                 "drive": dict(drive, max_wheel_speed=16), "sensors": _SENSORS}})
    doc = {"name": "bitid-all", "seed": 7, "dt": 0.02, "max_time": 6.0,
           "record": {"rate": 25, "sensors": True},
           "world": {"size": [12, 8], "obstacles": [
               {"type": "circle", "center": [4.0, 4.0], "radius": 0.5},
               {"type": "rect", "center": [8.0, 4.0], "size": [0.4, 3.0], "heading_deg": 20},
               {"type": "polygon", "points": [[10, 6], [11.5, 6.5], [10.5, 7.5]]},
               {"type": "rect", "center": [6.0, 2.6], "size": [0.4, 0.4], "movable": True, "mass": 0.5,
                "tag": "box"},
               {"type": "circle", "center": [2.5, 6.0], "radius": 0.25, "movable": True, "mass": 0.5,
                "tag": "box"}],
               "zones": [{"name": "middle", "type": "circle", "center": [6.0, 4.0], "radius": 1.5},
                         {"name": "east", "type": "rect", "center": [10.0, 4.0], "size": [2.0, 8.0]}]},
           "robots": robots}
    import yaml
    sim = arena.load_text(yaml.safe_dump(doc), file="<bitid-all>")
    probes = []
    for i, robot in enumerate(sim.robots):
        probe = Probe(phase=0.5 * i, wheel_cmd=_wheel_command(_DRIVES[robot.name][1]))
        sim.attach_controller(robot, probe, rng=np.random.default_rng(100 + i))
        probes.append(probe)
    return sim, probes


def _run_all_sensors() -> str:
    sim, probes = all_sensors_case()
    result = sim.run()
    return result_hash(sim, result, [p.digest.hexdigest() for p in probes])


def _run_bench_core(n: int, steps: int) -> str:
    from arena.bench import _load
    sim = _load(n)
    for _ in range(steps):
        sim.step()
    return result_hash(sim, sim.result())


def _run_gym_bench(steps: int) -> str:
    """The gym benchmark's env (64-beam lidar, a zone trigger): observations and rewards."""
    import importlib.util
    import tempfile
    spec = importlib.util.spec_from_file_location("_bench_gym", REPO / "benchmarks" / "bench_gym.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)  # type: ignore[union-attr]
    from arena.gym import ArenaEnv
    with tempfile.TemporaryDirectory() as tmp:
        path, obs_name = mod.scenario_file(Path(tmp))
        env = ArenaEnv(str(path), observation=[obs_name])
        env.reset(seed=0)
        env.action_space.seed(0)
        h = hashlib.sha256()
        for _ in range(steps):
            obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
            h.update(np.ascontiguousarray(obs[obs_name]).tobytes())
            h.update(json.dumps([reward, terminated, truncated, _canon(info)]).encode())
            if terminated or truncated:
                env.reset()
        return result_hash(env.sim, env.sim.result(), h.hexdigest())


def _run_file(rel: str, max_time: float | None) -> str:
    overrides: dict[str, Any] = {"record.sensors": True}
    if max_time is not None:
        overrides["max_time"] = max_time
    sim = arena.load(ROOT / rel, overrides=overrides)
    return result_hash(sim, sim.run())


SELF_CASES = {
    "all_sensors": _run_all_sensors,
    "bench_core_1": lambda: _run_bench_core(1, 2000),
    "bench_core_100": lambda: _run_bench_core(100, 200),
    "bench_gym": lambda: _run_gym_bench(500),
}


def _self_fingerprint(name: str) -> str:
    """Hash of the sources outside this file that a self-contained case depends on: the
    benchmark scenarios and their constant-twist controller."""
    import inspect
    h = hashlib.sha256()
    if name.startswith("bench_core"):
        import arena.bench
        from arena.controllers.basic_motion import Constant
        h.update(inspect.getsource(arena.bench.core_scenario).encode())
        h.update(repr(arena.bench._MODEL).encode())
        h.update(inspect.getsource(Constant).encode())
    elif name == "bench_gym":
        h.update((REPO / "benchmarks" / "bench_gym.py").read_bytes())
    return h.hexdigest()[:12]

# Produced by `.venv/bin/python tests/test_bit_identical.py` with the code from *before* the
# per-step overhead changes first on sys.path (a frozen copy of arena/ from 2026-12-13 23:21 UTC,
# via ARENA_BITID_ROOT pointing at a folder holding it and links to this repository's worlds/,
# robots/, assets/ and controllers/ as of 23:53 UTC). {case: (inputs fingerprint, hash)}.
# Regenerated on purpose for three files whose controllers changed behaviour (the engine did
# not): demo.yaml (Sequence now runs its Figure8 at the Figure8's 50 Hz, not every step),
# bitmap_room.yaml (GotoPID is the one-point Waypoints controller, steering through
# steer_twist) and ackermann_figure8.yaml (Figure8 is PathIK and adds a `path` event; its
# trajectory bytes are unchanged). Regenerated again when the result gained each robot's
# limited-command report (clipped_steps, driven_steps, max_excess; written only for a robot
# some limit acted on): the cases whose robots were limited changed only by those keys, and
# hashing the results without them gives the previous values (the engine did not move a bit).
# Fingerprints only (hashes unchanged) for the four cases whose controller module,
# controllers/basic_motion.py, gained Constant.step_many (the batched call gives the same runs).
GOLDEN_SELF: dict[str, tuple[str, str]] = {
    # all_sensors regenerated on purpose: its movable box moved from (6, 2) to (6, 2.6), off the
    # ackermann robot that started inside it (a robot may no longer start on a movable
    # obstacle); with the box where it was and that check off, the engine still gives 806c57a0913027d2
    'all_sensors': ('e3b0c44298fc', '75fb1ed11275d4c8'),
    'bench_core_1': ('774b20ca0ff1', '6fa8c8b2b563bdff'),
    'bench_core_100': ('774b20ca0ff1', '0542fff1ab043e92'),
    'bench_gym': ('f5b11e9ea513', 'f73876e7e7cb36cb'),
}
GOLDEN_FILES: dict[str, tuple[str, str]] = {
    'worlds/demo.yaml': ('40251a0b2792', '3eb4323d16dc907f'),
    'worlds/bitmap_room.yaml': ('9b7b26533b5a', '112a910390bb8974'),
    'worlds/drives/ackermann_figure8.yaml': ('c3b1ded47b13', 'a65f3c051689ba59'),
    'worlds/drives/ackermann_three_point.yaml': ('c45086d18875', 'cc38aab9c519f980'),
    'worlds/drives/ddd_free_pivots.yaml': ('4038ddf662c8', 'f4344cc73414d682'),
    'worlds/drives/ddd_locked_pivots.yaml': ('1595fb1bbe9d', 'f2e930cff5587807'),
    'worlds/drives/fws_six_step.yaml': ('59352bc88fba', '2456e0023d5c945d'),
    'worlds/drives/fws_spin.yaml': ('de34f072d853', 'e3c9b637b4ac7650'),
    'worlds/drives/mecanum_square.yaml': ('2dfbe8ab37d6', '9bd7ba34ab590f65'),
    'worlds/games/pucks.yaml': ('c6a6677ec35d', 'cc8ea5e8c32676c0'),
    'worlds/games/race.yaml': ('23135252230d', '40545dc116b20dba'),
    'worlds/games/sumo.yaml': ('1d1a0f563f6a', 'cf8993405558492e'),
    'worlds/nav/maze.yaml': ('4e275fd10f3f', '36b67fbad87e354d'),
    'worlds/nav/comb_1.yaml': ('9493b36bbbf5', 'b42b96f161c7b3ec'),
    'worlds/nav/open_01.yaml': ('1cb0616e3373', 'ae5b8c6418b5ab9d'),
}


@pytest.mark.parametrize("name", sorted(SELF_CASES))
def test_self_contained_case_is_bit_identical(name: str) -> None:
    assert name in GOLDEN_SELF, "golden value missing: regenerate with the script"
    fingerprint, golden = GOLDEN_SELF[name]
    if _self_fingerprint(name) != fingerprint:
        pytest.skip(f"{name}: the benchmark scenario or controller it runs changed since the golden "
                    "hash was recorded (regenerate with the script if the engine is unchanged)")
    assert SELF_CASES[name]() == golden


@pytest.mark.parametrize("rel,max_time", FILE_CASES)
def test_scenario_file_is_bit_identical(rel: str, max_time: float | None) -> None:
    if not (ROOT / rel).is_file():
        pytest.skip(f"{rel} no longer exists")
    fingerprint, golden = GOLDEN_FILES[rel]
    if _inputs_fingerprint(ROOT / rel) != fingerprint:
        pytest.skip(f"{rel}: its scenario, model, map or controller files changed since the golden "
                    "hash was recorded (regenerate with the script if the engine is unchanged)")
    assert _run_file(rel, max_time) == golden


def main() -> None:
    import time
    print("GOLDEN_SELF = {")
    for name, fn in sorted(SELF_CASES.items()):
        t0 = time.perf_counter()
        value = fn()
        print(f"    {name!r}: ({_self_fingerprint(name)!r}, {value!r}),   # {time.perf_counter() - t0:.2f} s",
              flush=True)
    print("}\nGOLDEN_FILES = {")
    for rel, max_time in FILE_CASES:
        if not (ROOT / rel).is_file():
            continue
        t0 = time.perf_counter()
        value = _run_file(rel, max_time)
        print(f"    {rel!r}: ({_inputs_fingerprint(ROOT / rel)!r}, {value!r}),   "
              f"# {time.perf_counter() - t0:.2f} s", flush=True)
    print("}")


if __name__ == "__main__":
    main()
