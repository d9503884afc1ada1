"""Range sensors on the one batched ray caster: lidar, sonar (single or ring) and IR.

All three cast their rays from their mount through the step's
:class:`~arena.sensors.frame.SensingFrame` (the one batched caster of
:mod:`arena.sensors.raycast`; the robot's own shape is ignored, other robots and movable
objects are seen), then add
their own seeded noise (:mod:`arena.sensors.noise`). Angles in the readings are in the
body frame, counter-clockwise from forward. Their shared mechanism (grouped reading, noise,
limits) is :class:`~arena.sensors.ranging.RangeSensor`.

* ``lidar`` (McGough §3.14, §8.4.2, §22.6.4) → :class:`~arena.sensors.readings.Scan`, ROS
  LaserScan naming, ``inf`` where nothing is within ``range_max`` or the beam dropped out.
* ``sonar`` (§8.4.2) → :class:`~arena.sensors.readings.Range`: per sensor the nearest echo
  within its cone (``cone_deg``, sampled by ``rays`` rays); a surface hit at an incidence
  angle above ``max_incidence_deg`` returns no echo (the book's missed reflection), so an
  oblique wall can read ``inf`` (no echo within range).
* ``ir`` (§9.1 Sharp triangulation, §5 GeekBot's servo-mounted IR) → ``Range`` with one
  reading, optionally as the Sharp-style voltage ``V = k/(d + d0) + v0`` quantised by an
  ADC, on a servo a controller turns with ``obs[name].servo.set(angle)``.
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from ..config.schema import Ctx, Field, Mapping, Number, Str, Vec, angle_deg
from ..config.registry import SENSORS
from .base import common_fields
from .group import fixed
from .ranging import RangeSensor
from .noise import noise_field
from .raycast import Beams
from .readings import Range, Scan

__all__ = ["RangeSensor", "Lidar", "Sonar", "IR", "Servo", "ring_angles", "sharp_voltage",
           "sharp_distance"]

_TWO_PI = 2.0 * math.pi


def _key_error(ctx: Ctx, key: str, message: str, found: Any) -> Exception:
    return Ctx(ctx.file, f"{ctx.path}.{key}" if ctx.path else key, ctx.line).error(message, found)


def _check_range(out: dict, ctx: Ctx) -> None:
    lo, hi = out["range"]
    if not lo < hi:
        raise _key_error(ctx, "range", "expected [min, max] with min < max", [lo, hi])


def _check_ring(out: dict, ctx: Ctx) -> None:
    if out["end"] < out["start"] or out["end"] - out["start"] > _TWO_PI + 1e-9:
        raise _key_error(ctx, "end_deg", "expected start_deg <= end_deg <= start_deg + 360",
                         math.degrees(out["end"]))


def ring_angles(count: int, start: float, end: float) -> np.ndarray:
    """Angles of a ring of ``count`` sensors: ``start + i (end - start)/(count - 1)``.

    >>> np.degrees(ring_angles(8, 0.0, math.radians(315))).round(6).tolist()
    [0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0]
    """
    if count == 1:
        return np.array([start])
    return start + (end - start) * np.arange(count) / (count - 1)


# --------------------------------------------------------------------------------------------
# lidar
# --------------------------------------------------------------------------------------------

def _check_lidar(out: dict, ctx: Ctx) -> None:
    if out["fov"] > _TWO_PI + 1e-9:
        raise _key_error(ctx, "fov_deg", "expected fov_deg <= 360", math.degrees(out["fov"]))
    _check_range(out, ctx)


LIDAR_SCHEMA = Mapping({
    **common_fields(10.0),
    "beams": Field(Number(integer=True, gt=0, le=100_000), 360, "number of beams"),
    "fov_deg": Field(Number(gt=0, le="36000 deg"), 360.0, "field of view, centred on the mount heading"),
    "range": Field(Vec(2, Number(ge=0, le="10 km")), (0.05, 10.0), "[min, max] m"),
    "noise": noise_field(),
}, name="lidar", check_extra=_check_lidar)


@SENSORS.register("lidar", LIDAR_SCHEMA)
class Lidar(RangeSensor):
    """A scanning laser range finder.

    Reading: :class:`~arena.sensors.readings.Scan` ``(ranges, angle_min, angle_increment,
    range_min, range_max)``; ``ranges`` is a numpy array, ``ranges[i]`` at body-frame angle
    ``angle_min + i·angle_increment``. A 360° scan has ``angle_increment = 2π/beams``
    starting at ``-π`` (no duplicate beam); a narrower one spans ``[-fov/2, fov/2]``.
    """

    hit_detail = False

    def __init__(self, name: str, params: dict[str, Any], rng: np.random.Generator) -> None:
        super().__init__(name, params, rng)
        beams, fov = params["beams"], params["fov"]
        if fov >= _TWO_PI - 1e-12:
            inc = _TWO_PI / beams
        else:
            inc = fov / (beams - 1) if beams > 1 else 0.0
        first = -fov / 2.0 if beams > 1 else 0.0
        self.rel_angles = first + inc * np.arange(beams)
        self.angle_min = self.mount[2] + first
        self.angle_increment = inc
        self._unit = np.column_stack([np.cos(self.rel_angles), np.sin(self.rel_angles)])
        self._ux, self._uy = self._unit[:, 0].copy(), self._unit[:, 1].copy()
        self.ray_count = self.range_count = beams

    def rays(self, frame: Any) -> tuple[np.ndarray, np.ndarray]:
        x, y, th = self.mount_pose(frame)
        c, s = math.cos(th), math.sin(th)
        ux, uy = self._ux, self._uy   # beam directions in the sensor frame, rotated to the world
        dirs = np.empty((len(ux), 2))
        np.subtract(c * ux, s * uy, out=dirs[:, 0])
        np.add(s * ux, c * uy, out=dirs[:, 1])
        return np.array([x, y]), dirs

    def batch_key(self) -> tuple[Any, ...]:
        """Lidars of one beam layout (count and field of view) share one :class:`Beams` table."""
        return (type(self), self.ray_count, self.range_count, self.params["fov"])

    @classmethod
    def rays_of(cls, sensors: Sequence["Lidar"], frame: Any) -> tuple[np.ndarray, Beams]:
        """:meth:`rays` of every lidar at once: the origins, and the beam table turned by each
        lidar's heading (the same arithmetic, element for element: the mount poses as
        :meth:`~arena.sensors.base.Sensor.mount_pose` computes them, ``math.cos``/``math.sin``
        per sensor; the kernel turns the table as :meth:`rays` does)."""
        index, mx, my, mth = fixed(sensors, "lidar mounts", lambda: (
            [sensor.index for sensor in sensors], *np.array([sensor.mount for sensor in sensors]).T))
        poses = frame.poses
        x, y, th = np.array([poses[i] for i in index]).T
        c = np.array([math.cos(a) for a in th.tolist()])
        s = np.array([math.sin(a) for a in th.tolist()])
        ox = x + c * mx - s * my
        oy = y + s * mx + c * my
        heading = (th + mth).tolist()
        beams = Beams(sensors[0]._ux, sensors[0]._uy, np.array([math.cos(a) for a in heading]),
                      np.array([math.sin(a) for a in heading]))
        return np.column_stack([ox, oy]), beams

    def make_reading(self, ranges: np.ndarray) -> Scan:
        return Scan(ranges, self.angle_min, self.angle_increment, self.range_min, self.range_max)


# --------------------------------------------------------------------------------------------
# sonar
# --------------------------------------------------------------------------------------------

def _check_sonar(out: dict, ctx: Ctx) -> None:
    _check_range(out, ctx)
    _check_ring(out, ctx)


SONAR_SCHEMA = Mapping({
    **common_fields(10.0),
    "count": Field(Number(integer=True, gt=0, le=1_000), 1, "sensors in the ring"),
    "start_deg": Field(angle_deg(), 0.0, "angle of the first sensor (body frame, from the mount)"),
    "end_deg": Field(angle_deg(), 0.0, "angle of the last sensor"),
    "ring_radius": Field(Number(ge=0, le="100 m"), 0.0, "[m] distance of each sensor from the mount"),
    "cone_deg": Field(Number(gt=0, le=180), 30.0, "full beam width (20-40 typical)"),
    "rays": Field(Number(integer=True, gt=0, le=1_000), 9, "rays sampling each cone"),
    "max_incidence_deg": Field(Number(ge=0, le=90), 90.0,
                               "echoes off surfaces hit more obliquely than this are lost"),
    "range": Field(Vec(2, Number(ge=0, le="10 km")), (0.03, 4.0), "[min, max] m"),
    "noise": noise_field(),
}, name="sonar", check_extra=_check_sonar)


@SENSORS.register("sonar", SONAR_SCHEMA)
class Sonar(RangeSensor):
    """Ultrasonic ranger (one, or a ring of ``count`` from ``start_deg`` to ``end_deg``).

    Reading: :class:`~arena.sensors.readings.Range` ``(ranges, angles, range_min,
    range_max)``: ``ranges[i]`` is the nearest echo within sensor i's cone (``inf``: no
    echo within ``range_max``), ``angles[i]`` its body-frame heading.
    """

    def __init__(self, name: str, params: dict[str, Any], rng: np.random.Generator) -> None:
        super().__init__(name, params, rng)
        self.angles = ring_angles(params["count"], params["start"], params["end"])
        n = params["rays"]
        half = params["cone"] / 2.0
        self.offsets = np.linspace(-half, half, n) if n > 1 else np.zeros(1)
        self.cos_max_incidence = math.cos(params["max_incidence"])
        self.ring_radius = params["ring_radius"]
        self.range_count = len(self.angles)
        self.ray_count = self.range_count * n

    def rays(self, frame: Any) -> tuple[np.ndarray, np.ndarray]:
        x, y, th = self.mount_pose(frame)
        heads = th + self.angles                                   # (count,)
        ox = x + self.ring_radius * np.cos(heads)
        oy = y + self.ring_radius * np.sin(heads)
        n = len(self.offsets)
        origins = np.column_stack([np.repeat(ox, n), np.repeat(oy, n)])
        angles = (heads[:, None] + self.offsets[None, :]).ravel()
        self._angles = angles   # for the incidence test of the sample these rays serve
        return origins, np.column_stack([np.cos(angles), np.sin(angles)])

    def measure(self, hits: Any) -> np.ndarray:
        angles = self._angles      # of the rays() these hits are of
        # incidence: angle between the reversed ray and the surface normal
        cos_inc = -(np.cos(angles) * hits.normals[:, 0] + np.sin(angles) * hits.normals[:, 1])
        echo = np.where(cos_inc >= self.cos_max_incidence - 1e-12, hits.ranges, np.inf)
        return echo.reshape(len(self.angles), len(self.offsets)).min(axis=1)

    def make_reading(self, ranges: np.ndarray) -> Range:
        return Range(ranges, self.mount[2] + self.angles, self.range_min, self.range_max)


# --------------------------------------------------------------------------------------------
# IR
# --------------------------------------------------------------------------------------------

def sharp_voltage(d: Any, k: float, d0: float, v0: float, range_min: float) -> np.ndarray:
    """Sharp-style output voltage at distance ``d`` (McGough §9.1: D = fb/(2d), so the
    output falls like ``1/distance``): ``V = k/(d + d0) + v0`` for ``d >= range_min``;
    nearer than ``range_min`` the output folds back linearly to 0 at contact, as the real
    sensor's does (the same voltage then means two distances).

    >>> round(float(sharp_voltage(0.1, 0.2171, 0.0, 0.1286, 0.1)), 4)
    2.2996
    >>> round(float(sharp_voltage(0.05, 0.2171, 0.0, 0.1286, 0.1)), 4)
    1.1498
    """
    d = np.asarray(d, dtype=np.float64)
    vmin = k / (range_min + d0) + v0
    with np.errstate(divide="ignore"):
        far = k / (d + d0) + v0
    return np.where(d >= range_min, far, vmin * np.maximum(d, 0.0) / range_min)


def sharp_distance(v: Any, k: float, d0: float, v0: float) -> np.ndarray:
    """The calibration curve's inverse: ``d = k/(V - v0) - d0`` (``inf`` for ``V <= v0``).

    >>> round(float(sharp_distance(sharp_voltage(0.3, 0.2171, 0.0, 0.1286, 0.1), 0.2171, 0.0, 0.1286)), 12)
    0.3
    """
    v = np.asarray(v, dtype=np.float64)
    with np.errstate(divide="ignore"):
        return np.where(v > v0, k / np.where(v > v0, v - v0, 1.0) - d0, np.inf)


class Servo:
    """The IR sensor's servo: ``set(angle)`` [rad, body frame relative to the mount],
    clamped to its limits; the next sample points there."""

    def __init__(self, angle: float, lo: float, hi: float) -> None:
        self.lo, self.hi = lo, hi
        self.angle = 0.0
        self.set(angle)

    def set(self, angle: float) -> float:
        """Point the servo at ``angle`` (clamped); returns the angle it took."""
        self.angle = float(min(self.hi, max(self.lo, angle)))
        return self.angle

    def __repr__(self) -> str:
        return f"Servo(angle={self.angle:.4f})"


def _check_ir(out: dict, ctx: Ctx) -> None:
    _check_range(out, ctx)
    lo, hi = out["servo_limits"]
    if not lo <= out["servo"] <= hi:
        raise _key_error(ctx, "servo_deg", "expected servo_deg within servo_limits_deg",
                         math.degrees(out["servo"]))


IR_CURVE = Mapping({
    "k": Field(Number(gt=0, le=1e6), 0.2171, "[V m] gain of V = k/(d + d0) + v0"),
    "d0": Field(Number(ge=0, le="100 m"), 0.0, "[m] distance offset"),
    "v0": Field(Number(ge=0, le=1e6), 0.1286, "[V] voltage offset"),
}, name="IR curve")

IR_SCHEMA = Mapping({
    **common_fields(10.0),
    "range": Field(Vec(2, Number(gt=0, le="10 km")), (0.1, 0.8), "[min, max] m"),
    "output": Field(Str(("distance", "voltage")), "distance", "what `ranges` is computed from"),
    "curve": Field(IR_CURVE, {"k": 0.2171, "d0": 0.0, "v0": 0.1286},
                   "Sharp calibration (default ~GP2Y0A21: 2.3 V at 0.1 m, 0.4 V at 0.8 m)"),
    "adc_bits": Field(Number(integer=True, ge=1, le=24), 10, "ADC resolution (voltage output)"),
    "vref": Field(Number(gt=0, le=1e6), 5.0, "[V] ADC reference"),
    "resolution": Field(Number(ge=0, le="100 m"), 0.0, "[m] distance quantum (distance output; 0: none)"),
    "servo_deg": Field(angle_deg(), 0.0, "initial servo angle, added to the mount heading"),
    "servo_limits_deg": Field(Vec(2, angle_deg()), (-90.0, 90.0), "[min, max] servo angle"),
    "noise": noise_field(),
}, name="ir", check_extra=_check_ir)


@SENSORS.register("ir", IR_SCHEMA)
class IR(RangeSensor):
    """A narrow short-range IR ranger (one ray) on a servo.

    Reading: :class:`~arena.sensors.readings.Range` with one entry. With ``output:
    distance`` ``ranges[0]`` is the distance (``range_min`` when nearer, ``inf`` beyond
    ``range_max``, quantised by ``resolution``). With ``output: voltage`` ``voltage[0]`` is
    the ADC-quantised Sharp voltage (beyond ``range_max`` the sensor's floor ``V(range_max)``;
    folded back below ``range_min``) and ``ranges[0]`` the distance the calibration curve
    gives for it (``inf`` at or below the floor), as software on the robot would compute.
    ``servo`` is the :class:`Servo` to turn the sensor with.
    """

    hit_detail = False

    def __init__(self, name: str, params: dict[str, Any], rng: np.random.Generator) -> None:
        super().__init__(name, params, rng)
        lo, hi = params["servo_limits"]
        self.servo = Servo(params["servo"], lo, hi)
        c = params["curve"]
        self.k, self.d0, self.v0 = c["k"], c["d0"], c["v0"]
        self.lsb = params["vref"] / (2 ** params["adc_bits"])

    def voltage(self, d: Any) -> np.ndarray:
        """ADC-quantised output voltage for true distances ``d`` (``inf``: nothing seen)."""
        d = np.asarray(d, dtype=np.float64)
        v = sharp_voltage(np.minimum(d, self.range_max), self.k, self.d0, self.v0, self.range_min)
        v = np.clip(v, 0.0, self.params["vref"])
        return np.floor(v / self.lsb) * self.lsb

    def distance(self, v: Any) -> np.ndarray:
        """Calibrated distance for a measured voltage (``inf`` at or below the floor)."""
        floor = self.voltage(self.range_max)
        d = sharp_distance(v, self.k, self.d0, self.v0)
        return np.where(np.asarray(v) > floor, np.minimum(d, self.range_max), np.inf)

    def rays(self, frame: Any) -> tuple[np.ndarray, np.ndarray]:
        x, y, th = self.mount_pose(frame)
        angle = np.array([th + self.servo.angle])
        return np.array([x, y]), np.column_stack([np.cos(angle), np.sin(angle)])

    @classmethod
    def limit_rows(cls, sensors: Sequence["RangeSensor"], out: np.ndarray) -> np.ndarray:
        return out      # the limits depend on the output: make_reading() applies them

    def make_reading(self, d: np.ndarray) -> Range:
        body_angle = np.array([self.mount[2] + self.servo.angle])
        if self.params["output"] == "voltage":
            v = self.voltage(np.maximum(d, 0.0))
            return Range(self.distance(v), body_angle, self.range_min, self.range_max, v, self.servo)
        out = d.copy()
        finite = np.isfinite(out)
        out[finite] = np.maximum(out[finite], self.range_min)
        out[out > self.range_max] = np.inf
        res = self.params["resolution"]
        if res > 0:
            out[np.isfinite(out)] = np.round(out[np.isfinite(out)] / res) * res
        return Range(out, body_angle, self.range_min, self.range_max, None, self.servo)

    def fields(self, reading: Range) -> Any:
        data = super().fields(reading)
        data["servo"] = self.servo.angle   # the angle, not the handle
        return data
