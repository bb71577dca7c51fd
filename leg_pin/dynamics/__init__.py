"""Dynamics models of the leg behind one interface and one registry.

* :class:`~leg_pin.dynamics.base.DynamicsModel`: the protocol (``inverse_dynamics(p, v, a,
  f_ground) -> DynamicsResult`` with ``tau``, ``lengths``, ``ldot``, ``lddot``);
* :func:`get_model`, :func:`register_model`, :func:`available_models`: the registry;
* ``"hand"``: the hand-derived Lagrangian model (:mod:`leg_pin.dynamics.lagrangian`, the paper's
  method); ``"pinocchio"``: the constrained model on the URDF (:mod:`leg_pin.dynamics.pinocchio_model`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

if TYPE_CHECKING:
    from .base import CYLINDERS, DynamicsModel, DynamicsResult
    from .lagrangian import HandDynamics, HandModel
    from .pinocchio_model import LegDynamics, PinocchioModel
    from .registry import available_models, get_model, register_model

#: Public name -> submodule that defines it.
_EXPORTS = {
    "CYLINDERS": "base",
    "DynamicsModel": "base",
    "DynamicsResult": "base",
    "HandDynamics": "lagrangian",
    "HandModel": "lagrangian",
    "LegDynamics": "pinocchio_model",
    "PinocchioModel": "pinocchio_model",
    "available_models": "registry",
    "get_model": "registry",
    "register_model": "registry",
}

__all__ = [
    "CYLINDERS",
    "DynamicsModel",
    "DynamicsResult",
    "HandDynamics",
    "HandModel",
    "LegDynamics",
    "PinocchioModel",
    "available_models",
    "get_model",
    "register_model",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
