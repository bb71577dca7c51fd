"""Pinocchio from the MJCF: Pinocchio's own MJCF parser, the loops from the file's site connects.

:func:`load_pinocchio_mjcf` reads ``mjcf/hybrid_leg.xml`` or ``mjcf/quadruped.xml`` (or a file
of the same kind) with ``pin.buildModelAndLegacyConstraintsFromMJCF``: every ``<connect>``
becomes a ``pin.RigidConstraintModel`` (CONTACT_3D, LOCAL) between the two sites, returned in the
file's order (the parser reorders them; the sites are frames of the model). Conventions of
the model it returns, as Pinocchio 4.1's parser builds it:

* q is MuJoCo's ``qpos`` with the quaternion as Pinocchio stores it: joint coordinates are the
  URDF's (revolute angles from the reference pose, cylinder lengths [m]), the joints ordered by
  the MJCF's body nesting (not the URDF's order: map a q joint by joint by name). The quadruped's
  ``<freejoint>`` is a free flyer (position [m], quaternion x, y, z, w) whose q is the trunk's
  placement in the world; the leg's hip mount is fixed to the world.
* ``model.referenceConfigurations["qpos0"]`` is the stance (every loop closed).
* The parser stores a joint's range minus its ``ref`` as the position limits; this loader adds
  ``ref`` back, so the limits are the URDF's (strokes, hip roll, foot slide, +-pi).

Masses (16.75 kg, 244.648 kg), mass matrix and bias forces equal Pinocchio's on the URDF with
the sidecar's loops (tests/loaders/test_pinocchio_mjcf.py, to 1e-12).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .._util.text import read_text_file
from .._util.xml import parse_xml
from ..errors import ModelFileError
from ..model.loader import ClosedLoopModel
from ..model.urdf_check import check_model_inertias
from ._files import check_robot
from ._mjcf_limits import check_mjcf
from .mujoco import MAX_MJCF_BYTES, MJCF_ROBOTS, mjcf_dir

#: A constraint model's anchor and its site frame's origin agree to this [m] (both are the file's
#: numbers).
SITE_MATCH_M = 1e-12


def _mjcf_loops_and_motors(text: str, where: str) -> tuple[list[tuple[str, str]], list[str]]:
    """The (site1, site2) pair of every ``<connect>`` and the joint of every ``*_force`` motor.

    Both in file order.
    """
    loops: list[tuple[str, str]] = []
    motors: list[str] = []

    def start(tag: str, attrs: dict[str, str]) -> None:
        if tag == "connect":
            loops.append((attrs.get("site1", ""), attrs.get("site2", "")))
        elif tag == "motor" and "joint" in attrs:
            motors.append(attrs["joint"])
        elif tag == "include":
            raise ModelFileError(
                f"{where}: includes {attrs.get('file', '?')!r}, "
                "which Pinocchio's MJCF parser does not follow "
                "(a scene file): load the robot file it includes"
            )

    parse_xml(text, where, "an MJCF file", start)
    return loops, motors


def _restore_limits(model: Any) -> None:
    """Position limits = the MJCF's ranges on one-coordinate joints.

    Pinocchio 4.1 stores range - ref.
    """
    qpos0 = np.asarray(model.referenceConfigurations["qpos0"])
    lower, upper = model.lowerPositionLimit.copy(), model.upperPositionLimit.copy()
    for joint in model.joints[1:]:
        if joint.nq == 1:
            lower[joint.idx_q] += qpos0[joint.idx_q]
            upper[joint.idx_q] += qpos0[joint.idx_q]
    model.lowerPositionLimit, model.upperPositionLimit = lower, upper


def _in_file_order(
    model: Any, constraint_models: list, loops: list[tuple[str, str]], where: str
) -> list:
    """Constraint models reordered as the file's connects (Pinocchio 4.1's parser reorders them).

    Each connect's two sites are frames of the model; a constraint model is that connect's when its
    two joints and anchor points are those of the two site frames.

    Raises:
        ModelFileError: A connect has no constraint model (or a site is not a frame of the model).
    """
    ordered = []
    for a, b in loops:
        if not (model.existFrame(a) and model.existFrame(b)):
            raise ModelFileError(
                f"{where}: connect {a}__{b}: its sites are not frames of Pinocchio's model"
            )
        fa, fb = model.frames[model.getFrameId(a)], model.frames[model.getFrameId(b)]
        match = [
            cm
            for cm in constraint_models
            if (cm.joint1_id, cm.joint2_id) == (fa.parentJoint, fb.parentJoint)
            and np.abs(cm.joint1_placement.translation - fa.placement.translation).max()
            <= SITE_MATCH_M
            and np.abs(cm.joint2_placement.translation - fb.placement.translation).max()
            <= SITE_MATCH_M
        ]
        if len(match) != 1:
            raise ModelFileError(
                f"{where}: connect {a}__{b}: {len(match)} matching constraint models in Pinocchio's"
            )
        ordered.append(match[0])
    return ordered


def load_pinocchio_mjcf(robot: str = "leg", path: str | Path | None = None) -> ClosedLoopModel:
    """Load a robot's MJCF with Pinocchio's MJCF parser, its site connects as constraint models.

    Args:
        robot: ``"leg"`` (hip fixed, nq = nv = 15, 6 loops) or ``"quadruped"`` (free flyer, nq 67,
            nv 66, 24 loops).
        path: MJCF robot file (default: the committed/packaged one of ``robot``); a scene file is
            not what Pinocchio reads: give the robot file it includes.

    Returns:
        A :class:`~leg_pin.model.loader.ClosedLoopModel`: the model (q ordered as MuJoCo's qpos),
        one ``pin.RigidConstraintModel`` per ``<connect>`` (``loop_frames``: its two site names)
        and the cylinder joints (those of the ``<motor>`` actuators) with their q and v indices.

    Raises:
        LegPinValueError: Unknown robot name.
        ModelFileError: A missing or malformed file, one that expands beyond a limit of
            :mod:`leg_pin.loaders._mjcf_limits` (bodies, nesting, elements: Pinocchio's parser
            takes 19 s on a chain of 600 bodies), one Pinocchio's parser refuses (the message
            names Pinocchio and its reason), or a body inertia that is not physical.
    """
    import pinocchio as pin

    check_robot(robot)
    file = Path(path) if path is not None else mjcf_dir() / MJCF_ROBOTS[robot]
    text = read_text_file(file, "MJCF file", ModelFileError, MAX_MJCF_BYTES)
    check_mjcf(
        file, text, MAX_MJCF_BYTES, follow_includes=False
    )  # bodies, nesting, ...: Pinocchio's work
    loops, motors = _mjcf_loops_and_motors(text, str(file))
    try:
        model, constraint_models = pin.buildModelAndLegacyConstraintsFromMJCF(str(file))[:2]
    except (RuntimeError, ValueError) as exc:
        reason = " ".join(str(exc).split())
        raise ModelFileError(f"Pinocchio cannot build a model from {file}: {reason}") from exc
    if len(constraint_models) != len(loops):
        raise ModelFileError(
            f"{file}: Pinocchio read {len(constraint_models)} loop constraints, "
            f"the file has {len(loops)} connects"
        )
    check_model_inertias(model, str(file))
    _restore_limits(model)
    constraint_models = _in_file_order(model, list(constraint_models), loops, str(file))
    missing = [name for name in motors if not model.existJointName(name)]
    if missing:
        raise ModelFileError(
            f"{file}: actuated joint(s) {missing} are not joints of Pinocchio's model"
        )
    ids = [model.getJointId(name) for name in motors]
    return ClosedLoopModel(
        model,
        constraint_models,
        loops,
        motors,
        np.array([model.joints[i].idx_q for i in ids], dtype=int),
        np.array([model.joints[i].idx_v for i in ids], dtype=int),
    )
