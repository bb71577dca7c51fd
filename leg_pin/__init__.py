"""leg_pin: Pinocchio model and analytic model of a serial-parallel hybrid hydraulic leg.

The short public surface is re-exported here; the code lives in subpackages by layer
(``model`` <- ``loaders`` <- ``dynamics`` <- ``motion`` <- ``quadruped``, ``baselines`` <-
``analysis``, ``viewer`` <- ``cli``; see the README's "Architecture"). The re-exports are
resolved on first use, so importing a light module (e.g. the figure renderer) does not load
Pinocchio.

A model in a tool (Pinocchio, MuJoCo, PyBullet, Drake, yourdfpy) comes from :mod:`leg_pin.loaders`,
e.g. ``leg_pin.loaders.load_pinocchio("leg")``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .errors import (
        LegPinError,
        ModelFileError,
        ParameterError,
        SingularityError,
        WorkspaceError,
    )
    from .model.configuration import (
        close_loops,
        configuration_from_foot,
        configuration_from_lengths,
    )
    from .model.kinematics import LegPose, forward_kinematics, inverse_kinematics, reachable
    from .model.loader import ClosedLoopLeg, diagnose
    from .model.params import LegParameters, default_parameters, load_parameters
    from .motion.gait import GaitSpec, gait_trajectory

#: Public name -> module that defines it.
_EXPORTS = {
    "close_loops": "model.configuration",
    "configuration_from_foot": "model.configuration",
    "configuration_from_lengths": "model.configuration",
    "LegPinError": "errors",
    "ModelFileError": "errors",
    "ParameterError": "errors",
    "SingularityError": "errors",
    "WorkspaceError": "errors",
    "LegPose": "model.kinematics",
    "forward_kinematics": "model.kinematics",
    "inverse_kinematics": "model.kinematics",
    "reachable": "model.kinematics",
    "ClosedLoopLeg": "model.loader",
    "diagnose": "model.loader",
    "LegParameters": "model.params",
    "default_parameters": "model.params",
    "load_parameters": "model.params",
    "GaitSpec": "motion.gait",
    "gait_trajectory": "motion.gait",
}

__all__ = [
    "ClosedLoopLeg",
    "GaitSpec",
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
    "gait_trajectory",
    "inverse_kinematics",
    "load_parameters",
    "reachable",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
