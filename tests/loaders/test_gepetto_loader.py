"""Gepetto's example-parallel-robots loader (``completeRobotLoader``) reads the URDF and the loop
sidecar.

example-parallel-robots is not on PyPI, so this test does its reading steps itself, with Pinocchio,
PyYAML's SafeLoader and the ActuationModel, constraintsResidual and freezeJoints of its companion
toolbox-parallel-robots (PyPI, in the ``test`` extra), and checks what the loader relies on: every
frame of ``closed_loop`` exists, one 3D constraint per loop, ``name_mot`` picks the cylinders' q
indices, and the constraints it builds are closed (below 1e-9 m) where leg_pin closes the loops and
open at ``pin.neutral``.

toolbox-parallel-robots' own mounting cannot close our loops from neutral: closedLoopMountScipy
refuses a problem with more equality constraints than variables (18 against 15 for the leg: the
point constraints of its planar loops are redundant), closedLoopMountProximal calls
``RigidConstraintModel.size()``, which Pinocchio 4 no longer has, and closedLoopMountCasadi needs
``pinocchio.casadi``, which PyPI's pin wheel does not build.
"""

import importlib
import importlib.util
import sys
import types
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import pytest
import yaml
from helpers import random_reachable_feet
from pinocchio.robot_wrapper import RobotWrapper

from leg_pin.loaders import load_pinocchio
from leg_pin.model.configuration import configuration_from_foot
from leg_pin.model.loader import urdf_dir
from leg_pin.model.quadruped import quadruped_configuration
from leg_pin.model.quadruped_description import LEG_NAMES

CYLINDERS = ("cylinder_upper", "cylinder_lower", "cylinder_swing")


@dataclass(frozen=True)
class Robot:
    """One robot's files, as completeRobotLoader's arguments, and what the sidecar describes."""

    name_urdf: str
    name_yaml: str
    freeflyer: bool
    loops: int
    cylinders: tuple[str, ...]


ROBOTS = {
    "leg": Robot("hybrid_leg.urdf", "hybrid_leg.loops.yaml", False, 6, CYLINDERS),
    "quadruped": Robot(
        "quadruped.urdf",
        "quadruped.loops.yaml",
        True,
        24,
        tuple(f"{leg}_{c}" for leg in LEG_NAMES for c in CYLINDERS),
    ),
}


def _import_toolbox() -> types.ModuleType:
    """toolbox_parallel_robots, with at least ActuationModel, constraintsResidual and freezeJoints.

    Its ``__init__`` imports every module, and some of them import casadi, ``pinocchio.casadi`` and
    qpsolvers, which 1.2.0 does not declare (it requires only pin) and PyPI's pin wheel lacks. Then
    the three modules the loader's steps use are imported on their own, the package registered
    without running its ``__init__``; constraints.py imports casadi at its top but uses it only for
    casadi expressions (``pinspace=pinocchio.casadi``), so without casadi it gets an empty module
    for the length of its import.
    """
    try:
        import toolbox_parallel_robots
    except ImportError:
        pass
    else:
        return toolbox_parallel_robots
    spec = importlib.util.find_spec("toolbox_parallel_robots")
    if spec is None:
        pytest.fail('toolbox-parallel-robots is not installed: python -m pip install -e ".[test]"')
    package = sys.modules[spec.name] = importlib.util.module_from_spec(spec)
    placeholder = "casadi" not in sys.modules and importlib.util.find_spec("casadi") is None
    if placeholder:
        sys.modules["casadi"] = types.ModuleType("casadi")
    try:
        package.ActuationModel = importlib.import_module(
            f"{spec.name}.actuation_model"
        ).ActuationModel
        package.constraintsResidual = importlib.import_module(
            f"{spec.name}.constraints"
        ).constraintsResidual
        package.freezeJoints = importlib.import_module(f"{spec.name}.freeze_joints").freezeJoints
    finally:
        if placeholder:
            del sys.modules["casadi"]
    return package


@dataclass
class Loaded:
    """What the loader's steps build from one robot's files."""

    model: pin.Model
    yaml_content: dict
    constraint_models: list
    actuation_model: object
    simplified: tuple  # (model, constraint_models, actuation_model): after simplifyModel's step


def _read_like_complete_robot_loader(path: str, robot: Robot, toolbox: types.ModuleType) -> Loaded:
    """The reading steps of example_parallel_robots.loader_tools.completeRobotLoader
    (commit 52e64b3).

    Build the URDF's tree (a free-flyer root if asked), read the sidecar with SafeLoader, make one
    RigidConstraintModel per ``closed_loop`` pair (CONTACT_3D for type 3D/3d, else 6D) between the
    two frames' parent joints at the frames' placements, in LOCAL, and the ActuationModel of
    ``name_mot``; then what simplifyModel does with our files (see
    :func:`_simplify_like_simplify_model`). The loader also rebuilds the model joint by joint,
    changing only the joints of an optional ``joint_name`` key, which our sidecars do not have
    (asserted here), so the rebuilt model is the URDF's tree.
    """
    root = {"root_joint": pin.JointModelFreeFlyer()} if robot.freeflyer else {}
    wrapper = RobotWrapper.BuildFromURDF(path + "/" + robot.name_urdf, path, **root)
    model = wrapper.model
    with open(path + "/" + robot.name_yaml) as f:
        yaml_content = yaml.load(f, Loader=yaml.SafeLoader)
    assert "joint_name" not in yaml_content, (
        "the sidecar changes joints: mirror the loader's joint rebuild"
    )
    constraint_models = []
    for (name1, name2), ctype in zip(
        yaml_content["closed_loop"], yaml_content["type"], strict=True
    ):
        frame1, frame2 = (
            model.frames[model.getFrameId(name1)],
            model.frames[model.getFrameId(name2)],
        )
        contact = (
            pin.ContactType.CONTACT_3D if ctype in ("3D", "3d") else pin.ContactType.CONTACT_6D
        )
        constraint = pin.RigidConstraintModel(
            contact,
            model,
            frame1.parentJoint,
            frame1.placement,
            frame2.parentJoint,
            frame2.placement,
            pin.ReferenceFrame.LOCAL,
        )
        constraint.name = name1 + "C" + name2
        constraint_models.append(constraint)
    actuation_model = toolbox.ActuationModel(model, yaml_content["name_mot"])
    simplified = _simplify_like_simplify_model(wrapper, constraint_models, actuation_model, toolbox)
    return Loaded(model, yaml_content, constraint_models, actuation_model, simplified)


def _simplify_like_simplify_model(
    wrapper: RobotWrapper, constraint_models, actuation_model, toolbox
) -> tuple:
    """example_parallel_robots.loader_tools.simplifyModel (commit 52e64b3) on our models.

    simplifyModel turns three revolute joints in a row (consecutive ids, RX/RY/RZ) into one
    spherical joint when the first two carry less than 1e-5 kg and the three axes meet in one point
    at neutral, then calls freezeJoints with the first two. Every moving joint of our URDFs carries
    a body of 0.05 kg or more (asserted here), so it merges nothing and freezeJoints locks no joint,
    which still rebuilds the model (buildReducedModel) and re-anchors each constraint on the frame
    named after its joint.
    """
    model = wrapper.model
    lightest = min(model.inertias[j].mass for j in range(1, model.njoints))
    assert lightest > 1e-5, (
        f"a joint body of {lightest} kg: simplifyModel may merge joints into a spherical one"
    )
    reduced = toolbox.freezeJoints(
        model,
        constraint_models,
        actuation_model,
        wrapper.visual_model,
        wrapper.collision_model,
        [],
        pin.neutral(model),
    )
    return reduced[:3]


@pytest.fixture(scope="module", params=sorted(ROBOTS))
def loaded(request) -> tuple[str, Loaded]:
    return request.param, _read_like_complete_robot_loader(
        str(urdf_dir()), ROBOTS[request.param], _import_toolbox()
    )


def _q_by_joint_name(source: pin.Model, q_source: np.ndarray, target: pin.Model) -> np.ndarray:
    """Configurations (N, source.nq) of ``source`` as (N, target.nq) of ``target``, joint by joint
    by name."""
    q = np.tile(pin.neutral(target), (len(q_source), 1))
    for j in range(1, target.njoints):
        name = target.names[j]
        assert source.existJointName(name), name
        src, dst = source.joints[source.getJointId(name)], target.joints[j]
        assert src.nq == dst.nq, name
        q[:, dst.idx_q : dst.idx_q + dst.nq] = q_source[:, src.idx_q : src.idx_q + src.nq]
    return q


def _closed_configurations(robot: str) -> tuple[pin.Model, np.ndarray]:
    """leg_pin's model of ``robot`` and a few of its configurations, every loop closed: (N, nq)."""
    closed = load_pinocchio(robot)
    if robot == "leg":
        return closed.model, configuration_from_foot(closed, random_reachable_feet(5, seed=23))
    feet = {leg: random_reachable_feet(3, seed=31 + k) for k, leg in enumerate(LEG_NAMES)}
    base = pin.SE3(pin.rpy.rpyToMatrix(0.1, -0.2, 0.3), np.array([0.4, -0.1, 0.9]))
    return closed.model, quadruped_configuration(closed, feet, base_pose=base)


def _max_residual_m(model: pin.Model, constraint_models: list, qs: np.ndarray) -> float:
    """The largest |component| of toolbox_parallel_robots.constraintsResidual over the
    configurations [m]."""
    toolbox = _import_toolbox()
    data, datas = model.createData(), [cm.createData() for cm in constraint_models]
    return max(
        float(np.abs(toolbox.constraintsResidual(model, data, constraint_models, datas, q)).max())
        for q in qs
    )


def test_every_loop_frame_resolves_to_one_3d_constraint(loaded):
    robot, got = loaded
    model, content = got.model, got.yaml_content
    assert len(content["closed_loop"]) == len(content["type"]) == ROBOTS[robot].loops
    for pair in content["closed_loop"]:
        assert len(pair) == 2 and all(model.getFrameId(name) < model.nframes for name in pair), pair
    for constraints in (got.constraint_models, got.simplified[1]):
        assert len(constraints) == ROBOTS[robot].loops
        assert all(cm.type == pin.ContactType.CONTACT_3D for cm in constraints)
    pairs = zip(content["closed_loop"], got.constraint_models, got.simplified[1], strict=True)
    for (name1, name2), before, after in pairs:
        joints = tuple(model.frames[model.getFrameId(name)].parentJoint for name in (name1, name2))
        assert joints[0] != joints[1], (
            name1,
            name2,
        )  # freezeJoints drops a constraint within one joint
        assert (before.joint1_id, before.joint2_id) == (after.joint1_id, after.joint2_id) == joints
        assert before.joint1_placement.isApprox(after.joint1_placement, 1e-15), name1
        assert before.joint2_placement.isApprox(after.joint2_placement, 1e-15), name2


def test_actuation_model_is_the_cylinders(loaded):
    robot, got = loaded
    model = got.model
    cylinders = [model.joints[model.getJointId(name)] for name in ROBOTS[robot].cylinders]
    assert all(
        joint.shortname() == "JointModelPX" for joint in cylinders
    )  # prismatic: q is the length
    expected = sorted(joint.idx_q for joint in cylinders)
    for actuation in (got.actuation_model, got.simplified[2]):
        assert actuation.mot_ids_q.tolist() == expected
        assert actuation.mot_ids_v.tolist() == sorted(joint.idx_v for joint in cylinders)
        assert actuation.free_ids_q == [i for i in range(model.nq) if i not in expected]
    assert got.simplified[0].nq == model.nq and list(got.simplified[0].names) == list(model.names)


def test_constraints_close_where_leg_pin_closes_the_loops(loaded):
    robot, got = loaded
    source, q_closed = _closed_configurations(robot)
    qs = _q_by_joint_name(source, q_closed, got.model)
    for model, constraints in ((got.model, got.constraint_models), got.simplified[:2]):
        closed = _max_residual_m(model, constraints, qs)
        assert closed < 1e-9, (
            f"{robot}: loops open by {closed:.3g} m at leg_pin's closed configurations"
        )
        neutral = _max_residual_m(model, constraints, pin.neutral(model)[None])
        assert neutral > 1e-3, f"{robot}: loops open by only {neutral:.3g} m at neutral"
