"""Analyses and reports of the whole quadruped.

* :mod:`.trunk`: the trot with the trunk carried or at rest (:func:`trot_dynamics`,
  :class:`TrotDynamics`: peak cylinder forces, energy index and unbalanced base wrench of one trot;
  :func:`compare_trunk_motion`, :class:`TrunkComparison`: the same trot with the trunk at rest and
  carried);
* :mod:`.report`: the trot report, Markdown and a JSON-ready summary (:func:`build_report`): the
  fixed-hip single-leg analysis against the whole-robot inverse dynamics with the trunk carried,
  the Fig. 6a / 7a sweeps, the clearance and the HyQ baseline;
* :mod:`.mujoco_report`: what the MuJoCo standing test and trot did, as text (:func:`stand_report`,
  :func:`trot_report`; the runs are :mod:`leg_pin.sim.stand` and
  :mod:`leg_pin.sim.servo_trot`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .mujoco_report import stand_report, trot_report
    from .report import build_report
    from .trunk import TrotDynamics, TrunkComparison, compare_trunk_motion, trot_dynamics

#: Public name -> submodule that defines it.
_EXPORTS = {
    "TrotDynamics": "trunk",
    "TrunkComparison": "trunk",
    "compare_trunk_motion": "trunk",
    "trot_dynamics": "trunk",
    "build_report": "report",
    "stand_report": "mujoco_report",
    "trot_report": "mujoco_report",
}

__all__ = [
    "TrotDynamics",
    "TrunkComparison",
    "build_report",
    "compare_trunk_motion",
    "stand_report",
    "trot_dynamics",
    "trot_report",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
