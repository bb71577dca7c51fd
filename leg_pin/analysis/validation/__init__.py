"""Validation of the leg's models: is the hand-derived model right, does a prototype agree with it?

* :mod:`.compare`: run one foot motion (or gait) through the hand-derived model and another model
  of the registry and compare them (:func:`compare_models`, :func:`compare_on_gait`);
* :mod:`.crosscheck`: the hand-derived model against Pinocchio's constrained dynamics at every level
  (GV, D, T, U, l_dot, tau and the forward direction), the ``crosscheck`` command;
* :mod:`.virtual_prototype`: the paper's ADAMS check redone with the MuJoCo prototype, the
  ``simulate`` command;
* :mod:`.fig4`: the paper's Fig. 4 (two models' cylinder forces and their difference).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .compare import ModelComparison, compare_models, compare_on_gait
    from .crosscheck import run_case
    from .virtual_prototype import run_check

#: Public name -> submodule that defines it.
_EXPORTS = {
    "ModelComparison": "compare",
    "compare_models": "compare",
    "compare_on_gait": "compare",
    "run_case": "crosscheck",
    "run_check": "virtual_prototype",
}

__all__ = ["ModelComparison", "compare_models", "compare_on_gait", "run_case", "run_check"]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
