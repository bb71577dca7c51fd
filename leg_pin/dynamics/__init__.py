"""Dynamics models of the leg: the hand-derived Lagrangian model and the Pinocchio constrained
model.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

if TYPE_CHECKING:
    from .lagrangian import HandDynamics
    from .pinocchio_model import LegDynamics

#: Public name -> submodule that defines it.
_EXPORTS = {
    "HandDynamics": "lagrangian",
    "LegDynamics": "pinocchio_model",
}

__all__ = [
    "HandDynamics",
    "LegDynamics",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
