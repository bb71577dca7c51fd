"""The paper's analyses of the leg and of the quadruped, grouped by what a user asks.

* :mod:`.validation`: are the models right? The crosscheck of the hand-derived model against
  Pinocchio, the MuJoCo virtual prototype, and the one comparison module both use;
* :mod:`.energy`: what does the leg cost to run? The energy index and the hydraulic view;
* :mod:`.study` (Fig. 5-7, claims, sensitivity), :mod:`.quadruped` (the whole robot's trot),
  :mod:`.walk` (the controlled walk's targets and report).

The MuJoCo simulations these read are in :mod:`leg_pin.sim`; the design optimiser, which uses the
validation and the hydraulics, is :mod:`leg_pin.design`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .energy import trot_energy
    from .study import judge_claims, run_study

#: Public name -> submodule that defines it.
_EXPORTS = {
    "judge_claims": "study",
    "run_study": "study",
    "trot_energy": "energy",
}

__all__ = [
    "judge_claims",
    "run_study",
    "trot_energy",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
