"""The simulation: a fixed-step loop over controllers, drives, physics, sensors and rules.

>>> import arena
>>> sim = arena.load_text('''
... max_time: 1.0
... world: {size: [4, 4]}
... robots:
...   - name: r1
...     pose: [1, 2, 0]
...     model: {shape: {type: circle, radius: 0.15},
...             drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}
...     controller: {class: "controllers.basic_motion:Constant", params: {v: 0.5}}
... ''')
>>> result = sim.run()
>>> round(result.robots["r1"].final_pose[0], 1)
1.5
"""

from __future__ import annotations

import math
import time
import traceback
import warnings
from pathlib import Path
from typing import Any, Callable

import numpy as np

from .behaviors.movers import Movers
from .config.registry import SECTIONS
from .config.robot import ControllerRef
from .config.scenario import ScenarioSpec, load_scenario, load_scenario_text, scenario_from_dict
from .drives.limits import LimitWarning
from .config.params import check_params
from .controller import (STATUSES, Controller, Done, FunctionController, Observation, RobotInfo, import_controller,
                         load_controller)
from .errors import ControllerError
from .guard import fault_text, time_limit
from .recording import RobotResult, RunResult, SensorLog, Trajectory
from .robot import Robot
from .sensors.frame import SensingFrame
from .world import COLLISION_ROBOT, World

__all__ = ["Simulation", "load", "load_text"]

MAX_EVENTS = 100_000
#: physics sub-steps per step at most: a scenario that would need more is refused at load
MAX_SUBSTEPS = 128
#: [m] the reach of a body thinner than this is taken as this (the smallest shape is 1 mm)
MIN_REACH = 1e-3


class Simulation:
    """A loaded scenario, ready to ``step()`` or ``run()``.

    Build it with :func:`arena.load`. Every random stream is spawned from
    ``numpy.random.SeedSequence(seed)`` in a fixed order (robots in file order; for each
    robot its sensors in order, then its controller, then its drive), so a run is
    bit-identical across repeats and processes.
    """

    def __init__(self, scenario: ScenarioSpec | dict[str, Any], seed: int | None = None,
                 wall_limit: float | None = None, controllers: bool = True) -> None:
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
        self.substeps = self._physics_substeps()
        self.world.space.on_collision(COLLISION_ROBOT, None, begin=self._on_robot_contact)
        record = scenario.record
        every = max(1, int(round(1.0 / (record.rate * self.dt))))
        # drive state (steer, pod/axle angles, slip) rides along as extra trajectory columns
        self.trajectories = {r.name: Trajectory(record.max_points, every, 4 + len(r.drive.state_columns))
                             for r in self.robots}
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
        self.frame = SensingFrame(self.world, self.robots)
        self.frame.update(self.t, self.steps, [robot.read_pose() for robot in self.robots])
        frame = self.frame
        for robot in self.robots:   # every sensor samples once at start: the first obs is complete
            for sensor in robot.sensors:
                sensor.reading = sensor.sample(frame)
                if self.sensor_log is not None:
                    self._log_reading(robot, sensor)
            self._record(robot)
            while robot.status == "running" and self.goal_reached(robot):   # starts on its goal(s)
                self._reach_goal(robot)

    # construction helpers -------------------------------------------------------------------
    def _physics_substeps(self) -> int:
        """Physics sub-steps per step, so nothing moves more than half its inscribed radius
        per ``space.step``: pymunk has no continuous collision detection, and a body that
        moves further than its radius in one step is pushed through a thin wall.

        A robot's reach per sub-step is bounded by its top speed, the tip speed of its
        fastest turn (turn rate x bounding radius), and what its drive force can add within
        the sub-step (``max_accel`` and ``max_angular_accel``: a stiff drive pushes into a
        wall harder than its speed says); a movable object moves at most as fast as the
        fastest robot, and must not pass a wall within its own radius either. More than
        :data:`MAX_SUBSTEPS` needed is a :class:`~arena.errors.ConfigError` naming the robot
        (a step that cannot be made safe is refused, never run for hours).
        """
        n = 1.0
        dt = self.dt
        fastest = 0.0
        for robot in self.robots:
            try:
                speed = robot.drive.max_speed()
                turn = robot.drive.max_turn_rate()
            except NotImplementedError:
                continue
            reach = 0.5 * max(robot.inner_radius, MIN_REACH)
            tip = speed + turn * robot.radius
            fastest = max(fastest, tip)
            model = robot.model
            need = max(tip * dt / reach,
                       # a drive force reaches max_accel x h^2 in a sub-step of h
                       dt * math.sqrt(model.max_accel / reach),
                       dt * math.sqrt(model.max_angular_accel * robot.radius / reach))
            if need > MAX_SUBSTEPS:
                raise robot.spec.source.child("model").error(
                    f"robot {robot.name!r} can move {tip * dt:.3g} m per step of {dt:g} s (top speed "
                    f"{speed:.3g} m/s, turning tip {turn * robot.radius:.3g} m/s, max_accel {model.max_accel:g}), "
                    f"too far for its inscribed radius {robot.inner_radius:.3g} m even in {MAX_SUBSTEPS} "
                    "physics sub-steps: lower dt, the wheel speed or radius, or max_accel")
            n = max(n, need)
        for movable in self.world.movables:
            inner = movable.shape.centred()[1].inscribed_radius
            reach = 0.5 * max(inner, MIN_REACH)
            need = fastest * dt / reach
            if need > MAX_SUBSTEPS:
                raise movable.spec.source.error(
                    f"movable {movable.name!r} (inscribed radius {inner:.3g} m) "
                    f"can be pushed {fastest * dt:.3g} m per step of {dt:g} s, too far even in {MAX_SUBSTEPS} "
                    "physics sub-steps: lower dt or the robots' top speed, or make it larger")
            n = max(n, need)
        return max(1, math.ceil(n - 1e-9))

    def _setup_controller(self, robot: Robot, ref: ControllerRef | None, rng: np.random.Generator) -> None:
        if ref is None:
            return
        try:
            if isinstance(ref.ref, str):
                with time_limit(self.wall_limit):      # importing runs the module's code
                    target = import_controller(ref.ref, self.scenario.base_dir)
            else:                                      # a class, a function or an object given in a dict
                target = ref.ref
        except ControllerError as exc:
            raise ref.source.error(str(exc)) from None
        read = ref.params_read if ref.params_read is not None else dict(ref.params)
        if not isinstance(target, Controller):         # an object is built already: no params to check
            params = check_params(target, read, ref.params_ctx())
        else:
            params = dict(read)
        call = "__init__"
        try:   # the controller's own code: what it raises ends this robot, the others go on
            with time_limit(self.wall_limit):
                controller = load_controller(target, params, name=ref.ref if isinstance(ref.ref, str) else None)
                call = "reset"
                self.attach_controller(robot, controller, rate=ref.rate, rng=rng)
        except ControllerError as exc:   # it refused its parameters or its robot: the file is wrong
            raise ref.source.error(str(exc)) from None
        except KeyboardInterrupt:
            raise
        except BaseException as exc:  # noqa: BLE001 - user code may raise anything, SystemExit too
            self._controller_fault(robot, exc, call)

    def attach_controller(self, robot: Robot | str, controller: Any, rate: float | None = None,
                          rng: np.random.Generator | None = None, params: dict[str, Any] | None = None) -> Controller:
        """Give ``robot`` (a robot or its name) a controller, replacing its own; returns it.

        ``controller`` is a :class:`~arena.Controller` object, a Controller class (built with
        ``params``), a function ``step(obs)``, or a name as in a file (``"bug2"``,
        ``"module:Class"``). Its ``reset`` is called now with the robot's
        :class:`~arena.RobotInfo` (it may raise ControllerError); ``rate`` [Hz] overrides the
        controller's own; ``rng`` defaults to a generator seeded with the run's seed.

        >>> import arena
        >>> sim = arena.load({"world": {"size": [4, 3]},
        ...                   "robots": [{"pose": [1, 1.5, 0], "goal": [3, 1.5], "model": "nav_lidar"}]})
        >>> sim.attach_controller("r1", "goto_pid", params={"speed": 0.3}).__class__.__name__
        'GotoPID'
        """
        if isinstance(robot, str):
            robot = self.robot_by_name[robot]
        if not isinstance(controller, Controller) or params:
            controller = load_controller(controller, params, base_dir=self.scenario.base_dir)
        controller.rng = rng if rng is not None else np.random.default_rng(self.seed)
        controller._event_sink = lambda kind, _r=robot, **data: self.emit(kind, robot=_r.name, **data)
        rate = rate if rate is not None else controller.rate
        robot.controller_period = 1 if rate is None else max(1, int(round(1.0 / (rate * self.dt))))
        info = RobotInfo(
            name=robot.name, drive=robot.model.drive, sensors=robot.sensor_specs(),
            goal=robot.goal, rng=controller.rng, radius=robot.radius, dt=self.dt, start=robot.start,
            world_map=self.world.occupancy, world_size=self.world.size, world_bounds=self.world.bounds,
            period=robot.controller_period * self.dt, goals=robot.goals)
        robot.controller = controller
        if not isinstance(controller, FunctionController):
            controller.reset(info)
        return controller

    # hooks: how services (the game, video, views) observe a run ----------------------------
    def on_step(self, callback: Callable[["Simulation"], None]) -> Callable[["Simulation"], None]:
        """Register ``callback(sim)``, called after every physics step (in the order of
        registration, once the step's sensors, goals and zones are done); returns it."""
        self._callbacks.append(callback)
        return callback

    def on_contact(self, callback: Callable[["Simulation", Robot, str, str], None]) -> Callable:
        """Register ``callback(sim, robot, kind, name)``, called during a physics step when a
        contact of ``robot`` with something begins (``kind``: ``"wall"``, ``"obstacle"``,
        ``"map"``, ``"robot"`` or ``"movable"``, and its name); returns it."""
        self._contact_callbacks.append(callback)
        return callback

    def on_robot_finished(self, callback: Callable[["Simulation", Robot], None]) -> Callable:
        """Register ``callback(sim, robot)``, called when a robot stops running (its
        ``status`` and ``reason`` are set); returns it."""
        self._finish_callbacks.append(callback)
        return callback

    def finish(self, robot: Robot, status: str, reason: str = "") -> None:
        """End ``robot``'s run with ``status`` (one of :data:`arena.controller.STATUSES`): it
        halts, and a ``finished`` event is recorded."""
        robot.status = status
        robot.reason = reason
        robot.halt()
        self.emit("finished", robot=robot.name, status=status, **({"reason": reason} if reason else {}))
        for callback in self._finish_callbacks:
            callback(self, robot)

    def stop(self) -> None:
        """End the run after this step (a rule ended it, e.g. a match is decided)."""
        self.finished = True

    # public API -------------------------------------------------------------------------------

    def robot(self, name: str) -> Robot:
        return self.robot_by_name[name]

    def emit(self, kind: str, robot: str | None = None, **data: Any) -> None:
        """Record an event at the current time."""
        if len(self.events) < MAX_EVENTS:
            event = {"t": round(self.t, 9), "type": kind}
            if robot is not None:
                event["robot"] = robot
            event.update(data)
            self.events.append(event)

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
            if r.status == "running":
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
        # The hot loop of every run: robot.status is compared directly (not the ``running``
        # property) and per-robot lookups are hoisted.
        dt = self.dt
        robots = self.robots
        teleop = self.teleop
        steps = self.steps
        if self.movers is not None:
            self.movers.step(steps, self.t)
        for robot in robots:
            if robot.status != "running":
                continue
            if teleop and robot.name in teleop:
                self._command(robot, teleop[robot.name])
            elif robot.controller is not None and steps % robot.controller_period == 0:
                self._run_controller(robot)
            if robot.status == "running":
                robot.apply_twist(*robot.drive.update(dt), dt)
        if self.substeps == 1:
            self.world.space.step(dt)
        else:
            for _ in range(self.substeps):
                self.world.space.step(dt / self.substeps)
        self.steps = steps = steps + 1
        self.t = steps * dt
        trajectories = self.trajectories
        try:
            # Bodies do not move until the next physics step: read each pose once for the
            # path, sensors, goal check, recording and zones (Robot.pose returns the copy),
            # and hand the sensors one frame of this step.
            poses = [robot.read_pose() for robot in robots]
            for i, (x, y, th) in enumerate(poses):
                if not math.isfinite(x + y + th):     # NaN or infinite anywhere: the physics diverged
                    poses[i] = self._diverged(robots[i], (x, y, th))
            frame = self.frame
            frame.update(self.t, steps, poses)
            for robot, pose in zip(robots, poses):
                robot._pose_cache = pose
                robot.track_path()
                for sensor in robot.sensors:
                    if sensor._after_physics_hook:
                        sensor.after_physics(frame)
                    if steps % sensor.period_steps == 0:
                        sensor.reading = sensor.sample(frame)
                        if self.sensor_log is not None:
                            self._log_reading(robot, sensor)
                if robot.status == "running" and robot.goal is not None and self.goal_reached(robot):
                    self._reach_goal(robot)
                if not steps % trajectories[robot.name].every:
                    self._record(robot)
            if self.world.zones:
                self._update_zones()
        finally:
            for robot in robots:
                robot._pose_cache = None
        for callback in self._callbacks:
            callback(self)
        if self.t >= self.max_time - 1e-9:
            for robot in self.robots:
                if robot.running:
                    self._at_max_time(robot)
            self.finished = True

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

    def warn_limits(self) -> None:
        """Warn (:class:`~arena.drives.limits.LimitWarning`, once per robot and run) about each
        robot whose commands were limited on more than 1 % of its steps, naming the limits."""
        for robot in self.robots:
            text = robot.drive.limits.warning(robot.name)
            if text is not None and robot.name not in self._warned:
                self._warned.add(robot.name)
                warnings.warn(LimitWarning(text), stacklevel=3)

    def _out_of_wall_time(self) -> None:
        """The run's wall-clock limit is reached: the robots still running end with ``timeout``."""
        reason = f"wall-clock limit of {self.wall_limit:g} s reached"
        self.emit("wall_limit", seconds=self.wall_limit)
        for robot in self.robots:
            if robot.status == "running":
                self.finish(robot, "timeout", reason)
        self.finished = True

    def result(self) -> RunResult:
        robots = {}
        for r in self.robots:
            robots[r.name] = RobotResult(
                status=r.status, time_to_goal=r.time_to_goal, path_length=r.path_length,
                collisions=r.collisions, final_pose=tuple(float(v) for v in r.pose),
                trajectory=self.trajectories[r.name].array(), reason=r.reason, error=r.error,
                score=self.scores.get(r.name), trajectory_columns=("t", "x", "y", "theta", *r.drive.state_columns),
                goals=tuple(zip(r.goals, r.goal_times)) if len(r.goals) > 1 else (),
                clipped_steps=r.drive.limits.clipped_steps, max_excess=r.drive.limits.summary(),
                driven_steps=r.drive.limits.steps)
        return RunResult(scenario=self.name, seed=self.seed, sim_time=round(self.t, 9),
                         wall_time=self.wall_time, steps=self.steps, robots=robots,
                         events=list(self.events), scores=dict(self.scores), ranking=list(self.ranking),
                         sensors=self.sensor_log.snapshot() if self.sensor_log is not None else [])

    # internals ----------------------------------------------------------------------------
    def _log_reading(self, robot: Robot, sensor: Any) -> None:
        self.sensor_log.add(robot.name, sensor, round(self.t, 9))  # type: ignore[union-attr]

    def observation(self, robot: Robot | str) -> Observation:
        """What ``robot`` (a robot or its name) senses now: the :class:`~arena.Observation` its
        controller is given (``obs["lidar"]``, ``obs.goal``, ``obs.t``), e.g. to look at the
        readings between :meth:`step` calls.

        >>> import arena
        >>> sim = arena.load({"world": {"size": [4, 3]}, "robots": [{"pose": [1, 1.5, 0], "model": "nav_lidar"}]})
        >>> obs = sim.observation("r1")
        >>> sorted(obs.readings), float(obs["lidar"].ranges.min())    # the wall behind, 1 m away
        (['bump', 'lidar', 'pose'], 1.0)
        """
        if isinstance(robot, str):
            robot = self.robot_by_name[robot]
        readings = {s.name: s.reading for s in robot.sensors}
        return Observation(self.t, robot.goal, readings, robot.name, robot.drive.state())

    def _run_controller(self, robot: Robot) -> None:
        try:
            if self.wall_limit is None:
                command = robot.controller.step(self.observation(robot))  # type: ignore[union-attr]
            else:
                with time_limit(self._call_limit(), self.wall_limit):
                    command = robot.controller.step(self.observation(robot))  # type: ignore[union-attr]
            self._command(robot, command)
        except KeyboardInterrupt:
            raise
        except BaseException as exc:  # noqa: BLE001 - a user's controller may raise anything: the run goes on
            self._controller_fault(robot, exc, "step")

    def _call_limit(self) -> float | None:
        """The wall-clock time a controller call may take now: the limit, or what is left of the run's."""
        if self.wall_limit is None:
            return None
        if self._deadline is None:
            return self.wall_limit
        return max(1e-3, min(self.wall_limit, self._deadline - time.perf_counter()))

    def _controller_fault(self, robot: Robot, exc: BaseException, call: str) -> None:
        """End ``robot`` with status ``error``: its controller's ``call`` raised ``exc``."""
        summary, text = fault_text(exc)
        robot.error = text
        robot.controller = None if call == "__init__" else robot.controller
        self.emit("controller_error", robot=robot.name, message=summary, call=call)
        if robot.status == "running":
            self.finish(robot, "error", f"controller {call}() raised {summary}"[:300])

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

    def _command(self, robot: Robot, command: Any) -> None:
        if command is None:
            return
        if isinstance(command, Done):
            status = command.status
            if status == "reached_goal" and not self.goal_reached(robot):
                status, reason = "done", "controller claimed reached_goal away from the goal"
            elif status not in STATUSES or status == "running":
                status, reason = "done", f"controller returned status {command.status!r}"
            else:
                reason = command.reason
            if status == "reached_goal":
                self._reach_goal(robot, reason)   # the last goal finishes the robot; before it, on to the next
                return
            self.finish(robot, status, reason)
            return
        robot.drive.command(command)
        robot.last_command = command

    def _at_max_time(self, robot: Robot) -> None:
        """Finish a robot still running at ``max_time``: its controller's
        :meth:`~arena.Controller.finish` may report that its work ended then, else ``timeout``."""
        done = None
        if robot.controller is not None and not (self.teleop and robot.name in self.teleop):
            try:
                with time_limit(self._call_limit(), self.wall_limit):
                    done = robot.controller.finish(self.observation(robot))
            except KeyboardInterrupt:
                raise
            except BaseException as exc:  # noqa: BLE001 - as in _run_controller
                self._controller_fault(robot, exc, "finish")
                return
        if isinstance(done, Done):
            self._command(robot, done)
        if robot.running:   # no Done, or one that only reached a goal before the last
            self.finish(robot, "timeout")

    def _record(self, robot: Robot) -> None:
        trajectory = self.trajectories[robot.name]
        if self.steps % trajectory.every:   # not a sample step: skip reading the pose (hot path)
            return
        x, y, th = robot.pose
        trajectory.maybe_add(self.steps, (self.t, x, y, th, *robot.drive.state_row()))

    def _on_robot_contact(self, arbiter, space, data) -> None:
        # The wildcard handler runs once per robot in the pair with that robot's shape first.
        shape_a, shape_b = arbiter.shapes
        owner = self.world.shape_owner.get(shape_a)
        if owner is None or owner[0] != "robot":
            return
        robot = self.robot_by_name[owner[1]]
        robot.collisions += 1
        other = self.world.shape_owner.get(shape_b, ("unknown", "?"))
        if len(self.events) < MAX_EVENTS:
            x, y = robot.body.position
            self.emit("collision", robot=robot.name, with_kind=other[0], with_name=other[1],
                      x=round(x, 6), y=round(y, 6))
        for callback in self._contact_callbacks:
            callback(self, robot, other[0], other[1])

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


def _is_yaml_text(text: str) -> bool:
    """Whether a string given to :func:`load` is YAML text rather than a path or a name."""
    return "\n" in text or ": " in text or text.lstrip().startswith("{")


def load(source: str | Path | dict[str, Any] | ScenarioSpec, seed: int | None = None,
         overrides: dict[str, Any] | None = None, wall_limit: float | None = None,
         controllers: bool = True) -> Simulation:
    """A :class:`Simulation` of a scenario, ready to :meth:`~Simulation.step` or
    :meth:`~Simulation.run` (raises ConfigError on bad input, naming file, line and key).

    ``source`` is a scenario file's path, a shipped scenario's short name (``"demo"``,
    ``"nav/open_01"``: ``arena list worlds``), YAML text (a string with a newline or a
    ``key: value``), a dict in the form of the files, or a :class:`ScenarioSpec`. In a dict a
    robot's ``controller`` may be a Controller object or class, or a function ``step(obs)``.
    ``overrides`` set keys as ``--set`` does (``{"robots[0].pose": [1, 2, 0]}``); ``seed``
    replaces the scenario's. ``wall_limit`` [s] bounds the wall-clock time of each controller
    call and of the run (:mod:`arena.guard`); ``controllers=False`` imports and builds no
    controller, so no user code runs (``arena validate --no-import``).

    >>> import arena
    >>> arena.load("demo", overrides={"max_time": 1}).run().sim_time
    1.0
    >>> sim = arena.load({"world": {"size": [4, 3]}, "robots": [{"pose": [1, 1.5, 0], "model": "nav_lidar",
    ...                   "controller": lambda obs: arena.Twist(0.4)}], "max_time": 1})
    >>> round(sim.run().robots["r1"].final_pose[0], 1)
    1.4
    """
    if isinstance(source, ScenarioSpec):
        if overrides:
            raise TypeError("overrides apply when a scenario is read: give load() the file, text or dict")
        return Simulation(source, seed, wall_limit=wall_limit, controllers=controllers)
    if isinstance(source, dict):
        return Simulation(scenario_from_dict(source, overrides), seed, wall_limit=wall_limit, controllers=controllers)
    if isinstance(source, str) and _is_yaml_text(source):
        return Simulation(load_scenario_text(source, overrides), seed, wall_limit=wall_limit, controllers=controllers)
    if not isinstance(source, (str, Path)):
        raise TypeError(f"load() takes a path, a shipped scenario's name, YAML text, a dict or a ScenarioSpec, "
                        f"not {type(source).__name__}")
    return Simulation(load_scenario(source, overrides), seed, wall_limit=wall_limit, controllers=controllers)


def load_text(text: str, seed: int | None = None, overrides: dict[str, Any] | None = None,
              file: str = "<string>") -> Simulation:
    """Like :func:`load` for YAML text."""
    return Simulation(load_scenario_text(text, overrides, file=file), seed)
