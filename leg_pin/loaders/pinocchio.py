"""Pinocchio with the loops closed: the model, its constraint models and the actuated joints."""

from __future__ import annotations

from ..errors import LegPinValueError
from ..model.loader import ClosedLoopLeg, leg_from_parameters, load_leg
from ..model.params import LegParameters
from ..model.quadruped import ClosedLoopQuadruped, load_quadruped, quadruped_from_parameters
from ..model.quadruped_description import QuadrupedParameters
from ._files import check_robot


def load_pinocchio(
    robot: str = "leg", params: LegParameters | QuadrupedParameters | None = None
) -> ClosedLoopLeg | ClosedLoopQuadruped:
    """Load a robot as a closed-loop Pinocchio model.

    ``"leg"``: the hip fixed (root ``hip_mount`` = the paper's OXYZ frame, Z up), nq = nv = 15,
    6 point loops (``pin.RigidConstraintModel`` CONTACT_3D), 3 actuated cylinders, 16.75 kg.
    ``"quadruped"``: a free-flyer trunk (q = world position [m], quaternion x, y, z, w, then the
    60 leg joints; nq 67, nv 66), 24 loops, 12 cylinders, 244.648 kg. Prismatic cylinder
    coordinates are the cylinder lengths [m], angles [rad].

    Args:
        robot: ``"leg"`` or ``"quadruped"``.
        params: ``None`` loads the packaged URDF and sidecar; :class:`~leg_pin.model.params.LegParameters`
            (leg) or :class:`~leg_pin.model.quadruped_description.QuadrupedParameters` (quadruped) builds
            the model in memory from those parameters (``urdf_path`` is then ``<generated>``).

    Returns:
        :class:`~leg_pin.model.loader.ClosedLoopLeg` or :class:`~leg_pin.model.quadruped.ClosedLoopQuadruped`.

    Raises:
        LegPinValueError: Unknown robot, or parameters of the wrong kind for it.
        ModelFileError: A packaged file is missing or inconsistent.
    """
    if check_robot(robot) == "leg":
        if params is None:
            return load_leg()
        if isinstance(params, LegParameters):
            return leg_from_parameters(params)
        expected = "LegParameters"
    else:
        if params is None:
            return load_quadruped()
        if isinstance(params, QuadrupedParameters):
            return quadruped_from_parameters(params)
        expected = "QuadrupedParameters"
    raise LegPinValueError(f"params for robot {robot!r} must be {expected} or None, got {type(params).__name__}")
