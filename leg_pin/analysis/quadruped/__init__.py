"""Analyses of the whole quadruped: the trot with the trunk carried or at rest.

* :func:`trot_dynamics`, :class:`TrotDynamics`: peak cylinder forces, energy index and
  unbalanced base wrench of one trot;
* :func:`compare_trunk_motion`, :class:`TrunkComparison`: the same trot with the trunk at rest
  and carried.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..._lazy import lazy_exports

if TYPE_CHECKING:
    from .trunk import TrotDynamics, TrunkComparison, compare_trunk_motion, trot_dynamics

#: Public name -> submodule that defines it.
_EXPORTS = {
    "TrotDynamics": "trunk",
    "TrunkComparison": "trunk",
    "compare_trunk_motion": "trunk",
    "trot_dynamics": "trunk",
}

__all__ = ["TrotDynamics", "TrunkComparison", "compare_trunk_motion", "trot_dynamics"]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
