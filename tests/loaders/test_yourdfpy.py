"""leg_pin.loaders.load_yourdfpy: the tree, and its transforms equal Pinocchio's at closed-loop
q."""

import numpy as np
import pinocchio as pin
import pytest
from helpers import assert_close, random_reachable_feet

from leg_pin.errors import LegPinValueError
from leg_pin.loaders import load_yourdfpy
from leg_pin.model.configuration import configuration_from_foot
from leg_pin.model.quadruped import quadruped_configuration
from leg_pin.model.quadruped_description import LEG_NAMES


def _tree_cfg(model: pin.Model, q) -> dict[str, float]:
    """Joint name -> coordinate (every joint of these trees has one coordinate, after a free
    flyer)."""
    return {
        model.names[j]: float(q[model.joints[j].idx_q])
        for j in range(1, model.njoints)
        if model.joints[j].nq == 1
    }


def _assert_same_frames(
    urdf, model: pin.Model, data: pin.Data, root: str, root_in_world: pin.SE3
) -> None:
    for frame in model.frames:
        if frame.type != pin.FrameType.BODY:
            continue
        transform = root_in_world.homogeneous @ urdf.get_transform(frame.name, root)
        placement = data.oMf[model.getFrameId(frame.name)]
        assert_close(
            transform[:3, 3], placement.translation, atol=1e-12, what=f"{frame.name} position [m]"
        )
        assert_close(
            transform[:3, :3], placement.rotation, atol=1e-12, what=f"{frame.name} rotation"
        )


def test_leg_tree_agrees_with_pinocchio(leg):
    urdf = load_yourdfpy("leg")
    assert urdf.validate()
    assert sorted(urdf.actuated_joint_names) == sorted(leg.model.names[1:])
    data = leg.create_data()
    for q in configuration_from_foot(leg, random_reachable_feet(20, seed=21)):
        urdf.update_cfg(_tree_cfg(leg.model, q))
        pin.framesForwardKinematics(leg.model, data, q)
        _assert_same_frames(urdf, leg.model, data, "hip_mount", pin.SE3.Identity())


def test_quadruped_tree_agrees_with_pinocchio(robot):
    urdf = load_yourdfpy("quadruped")
    assert urdf.validate()
    assert (
        len(urdf.actuated_joint_names) == 60 == robot.model.njoints - 2
    )  # universe and free flyer
    base = pin.SE3(pin.rpy.rpyToMatrix(0.1, -0.2, 0.3), np.array([0.4, -0.1, 0.9]))
    feet = random_reachable_feet(4, seed=3)
    q = quadruped_configuration(robot, dict(zip(LEG_NAMES, feet, strict=True)), base_pose=base)
    urdf.update_cfg(_tree_cfg(robot.model, q))
    data = robot.create_data()
    pin.framesForwardKinematics(robot.model, data, q)
    _assert_same_frames(urdf, robot.model, data, "trunk", base)


def test_unknown_robot():
    with pytest.raises(LegPinValueError, match="robot 'leg ' is not one of"):
        load_yourdfpy("leg ")
