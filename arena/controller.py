"""The controller API: commands, observations and the :class:`Controller` base class.

A controller is a class with ``reset(robot)`` and ``step(obs)``, or a plain function
``step(obs)``. ``step`` returns a command (:class:`Twist` or the drive's wheel-level
command), ``None`` to keep the last one, or :class:`Done` to finish the robot.

>>> class Forward(Controller):
...     rate = 10
...     def step(self, obs):
...         return Twist(v=0.3)
>>> Forward().step(None)
Twist(v=0.3, omega=0.0, vy=0.0)
"""

from __future__ import annotations

import difflib
import importlib
import importlib.util
import inspect
import pkgutil
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Mapping, NamedTuple, Sequence

import numpy as np

from .errors import ControllerError
from .geometry import Pose
from .observations import Observation, Observations

__all__ = ["Twist", "Wheels", "Done", "Controller", "Observation", "Observations", "RobotInfo", "load_controller",
           "import_controller", "controller_ref", "shipped_controllers", "FunctionController", "STATUSES", "SHIPPED"]

STATUSES = ("reached_goal", "unreachable", "gave_up", "timeout", "error", "done", "running")


class Twist(NamedTuple):
    """Body-frame velocity command: forward speed [m/s], yaw rate [rad/s], leftward speed [m/s]."""

    v: float
    omega: float = 0.0
    vy: float = 0.0


class Wheels(NamedTuple):
    """Differential-drive wheel-level command: right and left wheel speeds [rad/s]."""

    right: float
    left: float


class Done(NamedTuple):
    """Returned by a controller to finish its robot with ``status`` (and an optional reason)."""

    status: str = "done"
    reason: str = ""


@dataclass
class RobotInfo:
    """What a controller may know about its robot at ``reset``.

    ``sensors`` maps sensor name to its spec, ``drive`` is the drive's spec: read-only
    mappings of their validated keys, ``type`` among them (``robot.drive["wheel_radius"]``,
    angles in radians); ``rng`` is the controller's own seeded
    random generator. ``world_map`` is the world's occupancy grid: only planners that the
    book gives the map (wave-front) should use it; ``world_size`` and ``world_bounds``
    (``x0, y0, x1, y1``) are the world rectangle. ``period`` [s] is the time between two
    calls of the controller's ``step`` (its rate rounded to whole physics steps of ``dt``).
    """

    name: str
    drive: Mapping[str, Any]
    sensors: dict[str, Mapping[str, Any]]
    goal: tuple[float, float] | None
    rng: np.random.Generator
    radius: float
    dt: float
    start: Pose
    world_map: Any = None
    world_size: tuple[float, float] | None = None
    world_bounds: tuple[float, float, float, float] | None = None
    period: float | None = None
    #: every goal of the robot, in the order it reaches them (``goal`` is the first; the
    #: observation's ``obs.goal`` is the current one)
    goals: tuple[tuple[float, float], ...] = ()

    def sensor_of_type(self, *types: str, name: str | None = None) -> str:
        """The name of the first sensor of one of ``types`` (or check ``name``), else raise."""
        if name is not None:
            if name not in self.sensors:
                raise ControllerError(f"robot {self.name!r} has no sensor named {name!r} "
                                      f"(it has: {', '.join(self.sensors) or 'none'})")
            return name
        for sensor_name, spec in self.sensors.items():
            if spec["type"] in types:
                return sensor_name
        have = ", ".join(f"{n} ({spec['type']})" for n, spec in self.sensors.items()) or "none"
        raise ControllerError(f"robot {self.name!r} has no {' or '.join(types)} sensor (it has: {have})")


class Controller:
    """Base class of controllers.

    Subclasses set ``rate`` [Hz] (``None``: every physics step), override ``step`` and
    optionally ``reset``. Keyword arguments of the constructor are the scenario's
    ``params``. ``self.rng`` is a seeded generator; ``self.event(kind, **data)`` records
    an event (hit point, mode switch, ...) in the run result.
    """

    rate: float | None = None

    def __init__(self, **params: Any) -> None:
        if params:
            raise TypeError(f"{type(self).__name__} takes no parameters, got {', '.join(params)}")

    # lifecycle -----------------------------------------------------------------------------
    def reset(self, robot: RobotInfo) -> None:
        """Called once before the first step."""

    def step(self, obs: Observation) -> Any:
        """Return a command, ``None`` (keep the last command) or :class:`Done`."""
        return None

    #: Optional batched form of :meth:`step`, a classmethod ``step_many(cls, controllers,
    #: observations)`` (an :class:`~arena.Observations`) returning what
    #: ``[c.step(o) for c, o in zip(controllers, observations)]`` would: the same commands,
    #: the same side effects in the same order. With many robots the simulation calls it once
    #: for all the robots of the class due in a step (docs/swarm.md); ``None``: one ``step``
    #: per robot. A subclass that overrides ``step`` and not ``step_many`` is called per robot.
    step_many: Callable[..., Sequence[Any]] | None = None

    def finish(self, obs: Observation) -> Done | None:
        """Asked once when the run stops at ``max_time`` with this robot still running.

        A controller whose work ended exactly then (a script whose last step ran up to
        ``max_time``) returns its :class:`Done`; ``None`` (the default) means status ``timeout``.
        """
        return None

    # helpers ---------------------------------------------------------------------------------
    rng: np.random.Generator
    _event_sink: Callable[..., None] | None = None

    def event(self, kind: str, **data: Any) -> None:
        """Record an event of this robot (e.g. ``self.event("hit_point", x=1.0, y=2.0)``)."""
        if self._event_sink is not None:
            self._event_sink(kind, **data)


class FunctionController(Controller):
    """Adapts a plain function ``step(obs)`` to the :class:`Controller` interface."""

    def __init__(self, func: Callable[[Observation], Any], rate: float | None = None, **params: Any) -> None:
        self._func = func
        self._params = params
        self.rate = rate if rate is not None else getattr(func, "rate", None)

    def step(self, obs: Observation) -> Any:
        return self._func(obs, **self._params) if self._params else self._func(obs)


#: the package of the shipped controllers (the repository's ``controllers/`` folder)
SHIPPED = "arena.controllers"


def _has_module(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except ImportError:     # a parent package is missing
        return False


def controller_ref(name: str) -> str:
    """A controller's short name → ``"module:Class"`` (a full reference is returned unchanged).

    ``bug1`` → ``arena.controllers.bug1:Bug1``, ``goto_pid`` → ``arena.controllers.goto_pid:GotoPID``:
    the shipped module ``<name>`` and its Controller class whose name is ``name`` without
    underscores, case-insensitively (``tangent_bug`` → ``TangentBug``).

    >>> controller_ref("tangent_bug")
    'arena.controllers.tangent_bug:TangentBug'
    >>> controller_ref("my_module:MyController")
    'my_module:MyController'
    """
    if ":" in name:
        return name
    camel = "".join(part[:1].upper() + part[1:] for part in name.split("_"))
    module_name = f"{SHIPPED}.{name}"
    if not name.isidentifier() or not _has_module(module_name):
        return f"{module_name}:{camel}"
    module = importlib.import_module(module_name)
    wanted = name.replace("_", "").lower()
    for attr, obj in vars(module).items():
        if (inspect.isclass(obj) and issubclass(obj, Controller) and obj.__module__ == module.__name__
                and attr.lower() == wanted):
            return f"{module_name}:{attr}"
    return f"{module_name}:{camel}"


def shipped_controllers() -> dict[str, type]:
    """Every shipped controller class by the name a file may give it: the module's name when
    the class is named after it (``bug2``), else ``module:Class`` (``games:SumoCharger``).

    >>> names = shipped_controllers()
    >>> names["tangent_bug"].__name__, "basic_motion:Figure8" in names
    ('TangentBug', True)
    """
    package = importlib.import_module(SHIPPED)
    out: dict[str, type] = {}
    for info in sorted(pkgutil.iter_modules(package.__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{SHIPPED}.{info.name}")
        for attr, obj in sorted(vars(module).items()):
            if (inspect.isclass(obj) and issubclass(obj, Controller) and obj.__module__ == module.__name__
                    and not attr.startswith("_")):
                short = info.name if attr.lower() == info.name.replace("_", "") else f"{info.name}:{attr}"
                out[short] = obj
    return out


def _module_name(name: str) -> str:
    """The module a reference names. ``controllers.bug2`` (the repository's folder, as older
    files name it) and ``games`` (a shipped module by its own name) are the installed
    ``arena.controllers.bug2`` and ``arena.controllers.games``; a module of the user's own
    of the same name wins (``controllers.x`` only when arena ships no ``x``)."""
    if name == "controllers" or name.startswith("controllers."):
        shipped = f"arena.{name}"
        if _has_module(shipped):
            return shipped
    elif name.isidentifier() and not _has_module(name) and _has_module(f"{SHIPPED}.{name}"):
        return f"{SHIPPED}.{name}"
    return name


def _import_target(ref: str, base_dir: Path) -> Any:
    if ":" not in ref:
        if ref.isidentifier():      # a short name: a shipped controller
            short = ref
            ref = controller_ref(ref)
            if not _has_module(ref.partition(":")[0]):
                names = list(shipped_controllers())
                hint = difflib.get_close_matches(short, names, n=1)
                raise ControllerError(
                    f"no shipped controller {short!r}" + (f" (did you mean {hint[0]!r}?)" if hint else "")
                    + f"; the shipped ones: {', '.join(names)}; your own: 'file.py:Class' or 'module:Class'")
    mod_name, _, attr = ref.rpartition(":")
    if not mod_name.strip() or not attr.isidentifier():   # no colon, no module or no class name
        raise ControllerError("controller class must be 'module:Class', 'path/file.py:Class' or a shipped "
                              f"controller's name (bug2), got {ref!r}")
    if mod_name.endswith(".py") or "/" in mod_name:
        path = Path(mod_name)
        if not path.is_absolute():
            path = base_dir / path
        if not path.is_file():
            raise ControllerError(f"controller file not found: {path}")
        key = f"arena_user_{abs(hash(str(path.resolve())))}"
        module = sys.modules.get(key)
        if module is None:
            spec = importlib.util.spec_from_file_location(key, path)
            assert spec is not None and spec.loader is not None
            module = importlib.util.module_from_spec(spec)
            sys.modules[key] = module
            try:
                spec.loader.exec_module(module)
            except Exception as exc:
                del sys.modules[key]
                raise ControllerError(f"importing {path} failed: {exc.__class__.__name__}: {exc}") from exc
    else:
        try:
            module = importlib.import_module(_module_name(mod_name))
        except (ImportError, ValueError, TypeError) as exc:   # "" and ".x" are not importable names
            raise ControllerError(f"cannot import controller module {mod_name!r}: {exc}") from exc
    try:
        return getattr(module, attr)
    except AttributeError:
        names = [n for n in dir(module) if not n.startswith("_")]
        hint = difflib.get_close_matches(attr, names, n=1)
        raise ControllerError(f"module {mod_name!r} has no {attr!r}"
                              + (f" (did you mean {hint[0]!r}?)" if hint else "")) from None


def import_controller(ref: str, base_dir: Path | None = None) -> Any:
    """The class or function a name (``"bug2"``), ``"module:Class"`` or ``"file.py:Class"``
    names (imported: the module's code runs); raises ControllerError when it cannot be found."""
    return _import_target(ref, base_dir or Path.cwd())


def load_controller(ref: Any, params: dict[str, Any] | None = None, base_dir: Path | None = None,
                    name: str | None = None) -> Controller:
    """A controller from a shipped controller's short name (``"bug2"``), ``"module:Class"``,
    ``"file.py:Class"`` (relative to ``base_dir``), a Controller class, a function
    ``step(obs)``, or a Controller object (returned as it is; it takes no ``params``).

    >>> load_controller("goto_pid", {"speed": 0.3}).__class__.__name__
    'GotoPID'
    >>> load_controller(lambda obs: Twist(0.2)).step(None)
    Twist(v=0.2, omega=0.0, vy=0.0)
    """
    params = dict(params or {})
    if isinstance(ref, Controller):
        if params:
            raise ControllerError(f"a controller object takes no params (got {', '.join(params)}): "
                                  "give its class instead, or build it with them")
        return ref
    target = _import_target(ref, base_dir or Path.cwd()) if isinstance(ref, str) else ref
    name = name or (ref if isinstance(ref, str) else getattr(ref, "__name__", repr(ref)))
    if inspect.isclass(target) and not issubclass(target, Controller):
        raise ControllerError(f"{name!r} is a class but not an arena.Controller subclass")
    if not inspect.isclass(target) and not callable(target):
        raise ControllerError(f"{name!r} is neither a Controller subclass nor a function")
    try:
        if inspect.isclass(target):
            return target(**params)
        return FunctionController(target, **params)
    except TypeError as exc:
        raise ControllerError(f"bad params for controller {name!r}: {_text(exc)}") from exc


def _text(exc: BaseException) -> str:
    """``str(exc)``, or its class name when its ``__str__`` raises (a user's exception may)."""
    try:
        return str(exc)
    except Exception:  # noqa: BLE001
        return f"{type(exc).__name__} (its message cannot be shown)"
