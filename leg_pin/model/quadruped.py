"""The whole quadruped as a closed-loop Pinocchio model (free-flyer base) and its configurations."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..errors import LegPinError, ModelFileError
from .builders import assemble_closed_loop_model, build_closed_loop_model
from .description import FOOT_FRAME, POINT_FRAMES, ROOT_LINK, joint_values
from .kinematics import inverse_kinematics
from .loader import ClosedLoopModel, LoopSidecar, urdf_dir
from .quadruped_description import (
    LEG_NAMES,
    MIRROR_Y,
    QUADRUPED_SIDECAR_NAME,
    QUADRUPED_URDF_NAME,
    QuadrupedParameters,
    check_leg_name,
    is_mirrored,
    load_quadruped_parameters,
    quadruped_actuated_joints,
    quadruped_loops,
)
from .urdf import build_quadruped_urdf


@dataclass
class ClosedLoopQuadruped(ClosedLoopModel):
    """The quadruped's Pinocchio model (free-flyer base) with its loop closures.

    q = (trunk position [m], quaternion (x, y, z, w), 60 leg joints); 24 point constraints
    (6 per leg); 12 actuated cylinder joints.

    Attributes:
        foot_frame_ids: Leg name -> id of its foot frame.
        hip_frame_ids: Leg name -> id of its hip frame (the leg's hip mount).
        params: The quadruped parameters the files were generated from.
        urdf_path: File the model was built from (``<generated>``: built in memory).
        urdf_text: The URDF text of a model built in memory (its visuals are read from it); empty
            when the model was read from ``urdf_path``.
    """

    foot_frame_ids: dict[str, int]
    hip_frame_ids: dict[str, int]
    params: QuadrupedParameters
    urdf_path: Path
    urdf_text: str = field(default="", repr=False)

    def point_frame_id(self, leg: str, point: str) -> int:
        """Frame id of a mechanism point (``"O"``, ``"A"``, ... ``"N"``) of one leg."""
        check_leg_name(leg)
        return self.model.getFrameId(f"{leg}_{POINT_FRAMES[point]}")


def quadruped_from_files(
    urdf_path: str | Path | None = None,
    sidecar_path: str | Path | None = None,
    params: QuadrupedParameters | None = None,
) -> ClosedLoopQuadruped:
    """Load the quadruped with a free-flyer base and the loop closures of all four legs.

    The builder behind :func:`leg_pin.loaders.load_pinocchio` (``"quadruped"``), the public way.

    Args:
        urdf_path: URDF file (default: the packaged ``quadruped.urdf``).
        sidecar_path: Loop sidecar (default: ``quadruped.loops.yaml`` next to the URDF).
        params: Parameters the files were generated from (default: the packaged ones).
    """
    urdf_path = Path(urdf_path) if urdf_path is not None else urdf_dir() / QUADRUPED_URDF_NAME
    sidecar_path = (
        Path(sidecar_path)
        if sidecar_path is not None
        else urdf_path.with_name(QUADRUPED_SIDECAR_NAME)
    )
    built = build_closed_loop_model(urdf_path, sidecar_path, pin.JointModelFreeFlyer())
    return _quadruped_from_built(built, params or load_quadruped_parameters(), urdf_path)


def _quadruped_from_built(
    built: ClosedLoopModel, params: QuadrupedParameters, urdf_path: Path, urdf_text: str = ""
) -> ClosedLoopQuadruped:
    model = built.model

    def frame(name: str) -> int:
        if not model.existFrame(name):
            raise ModelFileError(f"URDF {urdf_path}: frame {name!r} is missing")
        return model.getFrameId(name)

    return ClosedLoopQuadruped(
        **vars(built),
        foot_frame_ids={leg: frame(f"{leg}_{FOOT_FRAME}") for leg in LEG_NAMES},
        hip_frame_ids={leg: frame(f"{leg}_{ROOT_LINK}") for leg in LEG_NAMES},
        params=params,
        urdf_path=urdf_path,
        urdf_text=urdf_text,
    )


def quadruped_configuration(
    robot: ClosedLoopQuadruped,
    feet_in_hips: dict[str, np.ndarray],
    base_pose: pin.SE3 | None = None,
) -> np.ndarray:
    """Joint coordinates q of the quadruped with each foot at a point of its own hip frame.

    Every loop is closed.

    Args:
        robot: The loaded quadruped.
        feet_in_hips: Leg name -> foot point(s) in that leg's hip frame, (3,) or (N, 3) [m]; all
            four legs are required.
        base_pose: Trunk placement in the world (default: identity).

    Returns:
        q of shape (nq,) or (N, nq).
    """
    unknown = sorted(set(feet_in_hips) - set(LEG_NAMES))
    missing = sorted(set(LEG_NAMES) - set(feet_in_hips))
    if unknown or missing:
        raise LegPinError(
            f"feet_in_hips: unknown leg(s) {unknown}, missing leg(s) {missing}; "
            f"expected {LEG_NAMES}"
        )
    arrays = {leg: np.asarray(p, dtype=float) for leg, p in feet_in_hips.items()}
    single = arrays["lf"].ndim == 1
    n = 1 if single else arrays["lf"].shape[0]
    model = robot.model
    q = np.tile(pin.neutral(model), (n, 1))
    base = base_pose if base_pose is not None else pin.SE3.Identity()
    q[:, :7] = pin.SE3ToXYZQUAT(base)
    for leg, p in arrays.items():
        p = np.atleast_2d(p)
        if p.shape != (n, 3):
            raise LegPinError(f"feet_in_hips[{leg!r}]: expected shape {(n, 3)}, got {p.shape}")
        # a mirrored leg reaches S p with the single leg's joint values of S p
        pose = inverse_kinematics(p @ MIRROR_Y if is_mirrored(leg) else p, robot.params.leg)
        for name, value in joint_values(pose, robot.params.leg).items():
            joint = model.joints[model.getJointId(f"{leg}_{name}")]
            q[:, joint.idx_q] = value
    return q[0] if single else q


def quadruped_from_parameters(params: QuadrupedParameters) -> ClosedLoopQuadruped:
    """Build the quadruped's closed-loop model (free-flyer base) in memory, not touching the disk.

    The parameters may be varied ones; the model's ``urdf_path`` is ``Path("<generated>")`` and
    ``urdf_text`` the generated URDF (the viewer reads the visuals from it).

    Args:
        params: Trunk, hip and leg parameters.

    Returns:
        The closed-loop quadruped.
    """
    text = build_quadruped_urdf(params)
    model = pin.buildModelFromXML(text, pin.JointModelFreeFlyer())
    loops = quadruped_loops()
    sidecar = LoopSidecar(loops, ["3d"] * len(loops), quadruped_actuated_joints())
    built = assemble_closed_loop_model(model, sidecar, "generated quadruped sidecar")
    return _quadruped_from_built(built, params, Path("<generated>"), text)
