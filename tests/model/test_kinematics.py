"""Analytic position kinematics: inverse/forward consistency, geometry, limits, bad input."""

import math

import numpy as np
import pytest
from helpers import assert_close, random_reachable_feet, random_reachable_lengths

from leg_pin.errors import WorkspaceError
from leg_pin.model.kinematics import (
    forward_kinematics,
    inverse_kinematics,
    pose_from_angles,
    reachable,
)
from leg_pin.model.workspace import sample_workspace


def test_nominal_pose(params):
    pose = inverse_kinematics([0.0, 0.0, -params.nominal_height])
    assert_close(pose.psi, [0.0], atol=1e-15, what="psi")
    assert_close(pose.phi, [0.0], atol=1e-15, what="phi")
    assert_close(
        4 * params.geometry.l * np.cos(pose.theta), [params.nominal_height], atol=1e-15, what="|OI|"
    )
    # the swing cylinder is at l10 by construction of the assumed lateral geometry
    assert_close(pose.lengths[0, 2], params.geometry.l10, atol=1e-15, what="l8 at phi = 0")


def test_fk_of_ik_is_identity(params):
    feet = random_reachable_feet(500, seed=1)
    pose = inverse_kinematics(feet)
    back = forward_kinematics(pose.lengths)
    assert_close(back.foot, feet, atol=1e-12, what="FK(IK(p))")
    lengths = random_reachable_lengths(500, seed=2)
    assert_close(
        inverse_kinematics(forward_kinematics(lengths).foot).lengths,
        lengths,
        atol=1e-12,
        what="IK(FK(l))",
    )


def test_mechanism_geometry_holds(params):
    """Link lengths, rhombi and straight rods hold at every sample: nothing but geometry."""
    g = params.geometry
    pose = inverse_kinematics(random_reachable_feet(300, seed=3))
    p = pose.points

    def dist(a, b):
        return np.linalg.norm(p[a] - p[b], axis=1)

    for a, b, length in [
        ("O", "A", g.l1),
        ("O", "D", g.l5),
        ("O", "F", g.l),
        ("O", "E", g.l),
        ("F", "G", g.l),
        ("G", "J", g.l),
        ("E", "G", g.l),
        ("G", "H", g.l),
        ("H", "I", g.l),
        ("J", "I", g.l),
        ("B", "C", g.l3),
        ("O", "C", g.l6),
        ("M", "K", g.l7),
    ]:
        assert_close(dist(a, b), np.full(len(pose), length), atol=1e-13, what=f"|{a}{b}|")
    assert_close(dist("F", "J"), np.full(len(pose), 2 * g.l), atol=1e-13, what="FGJ straight")
    assert_close(dist("E", "H"), np.full(len(pose), 2 * g.l), atol=1e-13, what="EGH straight")
    cos_aof = np.einsum("ij,ij->i", p["A"], p["F"]) / (g.l1 * g.l)
    assert_close(cos_aof, np.full(len(pose), math.cos(g.gamma_prime)), atol=1e-13, what="angle AOF")
    cos_doe = np.einsum("ij,ij->i", p["D"], p["E"]) / (g.l5 * g.l)
    assert_close(cos_doe, np.full(len(pose), math.cos(g.gamma)), atol=1e-13, what="angle DOE")
    assert_close(
        np.linalg.norm(p["I"], axis=1),
        4 * g.l * np.cos(pose.theta),
        atol=1e-13,
        what="|OI| = 4 l cos",
    )
    # every planar point lies in the leg plane, whose normal is R_x(phi) Y
    normal = np.stack([0 * pose.phi, np.cos(pose.phi), np.sin(pose.phi)], axis=1)
    for name in "OABCDEFGHIJ":
        assert_close(
            np.einsum("ij,ij->i", p[name], normal),
            np.zeros(len(pose)),
            atol=1e-13,
            what=f"{name} in plane",
        )
    assert_close(pose.theta6, pose.phi + np.pi / 2, atol=0, what="theta6 = phi + pi/2 (eq. 9)")


def test_foot_formula_eq1(params):
    theta, psi, phi = np.radians([40.0, 20.0, 23.0][:1]), np.radians([-12.0]), np.radians([9.0])
    pose = pose_from_angles(theta, psi, phi, check=False)
    r = 4 * params.geometry.l * np.cos(theta)
    expected = np.stack(
        [-r * np.sin(psi), r * np.cos(psi) * np.sin(phi), -r * np.cos(psi) * np.cos(phi)], axis=1
    )
    assert_close(pose.foot, expected, atol=1e-15, what="eq. 1")


def test_workspace_extent_and_mask(params):
    ws = sample_workspace(16)
    assert reachable(ws.foot).all()
    ext = ws.extent()
    # symmetric in Y (phi limits symmetric), bounded by the leg length 4 l cos(theta_min)
    assert ext["z"][0] >= -4 * params.geometry.l * math.cos(params.limits.theta_min) - 1e-12
    assert ext["x"][1] - ext["x"][0] > 1.0  # the fore/aft reach exceeds a metre with these strokes
    far = np.array([[0.0, 0.0, -1.2], [0.0, 0.0, 0.1], [0.9, 0.0, -0.3]])
    assert not reachable(far).any()


@pytest.mark.parametrize(
    "foot, message",
    [
        ([0.0, 0.0, -1.2], "4 l = 1.04 m"),
        ([0.0, 0.0, 0.3], "p_z < 0"),
        ([0.0, 0.0, -1.01], "theta >= theta_min = 15 deg"),
        ([0.0, 0.0, -0.25], "theta <= theta_max = 75 deg"),
        ([0.0, 0.30, -0.7], "phi <= phi_max = 15 deg"),
        ([0.0, -0.30, -0.7], "phi >= phi_min = -15 deg"),
        ([0.78, 0.0, -0.45], "l2 (upper cylinder) <= stroke_max = 0.34 m"),
        ([-0.78, 0.0, -0.45], "l4 (lower cylinder) <= stroke_max = 0.34 m"),
        ([-0.3, 0.0, -0.4], "l2 (upper cylinder) >= stroke_min = 0.255 m"),
        ([float("nan"), 0.0, -0.8], "not finite"),
        ([0.0, float("inf"), -0.8], "not finite"),
    ],
)
def test_ik_bad_input_names_the_limit(foot, message):
    with pytest.raises(WorkspaceError) as info:
        inverse_kinematics(foot)
    assert message in str(info.value)


def test_fk_bad_input():
    with pytest.raises(
        WorkspaceError, match=r"l4 \(lower cylinder\) = 0.35 m breaks stroke_max = 0.34 m"
    ):
        forward_kinematics([0.3, 0.35, 0.3])
    with pytest.raises(WorkspaceError, match="sample 1"):
        forward_kinematics([[0.3, 0.3, 0.3], [0.2, 0.3, 0.3]])
    with pytest.raises(WorkspaceError, match="theta >= theta_min"):
        forward_kinematics(
            [0.306564, 0.317007, 0.301208]
        )  # a stroke-valid triple with theta = 11.6 deg
    with pytest.raises(WorkspaceError, match=r"expected shape \(3,\) or \(N, 3\)"):
        forward_kinematics([0.3, 0.3])


def test_pose_from_angles_checks_limits():
    with pytest.raises(WorkspaceError, match="theta <= theta_max = 75 deg"):
        pose_from_angles(math.radians(80), 0.0, 0.0)
    with pytest.raises(WorkspaceError, match="phi <= phi_max"):
        pose_from_angles(math.radians(40), 0.0, math.radians(20))
    with pytest.raises(WorkspaceError, match="not finite"):
        pose_from_angles(float("nan"), 0.0, 0.0)


def test_lower_cylinder_dead_point_is_excluded(params):
    """l4 = l6 - l5 puts D on OC: a true singularity of the mechanism, rejected as outside the
    modes."""
    g = params.geometry
    with pytest.raises(WorkspaceError, match="below OC"):
        forward_kinematics([0.30, g.l6 - g.l5, 0.30])
