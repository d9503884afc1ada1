"""Controllers in a run: attached to their robots, called at their rate with an
observation, their commands given to the drives, and their faults ending their robot."""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from ..config.params import check_params
from ..config.robot import ControllerRef
from ..controller import (STATUSES, Controller, Done, FunctionController, Observation, RobotInfo, import_controller,
                          load_controller)
from ..errors import ControllerError
from ..guard import fault_text, time_limit
from ..observations import refcount
from ..robot import Robot
from .batched import batched_form

__all__ = ["Control"]



class Control:
    """The :class:`~arena.sim.Simulation`'s controller calls and their commands."""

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
        batched_form(controller)   # a step_many that breaks its form is refused now (ControllerError)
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
        # The observation is lazy: its readings dict and drive state are built if the
        # controller reads them, during the call, when they are what they were at its start.
        # One that outlives the call (kept by the controller: more references than this
        # frame's and getrefcount's own) is completed before the command changes the drive.
        # One nobody kept is the robot's spare, made the next observation (the same as a new one).
        obs = robot.observe(self.t)
        try:
            try:
                if self.wall_limit is None:
                    command = robot._controller.step(obs)  # type: ignore[union-attr]
                else:
                    with time_limit(self._call_limit(), self.wall_limit):
                        command = robot._controller.step(obs)  # type: ignore[union-attr]
            finally:
                if refcount(obs) > 2:   # this frame's and refcount's own: more is the controller's
                    obs.freeze()
                else:
                    robot._spare_obs = obs
            if command is not robot.last_command or not robot.drive.holds(command):
                self._command(robot, command)   # (else: given its last command again, it changes nothing)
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

    def _command(self, robot: Robot, command: Any) -> None:
        if command is None:
            return
        if command is robot.last_command and robot.drive.holds(command):
            # the drive holds it (Drive.command would only mark it fresh, which changes nothing
            # for a drive that holds its command), and a parked drive stays parked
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
