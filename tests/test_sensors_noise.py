"""Seeded sensor noise: over 10,000 samples the mean and standard deviation match the
configured values within 3 standard errors; dropout and fix probabilities likewise; the
same seed repeats exactly (DESIGN §3), another seed differs. Noise models: McGough §3.13
(Gaussian noise), §22.6.3 (Veranda GPS drift, noise, probability), §22.6.5 (noisy encoders)."""

from __future__ import annotations

import json
import math

import numpy as np
import yaml

import arena

N = 10_000


def make_sim(sensors, pose=(2.0, 1.5, 0.0), seed=0):
    doc = {"seed": seed, "world": {"size": [4, 3]},
           "robots": [{"name": "r1", "pose": list(pose),
                       "model": {"shape": {"type": "circle", "radius": 0.15},
                                 "drive": {"type": "differential", "wheel_radius": 0.05, "axle_half_length": 0.1},
                                 "sensors": list(sensors)}}]}
    return arena.load_text(yaml.safe_dump(doc))


def sensor(sim, name):
    return next(s for s in sim.robots[0].sensors if s.name == name)


def check_mean_std(x: np.ndarray, mean: float, std: float) -> None:
    n = len(x)
    assert abs(x.mean() - mean) <= 3 * std / math.sqrt(n), (x.mean(), mean)
    assert abs(x.std(ddof=1) - std) <= 3 * std / math.sqrt(2 * (n - 1)), (x.std(ddof=1), std)


def lidar_errors(noise, beams=1000, samples=10):
    sim = make_sim([{"name": "l", "type": "lidar", "beams": beams, "noise": noise}])
    s = sensor(sim, "l")
    exact = make_sim([{"name": "l", "type": "lidar", "beams": beams}]).robots[0].sensors[0].reading.ranges
    return np.concatenate([s.sample(sim.frame).ranges for _ in range(samples)]), np.tile(exact, samples)


def test_lidar_gaussian_noise():
    got, exact = lidar_errors({"sigma": 0.02})
    check_mean_std(got - exact, 0.0, 0.02)


def test_lidar_proportional_noise():
    got, exact = lidar_errors({"sigma": 0.01, "proportional": True})
    check_mean_std((got - exact) / exact, 0.0, 0.01)


def test_lidar_dropout_frequency():
    p = 0.1
    got, _ = lidar_errors({"dropout": p})
    frac = np.isinf(got).mean()
    assert abs(frac - p) <= 3 * math.sqrt(p * (1 - p) / len(got))


def test_gps_noise_and_fix_probability():
    sim = make_sim([{"name": "gps", "type": "gps", "sigma": 0.5, "probability": 0.7}], pose=(2.0, 1.5, 0.0))
    s = sensor(sim, "gps")
    fixes = [s.sample(sim.frame) for _ in range(N)]
    valid = np.array([f.valid for f in fixes])
    assert abs(valid.mean() - 0.7) <= 3 * math.sqrt(0.21 / N)
    xs = np.array([f.x for f in fixes if f.valid])
    ys = np.array([f.y for f in fixes if f.valid])
    check_mean_std(xs, 2.0, 0.5)
    check_mean_std(ys, 1.5, 0.5)
    assert all(math.isnan(f.x) for f in fixes if not f.valid)


def test_gps_drift_is_a_random_walk():
    """Without white noise consecutive fixes differ by the walk's step, std drift·√period
    (1 Hz: period 1 s)."""
    sim = make_sim([{"name": "gps", "type": "gps", "drift": 0.2}])
    s = sensor(sim, "gps")
    xs = np.array([s.sample(sim.frame).x for _ in range(N + 1)])
    check_mean_std(np.diff(xs), 0.0, 0.2)
    assert abs(xs[-1] - 2.0) > 0.0


def test_compass_noise_and_bias():
    sim = make_sim([{"name": "c", "type": "compass", "sigma_deg": 2.0, "bias_deg": 1.0}], pose=(2, 1.5, 30))
    s = sensor(sim, "c")
    th = np.array([s.sample(sim.frame).theta for _ in range(N)])
    check_mean_std(np.degrees(th) - 30.0, 1.0, 2.0)


def test_imu_noise_and_bias():
    sim = make_sim([{"name": "imu", "type": "imu", "gyro": {"sigma": 0.01, "bias": 0.002},
                     "accel": {"sigma": 0.05, "bias": -0.1}}])
    s = sensor(sim, "imu")
    r = np.array([s.sample(sim.frame) for _ in range(N)])
    check_mean_std(r[:, 0], 0.002, 0.01)
    check_mean_std(r[:, 1], -0.1, 0.05)
    check_mean_std(r[:, 2], -0.1, 0.05)


def test_encoder_slip_noise():
    """Each sample's increment is scaled by 1 + N(0, sigma): at a constant wheel speed the
    relative increments have std sigma (ticks fine enough that quantisation is negligible)."""
    sim = make_sim([{"name": "enc", "type": "encoders", "ticks_per_rev": 10_000_000, "sigma": 0.05}],
                   pose=(2.0, 1.5, 0.0))
    sim.teleop["r1"] = arena.Wheels(right=1.0, left=-1.0)      # spin in place: stays in the room
    s = sensor(sim, "enc")
    true_step = 1.0 * sim.dt * 10_000_000 / (2 * math.pi)
    ticks = []
    for _ in range(2000):
        sim.step()
        ticks.append(s.reading.ticks[0])
    inc = np.diff(np.array(ticks, dtype=float)) / true_step
    check_mean_std(inc, 1.0, 0.05)


NOISY = [{"name": "l", "type": "lidar", "beams": 90, "noise": {"sigma": 0.01, "dropout": 0.05}},
         {"name": "s", "type": "sonar", "count": 4, "start_deg": 0, "end_deg": 270, "noise": {"sigma": 0.01}},
         {"name": "ir", "type": "ir", "noise": {"sigma": 0.01}},
         {"name": "gps", "type": "gps", "sigma": 0.1, "drift": 0.01, "probability": 0.9, "rate": 100},
         {"name": "c", "type": "compass", "sigma_deg": 1},
         {"name": "imu", "type": "imu", "gyro": {"sigma": 0.01}},
         {"name": "enc", "type": "encoders", "sigma": 0.1}]


def _run(seed):
    sim = make_sim(NOISY, seed=seed)
    sim.teleop["r1"] = arena.Twist(0.2, 0.5)
    out = []
    for _ in range(50):
        sim.step()
        out.append({s.name: s.record(s.reading) for s in sim.robots[0].sensors})
    return json.dumps(out, sort_keys=True)


def test_same_seed_same_readings_other_seed_differs():
    a, b, c = _run(3), _run(3), _run(4)
    assert a == b
    assert a != c
    # each noisy sensor differs on its own stream
    da, dc = json.loads(a)[-1], json.loads(c)[-1]
    assert all(da[name] != dc[name] for name in ("l", "s", "gps", "c", "imu"))
