"""The quadruped in motion: the trot of the whole robot, its inverse dynamics and the leg clearance.

Analyses of the trot (peak forces and energy with the trunk carried or at rest) are in
:mod:`leg_pin.analysis.quadruped`; the trot simulated in MuJoCo is :mod:`leg_pin.sim`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .clearance import check_clearance
    from .dynamics import QuadrupedDynamics, peak_forces
    from .trot import TrotMotion, trot_motion

#: Public name -> submodule that defines it.
_EXPORTS = {
    "QuadrupedDynamics": "dynamics",
    "TrotMotion": "trot",
    "check_clearance": "clearance",
    "peak_forces": "dynamics",
    "trot_motion": "trot",
}

__all__ = [
    "QuadrupedDynamics",
    "TrotMotion",
    "check_clearance",
    "peak_forces",
    "trot_motion",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
