"""The :class:`Sensor` base class shared by every sensor.

A sensor is built from its validated YAML spec and its own seeded random generator,
attached to its robot, and sampled by the simulation every ``period_steps`` physics steps
(its ``rate``). ``sample(frame)`` returns the reading a controller finds in ``obs[name]``;
the :class:`~arena.sensors.frame.SensingFrame` is everything the sensor sees of the world
this step (time, robot poses, ray casts against the map, robots and objects). Contact-driven
sensors (bump ring) may also override ``after_physics(frame)``, called after every physics
step. Besides the frame a sensor reads only its own robot (``self.robot``: its body,
shape and drive), the hardware it is mounted on.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from ..config.schema import Field, Number, Pose as PoseSpec, Str

if TYPE_CHECKING:  # pragma: no cover
    from .frame import SensingFrame

__all__ = ["Sensor", "common_fields"]


def common_fields(default_rate: float | None) -> dict[str, Field]:
    """YAML keys every sensor accepts: ``name``, ``rate`` [Hz] and ``mount``."""
    return {
        "name": Field(Str(), None, "defaults to the type, numbered when repeated"),
        "rate": Field(Number(ge=1e-3, le="10 kHz"), default_rate, "[Hz]; default " + ("every step" if default_rate is None else f"{default_rate:g} Hz")),
        "mount": Field(PoseSpec(), (0.0, 0.0, 0.0), "[x, y, heading_deg] on the body"),
    }


class Sensor:
    """Base of all sensors."""

    type_name: ClassVar[str] = "sensor"
    #: True when the class overrides :meth:`after_physics`: the simulation calls it only then
    #: (it would run for every sensor after every physics step)
    _after_physics_hook: ClassVar[bool] = False

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        cls._after_physics_hook = cls.after_physics is not Sensor.after_physics

    def __init__(self, name: str, params: dict[str, Any], rng: np.random.Generator) -> None:
        self.name = name
        self.params = params
        self.rng = rng
        self.rate: float | None = params.get("rate")
        self.mount: tuple[float, float, float] = tuple(params.get("mount", (0.0, 0.0, 0.0)))  # type: ignore[assignment]
        self.period_steps = 1
        #: the robot the sensor is mounted on (its ``index``, ``pose``, ``body``, ``shape``, ``drive``)
        self.robot: Any = None
        self.index = -1                    # the robot's index (its pose in ``frame.poses``)
        self.reading: Any = None

    def attach(self, robot: Any, dt: float) -> None:
        """Bind to ``robot``; sets the sampling period in physics steps."""
        self.robot = robot
        self.index = robot.index
        if "after_physics" in vars(self):   # set on the instance: call it too
            self._after_physics_hook = True
        self.period_steps = 1 if self.rate is None else max(1, int(round(1.0 / (self.rate * dt))))

    def mount_pose(self, frame: "SensingFrame | None" = None) -> tuple[float, float, float]:
        """World pose of the sensor's mount (in ``frame``; without one, where the robot is now)."""
        assert self.robot is not None
        x, y, th = frame.poses[self.index] if frame is not None else self.robot.pose
        mx, my, mth = self.mount
        c, s = math.cos(th), math.sin(th)
        return (x + c * mx - s * my, y + s * mx + c * my, th + mth)

    def after_physics(self, frame: "SensingFrame") -> None:
        """Called after every physics step (for contact-driven sensors)."""

    def sample(self, frame: "SensingFrame") -> Any:
        """Take a reading of the world in ``frame``."""
        raise NotImplementedError

    def fields(self, reading: Any) -> Any:
        """A reading as named values for the sensor log (arrays stay arrays), or the reading
        itself when it has no fields; :meth:`record` is its JSON-friendly form."""
        if hasattr(reading, "_asdict"):
            return reading._asdict()
        return reading

    def record(self, reading: Any) -> Any:
        """A JSON-friendly form of a reading, for recorded runs."""
        data = self.fields(reading)
        if isinstance(data, dict):
            return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in data.items()}
        return data
