"""The robot models of the leg and of the quadruped.

Parameters, analytic kinematics, the URDF descriptions of the leg and the quadruped, their
closed-loop Pinocchio models, configurations, the joint positions of given cylinder lengths (what a
closed-loop robot's ``robot_state_publisher`` needs) and the workspace. Load a model in a tool with
:mod:`leg_pin.loaders` (``load_pinocchio("leg")``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._util.lazy import lazy_exports

if TYPE_CHECKING:
    from ._closed_loop import ClosedLoopLeg, ClosedLoopModel, urdf_dir
    from .configuration import close_loops, configuration_from_foot, configuration_from_lengths
    from .joint_states import (
        joint_positions_from_cylinders,
        quadruped_joint_positions_from_cylinders,
        stance_cylinder_lengths,
    )
    from .kinematics import LegPose, forward_kinematics, inverse_kinematics, reachable
    from .loader import diagnose
    from .params import LegParameters, default_parameters, load_parameters
    from .quadruped import ClosedLoopQuadruped, quadruped_configuration
    from .quadruped_description import QuadrupedParameters, load_quadruped_parameters

#: Public name -> submodule that defines it.
_EXPORTS = {
    "ClosedLoopLeg": "_closed_loop",
    "ClosedLoopModel": "_closed_loop",
    "ClosedLoopQuadruped": "quadruped",
    "LegParameters": "params",
    "LegPose": "kinematics",
    "QuadrupedParameters": "quadruped_description",
    "close_loops": "configuration",
    "configuration_from_foot": "configuration",
    "configuration_from_lengths": "configuration",
    "default_parameters": "params",
    "diagnose": "loader",
    "forward_kinematics": "kinematics",
    "inverse_kinematics": "kinematics",
    "joint_positions_from_cylinders": "joint_states",
    "load_parameters": "params",
    "load_quadruped_parameters": "quadruped_description",
    "quadruped_configuration": "quadruped",
    "quadruped_joint_positions_from_cylinders": "joint_states",
    "reachable": "kinematics",
    "stance_cylinder_lengths": "joint_states",
    "urdf_dir": "_closed_loop",
}

__all__ = [
    "ClosedLoopLeg",
    "ClosedLoopModel",
    "ClosedLoopQuadruped",
    "LegParameters",
    "LegPose",
    "QuadrupedParameters",
    "close_loops",
    "configuration_from_foot",
    "configuration_from_lengths",
    "default_parameters",
    "diagnose",
    "forward_kinematics",
    "inverse_kinematics",
    "joint_positions_from_cylinders",
    "load_parameters",
    "load_quadruped_parameters",
    "quadruped_configuration",
    "quadruped_joint_positions_from_cylinders",
    "reachable",
    "stance_cylinder_lengths",
    "urdf_dir",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
