"""leg_pin: Pinocchio model and analytic model of a serial-parallel hybrid hydraulic leg.

The short public surface is re-exported here; each concept lives in its own module
(``params``, ``kinematics``, ``model``, ``configuration``, ``workspace``, ...).
"""

from .configuration import close_loops, configuration_from_foot, configuration_from_lengths
from .errors import LegPinError, ModelFileError, ParameterError, SingularityError, WorkspaceError
from .kinematics import LegPose, forward_kinematics, inverse_kinematics, reachable
from .model import ClosedLoopLeg, diagnose, load_leg
from .params import LegParameters, default_parameters, load_parameters

__all__ = [
    "ClosedLoopLeg",
    "LegParameters",
    "LegPinError",
    "LegPose",
    "ModelFileError",
    "ParameterError",
    "SingularityError",
    "WorkspaceError",
    "close_loops",
    "configuration_from_foot",
    "configuration_from_lengths",
    "default_parameters",
    "diagnose",
    "forward_kinematics",
    "inverse_kinematics",
    "load_leg",
    "load_parameters",
    "reachable",
]
