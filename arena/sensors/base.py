"""The :class:`Sensor` base class shared by every sensor.

A sensor is built from its validated YAML spec and its own seeded random generator,
attached to its robot, and sampled by the simulation every ``period_steps`` physics steps
(its ``rate``). ``sample`` returns the reading a controller finds in ``obs[name]``.
Contact-driven sensors (bump ring) may also override ``after_physics``, called after every
physics step.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from ..config.schema import Field, Number, Pose as PoseSpec, Str

if TYPE_CHECKING:  # pragma: no cover
    from ..robot import Robot
    from ..sim import Simulation

__all__ = ["Sensor", "common_fields"]


def common_fields(default_rate: float | None) -> dict[str, Field]:
    """YAML keys every sensor accepts: ``name``, ``rate`` [Hz] and ``mount``."""
    return {
        "name": Field(Str(), None, "defaults to the type, numbered when repeated"),
        "rate": Field(Number(gt=0), default_rate, "[Hz]; default " + ("every step" if default_rate is None else f"{default_rate:g} Hz")),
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
        self.robot: "Robot | None" = None
        self.reading: Any = None

    def attach(self, robot: "Robot", dt: float) -> None:
        """Bind to ``robot``; sets the sampling period in physics steps."""
        self.robot = robot
        if "after_physics" in vars(self):   # set on the instance: call it too
            self._after_physics_hook = True
        self.period_steps = 1 if self.rate is None else max(1, int(round(1.0 / (self.rate * dt))))

    def mount_pose(self) -> tuple[float, float, float]:
        """World pose of the sensor's mount."""
        assert self.robot is not None
        x, y, th = self.robot.pose
        mx, my, mth = self.mount
        c, s = math.cos(th), math.sin(th)
        return (x + c * mx - s * my, y + s * mx + c * my, th + mth)

    def after_physics(self, sim: "Simulation") -> None:
        """Called after every physics step (for contact-driven sensors)."""

    def sample(self, sim: "Simulation") -> Any:
        """Take a reading of the world now."""
        raise NotImplementedError

    def record(self, reading: Any) -> Any:
        """A JSON-friendly form of a reading, for recorded runs."""
        if hasattr(reading, "_asdict"):
            return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in reading._asdict().items()}
        return reading
