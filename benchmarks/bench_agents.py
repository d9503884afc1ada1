"""Many agents: the PettingZoo parallel env, and a crowd of ORCA agents among lidar robots.

1. ``ArenaParallelEnv`` on sumo with four robots (the game's two and two more), twist
   actions, control period 0.1 s at dt 0.01 s: agent-steps per second (agents × env steps),
   against the bare simulation in the same process (the same commands and physics steps,
   set on the drives directly: ``env/sim`` is the wrapper's cost). Target: >= 2,000
   agent-steps/s.
2. ``worlds/crowds/crowd_200.yaml``: 200 ORCA agents (decisions at 20 Hz) and 10 robots with
   a 360-beam lidar, the robots' potential-field controllers replaced by a constant command:
   the real-time factor, against the same world without the crowd (the 10 lidar robots alone)
   and the share of the time the agents' decisions take. Target: RTF >= 5.

Each figure is the best of three alternating runs (the machine may be shared).

Usage: ``python benchmarks/bench_agents.py [--env-steps 2000] [--crowd-time 10]``.
"""

from __future__ import annotations

import argparse
import copy
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
CROWD = ROOT / "worlds" / "crowds" / "crowd_200.yaml"


def sumo_four() -> dict:
    """worlds/games/sumo.yaml with two more robots; the last one standing wins."""
    from arena.config import load_scenario
    spec = load_scenario(ROOT / "worlds" / "games" / "sumo.yaml").to_dict()
    north = {**copy.deepcopy(spec["robots"][0]), "name": "north", "pose": [2.5, 3.3, -90]}
    south = {**copy.deepcopy(spec["robots"][1]), "name": "south", "pose": [2.5, 1.7, 90]}
    spec["robots"] += [north, south]
    spec["game"]["end"] = [{"type": "last_standing"}, {"type": "time_limit", "time": 30}]
    return spec


def _actions(env, n: int) -> list[dict]:
    rng = np.random.default_rng(0)
    return [{a: rng.uniform(-0.4, 0.4, 2).astype(np.float32) for a in env.possible_agents} for _ in range(n)]


def bench_env(spec: dict, steps: int) -> float:
    from arena.pettingzoo import ArenaParallelEnv
    env = ArenaParallelEnv(spec)
    env.reset(seed=0)
    actions = _actions(env, steps)
    agent_steps = 0
    start = time.perf_counter()
    for a in actions:
        live = {k: v for k, v in a.items() if k in env.agents}
        env.step(live)
        agent_steps += len(live)
        if not env.agents:
            env.reset()
    return agent_steps / (time.perf_counter() - start)


def bench_sim(spec: dict, steps: int) -> float:
    """Agent-step-equivalents/s of the bare Simulation: the same commands and physics steps."""
    from arena.pettingzoo import ArenaParallelEnv
    env = ArenaParallelEnv(spec)
    env.reset(seed=0)
    sim, n = env.sim, env.n_substeps
    plan = [[(k, env._by_name[k].actions[k].command(v)) for k, v in a.items()]
            for a in _actions(env, steps)]
    agent_steps = 0
    start = time.perf_counter()
    for commands in plan:
        if not sim.running:
            env.reset()
            sim = env.sim
        for name, command in commands:
            robot = sim.robot_by_name[name]   # this episode's robot (a reset makes new ones)
            if robot.running:
                robot.drive.command(command)
                agent_steps += 1
        for _ in range(n):
            if sim.running:
                sim.step()
    return agent_steps / (time.perf_counter() - start)


def crowd_sim(crowd: bool):
    import arena
    from arena.controller import Twist
    from arena.config import load_scenario
    spec = load_scenario(CROWD)
    if not crowd:
        from dataclasses import replace
        spec = replace(spec, world=replace(spec.world, obstacles=()))
    sim = arena.Simulation(spec)
    for robot in sim.robots:
        robot.controller = None
        robot.drive.command(Twist(0.3, 0.1))
    return sim


def bench_crowd(crowd: bool, sim_time: float) -> tuple[float, float]:
    """(real-time factor, share of the wall time in the behaviours' decisions)."""
    sim = crowd_sim(crowd)
    decide = 0.0
    movers = sim.movers
    if movers is not None:
        original = movers.step

        def timed(steps, t):
            nonlocal decide
            t0 = time.perf_counter()
            original(steps, t)
            decide += time.perf_counter() - t0
        movers.step = timed
    start = time.perf_counter()
    while sim.t < sim_time - 1e-9:
        sim.step()
    wall = time.perf_counter() - start
    return sim.t / wall, decide / wall


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env-steps", type=int, default=2000, help="parallel-env steps per measurement")
    parser.add_argument("--crowd-time", type=float, default=10.0, help="[s] simulated time of the crowd run")
    args = parser.parse_args(argv)
    spec = sumo_four()
    bench_env(spec, 100)   # warm-up (imports, numba compiles)
    bench_crowd(True, 0.5)
    env_rate = sim_rate = 0.0
    for _ in range(3):
        sim_rate = max(sim_rate, bench_sim(spec, args.env_steps))
        env_rate = max(env_rate, bench_env(spec, args.env_steps))
    print("PettingZoo parallel env, sumo with 4 robots, control period 0.1 s, dt 0.01 s")
    print(f"  bare simulation       {sim_rate:9.0f} agent-step equivalents/s")
    print(f"  ArenaParallelEnv      {env_rate:9.0f} agent-steps/s   (env/sim {env_rate / sim_rate:.2f})")
    print(f"  target >= 2000 agent-steps/s: {'met' if env_rate >= 2000 else 'not met'}")
    best, alone, share = 0.0, 0.0, 0.0
    for _ in range(3):
        alone = max(alone, bench_crowd(False, args.crowd_time)[0])
        rtf, part = bench_crowd(True, args.crowd_time)
        if rtf > best:
            best, share = rtf, part
    print(f"crowd_200: 200 ORCA agents (20 Hz) + 10 robots with 360-beam lidars, {args.crowd_time:g} s")
    print(f"  10 lidar robots alone RTF {alone:7.2f}")
    print(f"  with the crowd        RTF {best:7.2f}   (x{best / alone:.2f} of alone; decisions {100 * share:.0f} % of the time)")
    print(f"  target RTF >= 5: {'met' if best >= 5 else 'not met'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
