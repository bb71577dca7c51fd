"""Every joint position of the closed-loop leg or quadruped from its cylinder lengths.

These are the ROS joint states.

A URDF holds the spanning tree of a closed-loop robot, so ``robot_state_publisher`` needs the
position of every moving joint of the tree (15 per leg, 60 for the quadruped) to place its links,
while the hardware, and ros2_control's ``joint_state_broadcaster``, know only the three cylinder
lengths per leg. The cylinder lengths fix the rest: the analytic forward kinematics
(:func:`~leg_pin.model.kinematics.forward_kinematics`: lateral four-bar, crank circles, in the
design's assembly modes) gives the pose, :func:`~leg_pin.model.description.joint_values` the
tree's joint coordinates, with every loop closed (exactly, up to the URDF's 1e-13 resolution).

* :func:`joint_positions_from_cylinders`: the leg's 3 lengths -> its 15 joint positions.
* :func:`quadruped_joint_positions_from_cylinders`: the quadruped's 12 lengths, in the URDF's
  cylinder order (``lf``, ``rf``, ``lh``, ``rh``; upper, lower, swing each) -> its 60 joint
  positions. A right leg is the left leg mirrored (its joint axes mirrored with it), so the same
  lengths give the same joint positions on either side.
* :func:`stance_cylinder_lengths`: the lengths at the stance pose, which the generated URDFs
  write as the ``initial_value`` of each cylinder's ros2_control position state (kept within the
  stroke there).

Joint names are the URDF's; positions are in the URDF's units: cylinder lengths and the foot slide
in metres, angles in radians. ``leg-pin joint-states --lengths L1,L2,L3`` prints them.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from .._util.samples import sample_array
from ..errors import WorkspaceError
from .description import ACTUATED_JOINTS, joint_values
from .kinematics import forward_kinematics, inverse_kinematics
from .params import LegParameters, resolve_parameters
from .quadruped_description import LEG_NAMES, QuadrupedParameters, quadruped_actuated_joints

#: What the quadruped's length vector holds, for error messages.
_QUADRUPED_LENGTHS = (
    f"quadruped cylinder lengths (upper, lower, swing of {', '.join(LEG_NAMES)}) [m]"
)
#: Joint name -> position: a float each for one sample, an (N,) array each for N samples [m or rad].
JointPositions = dict[str, float | npt.NDArray[np.float64]]


def _single(lengths: npt.ArrayLike) -> bool:
    """Whether ``lengths`` is one sample (1-D), which gets floats rather than (N,) arrays."""
    return np.ndim(lengths) == 1


def _leg_positions(
    lengths: np.ndarray, params: LegParameters, check: bool
) -> dict[str, npt.NDArray[np.float64]]:
    """The leg's joint positions, (N,) each, of (N, 3) validated lengths [m or rad]."""
    pose = forward_kinematics(lengths, params, check=check)
    values = {
        name: np.asarray(value, dtype=float) for name, value in joint_values(pose, params).items()
    }
    # the cylinders' positions are the lengths given, not their round-off through the mechanism
    # points
    values.update({name: lengths[:, j].copy() for j, name in enumerate(ACTUATED_JOINTS)})
    return values


def joint_positions_from_cylinders(
    lengths: npt.ArrayLike, params: LegParameters | None = None, check: bool = True
) -> JointPositions:
    """The position of each of the leg's 15 moving joints from its three cylinder lengths.

    Every loop of the leg's tree closes at these positions and the foot is at
    ``forward_kinematics(lengths, params).foot``, both exactly up to the precision of the model: the
    URDF's numbers are written to 1e-13 (m, rad), so in Pinocchio the loops close to below 1e-12 m
    and the foot sits within 1e-13 m (the tests measure both).

    Args:
        lengths: Cylinder lengths (upper AB, lower CD, swing KN), shape (3,) or (N, 3) [m].
        params: Leg parameters (default: the packaged ones).
        check: Raise when a resulting pantograph angle theta or hip roll phi breaks its limit;
            with ``False`` such a pose is returned as computed. Lengths outside the stroke, or that
            cannot assemble the mechanism, always raise.

    Returns:
        URDF joint name -> its position [m for the cylinders and the foot slide, rad for the
        rest]: a float each for a (3,) input, an (N,) array each for (N, 3).

    Raises:
        WorkspaceError: Lengths of the wrong shape or not finite, a length outside the stroke
            (naming the sample, the cylinder, its value and the stroke end it breaks), lengths that
            cannot assemble the mechanism, or (``check``) a pose outside the angle limits.
    """
    params = resolve_parameters(params)
    array = sample_array(lengths, 3, "cylinder lengths (upper, lower, swing) [m]")
    values = _leg_positions(array, params, check)
    if _single(lengths):
        return {name: float(v[0]) for name, v in values.items()}
    return dict(values)


def quadruped_joint_positions_from_cylinders(
    lengths: npt.ArrayLike,
    params: QuadrupedParameters | LegParameters | None = None,
    check: bool = True,
) -> JointPositions:
    """The position of each of the quadruped's 60 moving joints from its twelve cylinder lengths.

    The lengths come in the URDF's cylinder order (its ``<ros2_control>`` joints and the sidecar's
    ``name_mot``): ``lf_cylinder_upper``, ``lf_cylinder_lower``, ``lf_cylinder_swing``, then ``rf``,
    ``lh``, ``rh``. The trunk's free joint is not in the URDF and not returned: its pose comes from
    the robot's state estimate.

    Args:
        lengths: The twelve cylinder lengths, shape (12,) or (N, 12) [m].
        params: Quadruped parameters, or only its legs' (the trunk does not matter here; default:
            the packaged legs).
        check: As in :func:`joint_positions_from_cylinders`, for every leg.

    Returns:
        URDF joint name (``lf_hip_roll``, ...) -> its position [m or rad], leg by leg: a float
        each for a (12,) input, an (N,) array each for (N, 12).

    Raises:
        WorkspaceError: Lengths of the wrong shape or not finite, or a leg's lengths refused as in
            :func:`joint_positions_from_cylinders` (the message names the leg).
    """
    leg_params = resolve_parameters(
        params.leg if isinstance(params, QuadrupedParameters) else params
    )
    array = sample_array(lengths, len(quadruped_actuated_joints()), _QUADRUPED_LENGTHS)
    out: dict[str, npt.NDArray[np.float64]] = {}
    for k, leg in enumerate(LEG_NAMES):
        try:
            values = _leg_positions(array[:, 3 * k : 3 * k + 3], leg_params, check)
        except WorkspaceError as exc:
            raise WorkspaceError(f"{leg} leg (lengths {3 * k}..{3 * k + 2}): {exc}") from exc
        out.update({f"{leg}_{name}": v for name, v in values.items()})
    if _single(lengths):
        return {name: float(v[0]) for name, v in out.items()}
    return dict(out)


def stance_cylinder_lengths(
    params: LegParameters | None = None, check: bool = True
) -> dict[str, float]:
    """Cylinder lengths with the foot at the stance point (0, 0, -nominal_height) of the hip frame.

    Args:
        params: Leg parameters (default: the packaged ones).
        check: Raise when the stance breaks a limit (a stroke end included); with ``False`` the
            lengths are returned as computed (a point with no real solution still raises).

    Returns:
        Cylinder joint name (``cylinder_upper``, ``cylinder_lower``, ``cylinder_swing``) -> its
        length [m].

    Raises:
        WorkspaceError: The stance point is outside the leg's workspace.
    """
    params = resolve_parameters(params)
    pose = inverse_kinematics((0.0, 0.0, -params.nominal_height), params, check=check)
    return {
        name: float(value) for name, value in zip(ACTUATED_JOINTS, pose.lengths[0], strict=True)
    }
