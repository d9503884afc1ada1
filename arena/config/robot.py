"""Robots as a file describes them: the model (shape, mass, drive, sensors) and each robot's
name, start pose, goal, controller and team.

A drive's and a sensor's spec hold the keys their registered plugin validated, and are also
read-only mappings of them (``drive["wheel_radius"]``, ``sensor["type"]``): the form
controllers receive them in (:class:`arena.RobotInfo`).

>>> from arena.config.schema import Ctx
>>> model = robot_model_schema().check({"shape": {"type": "circle", "radius": 0.2},
...     "drive": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.1},
...     "sensors": [{"type": "lidar"}, {"type": "lidar"}]}, Ctx(file="bot.yaml"))
>>> [s.name for s in model.sensors], model.drive["type"], dict(model.drive)["max_wheel_speed"]
(['lidar', 'lidar2'], 'differential', 20.0)
>>> model.to_dict()["shape"], model.to_dict()["drive"]
({'type': 'circle', 'radius': 0.2}, {'type': 'differential', 'wheel_radius': 0.05, 'axle_half_length': 0.1})
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any, ClassVar

from ..controller import Controller
from ..geometry import Pose
from .defaults import DEFAULTS
from .behavior import BehaviorSpec, behavior_schema
from .registry import DRIVES, SENSORS
from .schema import Ctx, Either, Field, KeywordArgs, ListOf, Mapping, Number, Pose as PoseSpec, Spec, Str, Typed, Vec
from .specs import Build, Params, Source, dump, frozen, spec_dict
from .world import PLACEMENT_KEYS, ShapeOf

__all__ = ["DriveSpec", "SensorSpec", "ModelSpec", "ControllerRef", "RobotSpec", "PyController",
           "robot_model_schema", "robot_schema"]


@dataclass(frozen=True, eq=False)
class DriveSpec(Params):
    """A robot's drive: its registered ``type`` and validated keys (angles in radians)."""

    registry: ClassVar[Any] = DRIVES

    type: str
    params: MappingProxyType
    source: Source = field(default_factory=Source)


@dataclass(frozen=True, eq=False)
class SensorSpec(Params):
    """One sensor of a robot model: ``type``, ``name`` and validated keys (``rate``, ``mount``, ...)."""

    registry: ClassVar[Any] = SENSORS

    type: str
    name: str
    params: MappingProxyType
    source: Source = field(default_factory=Source)

    @classmethod
    def build(cls, checked: dict, source: Source) -> "SensorSpec":
        return cls(checked["type"], checked["name"], frozen({k: v for k, v in checked.items() if k != "type"}), source)

    def named(self, name: str) -> "SensorSpec":
        return replace(self, name=name, params=frozen({**self.params, "name": name}))


def _named_sensors(sensors: list[SensorSpec], source: Source) -> tuple[SensorSpec, ...]:
    """Sensors without a name are named by their type (``lidar``, ``lidar2``, ...); two of
    one name are an error."""
    seen: dict[str, int] = {}
    counts: dict[str, int] = {}
    out = []
    for i, sensor in enumerate(sensors):
        if sensor.name is None:
            counts[sensor.type] = counts.get(sensor.type, 0) + 1
            n = counts[sensor.type]
            sensor = sensor.named(sensor.type if n == 1 else f"{sensor.type}{n}")
        if sensor.name in seen:
            raise source.child(f"sensors[{i}].name").error(
                f"duplicate sensor name {sensor.name!r} (also sensors[{seen[sensor.name]}])")
        seen[sensor.name] = i
        out.append(sensor)
    return tuple(out)


@dataclass(frozen=True)
class ModelSpec:
    """A robot model: shape (body frame), mass and limits, drive and sensors."""

    shape: Any   # a registered arena.shapes.Shape (for a model: in the body frame)
    drive: DriveSpec
    sensors: tuple[SensorSpec, ...] = ()
    name: str | None = None
    mass: float = DEFAULTS["robot_mass"]
    friction: float = DEFAULTS["robot_friction"]
    max_accel: float = DEFAULTS["max_accel"]
    max_angular_accel: float = DEFAULTS["max_angular_accel"]
    description: str | None = None
    color: str | None = None
    source: Source = field(default_factory=Source, compare=False)

    @classmethod
    def build(cls, checked: dict, source: Source) -> "ModelSpec":
        return cls(shape=checked["shape"], drive=checked["drive"], sensors=_named_sensors(checked["sensors"], source),
                   name=checked["name"], mass=checked["mass"], friction=checked["friction"],
                   max_accel=checked["max_accel"], max_angular_accel=checked["max_angular_accel"],
                   description=checked["description"], color=checked["color"], source=source)

    def to_dict(self) -> dict[str, Any]:
        out = spec_dict(self, robot_model_schema())
        out["shape"] = {k: v for k, v in self.shape.to_dict().items() if k not in PLACEMENT_KEYS}
        return out


@dataclass(frozen=True, eq=False)
class ControllerRef:
    """A robot's controller: ``ref`` (a shipped controller's name, ``module:Class``,
    ``file.py:Class``, or from Python a Controller object or class or a function),
    ``params``, ``rate``."""

    ref: Any
    params: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))
    rate: float | None = None
    source: Source = field(default_factory=Source)
    #: the params mapping as the file held it (with the line of each key), for the errors of
    #: :func:`arena.config.params.check_params`
    params_read: Any = field(default=None, compare=False, repr=False)

    @classmethod
    def build(cls, checked: Any, source: Source) -> "ControllerRef":
        if not isinstance(checked, dict):     # a name, or a controller given in Python
            return cls(checked, MappingProxyType({}), None, source)
        return cls(checked["class"], frozen(checked["params"]), checked["rate"], source, checked["params"])

    def params_ctx(self) -> Ctx:
        """Where the params are: their file, key path and line (each key's line is in
        :attr:`params_read`)."""
        where = self.source.child("params")
        read = self.params_read
        return Ctx(file=getattr(read, "file", None) or where.file, path=where.key,
                   line=getattr(read, "line", None) or where.line)

    def to_dict(self) -> Any:
        if not self.params and self.rate is None:
            return _ref_text(self.ref)
        out: dict[str, Any] = {"class": _ref_text(self.ref)}
        if self.params:
            out["params"] = dump(KeywordArgs(), dict(self.params))
        if self.rate is not None:
            out["rate"] = self.rate
        return out

    def __eq__(self, other: object) -> bool:
        return isinstance(other, ControllerRef) and (self.ref, dict(self.params), self.rate) == (
            other.ref, dict(other.params), other.rate)

    __hash__ = None  # type: ignore[assignment]


@dataclass(frozen=True)
class RobotSpec:
    """One robot of a scenario: its name, model, start pose, goal (or several ``goals``, reached
    in order), controller or behaviour, team, colour."""

    name: str | None
    model: ModelSpec
    pose: Pose
    goal: tuple[float, float] | None = None
    controller: ControllerRef | None = None
    team: str | None = None
    color: str | None = None
    goals: tuple[tuple[float, float], ...] | None = None
    behavior: BehaviorSpec | None = None
    source: Source = field(default_factory=Source, compare=False)

    @classmethod
    def build(cls, checked: dict, source: Source) -> "RobotSpec":
        if checked["goal"] is not None and checked["goals"] is not None:
            raise source.child("goals").error("give either goal (one) or goals (several, reached in order)")
        if checked["controller"] is not None and checked["behavior"] is not None:
            raise source.child("behavior").error("give either a controller or a behavior, not both")
        goals = tuple(checked["goals"]) if checked["goals"] is not None else None
        return cls(name=checked["name"], model=checked["model"], pose=Pose(*checked["pose"]), goal=checked["goal"],
                   controller=checked["controller"], team=checked["team"], color=checked["color"], goals=goals,
                   behavior=checked["behavior"], source=source)

    @property
    def goal_sequence(self) -> tuple[tuple[float, float], ...]:
        """Every goal of the robot in the order it reaches them (``goals``, or ``goal`` alone)."""
        if self.goals is not None:
            return self.goals
        return () if self.goal is None else (self.goal,)

    def to_dict(self) -> dict[str, Any]:
        return spec_dict(self, robot_schema())


def robot_model_schema() -> Build:
    """A robot model (``model:`` of a robot, or a robot file): a :class:`ModelSpec`."""
    return Build(Mapping({
        "name": Field(Str(), None),
        "description": Field(Str(), None),
        "shape": Field(ShapeOf({}, "robot shape", body=True)),
        "mass": Field(Number(ge="1 g", le="10 t"), DEFAULTS["robot_mass"], "[kg]"),
        "friction": Field(Number(ge=0, le=10), DEFAULTS["robot_friction"]),
        "max_accel": Field(Number(ge=1e-3, le="10000 m/s^2"), DEFAULTS["max_accel"],
                           "[m/s^2] bound of the control-body force (mass x max_accel)"),
        "max_angular_accel": Field(Number(ge=1e-3, le="100000 rad/s^2"), DEFAULTS["max_angular_accel"], "[rad/s^2]"),
        "drive": Field(Build(Typed(DRIVES.schemas, "drive type"), DriveSpec.build)),
        "sensors": Field(ListOf(Build(Typed(SENSORS.schemas, "sensor type"), SensorSpec.build), max_len=64), []),
        "color": Field(Str(), None),
    }, name="robot model"), ModelSpec.build)


class PyController(Spec):
    """A controller given in Python, in a scenario built as a dict: a :class:`~arena.Controller`
    object or class, or a function ``step(obs)``."""

    expected = "a Controller object or class, or a function step(obs)"

    def check(self, value: Any, ctx: Ctx) -> Any:
        if isinstance(value, Controller) or (callable(value) and not isinstance(value, (str, bytes))):
            return value
        raise self.fail(ctx, value)


_CONTROLLER = Either((
    Mapping({"class": Field(Either((Str(), PyController()), "a controller's name, 'module:Class' or "
                                                            "'file.py:Class'")),
             "params": Field(KeywordArgs(), {}),
             "rate": Field(Number(ge=1e-3, le="10 kHz"), None)}),
    Str(),
    PyController(),
), "a shipped controller's name (bug2), 'module:Class', 'file.py:Class' or {class: ..., params: {...}} "
   "(from Python also a Controller object or class, or a function)")


def _ref_text(ref: Any) -> Any:
    """A Python controller as a file would name it (``module:Class``) when it can be imported
    by that name; else the object itself (such a scenario cannot be written to a file)."""
    if isinstance(ref, str):
        return ref
    target = ref if callable(ref) and not isinstance(ref, Controller) else None
    module = getattr(target, "__module__", None)
    qualname = getattr(target, "__qualname__", "")
    if module and module != "__main__" and qualname and "<" not in qualname:
        return f"{module}:{qualname}"
    return ref


def robot_schema() -> Build:
    """One entry of a scenario's ``robots:``: a :class:`RobotSpec`."""
    return Build(Mapping({
        "name": Field(Str(), None, "defaults to r1, r2, ..."),
        "model": Field(robot_model_schema()),
        "pose": Field(PoseSpec(), doc="[x, y, heading_deg]"),
        "goal": Field(Vec(2), None),
        "goals": Field(ListOf(Vec(2), min_len=1), None, "[[x, y], ...] reached in order"),
        "controller": Field(Build(_CONTROLLER, ControllerRef.build), None),
        "behavior": Field(behavior_schema(), None, "moves the robot without a controller (arena.behaviors)"),
        "team": Field(Str(), None),
        "color": Field(Str(), None),
    }, name="robot"), RobotSpec.build)
