"""The design constraints one by one: transmission angles in closed form, workspace extent,
hydraulic margin."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from helpers import assert_close

from leg_pin.design._constraints import (
    hydraulic_constraint,
    stroke_transmission,
    transmission_constraint,
    transmission_sines,
    workspace_extent,
)
from leg_pin.model.kinematics import forward_kinematics, within_limits


def test_transmission_angle_is_worst_at_a_stroke_end(params):
    """Law-of-cosines value at the stroke ends = the pose's own sine; inside the stroke it is
    larger."""
    lim = params.limits
    l2 = np.linspace(lim.stroke_min, lim.stroke_max, 41)
    lengths = np.stack([l2, np.full_like(l2, 0.30), np.full_like(l2, 0.2975)], axis=-1)
    sines = transmission_sines(forward_kinematics(lengths, params, check=False))[:, 0]
    ends = np.sqrt(1.0 - stroke_transmission(params)[0] ** 2)
    assert_close(
        sines[[0, -1]], ends, atol=1e-12, what="upper transmission sine at the stroke ends"
    )
    assert sines[1:-1].min() >= ends.min() - 1e-12


def test_transmission_sines_match_the_cross_product(params):
    lim = params.limits
    rng = np.random.default_rng(0)
    lengths = lim.stroke_min + 0.2 + rng.random((20, 3)) * 0.6 * (lim.stroke_max - lim.stroke_min)
    lengths = np.clip(lengths, lim.stroke_min + 0.01, lim.stroke_max - 0.01)
    pose = forward_kinematics(lengths, params, check=False)
    for j, (pivot, crank, base) in enumerate((("O", "A", "B"), ("O", "D", "C"), ("M", "K", "N"))):
        arm = pose.points[crank] - pose.points[pivot]
        rod = pose.points[base] - pose.points[crank]
        expected = np.linalg.norm(np.cross(arm, rod), axis=1) / (
            np.linalg.norm(arm, axis=1) * np.linalg.norm(rod, axis=1)
        )
        assert_close(
            transmission_sines(pose)[:, j], expected, atol=1e-13, what=f"sine of cylinder {j}"
        )


def test_the_constraint_value_is_zero_at_the_limit_angle(problem, params):
    """G = 1 at a dead point on a stroke end; with the limit at a leg's own worst angle, G = 0 and a
    hair either side of it the sign flips, the worst cylinder alone named."""
    c = problem.constraints
    metrics: dict = {}
    assert_close(
        transmission_constraint(params, c, metrics, []), 1.0, atol=1e-9, what="G at a dead point"
    )
    # d - r < stroke_min and d + r > stroke_max: both lower dead points move off the stroke
    leg = params.replace(geometry__l6=params.geometry.l6 - 0.0075)
    m: dict = {}
    transmission_constraint(leg, c, m, [])
    worst = m["min_transmission_angle_deg"]
    cylinder = min(
        ("upper", "lower", "swing"), key=lambda name: m[f"min_transmission_angle_{name}_deg"]
    )
    assert worst == m[f"min_transmission_angle_{cylinder}_deg"] and 0.0 < worst < 90.0
    for delta, sign in ((0.0, 0), (-0.01, -1), (0.01, 1)):
        violations: list = []
        g = transmission_constraint(
            leg, dataclasses.replace(c, min_transmission_angle_deg=worst + delta), {}, violations
        )
        if sign == 0:
            assert_close(g, 0.0, atol=1e-9, what="G with the limit at the worst angle")
        else:
            assert np.sign(g) == sign
            assert len(violations) == (sign > 0) and all(
                f"the {cylinder} cylinder" in v for v in violations
            )


def test_workspace_extent_grows_with_a_nested_grid(params):
    """The 21^3 grid holds the 11^3 one, so its extents are at least as large; every point is a real
    pose."""
    x11, z11, f11 = workspace_extent(params, 11)
    x21, z21, f21 = workspace_extent(params, 21)
    assert 0.0 < f11 <= 1.0 and 0.0 < f21 <= 1.0
    assert x21 >= x11 - 1e-12 and z21 >= z11 - 1e-12
    # the paper's leg reaches beyond the 1000 mm x 450 mm requirement
    assert x11 > 1.0 and z11 > 0.45


def test_workspace_extent_of_a_leg_that_cannot_assemble_is_zero(params):
    # every lower-cylinder length is too short to reach the crank (dead point far beyond the stroke)
    assert workspace_extent(params.replace(geometry__l6=0.6), 5) == (0.0, 0.0, 0.0)


def test_hydraulic_constraint_names_only_the_cylinder_beyond_the_supply(problem):
    cyl, c = problem.cylinder, problem.constraints
    tau = np.array(
        [
            [
                0.5 * cyl.max_extend_force_n,
                1.5 * cyl.max_extend_force_n,
                -0.25 * cyl.max_retract_force_n,
            ]
        ]
    )
    metrics, violations = {}, []
    g = hydraulic_constraint(tau, cyl, c, metrics, violations)
    assert_close(metrics["min_hydraulic_margin"], -0.5, rtol=1e-12, what="lower cylinder's margin")
    assert_close(g, c.min_hydraulic_margin + 0.5, rtol=1e-12)
    assert (
        len(violations) == 1
        and "the lower cylinder's smallest force margin is -0.5000" in violations[0]
    )


def test_hydraulic_constraint_without_forces_is_violated_and_says_why(problem):
    metrics, violations = {}, []
    g = hydraulic_constraint(
        np.zeros((0, 3)), problem.cylinder, problem.constraints, metrics, violations
    )
    assert g > 0 and metrics["min_hydraulic_margin"] == -1.0
    assert violations == [violations[0]] and "no gait sample can be given forces" in violations[0]


def test_reachable_points_of_the_workspace_are_inside_the_limits(params):
    lim = params.limits
    axis = np.linspace(lim.stroke_min, lim.stroke_max, 5)
    lengths = np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), axis=-1).reshape(-1, 3)
    pose = forward_kinematics(lengths, params, check=False)
    inside = within_limits(pose, params)
    assert inside.any() and not math.isnan(float(pose.foot[inside].sum()))
