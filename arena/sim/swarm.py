"""The step of many robots: Python work only for the robots with something to do.

With many robots (the batched path, :class:`~arena.sim.bodies.BodyBatch`) a step keeps what
every robot does in arrays and calls Python for a robot only when it has something to do:

- before the physics, robots whose controller is due (at its rate), robots driven by hand
  (teleop) and robots whose drive moves by itself (steering, acceleration limits, noise,
  ideal kinematics) are called one by one, in index order (a controller class with a
  batched form, :mod:`arena.sim.batched`, is called once for all its robots due, and each
  robot is given its command in its turn); a drive that holds its command on
  its steady path is *parked* (:mod:`arena.drives.parking`): not called, its steps counted
  on the swarm's lot and settled when it is read, its body twist kept in an array;
- after the physics, the poses are read as arrays; path lengths and last poses are arrays
  (the distances by :func:`math.hypot`, as one by one); a goal is checked exactly (with
  :func:`math.hypot`) only for the robots an array test finds near it; the sensors due are
  sampled in robot order from a plan made once per sampling pattern; every trajectory is
  sampled at once (:class:`~arena.recording.TrajectoryBatch`); the poses list of the sensing
  frame is built only when something reads it.

What the robots read (status, goal, controller, path length, last pose) is kept here through
the :class:`~arena.robot.Robot`'s properties, which report each change (:meth:`Swarm.changed`).
The results are the one-by-one path's to the last bit (``tests/test_vector_path.py``,
``tests/test_batched_controllers.py``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..drives.parking import ParkingLot
from ..sensors.frame import SensingFrame
from .batched import Batches

__all__ = ["Swarm", "ArrayPoseFrame"]

#: relative margin of the array goal test (numpy's hypot may differ from math.hypot in the last bit)
_GOAL_MARGIN = 1e-9


class ArrayPoseFrame(SensingFrame):
    """A :class:`~arena.sensors.frame.SensingFrame` given the poses as arrays: its ``poses``
    list is built from them on first read in each frame (the same floats)."""

    _arrays: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
    _pose_list: list[tuple[float, float, float]] | None = None

    @property  # type: ignore[override]
    def poses(self) -> list[tuple[float, float, float]]:
        poses = self._pose_list
        if poses is None:
            x, y, th = self._arrays  # type: ignore[misc]
            poses = self._pose_list = list(zip(x.tolist(), y.tolist(), th.tolist()))
        return poses

    @poses.setter
    def poses(self, value: list[tuple[float, float, float]] | None) -> None:
        self._pose_list = value

    def update_arrays(self, t: float, step: int, x: np.ndarray, y: np.ndarray, th: np.ndarray) -> None:
        """:meth:`update` with the poses as arrays ``x, y, theta``."""
        self._arrays = (x, y, th)
        self.update(t, step, None)  # type: ignore[arg-type]


class Swarm:
    """The robots' state of one simulation in arrays, and the batched step's two halves."""

    def __init__(self, sim: Any) -> None:
        """``sim``: the :class:`~arena.sim.Simulation` (its robots, bodies, frame and hooks)."""
        robots = sim.robots
        self.sim = sim
        self.robots = robots
        n = len(robots)
        #: the steps of the parked drives (arena.drives.parking)
        self.lot = ParkingLot()
        self.parked = np.zeros(n, dtype=bool)
        self.ideal = np.array([r.ideal for r in robots], dtype=bool)
        #: each robot's body twist ``(vx, vy, omega)`` of its last drive update
        self.twists = np.zeros((n, 3))
        #: each robot's path length and last finite pose ``(x, y, theta)`` (rows), read and
        #: written through Robot.path_length and Robot.last_finite_pose
        self.path = np.array([r.path_length for r in robots], dtype=float)
        self.last = np.array([r.last_finite_pose for r in robots], dtype=float).reshape(n, 3).T.copy()
        self.running = np.zeros(n, dtype=bool)
        self.goal_x = np.full(n, np.nan)
        self.goal_y = np.full(n, np.nan)
        self._period_of = [0] * n                           # 0: no controller
        self._groups: dict[int, set[int]] = {}              # controller period -> robots
        self._group_arrays: dict[int, np.ndarray] = {}
        self._dirty: list[int] = list(range(n))
        #: the robots whose controllers are called in batches (arena.sim.batched)
        self.batches = Batches(self)
        for robot in robots:
            robot._swarm = self
        self._sync()
        # the sensors in robot order, their periods, and which to call in each sampling pattern
        self._sensors = [(robot, sensor) for robot in robots for sensor in robot.sensors]
        self._periods = sorted({s.period_steps for _, s in self._sensors})
        self._plans: dict[tuple[bool, ...], list[tuple[Any, Any, bool]]] = {}

    def changed(self, index: int) -> None:
        """Robot ``index``'s status, goal or controller changed (its properties call this)."""
        self._dirty.append(index)

    def _sync(self) -> None:
        """Bring the arrays of the robots that changed up to date."""
        dirty, self._dirty = self._dirty, []
        for i in set(dirty):
            robot = self.robots[i]
            running = robot.status == "running"
            self.running[i] = running
            if not running and self.parked[i]:
                robot.drive.unpark()
                self.parked[i] = False
            goal = robot.goal
            self.goal_x[i], self.goal_y[i] = (np.nan, np.nan) if goal is None else (goal[0], goal[1])
            period = robot.controller_period if robot.controller is not None else 0
            old = self._period_of[i]
            if period != old:
                if old:
                    self._groups[old].discard(i)
                    self._group_arrays.pop(old, None)
                if period:
                    self._groups.setdefault(period, set()).add(i)
                    self._group_arrays.pop(period, None)
                self._period_of[i] = period
            self.batches.sync(i, period)
        #: whether a running robot has a goal (else a step checks none)
        self.goals = bool((self.running & ~np.isnan(self.goal_x)).any())
        #: the robots whose bodies the step drives (running, not ideal)
        self.driven = self.running & ~self.ideal

    def _due(self, steps: int) -> np.ndarray | None:
        """The robots whose controller is due at ``steps`` (a mask), or None: none."""
        due = None
        for period, members in self._groups.items():
            if steps % period or not members:
                continue
            rows = self._group_arrays.get(period)
            if rows is None:
                rows = self._group_arrays[period] = np.array(sorted(members), dtype=np.intp)
            if due is None:
                due = np.zeros(len(self.robots), dtype=bool)
            due[rows] = True
        return due

    # before the physics -------------------------------------------------------------------
    def controls(self, steps: int, dt: float) -> None:
        """Call the controllers due, the teleop commands and the drives not parked (in index
        order), park the drives that hold their commands, and drive every body."""
        sim, robots, lot, parked = self.sim, self.robots, self.lot, self.parked
        batches = self.batches
        if lot.woken:
            parked[lot.woken] = False
            batches.stale(lot.woken)
            lot.woken.clear()
        if self._dirty:
            self._sync()
        need = self.running & ~parked
        due = self._due(steps)
        pending = None
        if due is not None:
            pending = batches.run(steps, due, sim.teleop)   # the batched controllers' commands
            need |= due
            if pending:
                need[list(pending)] = True
        teleop = sim.teleop
        if teleop:
            for name in teleop:
                robot = sim.robot_by_name.get(name)
                if robot is not None:
                    need[robot.index] = True
        updated: list[int] = []
        twists: list[tuple[float, float, float]] = []
        to_park: list[int] = []
        run_controller, update = sim._run_controller, self._update
        for robot in map(robots.__getitem__, np.flatnonzero(need).tolist()):
            if robot._status != "running":
                continue
            if teleop and robot.name in teleop:
                sim._command(robot, teleop[robot.name])
            elif pending and robot.index in pending:
                batches.apply(robot, pending[robot.index])
            elif robot._controller is not None and steps % robot._controller_period == 0:
                run_controller(robot)   # a parked drive given its command again stays parked
            if robot._status == "running" and robot.drive._park is None:
                update(robot, dt, updated, twists, to_park)
        if batches.events:   # those of robots that ended before their turn
            batches.events.clear()
        if lot.woken:   # drives changed by another robot's controller during the loop
            batches.stale(lot.woken)
            done = set(updated)
            for i in lot.woken:
                robot = robots[i]
                if robot._status == "running" and i not in done and robot.drive._park is None:
                    done.add(i)
                    self._update(robot, dt, updated, twists, to_park)
            lot.woken.clear()
        if updated:
            parked[updated] = False
        lot.ticks += 1   # this step's update of every parked drive
        for i in to_park:
            robots[i].drive.park(lot, i, dt)
        if to_park:
            parked[to_park] = True
        if updated:
            self.twists[updated] = twists
        if self._dirty:
            self._sync()
        sim.bodies.drive_rows(self.driven, self.twists, dt)  # type: ignore[union-attr]

    def _update(self, robot: Any, dt: float, updated: list[int], twists: list, to_park: list[int]) -> None:
        drive = robot.drive
        twist = drive.update(dt)
        if robot.ideal:   # an ideal body takes its twist itself, in free space
            robot.drive_body(twist, dt)
            return
        updated.append(robot.index)
        twists.append(twist)
        if drive._steady and drive._held is None:   # the next update repeats this one
            to_park.append(robot.index)

    # after the physics -----------------------------------------------------------------------
    def after_physics(self, steps: int) -> None:
        """The path lengths, sensors, goal checks and trajectory samples of a step."""
        sim, robots = self.sim, self.robots
        x, y, th = sim.bodies.pose_arrays()  # type: ignore[union-attr]
        if not np.isfinite(x + y + th).all():
            x, y, th = x.copy(), y.copy(), th.copy()
            for i in np.flatnonzero(~np.isfinite(x + y + th)).tolist():   # the physics diverged
                x[i], y[i], th[i] = sim._diverged(robots[i], (float(x[i]), float(y[i]), float(th[i])))
        last = self.last
        dx, dy = (x - last[0]).tolist(), (y - last[1]).tolist()
        self.path += np.fromiter(map(math.hypot, dx, dy), dtype=float, count=len(dx))
        last[0], last[1], last[2] = x, y, th
        frame = sim.frame
        frame.update_arrays(sim.t, steps, x, y, th)
        if self._sensors:
            self._sense(steps)
        if self._dirty:
            self._sync()
        if self.goals:
            with np.errstate(invalid="ignore", over="ignore"):
                near = np.hypot(x - self.goal_x, y - self.goal_y) <= sim.goal_tolerance * (1.0 + _GOAL_MARGIN)
            near &= self.running
            if near.any():
                for i in np.flatnonzero(near).tolist():
                    robot = robots[i]
                    if robot._status == "running" and robot._goal is not None and sim.goal_reached(robot):
                        sim._reach_goal(robot)
        self.record(steps, x, y, th)

    def _sense(self, steps: int) -> None:
        key = tuple(steps % p == 0 for p in self._periods)
        plan = self._plans.get(key)
        if plan is None:
            due = {p for p, d in zip(self._periods, key) if d}
            plan = [(robot, sensor, sensor.period_steps in due) for robot, sensor in self._sensors
                    if sensor._after_physics_hook or sensor.period_steps in due]
            if len(self._plans) >= 64:
                self._plans.clear()
            self._plans[key] = plan
        frame, sim = self.sim.frame, self.sim
        log = sim.sensor_log
        for robot, sensor, sample in plan:
            if sensor._after_physics_hook:
                sensor.after_physics(frame)
            if sample:
                sensor.reading = sensor.sample(frame)
                if log is not None:
                    sim._log_reading(robot, sensor)

    def record(self, steps: int, x: np.ndarray, y: np.ndarray, th: np.ndarray) -> None:
        """Sample every trajectory at ``steps`` (when it is a sampling step)."""
        batch = self.sim.trajectory_batch
        if steps % batch.every:
            return
        extra = [(i, self.robots[i].drive.state_row()) for i in batch._extra]
        batch.add(steps, self.sim.t, x, y, th, extra)

