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

Each figure is the best of three alternating runs, by the wall clock and by this process's
CPU time (``time.process_time``): on a shared machine the wall clock counts the time other
processes hold the cores, the CPU time does not, so it is what an unloaded core would give.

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


class Clock:
    """Wall-clock and CPU seconds since it was made."""

    def __init__(self) -> None:
        self.wall, self.cpu = time.perf_counter(), time.process_time()

    def rates(self, amount: float) -> tuple[float, float]:
        """``amount`` per wall-clock second and per CPU second."""
        return amount / (time.perf_counter() - self.wall), amount / (time.process_time() - self.cpu)


def bench_env(spec: dict, steps: int) -> tuple[float, float]:
    from arena.pettingzoo import ArenaParallelEnv
    env = ArenaParallelEnv(spec)
    env.reset(seed=0)
    actions = _actions(env, steps)
    agent_steps = 0
    clock = Clock()
    for a in actions:
        live = {k: v for k, v in a.items() if k in env.agents}
        env.step(live)
        agent_steps += len(live)
        if not env.agents:
            env.reset()
    return clock.rates(agent_steps)


def bench_sim(spec: dict, steps: int) -> tuple[float, float]:
    """Agent-step-equivalents/s of the bare Simulation: the same commands and physics steps."""
    from arena.pettingzoo import ArenaParallelEnv
    env = ArenaParallelEnv(spec)
    env.reset(seed=0)
    sim, n = env.sim, env.n_substeps
    plan = [[(k, env._by_name[k].actions[k].command(v)) for k, v in a.items()]
            for a in _actions(env, steps)]
    agent_steps = 0
    clock = Clock()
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
    return clock.rates(agent_steps)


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


def bench_crowd(crowd: bool, sim_time: float) -> tuple[float, float, float]:
    """(real-time factor by the wall clock, by CPU time, share of the CPU time in the
    behaviours' decisions)."""
    sim = crowd_sim(crowd)
    decide = 0.0
    movers = sim.movers
    if movers is not None:
        original = movers.step

        def timed(steps, t):
            nonlocal decide
            t0 = time.process_time()
            original(steps, t)
            decide += time.process_time() - t0
        movers.step = timed
    clock = Clock()
    while sim.t < sim_time - 1e-9:
        sim.step()
    wall, cpu = clock.rates(sim.t)
    return wall, cpu, decide * cpu / sim.t


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env-steps", type=int, default=2000, help="parallel-env steps per measurement")
    parser.add_argument("--crowd-time", type=float, default=10.0, help="[s] simulated time of the crowd run")
    args = parser.parse_args(argv)
    spec = sumo_four()
    bench_env(spec, 100)   # warm-up (imports, numba compiles)
    bench_crowd(True, 0.5)
    env_rate = sim_rate = (0.0, 0.0)
    for _ in range(3):
        sim_rate = tuple(map(max, sim_rate, bench_sim(spec, args.env_steps)))
        env_rate = tuple(map(max, env_rate, bench_env(spec, args.env_steps)))
    print("PettingZoo parallel env, sumo with 4 robots, control period 0.1 s, dt 0.01 s")
    print("                        agent-steps/s: by wall clock   by CPU time")
    print(f"  bare simulation       {sim_rate[0]:20.0f} {sim_rate[1]:13.0f}")
    print(f"  ArenaParallelEnv      {env_rate[0]:20.0f} {env_rate[1]:13.0f}   "
          f"(env/sim {env_rate[0] / sim_rate[0]:.2f} wall, {env_rate[1] / sim_rate[1]:.2f} CPU)")
    print(f"  target >= 2000 agent-steps/s: {'met' if env_rate[0] >= 2000 else 'not met'} by the wall clock, "
          f"{'met' if env_rate[1] >= 2000 else 'not met'} by CPU time")
    alone, crowd, share = (0.0, 0.0), (0.0, 0.0), 0.0
    for _ in range(3):
        alone = tuple(map(max, alone, bench_crowd(False, args.crowd_time)[:2]))
        wall, cpu, part = bench_crowd(True, args.crowd_time)
        if cpu > crowd[1]:
            share = part
        crowd = (max(crowd[0], wall), max(crowd[1], cpu))
    print(f"crowd_200: 200 ORCA agents (20 Hz) + 10 robots with 360-beam lidars, {args.crowd_time:g} s")
    print("                        real-time factor: by wall clock   by CPU time")
    print(f"  10 lidar robots alone {alone[0]:23.2f} {alone[1]:13.2f}")
    print(f"  with the crowd        {crowd[0]:23.2f} {crowd[1]:13.2f}   "
          f"(x{crowd[1] / alone[1]:.2f} of alone; decisions {100 * share:.0f} % of the CPU time)")
    print(f"  target RTF >= 5: {'met' if crowd[0] >= 5 else 'not met'} by the wall clock, "
          f"{'met' if crowd[1] >= 5 else 'not met'} by CPU time")
    return 0


if __name__ == "__main__":
    sys.exit(main())
