"""leg_pin: Pinocchio model and analytic model of a serial-parallel hybrid hydraulic leg.

The short public surface is re-exported here; each concept lives in its own module
(``params``, ``kinematics``, ``model``, ``configuration``, ``lagrangian``, ``pin_dynamics``,
``gait``, ``viewer``, ...). The re-exports are resolved on first use, so importing a light module
(e.g. the figure renderer) does not load Pinocchio.
"""

from __future__ import annotations

import importlib

#: Public name -> module that defines it.
_EXPORTS = {
    "close_loops": "configuration",
    "configuration_from_foot": "configuration",
    "configuration_from_lengths": "configuration",
    "LegPinError": "errors",
    "ModelFileError": "errors",
    "ParameterError": "errors",
    "SingularityError": "errors",
    "WorkspaceError": "errors",
    "LegPose": "kinematics",
    "forward_kinematics": "kinematics",
    "inverse_kinematics": "kinematics",
    "reachable": "kinematics",
    "ClosedLoopLeg": "model",
    "diagnose": "model",
    "load_leg": "model",
    "LegParameters": "params",
    "default_parameters": "params",
    "load_parameters": "params",
    "GaitSpec": "gait",
    "gait_trajectory": "gait",
    "load_quadruped": "quadruped",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'leg_pin' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
