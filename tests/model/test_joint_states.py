"""Joint positions from cylinder lengths close every loop of the Pinocchio models and put the foot
where the forward kinematics does; the URDFs' ros2_control block is the ROS 2 form (transmissions
inside it, each cylinder starting at its stance length); bad lengths are refused naming the value
and the limit."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
from helpers import REPO, assert_close, random_reachable_lengths

from leg_pin.errors import LegPinValueError, WorkspaceError
from leg_pin.model import (
    joint_positions_from_cylinders,
    quadruped_joint_positions_from_cylinders,
    stance_cylinder_lengths,
)
from leg_pin.model.description import ACTUATED_JOINTS, ROOT_LINK, cylinder_force_range_n
from leg_pin.model.kinematics import forward_kinematics
from leg_pin.model.loader import loop_residuals
from leg_pin.model.quadruped_description import (
    LEG_NAMES,
    MIRROR_Y,
    is_mirrored,
    quadruped_actuated_joints,
)
from leg_pin.model.urdf import build_urdf

#: Loops closed and foot placed to round-off: the positions are exact, not a Newton projection.
TOLERANCE_M = 1e-12
FOOT_POINT = "I_on_foot"


def _q(model: pin.Model, positions: dict, n: int, base: np.ndarray | None = None) -> np.ndarray:
    """(n, nq) configurations from joint name -> (n,) positions (and the free flyer's base, if
    any)."""
    q = np.zeros((n, model.nq))
    if base is not None:
        q[:, :7] = base
    names = [model.names[j] for j in range(1, model.njoints) if model.joints[j].nq == 1]
    assert sorted(names) == sorted(positions), "one position per one-coordinate joint of the model"
    for name in names:
        q[:, model.joints[model.getJointId(name)].idx_q] = positions[name]
    return q


def _worst(leg, q: np.ndarray) -> float:
    data = leg.create_data()
    return max(float(np.abs(loop_residuals(leg, data, qi)).max()) for qi in q)


# -------------------------------------------------------------------------- the leg
def test_the_legs_positions_close_every_loop_and_place_the_foot(leg, params):
    lengths = random_reachable_lengths(200, seed=20240611, params=params)
    positions = joint_positions_from_cylinders(lengths, params)
    assert len(positions) == 15 and all(np.shape(v) == (200,) for v in positions.values())
    q = _q(leg.model, positions, len(lengths))
    assert _worst(leg, q) <= TOLERANCE_M
    foot = forward_kinematics(lengths, params).foot
    data = leg.create_data()
    frame = leg.model.getFrameId(FOOT_POINT)
    placed = []
    for qi in q:
        pin.framesForwardKinematics(leg.model, data, qi)
        placed.append(data.oMf[frame].translation.copy())
    assert_close(np.array(placed), foot, atol=TOLERANCE_M, what="foot point [m]")
    for j, name in enumerate(ACTUATED_JOINTS):
        assert_close(positions[name], lengths[:, j], atol=0.0, what=f"{name}: the length given [m]")


def test_one_sample_gives_floats_equal_to_the_vectorised_call(params):
    lengths = random_reachable_lengths(5, seed=7, params=params)
    many = joint_positions_from_cylinders(lengths, params)
    for k, row in enumerate(lengths):
        one = joint_positions_from_cylinders(row, params)
        assert list(one) == list(many)
        assert all(type(v) is float for v in one.values())
        assert_close(
            [one[n] for n in one], [many[n][k] for n in many], atol=0.0, what=f"sample {k}"
        )


def test_the_stance_lengths_give_the_stance_foot(params):
    stance = stance_cylinder_lengths(params)
    assert list(stance) == list(ACTUATED_JOINTS)
    limits = params.limits
    assert all(limits.stroke_min <= v <= limits.stroke_max for v in stance.values())
    foot = forward_kinematics(list(stance.values()), params).foot[0]
    assert_close(foot, [0.0, 0.0, -params.nominal_height], atol=TOLERANCE_M, what="stance foot [m]")


# -------------------------------------------------------------------------- the quadruped
def test_the_quadrupeds_positions_close_every_loop_and_place_each_foot(robot, params):
    n = 40
    per_leg = [
        random_reachable_lengths(n, seed=100 + k, params=params) for k in range(len(LEG_NAMES))
    ]
    lengths = np.hstack(per_leg)  # (n, 12), the URDF's cylinder order
    positions = quadruped_joint_positions_from_cylinders(lengths, params)
    assert len(positions) == 60
    identity = pin.SE3ToXYZQUAT(pin.SE3.Identity())
    q = _q(robot.model, positions, n, base=identity)
    assert_close(q[:, :7], np.tile([0, 0, 0, 0, 0, 0, 1.0], (n, 1)), atol=0.0, what="identity base")
    assert _worst(robot, q) <= TOLERANCE_M
    data = robot.create_data()
    for k, leg in enumerate(LEG_NAMES):
        foot = forward_kinematics(per_leg[k], params).foot
        expected = (
            foot @ MIRROR_Y if is_mirrored(leg) else foot
        )  # S is symmetric: row @ S = (S row)
        hip, point = (robot.model.getFrameId(f"{leg}_{name}") for name in (ROOT_LINK, FOOT_POINT))
        placed = []
        for qi in q:
            pin.framesForwardKinematics(robot.model, data, qi)
            placed.append(data.oMf[hip].actInv(data.oMf[point]).translation.copy())
        assert_close(
            np.array(placed), expected, atol=TOLERANCE_M, what=f"{leg} foot in its hip frame [m]"
        )


def test_a_right_leg_has_the_left_legs_positions_for_the_same_lengths(params):
    row = random_reachable_lengths(1, seed=3, params=params)[0]
    positions = quadruped_joint_positions_from_cylinders(np.tile(row, 4), params)
    single = joint_positions_from_cylinders(row, params)
    for leg in LEG_NAMES:
        assert {name: positions[f"{leg}_{name}"] for name in single} == single
    assert list(positions)[:15] == [f"lf_{name}" for name in single]


# -------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    ("lengths", "words"),
    [
        ([0.3, 0.3], ["expected shape (3,) or (N, 3)", "(2,)"]),
        (np.full((2, 4), 0.3), ["expected shape", "(2, 4)"]),
        ([0.3, np.nan, 0.3], ["not finite", "nan"]),
        ([0.3, 0.3, np.inf], ["not finite", "inf"]),
        ([0.25, 0.3, 0.3], ["l2 (upper cylinder) = 0.25 m", "stroke_min = 0.255 m"]),
        ([0.3, 0.3, 0.345], ["l8 (swing cylinder) = 0.345 m", "stroke_max = 0.34 m"]),
    ],
    ids=["short", "wide", "nan", "inf", "below-stroke", "above-stroke"],
)
def test_bad_leg_lengths_are_refused_naming_the_value_and_the_limit(params, lengths, words):
    with pytest.raises(WorkspaceError) as caught:
        joint_positions_from_cylinders(lengths, params)
    assert isinstance(caught.value, LegPinValueError)
    for word in words:
        assert word in str(caught.value), str(caught.value)


def test_bad_quadruped_lengths_name_the_leg(params):
    with pytest.raises(WorkspaceError, match=r"expected shape \(12,\) or \(N, 12\), got \(3,\)"):
        quadruped_joint_positions_from_cylinders([0.3, 0.3, 0.3], params)
    bad = np.full(12, 0.3)
    bad[len(quadruped_actuated_joints()) - 1] = 0.4  # rh_cylinder_swing
    with pytest.raises(
        WorkspaceError, match=r"^rh leg \(lengths 9\.\.11\): .*l8 \(swing cylinder\) = 0\.4 m"
    ):
        quadruped_joint_positions_from_cylinders(bad, params)


def test_check_false_returns_a_pose_beyond_the_angle_limits(params):
    """Lengths inside the stroke whose pantograph angle breaks its limit: refused, or returned with
    check=False."""
    lim = params.limits
    grid = np.linspace(lim.stroke_min + 1e-3, lim.stroke_max - 1e-3, 8)
    lengths = np.array(np.meshgrid(grid, grid, [0.2975])).reshape(3, -1).T
    pose = forward_kinematics(lengths, params, check=False)
    outside = lengths[(pose.theta < lim.theta_min) | (pose.theta > lim.theta_max)]
    assert len(outside), "the grid has a pose beyond the theta limits"
    with pytest.raises(WorkspaceError, match="theta"):
        joint_positions_from_cylinders(outside[0], params)
    assert len(joint_positions_from_cylinders(outside[0], params, check=False)) == 15


# -------------------------------------------------------------------------- the URDFs' ros2_control
#: The children ros2_control's URDF parser (hardware_interface's component_parser.cpp) accepts in a
#: block.
ROS2_CONTROL_CHILDREN = {"hardware", "joint", "sensor", "gpio", "transmission"}


def _params(element: ET.Element) -> dict[str, float]:
    return {p.get("name"): float(p.text) for p in element.findall("param")}


@pytest.mark.parametrize(("name", "cylinders"), [("hybrid_leg.urdf", 3), ("quadruped.urdf", 12)])
def test_ros2_control_starts_each_cylinder_at_its_stance_length(name, cylinders, params):
    root = ET.parse(REPO / "urdf" / name).getroot()
    (block,) = root.findall("ros2_control")
    assert {child.tag for child in block} <= ROS2_CONTROL_CHILDREN
    assert block.find("hardware/plugin").text == "mock_components/GenericSystem"
    limits = {
        j.get("name"): j.find("limit") for j in root.findall("joint") if j.get("type") != "fixed"
    }
    stance = stance_cylinder_lengths(params)
    joints = block.findall("joint")
    assert len(joints) == cylinders
    for joint in joints:
        cylinder = joint.get("name")
        command = _params(joint.find("command_interface"))
        pull_n, push_n = cylinder_force_range_n(params)
        assert command == pytest.approx(
            {"min": -pull_n, "max": push_n}, rel=1e-12
        )  # written to 13 digits
        states = {s.get("name"): _params(s) for s in joint.findall("state_interface")}
        assert list(states) == ["position", "velocity", "effort"]
        position = states["position"]["initial_value"]
        lo, hi = (float(limits[cylinder].get(k)) for k in ("lower", "upper"))
        assert (lo, hi) == (params.limits.stroke_min, params.limits.stroke_max)
        assert lo <= position <= hi, cylinder
        own = (
            cylinder if cylinder in stance else cylinder.split("_", 1)[1]
        )  # lf_cylinder_upper: cylinder_upper
        assert_close(position, stance[own], atol=TOLERANCE_M, what=f"{cylinder} initial length [m]")
        assert states["velocity"] == {"initial_value": 0.0}
        assert states["effort"] == {"initial_value": 0.0}
        assert command["min"] <= states["effort"]["initial_value"] <= command["max"]


@pytest.mark.parametrize(("name", "cylinders"), [("hybrid_leg.urdf", 3), ("quadruped.urdf", 12)])
def test_ros2_control_holds_one_ros2_transmission_per_cylinder(name, cylinders):
    root = ET.parse(REPO / "urdf" / name).getroot()
    block = root.find("ros2_control")
    declared = [j.get("name") for j in block.findall("joint")]
    transmissions = block.findall("transmission")
    assert (
        len(transmissions) == cylinders and len({t.get("name") for t in transmissions}) == cylinders
    )
    driven = []
    for transmission in transmissions:
        assert transmission.find("plugin").text == "transmission_interface/SimpleTransmission"
        (joint,) = transmission.findall("joint")
        (actuator,) = transmission.findall("actuator")
        assert joint.get("role") and actuator.get("role") and actuator.get("name")
        assert float(joint.find("mechanical_reduction").text) == 1.0
        driven.append(joint.get("name"))
    assert driven == declared  # the parser refuses a transmission joint the block does not declare
    # the top-level ones stay, in the ROS 1 format Drake reads: one per cylinder, <type> not
    # <plugin>
    top = root.findall("transmission")
    assert [t.find("joint").get("name") for t in top] == declared
    assert all(t.find("plugin") is None and t.find("type") is not None for t in top)


def test_a_leg_whose_stance_leaves_the_stroke_starts_at_the_stroke_end(params):
    """A varied design may need a length outside the stroke at its stance: the URDF still builds."""
    varied = params.replace(limits__stroke_min=0.28, nominal_height=0.5)
    root = ET.fromstring(build_urdf(varied))
    initial = {
        j.get("name"): _params(j.find("state_interface[@name='position']"))["initial_value"]
        for j in root.find("ros2_control").findall("joint")
    }
    assert initial == pytest.approx(
        {"cylinder_upper": 0.28, "cylinder_lower": 0.28, "cylinder_swing": 0.2975}
    )
    with pytest.raises(WorkspaceError, match="stroke_min = 0.28 m"):
        stance_cylinder_lengths(varied)
