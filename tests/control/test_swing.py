"""Swing legs: the foot path's ends, apex and derivatives (finite differences), and Raibert's
foothold in the heading frame."""

from __future__ import annotations

import math

import numpy as np
import pytest

from leg_pin.control.swing import SwingSettings, foothold, foothold_at, swing_point, swing_target
from leg_pin.motion.gait import cycloid_lift, cycloid_lift_at, parabolic, parabolic_at

SETTINGS = SwingSettings()
SWING_S, LIFT_M = 0.5, 0.15
START = (0.1, -0.2, 0.03)
HOLD = (0.45, -0.1)
GROUND_M = 0.05


def _path(t, horizontal_from_s=0.0):
    return swing_point(START, HOLD, GROUND_M, LIFT_M, t, SWING_S, SETTINGS, horizontal_from_s)


@pytest.mark.parametrize(
    ("scalar", "vectorised", "amplitude"),
    [(parabolic_at, parabolic, 1.3), (cycloid_lift_at, cycloid_lift, 0.15)],
)
def test_one_instant_profiles_equal_the_vectorised_ones(scalar, vectorised, amplitude):
    u = np.concatenate([[0.0, 0.25, 0.5], np.random.default_rng(3).uniform(0.0, 0.5, 2000)])
    expected = np.array(vectorised(u, 0.5, amplitude))
    got = np.array([scalar(x, 0.5, amplitude) for x in u.tolist()]).T
    np.testing.assert_allclose(got, expected, rtol=1e-15, atol=1e-15)


def test_path_starts_at_lift_off_and_lands_on_the_foothold_at_rest():
    (p0, v0, _), (p1, v1, _) = _path(0.0), _path(SWING_S)
    np.testing.assert_allclose(p0, START, atol=1e-15)
    np.testing.assert_allclose(p1, (*HOLD, GROUND_M - SETTINGS.touchdown_depth_m), atol=1e-15)
    np.testing.assert_allclose(v0, 0.0, atol=1e-15)
    np.testing.assert_allclose(v1, 0.0, atol=1e-14)
    # half way: half the span, the lift H above the straight line
    mid, _, _ = _path(0.5 * SWING_S)
    line_z = 0.5 * (START[2] + GROUND_M - SETTINGS.touchdown_depth_m)
    assert mid[2] == pytest.approx(line_z + LIFT_M, abs=1e-14)
    assert mid[0] == pytest.approx(0.5 * (START[0] + HOLD[0]), abs=1e-14)


@pytest.mark.parametrize("horizontal_from_s", [0.0, 0.1])
def test_path_velocity_and_acceleration_are_its_derivatives(horizontal_from_s):
    h = 1e-6
    for t in np.random.default_rng(0).uniform(0.01, SWING_S - 0.01, 40).tolist():
        if abs(t - 0.5 * SWING_S) < 2 * h or abs(t - horizontal_from_s) < 0.02:
            continue  # the profiles' acceleration jumps at their halves
        (pm, vm, _), (p, v, a), (pp, vp, _) = (
            _path(x, horizontal_from_s) for x in (t - h, t, t + h)
        )
        np.testing.assert_allclose(v, (np.subtract(pp, pm)) / (2 * h), atol=1e-6)
        np.testing.assert_allclose(a, (np.subtract(vp, vm)) / (2 * h), atol=1e-4)


def test_held_foot_starts_its_horizontal_motion_late_and_a_late_one_descends():
    p, v, _ = _path(0.08, horizontal_from_s=0.1)
    assert p[:2] == pytest.approx(START[:2], abs=1e-15) and v[:2] == pytest.approx((0.0, 0.0))
    late, v_late, a_late = _path(SWING_S + 0.1)
    assert late[2] == pytest.approx(
        GROUND_M - SETTINGS.touchdown_depth_m - SETTINGS.descend_m_s * 0.1, abs=1e-14
    )
    assert v_late == (0.0, 0.0, -SETTINGS.descend_m_s) and a_late == (0.0, 0.0, 0.0)


def test_swing_target_is_swing_point_per_foot():
    rng = np.random.default_rng(1)
    start, hold = rng.normal(size=(3, 3)), rng.normal(size=(3, 2))
    ground, since, late = rng.normal(size=3), np.array([0.1, 0.3, 0.7]), np.array([0.0, 0.1, 0.0])
    target = swing_target(start, hold, ground, LIFT_M, since, SWING_S, SETTINGS, late)
    for k in range(3):
        p, v, a = swing_point(
            tuple(start[k]), tuple(hold[k]), ground[k], LIFT_M, since[k], SWING_S, SETTINGS, late[k]
        )
        assert (target.position_m[k], target.velocity_m_s[k], target.acceleration_m_s2[k]) == (
            pytest.approx(p, abs=0.0),
            pytest.approx(v, abs=0.0),
            pytest.approx(a, abs=0.0),
        )


def test_foothold_centres_the_stance_under_the_hip_and_turns_with_the_heading():
    hip, v, remaining, stance_s = (1.0, 2.0), (0.6, 0.0), 0.2, 0.5
    x, y = foothold_at(hip, v, v, remaining, stance_s, (0.0, 0.0), SETTINGS, (0.0, 0.0))
    assert (x, y) == pytest.approx((1.0 + 0.2 * 0.6 + 0.5 * 0.5 * 0.6, 2.0), abs=1e-15)
    # the same situation seen in a frame turned by yaw: the foothold turns with it
    yaw = 0.7
    rot = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
    args = [rot @ np.array(u) for u in (hip, (0.5, 0.1), (0.6, 0.0), (0.01, 0.02), (0.03, -0.04))]
    turned = foothold_at(
        args[0], args[1], args[2], remaining, stance_s, args[3], SETTINGS, args[4], yaw
    )
    plain = foothold_at(
        hip, (0.5, 0.1), (0.6, 0.0), remaining, stance_s, (0.01, 0.02), SETTINGS, (0.03, -0.04)
    )
    np.testing.assert_allclose(turned, rot @ np.array(plain), atol=1e-14)


def test_foothold_step_is_limited_in_the_heading_frame_and_the_array_form_agrees():
    limit_f, limit_l = SETTINGS.foothold_limit_m
    far = foothold_at(
        (0.0, 0.0), (50.0, 50.0), (50.0, 50.0), 0.0, 0.5, (0.0, 0.0), SETTINGS, (0.0, 0.0)
    )
    assert far == pytest.approx((limit_f, limit_l), abs=1e-15)
    hips = np.array([[0.0, 0.0, 0.5], [1.0, -1.0, 0.5]])
    velocity, command = np.array([0.3, 0.1, 0.0]), np.array([[0.2, 0.0, 0.0], [0.0, 0.3, 0.0]])
    rows = foothold(
        hips, velocity, command, np.array([0.1, 0.2]), 0.5, np.zeros(3), SETTINGS, np.zeros(3), 0.4
    )
    for k in range(2):
        one = foothold_at(
            hips[k, :2],
            velocity[:2],
            command[k, :2],
            (0.1, 0.2)[k],
            0.5,
            (0.0, 0.0),
            SETTINGS,
            (0.0, 0.0),
            0.4,
        )
        assert tuple(rows[k]) == one


def test_foothold_limit_turns_with_the_heading():
    """At yaw 0.7 rad a large forward command is clipped along the heading, not the world axes."""
    yaw = 0.7
    heading = np.array([math.cos(yaw), math.sin(yaw)])
    left = np.array([-math.sin(yaw), math.cos(yaw)])
    command = tuple(50.0 * heading)  # the step 0.5 * 0.5 * 50 m far beyond the limit, forward
    x, y = foothold_at(
        (0.0, 0.0), command, command, 0.0, 0.5, (0.0, 0.0), SETTINGS, (0.0, 0.0), yaw
    )
    limit_f, _ = SETTINGS.foothold_limit_m
    np.testing.assert_allclose((x, y), limit_f * heading, atol=1e-15)
    assert abs(np.dot((x, y), left)) < 1e-15  # nothing sideways in the heading frame


def test_held_foot_has_no_horizontal_acceleration_until_it_moves():
    _, v, a = _path(0.08, horizontal_from_s=0.1)
    _, _, zdd = cycloid_lift_at(0.08, SWING_S, LIFT_M)
    assert v[:2] == (0.0, 0.0) and a == (0.0, 0.0, zdd)
