"""The paper's analyses of the leg and of the quadruped.

The cross-check of both models, the energy index, the hydraulic view and the study of Fig. 5-7
with its claims and sensitivity.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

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
