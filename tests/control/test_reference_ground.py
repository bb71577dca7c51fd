"""The controller's reference (rate-limited velocity and heading) and its ground-plane estimate."""

from __future__ import annotations

import math

import numpy as np
import pytest

from leg_pin.control.ground import GroundEstimate, GroundEstimator, GroundSettings
from leg_pin.control.reference import ReferenceSettings, VelocityReference, constant_command


def test_a_step_of_command_becomes_a_ramp_at_the_rate_limit():
    settings = ReferenceSettings(accel_m_s2=1.0)
    ref = VelocityReference(lambda t: (0.5, 0.0, 0.0), 0.0, 0.0, 1.0, settings)
    velocities = [ref.update(k * 1e-3).velocity_m_s[0] for k in range(1001)]
    assert velocities[250] == pytest.approx(0.25, abs=1e-12)  # 1 m/s^2 for 0.25 s
    assert velocities[500] == pytest.approx(0.5, abs=1e-12) and velocities[1000] == 0.5
    assert ref.update(1.0) is ref.update(1.0)  # the same instant, the same reference


def test_the_heading_integrates_the_yaw_rate_and_turns_the_velocity():
    wz, v = 0.25, 0.5  # a circle of 2 m radius
    no_limit = ReferenceSettings(accel_m_s2=math.inf, yaw_accel_rad_s2=math.inf)
    ref = VelocityReference(constant_command(v, 0.0, wz), 0.0, 0.0, math.inf, no_limit)
    dt, position = 1e-3, np.zeros(3)
    for k in range(round(2 * math.pi / wz / dt) + 1):
        r = ref.update(k * dt)
        position += dt * r.velocity_m_s
        centripetal = np.cross([0.0, 0.0, r.yaw_rate_rad_s], r.velocity_m_s)
        assert np.allclose(r.acceleration_m_s2, centripetal, atol=1e-12)
    assert r.yaw_rad == pytest.approx(2 * math.pi, abs=2 * wz * dt)
    assert np.linalg.norm(position[:2]) < 5e-3  # back at the start after one turn


def test_the_plane_through_four_feet_on_a_ramp_is_the_ramp():
    rng = np.random.default_rng(3)
    slope = math.tan(math.radians(12.0))
    feet = np.column_stack([rng.uniform(-1, 1, 4), rng.uniform(-1, 1, 4), np.zeros(4)])
    feet[:, 2] = 0.2 + slope * feet[:, 0]
    ground = GroundEstimator(feet)
    plane = ground.update(0.0, feet, np.ones(4, dtype=bool))
    assert (plane.height_m, plane.slope_x, plane.slope_y) == pytest.approx((0.2, slope, 0.0))
    rot = plane.rotation(0.3)
    assert np.allclose(rot.T @ rot, np.eye(3), atol=1e-12)
    assert np.allclose(rot[:, 2], plane.normal) and abs(rot[:, 0] @ plane.normal) < 1e-12
    trunk = plane.heading_rotation(0.0)
    assert abs(trunk[2, 1]) < 1e-15  # level across the heading
    assert math.degrees(math.atan2(trunk[2, 0], trunk[0, 0])) == pytest.approx(12.0)


def test_slopes_follow_a_change_at_their_time_constant():
    flat = np.array([[0.5, 0.25, 0.0], [0.5, -0.25, 0.0], [-0.5, 0.25, 0.0], [-0.5, -0.25, 0.0]])
    ground = GroundEstimator(flat, GroundSettings(slope_time_constant_s=0.1))
    up = flat.copy()
    up[:2, 2] = 0.1  # the front feet on a kerb: the raw plane rises 0.1 over 1 m
    ground.update(0.0, up, np.ones(4, dtype=bool))
    plane = ground.update(0.1, up, np.ones(4, dtype=bool))
    assert plane.slope_x == pytest.approx(0.1 * (1 - math.exp(-1.0)), rel=1e-12)
    assert float(plane.height_at(0.0, 0.0)) == pytest.approx(0.05)  # no lag in the height
    steep = GroundEstimate(0.0, 10.0, 0.0)
    assert steep.normal @ [0.0, 0.0, 1.0] == pytest.approx(1 / math.sqrt(101))
