"""The simulation: a scenario built (world, robots, sensors, controllers) and its step loop."""

from __future__ import annotations

import math
import time
from typing import Any, Callable

import numpy as np

from ..behaviors.movers import Movers
from ..config.registry import SECTIONS
from ..config.scenario import ScenarioSpec, scenario_from_dict
from ..drives.parking import ParkingLot
from ..recording import RunResult, SensorLog, Trajectory, TrajectoryBatch
from ..robot import Robot
from ..sensors.frame import SensingFrame
from ..world import COLLISION_ROBOT, World
from .control import Control
from .hooks import Hooks
from .bodies import BATCH_MIN, BodyBatch
from .results import Results
from .substeps import physics_substeps
from .swarm import ArrayPoseFrame, Swarm

__all__ = ["Simulation"]


class Simulation(Hooks, Control, Results):
    """A loaded scenario, ready to ``step()`` or ``run()``.

    Build it with :func:`arena.load`. Every random stream is spawned from
    ``numpy.random.SeedSequence(seed)`` in a fixed order (robots in file order; for each
    robot its sensors in order, then its controller, then its drive), so a run is
    bit-identical across repeats and processes.

    ``batch``: read the poses and write the control velocities of all robots at once
    (:class:`~arena.sim.bodies.BodyBatch`); ``None`` (the default) does so from
    :data:`~arena.sim.bodies.BATCH_MIN` robots on, where it is faster. Both paths give the
    same results to the last bit.
    """

    def __init__(self, scenario: ScenarioSpec | dict[str, Any], seed: int | None = None,
                 wall_limit: float | None = None, controllers: bool = True, batch: bool | None = None) -> None:
        if not isinstance(scenario, ScenarioSpec):   # a mapping in the form of the files
            scenario = scenario_from_dict(scenario)
        self.seed = int(scenario.seed if seed is None else seed)
        for name, section in scenario.sections.items():
            # a section may draw the scenario for the seed (randomize:) before anything is built
            prepare = getattr(SECTIONS.get(name), "prepare", None)
            if prepare is not None:
                scenario = prepare(section, scenario, self.seed)
        self.scenario = scenario
        self.file: str | None = scenario.source.file
        self.name: str = scenario.name
        self.dt: float = scenario.dt
        self.max_time: float = scenario.max_time
        self.goal_tolerance: float = scenario.goal_tolerance
        #: the world this run is in: the scenario's, with its generated obstacles (world.generate)
        self.world_spec, generated = scenario.world.generated(scenario.robots, self.seed)
        self.world = World.from_spec(self.world_spec)
        self.t = 0.0
        self.steps = 0
        self.events: list[dict[str, Any]] = []
        self.scores: dict[str, float] = {}
        self.ranking: list[str] = []
        self._callbacks: list[Callable[["Simulation"], None]] = []
        self._contact_callbacks: list[Callable[["Simulation", Robot, str, str], None]] = []
        self._finish_callbacks: list[Callable[["Simulation", Robot], None]] = []
        self.finished = False
        self.wall_time = 0.0
        self.teleop: dict[str, Any] = {}   # robot name -> command overriding its controller (live view)
        self._warned: set[str] = set()     # robots already warned about their limited commands
        #: [s] wall-clock limit of each controller call and of :meth:`run` (None: none)
        self.wall_limit: float | None = wall_limit
        self._deadline: float | None = None

        robot_seeds = np.random.SeedSequence(self.seed).spawn(len(scenario.robots))
        self.robots: list[Robot] = []
        behavior_rngs: dict[int, np.random.Generator] = {}
        for i, (spec, seq) in enumerate(zip(scenario.robots, robot_seeds)):
            n_sensors = len(spec.model.sensors)
            streams = seq.spawn(n_sensors + 2)
            robot = Robot(i, spec, self.world, [np.random.default_rng(s) for s in streams[:n_sensors]])
            robot.drive.rng = np.random.default_rng(streams[n_sensors + 1])
            self.robots.append(robot)
            if spec.behavior is not None:   # the behaviour draws from the controller's stream
                behavior_rngs[i] = np.random.default_rng(streams[n_sensors])
            if controllers:   # False: build everything but run no user code (``arena validate --no-import``)
                self._setup_controller(robot, spec.controller, np.random.default_rng(streams[n_sensors]))
        self.robot_by_name = {r.name: r for r in self.robots}
        #: the obstacles and robots that behaviours move (arena.behaviors), or None
        self.movers = Movers.of(self.world, self.robots, self.seed, self.dt, behavior_rngs)
        if self.movers is not None:
            for index, controller in self.movers.controllers.items():
                self.attach_controller(self.robots[index], controller, rng=behavior_rngs[index])
        self.substeps = physics_substeps(self.robots, self.world.movables, self.dt)
        self.world.space.on_collision(COLLISION_ROBOT, None, begin=self._on_robot_contact)
        record = scenario.record
        every = max(1, int(round(1.0 / (record.rate * self.dt))))
        batched = len(self.robots) >= BATCH_MIN if batch is None else batch
        # drive state (steer, pod/axle angles, slip) rides along as extra trajectory columns
        columns = [4 + len(r.drive.state_columns) for r in self.robots]
        #: every robot's trajectory sampled at once (many robots), or None: one by one
        self.trajectory_batch = TrajectoryBatch(record.max_points, every, columns) if batched else None
        self.trajectories = ({r.name: self.trajectory_batch.track(r.index) for r in self.robots} if batched else
                             {r.name: Trajectory(record.max_points, every, c) for r, c in zip(self.robots, columns)})
        self._zones_in: dict[str, frozenset[str]] = {r.name: frozenset(self.world.zones_at(*r.pose[:2]))
                                                     for r in self.robots}
        #: what each registered scenario section present in the file built (``"game"``: the
        #: match's :class:`arena.game.Game`); sections observe the run through the hooks below
        self.sections: dict[str, Any] = {name: SECTIONS.get(name)(section, self)
                                         for name, section in scenario.sections.items()}
        if scenario.world.generate is not None:
            self.emit("generated", obstacles=generated, asked=scenario.world.generate.count)
        for robot in self.robots:
            for sensor in robot.sensors:
                sensor.attach(robot, self.dt)
        # record: {sensors: true} keeps every reading as it is sampled (sensors.md)
        self.sensor_log: SensorLog | None = SensorLog() if record.sensors else None
        #: what the sensors see each step (arena.sensors.frame), refreshed after every physics step
        self.frame = (ArrayPoseFrame if batched else SensingFrame)(self.world, self.robots)
        self.frame.update(self.t, self.steps, [robot.read_pose() for robot in self.robots])
        #: one robot at a time: the lot of each robot's parked drive (arena.drives.parking),
        #: ticked at the robot's turn in the step, when its update would have been called
        self._lots = [ParkingLot(listens=False) for _ in self.robots] if not batched else []
        #: the trajectories' first sampling interval, which divides every later one (they double)
        self._record_every = every
        #: the robots' bodies read and driven in batches (many robots), or None: one by one
        self.bodies: BodyBatch | None = BodyBatch(self.world.space, self.robots) if batched else None
        frame = self.frame
        for robot in self.robots:   # every sensor samples once at start: the first obs is complete
            for sensor in robot.sensors:
                sensor.reading = sensor.sample(frame)
                if self.sensor_log is not None:
                    self._log_reading(robot, sensor)
        #: the robots' state in arrays and the batched step (many robots), or None: one by one
        self.swarm: Swarm | None = Swarm(self) if batched else None
        if self.swarm is not None:
            self.swarm.record(0, *self.bodies.pose_arrays())  # type: ignore[union-attr]
        for robot in self.robots:
            if self.swarm is None:
                self._record(robot)
            while robot.status == "running" and self.goal_reached(robot):   # starts on its goal(s)
                self._reach_goal(robot)


    # public API -------------------------------------------------------------------------------

    def robot(self, name: str) -> Robot:
        return self.robot_by_name[name]

    def goal_reached(self, robot: Robot) -> bool:
        if robot.goal is None:
            return False
        x, y, _ = robot.pose
        return math.hypot(x - robot.goal[0], y - robot.goal[1]) <= self.goal_tolerance

    def _reach_goal(self, robot: Robot, reason: str = "") -> None:
        """``robot`` is at its current goal: on to the next (a ``goal_reached`` event), or,
        at the last, it has ``reached_goal``."""
        k = robot.goal_index
        robot.goal_times[k] = self.t
        if k + 1 < len(robot.goals):
            self.emit("goal_reached", robot=robot.name, index=k, goal=list(robot.goal))
            robot.goal_index = k + 1
            robot.goal = robot.goals[k + 1]
            return
        robot.time_to_goal = self.t
        self.finish(robot, "reached_goal", reason)

    @property
    def running(self) -> bool:
        if self.finished:
            return False
        for r in self.robots:   # called every step by run(): no generator, no property per robot
            if r._status == "running":
                return True
        return False

    def step(self) -> None:
        """Advance the simulation by one physics step of ``dt`` seconds.

        In order: each running robot's controller is called when its rate is due (with
        :meth:`observation`) and its command goes to the drive; the drive's twist moves the
        body through the physics (in sub-steps when a robot is fast for its size); then every
        robot's path, sensors (each at its own rate), goal check, trajectory sample and zones
        are updated from one reading of the poses, the ``on_step`` callbacks run, and robots
        still running at ``max_time`` time out. Use it to drive a run by hand (a notebook, a
        training loop); :meth:`run` is ``while sim.running: sim.step()``.

        >>> import arena
        >>> sim = arena.load({"world": {"size": [4, 3]}, "robots": [{"pose": [1, 1.5, 0],
        ...     "model": "nav_lidar", "controller": lambda obs: arena.Twist(0.5)}]})
        >>> for _ in range(100):
        ...     sim.step()
        >>> round(sim.t, 6), round(sim.robot("r1").pose[0], 1)
        (1.0, 1.5)
        """
        # The hot loop of every run: per-robot lookups are hoisted.
        dt = self.dt
        robots = self.robots
        teleop = self.teleop
        steps = self.steps
        if self.movers is not None:
            self.movers.step(steps, self.t)
        swarm = self.swarm
        if swarm is not None:
            swarm.controls(steps, dt)
        else:
            for robot in robots:   # the properties' own attributes: this is the hot loop
                if robot._status != "running":
                    continue
                if teleop and robot.name in teleop:
                    self._command(robot, teleop[robot.name])
                elif robot._controller is not None and steps % robot._controller_period == 0:
                    self._run_controller(robot)
                if robot._status == "running":
                    drive = robot.drive
                    park = drive._park
                    if park is not None:   # parked: this step's update is a tick of its lot
                        park[0].ticks += 1
                        robot.drive_body(drive.velocity, dt)
                    else:
                        fresh = drive._fresh
                        robot.drive_body(drive.update(dt), dt)
                        if not fresh and drive.parkable():
                            # no command since the last update, and the next repeats this one
                            # (arena.drives.parking): count the steps instead of calling it
                            drive.park(self._lots[robot.index], robot.index, dt)
        if self.substeps == 1:
            self.world.space.step(dt)
        else:
            for _ in range(self.substeps):
                self.world.space.step(dt / self.substeps)
        self.steps = steps = steps + 1
        self.t = steps * dt
        if swarm is not None:
            swarm.after_physics(steps)
            if self.world.zones:
                self._update_zones()
        else:
            self._after_physics(steps)
        for callback in self._callbacks:
            callback(self)
        if self.t >= self.max_time - 1e-9:
            for robot in self.robots:
                if robot.running:
                    self._at_max_time(robot)
            self.finished = True

    def _after_physics(self, steps: int) -> None:
        """The robots' paths, sensors, goal checks, trajectory samples and zones after a step,
        one robot at a time (few robots; many: :meth:`Swarm.after_physics`)."""
        robots = self.robots
        try:
            # Bodies do not move until the next physics step: read each pose once for the
            # path, sensors, goal check, recording and zones (Robot.pose returns the copy),
            # and hand the sensors one frame of this step.
            poses = Robot.read_poses(robots)
            isfinite = math.isfinite
            for x, y, th in poses:
                if not isfinite(x + y + th):     # NaN or infinite anywhere: the physics diverged
                    for i, (x, y, th) in enumerate(poses):
                        if not isfinite(x + y + th):
                            poses[i] = self._diverged(robots[i], (x, y, th))
                    break
            frame = self.frame
            frame.update(self.t, steps, poses)
            hypot = math.hypot
            for robot, pose in zip(robots, poses):
                robot._pose_cache = pose
                last = robot._last_finite_pose
                robot._path_length += hypot(pose[0] - last[0], pose[1] - last[1])  # from the last finite pose
                robot._last_finite_pose = pose
                for sensor in robot.sensors:
                    if sensor._after_physics_hook:
                        sensor.after_physics(frame)
                    if steps % sensor.period_steps == 0:
                        sensor.reading = sensor.sample(frame)
                        if self.sensor_log is not None:
                            self._log_reading(robot, sensor)
            for robot in robots:
                if robot._status == "running" and robot._goal is not None and self.goal_reached(robot):
                    self._reach_goal(robot)
            if not steps % self._record_every:   # a sampling step of some trajectory
                for robot, pose in zip(robots, poses):
                    self._record(robot, pose)
            if self.world.zones:
                self._update_zones()
        finally:
            for robot in robots:
                robot._pose_cache = None

    def run(self, max_time: float | None = None) -> RunResult:
        """Step until every robot is done, the game ends or ``max_time``; return the result."""
        if max_time is not None:
            self.max_time = max_time
        start = time.perf_counter()
        self._deadline = None if self.wall_limit is None else start + self.wall_limit
        try:
            while self.running:
                self.step()
                if self._deadline is not None and time.perf_counter() > self._deadline:
                    self._out_of_wall_time()
        finally:
            self._deadline = None
        self.wall_time += time.perf_counter() - start
        self.warn_limits()
        return self.result()

    def _out_of_wall_time(self) -> None:
        """The run's wall-clock limit is reached: the robots still running end with ``timeout``."""
        reason = f"wall-clock limit of {self.wall_limit:g} s reached"
        self.emit("wall_limit", seconds=self.wall_limit)
        for robot in self.robots:
            if robot.status == "running":
                self.finish(robot, "timeout", reason)
        self.finished = True

    def _diverged(self, robot: Robot, pose: tuple[float, float, float]) -> tuple[float, float, float]:
        """End a robot whose pose became non-finite with status ``error``: it is put back
        where it last was, at rest, and taken out of the physics (so nothing it touched
        catches its NaN); returns that pose."""
        last = robot.last_finite_pose
        robot.body.position = last[:2]
        robot.body.angle = last[2]
        robot.body.velocity = (0.0, 0.0)
        robot.body.angular_velocity = 0.0
        space = self.world.space
        if robot.body.space is space:
            space.remove(*robot.body.constraints, robot.shape, robot.body, robot.control_body)
        shown = ", ".join(f"{v:g}" for v in pose)
        robot.error = (f"the physics produced a non-finite pose ({shown}) at t = {self.t:g} s; the robot was "
                       f"stopped at its last finite pose ({', '.join(f'{v:.6g}' for v in last)})")
        self.emit("physics_error", robot=robot.name, message=robot.error)
        if robot.status == "running":
            self.finish(robot, "error", "non-finite pose")
        else:
            robot.halt()
        return last

    def _update_zones(self) -> None:
        zones_in = self._zones_in
        for robot in self.robots:
            x, y, _ = robot.pose
            inside = self.world.zones_at(x, y)
            before = zones_in[robot.name]
            if not inside and not before:   # outside every zone, as before: the common case
                continue
            now = frozenset(inside)
            if now != before:
                for zone in sorted(now - before):
                    self.emit("zone_enter", robot=robot.name, zone=zone)
                for zone in sorted(before - now):
                    self.emit("zone_exit", robot=robot.name, zone=zone)
                self._zones_in[robot.name] = now
