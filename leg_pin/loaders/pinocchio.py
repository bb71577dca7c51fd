"""Pinocchio with the loops closed: the model, its constraint models and the actuated joints.

:func:`load_pinocchio` is the one public way to get a Pinocchio model of the leg or of the
quadruped: from the packaged URDF and loop sidecar, from your own URDF and sidecar, or built in
memory from parameters (a parameter study then runs Pinocchio on every variant without files).
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal, overload

from ..errors import LegPinValueError
from ..model.builders import leg_from_files, leg_from_parameters
from ..model.loader import ClosedLoopLeg
from ..model.params import LegParameters
from ..model.quadruped import ClosedLoopQuadruped, quadruped_from_files, quadruped_from_parameters
from ..model.quadruped_description import QuadrupedParameters
from ._files import check_robot


@overload
def load_pinocchio(
    robot: Literal["leg"] = "leg",
    params: LegParameters | None = None,
    *,
    urdf_path: str | Path | None = None,
    sidecar_path: str | Path | None = None,
) -> ClosedLoopLeg: ...


@overload
def load_pinocchio(
    robot: Literal["quadruped"],
    params: QuadrupedParameters | None = None,
    *,
    urdf_path: str | Path | None = None,
    sidecar_path: str | Path | None = None,
) -> ClosedLoopQuadruped: ...


@overload
def load_pinocchio(
    robot: str,
    params: LegParameters | QuadrupedParameters | None = None,
    *,
    urdf_path: str | Path | None = None,
    sidecar_path: str | Path | None = None,
) -> ClosedLoopLeg | ClosedLoopQuadruped: ...


def load_pinocchio(
    robot: str = "leg",
    params: LegParameters | QuadrupedParameters | None = None,
    *,
    urdf_path: str | Path | None = None,
    sidecar_path: str | Path | None = None,
) -> ClosedLoopLeg | ClosedLoopQuadruped:
    """Load a robot as a closed-loop Pinocchio model.

    ``"leg"``: the hip fixed (root ``hip_mount`` = the paper's OXYZ frame, Z up), nq = nv = 15,
    6 point loops (``pin.RigidConstraintModel`` CONTACT_3D), 3 actuated cylinders, 16.75 kg.
    ``"quadruped"``: a free-flyer trunk (q = world position [m], quaternion x, y, z, w, then the
    60 leg joints; nq 67, nv 66), 24 loops, 12 cylinders, 244.648 kg. Prismatic cylinder
    coordinates are the cylinder lengths [m], angles [rad]. Give the files or the parameters,
    not both.

    Args:
        robot: ``"leg"`` or ``"quadruped"``.
        params: ``None`` reads the URDF files; :class:`~leg_pin.model.params.LegParameters` (leg, SI
            units and radians) or :class:`~leg_pin.model.quadruped_description.QuadrupedParameters`
            (quadruped) builds the model in memory from those parameters (``urdf_path`` is then
            ``<generated>`` and ``urdf_text`` the generated URDF).
        urdf_path: URDF file (default: the packaged ``hybrid_leg.urdf`` / ``quadruped.urdf``).
        sidecar_path: Loop sidecar YAML (default: the one next to the URDF, ``<stem>.loops.yaml``).

    Returns:
        :class:`~leg_pin.model.loader.ClosedLoopLeg` or
        :class:`~leg_pin.model.quadruped.ClosedLoopQuadruped`.

    Raises:
        LegPinValueError: Unknown robot, parameters of the wrong kind for it, or both files and
            parameters given.
        ParameterError: The parameters fail validation (named).
        ModelFileError: A missing, unreadable or inconsistent URDF or sidecar (named).
    """
    kind = check_robot(robot)
    if params is not None and (urdf_path is not None or sidecar_path is not None):
        raise LegPinValueError(
            f"load_pinocchio({robot!r}): give the URDF files or the parameters, not both "
            "(parameters build the model in memory)"
        )
    if kind == "leg":
        if params is None:
            return leg_from_files(urdf_path, sidecar_path)
        if isinstance(params, LegParameters):
            return leg_from_parameters(params)
        expected = "LegParameters"
    else:
        if params is None:
            return quadruped_from_files(urdf_path, sidecar_path)
        if isinstance(params, QuadrupedParameters):
            return quadruped_from_parameters(params)
        expected = "QuadrupedParameters"
    raise LegPinValueError(
        f"params for robot {robot!r} must be {expected} or None, got {type(params).__name__}"
    )
