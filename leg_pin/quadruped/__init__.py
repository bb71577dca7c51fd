"""The quadruped in motion: the trot of the whole robot, its inverse dynamics and the leg clearance."""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

if TYPE_CHECKING:
    from .clearance import check_clearance
    from .dynamics import QuadrupedDynamics, trot_dynamics
    from .trot import TrotMotion, trot_motion

#: Public name -> submodule that defines it.
_EXPORTS = {
    "QuadrupedDynamics": "dynamics",
    "TrotMotion": "trot",
    "check_clearance": "clearance",
    "trot_dynamics": "dynamics",
    "trot_motion": "trot",
}

__all__ = [
    "QuadrupedDynamics",
    "TrotMotion",
    "check_clearance",
    "trot_dynamics",
    "trot_motion",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
