"""Leg-trunk and leg-leg clearance: the geometry against brute force, the packaged robot, colliding
parameters."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.motion.trot import TrotSpec
from leg_pin.quadruped.clearance import (
    ClearanceError,
    box_depth,
    check_clearance,
    leg_clearance,
    segment_distance,
)
from leg_pin.quadruped.trot import trot_motion

STRAIGHT = TrotSpec("straight", 0.6, 0.10)


@pytest.mark.slow
def test_clearance_geometry_against_brute_force():
    rng = np.random.default_rng(7)
    p0, p1, q0, q1 = (rng.normal(size=(60, 3)) for _ in range(4))
    s = np.linspace(0.0, 1.0, 401)
    x = p0[:, None] + s[None, :, None] * (p1 - p0)[:, None]
    y = q0[:, None] + s[None, :, None] * (q1 - q0)[:, None]
    brute = np.linalg.norm(x[:, :, None] - y[:, None], axis=-1).min(axis=(1, 2))
    exact = segment_distance(p0, p1, q0, q1)
    assert (exact <= brute + 1e-12).all()
    assert_close(exact, brute, atol=5e-3, what="segment distance vs sampled segments")
    parallel = segment_distance(
        np.zeros(3), np.array([1.0, 0, 0]), np.array([0.5, 0.2, 0]), np.array([2.0, 0.2, 0])
    )
    assert_close(parallel, 0.2, atol=1e-15, what="overlapping parallel segments")
    half = np.array([0.6, 0.25, 0.125])
    sampled = (half - np.abs(x)).min(axis=-1).max(axis=1)
    depth = box_depth(p0, p1, half)
    assert (depth >= sampled - 1e-12).all()
    assert_close(depth, sampled, atol=5e-3, what="deepest point in the box vs sampled segments")


def test_clearance_of_the_packaged_robot_and_of_colliding_parameters(quadruped_params):
    report = check_clearance(quadruped_params)
    assert report.clear
    assert_close(
        report.max_trunk_depth_m, 0.0, atol=1e-12, what="leg planes lie in the trunk's side faces"
    )
    assert_close(
        report.min_leg_distance_m, 0.5, atol=1e-12, what="left and right legs 2 x hip y apart"
    )
    # the leg planes lie in the side faces: any link thickness touches the trunk
    thick = leg_clearance(quadruped_params, link_radius_m=0.028)
    assert not thick.clear and {i.other for i in thick.interferences} == {"trunk"}
    with pytest.raises(ClearanceError, match=r"lf leg_frame and lh leg_frame are 0.0000 m apart"):
        check_clearance(dataclasses.replace(quadruped_params, hip_x=0.15))
    with pytest.raises(ClearanceError, match=r"lf leg_frame enters the trunk by 0.1000 m"):
        check_clearance(dataclasses.replace(quadruped_params, hip_y=0.15))
    with pytest.raises(ClearanceError, match=r"lf leg_frame enters the trunk by 0.0500 m"):
        check_clearance(dataclasses.replace(quadruped_params, trunk_size=(1.2, 0.6, 0.25)))
    with pytest.raises(ClearanceError, match=r"legs collide at the trot's nominal stance"):
        trot_motion(STRAIGHT, [0.1], dataclasses.replace(quadruped_params, hip_x=0.15))
    with pytest.raises(
        ClearanceError, match=r"link radius link_radius_m = -0.01 must be a finite number >= 0 m"
    ):
        leg_clearance(quadruped_params, link_radius_m=-0.01)
