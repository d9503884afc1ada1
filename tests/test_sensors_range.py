"""Lidar, sonar and IR sensors against rooms with analytic answers (McGough §3.14,
§8.4.2 sonar cone and missed echoes, §9.1 Sharp triangulation, §22.6.4 lidar "inf")."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

import arena
from arena.sensors.range import sharp_distance, sharp_voltage


def make_sim(sensors, *, pose=(2.0, 2.0, 0.0), size=(4.0, 4.0), obstacles=(), radius=0.15, seed=0,
             others=()):
    robots = [{"name": "r1", "pose": list(pose),
               "model": {"shape": {"type": "circle", "radius": radius},
                         "drive": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.1},
                         "sensors": list(sensors)}}]
    for i, p in enumerate(others):
        robots.append({"name": f"o{i}", "pose": list(p),
                       "model": {"shape": {"type": "circle", "radius": 0.15},
                                 "drive": {"type": "differential", "wheel_radius": 0.05,
                                           "axle_half_length": 0.1}}})
    doc = {"seed": seed, "world": {"size": list(size), "obstacles": list(obstacles)}, "robots": robots}
    return arena.load_text(yaml.safe_dump(doc))


def reading(sim, name, robot=0):
    return next(s for s in sim.robots[robot].sensors if s.name == name).reading


# --- lidar ----------------------------------------------------------------------------------

def test_lidar_scan_layout_and_mount():
    """Scan naming (ROS LaserScan): 360° has increment 2π/beams from -π; a 180° scan spans
    [-90°, 90°] around the mount heading; a mount offset moves the origin."""
    sim = make_sim([{"name": "full", "type": "lidar", "beams": 4},
                    {"name": "front", "type": "lidar", "beams": 3, "fov_deg": 180},
                    {"name": "side", "type": "lidar", "beams": 1, "fov_deg": 1, "mount": [0.1, 0.05, 90]}],
                   pose=(1.0, 1.5, 0.0))
    full, front, side = reading(sim, "full"), reading(sim, "front"), reading(sim, "side")
    assert full.angle_min == pytest.approx(-math.pi) and full.angle_increment == pytest.approx(math.pi / 2)
    np.testing.assert_allclose(full.ranges, [1.0, 1.5, 3.0, 2.5], atol=1e-12)   # -180, -90, 0, 90
    assert isinstance(full.ranges, np.ndarray)
    np.testing.assert_allclose(front.angles, [-math.pi / 2, 0, math.pi / 2], atol=1e-12)
    np.testing.assert_allclose(front.ranges, [1.5, 3.0, 2.5], atol=1e-12)
    assert side.angle_min == pytest.approx(math.pi / 2)
    assert side.ranges[0] == pytest.approx(4.0 - 1.55, abs=1e-12)


@pytest.mark.parametrize("pose", [(2.0, 2.0, 0.0), (0.7, 3.1, 37.0), (3.3, 0.4, -120.0)])
def test_lidar_square_room_from_several_poses(pose):
    """A 360-beam lidar mounted 0.1 m ahead of centre, in a 4 x 4 m room: every range is
    the slab distance from the mount to the walls along the beam's world angle (§3.14)."""
    sim = make_sim([{"name": "l", "type": "lidar", "beams": 360, "range": [0.01, 20], "mount": [0.1, 0, 0]}],
                   pose=pose, radius=0.15)
    scan = reading(sim, "l")
    x, y, th = pose[0], pose[1], math.radians(pose[2])
    mx, my = x + 0.1 * math.cos(th), y + 0.1 * math.sin(th)
    world = th + scan.angles
    c, s = np.cos(world), np.sin(world)
    with np.errstate(divide="ignore"):
        tx = np.where(c > 0, (4 - mx) / c, np.where(c < 0, -mx / c, np.inf))
        ty = np.where(s > 0, (4 - my) / s, np.where(s < 0, -my / s, np.inf))
    np.testing.assert_allclose(scan.ranges, np.minimum(tx, ty), rtol=0, atol=1e-9)


def test_lidar_inf_beyond_range_and_min_clamp():
    sim = make_sim([{"name": "l", "type": "lidar", "beams": 4, "range": [0.5, 1.2]}], pose=(1.0, 0.7, 0.0))
    scan = reading(sim, "l")
    # -180: 1.0 -> 1.0; -90: 0.7 -> 0.7; 0: 3.0 -> inf; 90: 3.3 -> inf
    assert scan.ranges[0] == pytest.approx(1.0) and scan.ranges[1] == pytest.approx(0.7)
    assert np.isinf(scan.ranges[2]) and np.isinf(scan.ranges[3])
    assert (scan.range_min, scan.range_max) == (0.5, 1.2)
    near = make_sim([{"name": "l", "type": "lidar", "beams": 4, "range": [0.5, 1.2]}], pose=(0.3, 2.0, 0.0))
    assert reading(near, "l").ranges[0] == 0.5       # nearer than range_min reads range_min


def test_lidar_follows_the_robot_as_it_turns():
    """Facing north, body-frame beams -180/-90/0/90 look south/east/north/west."""
    sim = make_sim([{"name": "l", "type": "lidar", "beams": 4, "rate": 100}], pose=(1.0, 1.5, 90.0))
    scan = reading(sim, "l")
    np.testing.assert_allclose(scan.ranges, [1.5, 3.0, 2.5, 1.0], atol=1e-9)


# --- sonar ----------------------------------------------------------------------------------

def test_sonar_ring_angles():
    sim = make_sim([{"name": "ring", "type": "sonar", "count": 4, "start_deg": 0, "end_deg": 270,
                     "ring_radius": 0.15, "cone_deg": 10, "rays": 11, "range": [0.02, 5.0]},
                    {"name": "arc", "type": "sonar", "count": 3, "start_deg": -90, "end_deg": 90,
                     "mount": [0, 0, 45]}], pose=(1.0, 1.5, 0.0))
    ring, arc = reading(sim, "ring"), reading(sim, "arc")
    np.testing.assert_allclose(np.degrees(ring.angles), [0, 90, 180, 270], atol=1e-12)
    np.testing.assert_allclose(np.degrees(arc.angles), [-45, 45, 135], atol=1e-12)
    # the central ray of each cone is perpendicular to a wall: nearest echo from the rim
    np.testing.assert_allclose(ring.ranges, [3.0 - 0.15, 2.5 - 0.15, 1.0 - 0.15, 1.5 - 0.15], atol=1e-9)


def test_sonar_reports_nearest_object_anywhere_in_cone():
    """A thin post 12° off-axis at 1 m inside a 30° cone is the echo; outside the cone it
    is not, and the wall ahead is read instead."""
    post_at = lambda deg: {"type": "circle", "center": [1.0 + math.cos(math.radians(deg)),
                                                          2.0 + math.sin(math.radians(deg))], "radius": 0.03}
    spec = {"name": "s", "type": "sonar", "cone_deg": 30, "rays": 61, "range": [0.02, 6.0]}
    inside = reading(make_sim([spec], pose=(1.0, 2.0, 0.0), size=(6, 4), obstacles=[post_at(12)]), "s")
    assert inside.ranges[0] == pytest.approx(0.97, abs=2e-3)
    outside = reading(make_sim([spec], pose=(1.0, 2.0, 0.0), size=(6, 4), obstacles=[post_at(20)]), "s")
    assert outside.ranges[0] == pytest.approx(5.0, abs=1e-9)


def test_sonar_misses_wall_at_grazing_incidence():
    """Facing the east wall 1 m away at 70°: all cone rays hit it at 55°-85° incidence.
    With max_incidence 45° nothing echoes (inf, 'max range'); with 90° the nearest echo is
    the ray at 55°: d = 1/cos(55°)."""
    base = {"name": "s", "type": "sonar", "cone_deg": 30, "rays": 31, "range": [0.02, 6.0]}
    pose = (3.0, 0.5, 70.0)
    # ray at heading 70-15 = 55 deg from the wall normal (+x) hits x=4 at 1/cos(55 deg)
    missed = reading(make_sim([dict(base, max_incidence_deg=45)], pose=pose, size=(4, 12)), "s")
    assert np.isinf(missed.ranges[0])
    seen = reading(make_sim([dict(base, max_incidence_deg=90)], pose=pose, size=(4, 12)), "s")
    assert seen.ranges[0] == pytest.approx(1.0 / math.cos(math.radians(55)), abs=1e-9)
    head_on = reading(make_sim([dict(base, max_incidence_deg=45)], pose=(3.0, 0.5, 0.0), size=(4, 12)), "s")
    assert head_on.ranges[0] == pytest.approx(1.0, abs=1e-9)


# --- IR -------------------------------------------------------------------------------------

K, D0, V0 = 0.2171, 0.0, 0.1286


def test_sharp_curve_and_inverse():
    """§9.1: the Sharp output falls like 1/d (about 2.3 V at 10 cm, 0.4 V at 80 cm); the
    calibration inverse recovers d; below range_min the output folds back."""
    d = np.linspace(0.1, 0.8, 71)
    v = sharp_voltage(d, K, D0, V0, 0.1)
    assert v[0] == pytest.approx(2.3, abs=0.01) and v[-1] == pytest.approx(0.40, abs=0.01)
    assert np.all(np.diff(v) < 0)
    np.testing.assert_allclose(sharp_distance(v, K, D0, V0), d, rtol=0, atol=1e-12)
    np.testing.assert_allclose(sharp_voltage([0.0, 0.025, 0.05], K, D0, V0, 0.1), [0, v[0] / 4, v[0] / 2])
    assert np.isinf(sharp_distance(V0, K, D0, V0))


def test_ir_voltage_output_quantised_and_calibrated():
    """A wall 0.3 m from the IR: 10-bit ADC voltage, and the calibrated distance is within
    the distance one ADC step spans there (|dd/dV| · lsb)."""
    spec = {"name": "ir", "type": "ir", "output": "voltage", "mount": [0.15, 0, 0]}
    r = reading(make_sim([spec], pose=(3.55, 2.0, 0.0)), "ir")
    lsb = 5.0 / 1024
    assert r.voltage[0] / lsb == pytest.approx(round(r.voltage[0] / lsb), abs=1e-9)
    true_v = sharp_voltage(0.3, K, D0, V0, 0.1)
    assert true_v - lsb < r.voltage[0] <= true_v
    step = lsb * 0.3 ** 2 / K
    assert abs(r.ranges[0] - 0.3) <= step * 1.01


def test_ir_out_of_range():
    spec = {"name": "ir", "type": "ir", "mount": [0.15, 0, 0]}
    far = make_sim([spec, dict(spec, name="irv", output="voltage")], pose=(2.0, 2.0, 0.0))
    assert np.isinf(reading(far, "ir").ranges[0])
    irv = reading(far, "irv")
    floor = math.floor(sharp_voltage(0.8, K, D0, V0, 0.1) / (5 / 1024)) * 5 / 1024
    assert irv.voltage[0] == pytest.approx(floor) and np.isinf(irv.ranges[0])
    # 5 cm from the wall (range_min 0.1): distance output reads range_min; the voltage
    # output folds back and the calibration then reports a wrong, far distance (§9.1)
    close = make_sim([spec, dict(spec, name="irv", output="voltage")], pose=(3.8, 2.0, 0.0))
    assert reading(close, "ir").ranges[0] == pytest.approx(0.1)
    v = reading(close, "irv")
    assert v.voltage[0] == pytest.approx(sharp_voltage(0.1, K, D0, V0, 0.1) / 2, abs=5 / 1024)
    assert v.ranges[0] > 0.15


def test_ir_servo_turns_the_beam():
    sim = make_sim([{"name": "ir", "type": "ir", "servo_deg": 0, "range": [0.1, 4.0]}], pose=(3.0, 1.0, 0.0))
    first = reading(sim, "ir")
    assert first.ranges[0] == pytest.approx(1.0)
    assert first.servo.set(math.radians(120)) == pytest.approx(math.pi / 2)   # clamped to +90°
    sim.step()
    sensor = sim.robots[0].sensors[0]
    after = sensor.sample(sim.frame)
    assert after.ranges[0] == pytest.approx(3.0, abs=1e-6) and after.angles[0] == pytest.approx(math.pi / 2)
