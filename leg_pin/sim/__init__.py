"""The quadruped in MuJoCo: standing and trotting with servoed cylinders, walking under control.

* :mod:`.stand`: :func:`simulate_stand`, the robot standing with its cylinders position-servoed,
  against leg_pin's whole-robot static forces (:func:`whole_robot_static_forces`);
* :mod:`.servo_trot`: :func:`simulate_trot`, every leg's cylinders servoed along its trot foot path
  (:class:`TrotResult`; :func:`pinocchio_configurations` for a replay);
* :mod:`.walk`: :func:`simulate_walk`, the force-controlled walk under the trot controller of
  :mod:`leg_pin.control`, the twelve force actuators alone acting (:class:`WalkSpec`, :class:`Push`,
  :class:`WalkResult`), on the precise MuJoCo quadruped or one of its faster variants
  (``WalkSpec.model``: ``"fast"``, 1 ms step; ``"learning"``, 2 ms);
* :mod:`.bench`: the walk's benchmarks (one control step, 10 s of walking).

What the runs mean (reports, the walk's targets and metrics) is in :mod:`leg_pin.analysis.quadruped`
and :mod:`leg_pin.analysis.walk`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .experiment import ModelChange, Wrench, WrenchSchedule, parse_wrench
    from .sensors import SensorSuite
    from .servo_trot import TrotResult, pinocchio_configurations, simulate_trot
    from .stand import StandResult, simulate_stand, whole_robot_static_forces
    from .terrain import Terrain, parse_terrain
    from .walk import Push, WalkResult, WalkSpec, simulate_walk

#: Public name -> submodule that defines it.
_EXPORTS = {
    "ModelChange": "experiment",
    "Push": "walk",
    "SensorSuite": "sensors",
    "StandResult": "stand",
    "Terrain": "terrain",
    "TrotResult": "servo_trot",
    "WalkResult": "walk",
    "WalkSpec": "walk",
    "Wrench": "experiment",
    "WrenchSchedule": "experiment",
    "parse_wrench": "experiment",
    "pinocchio_configurations": "servo_trot",
    "simulate_stand": "stand",
    "simulate_trot": "servo_trot",
    "simulate_walk": "walk",
    "parse_terrain": "terrain",
    "whole_robot_static_forces": "stand",
}

__all__ = [
    "ModelChange",
    "Push",
    "SensorSuite",
    "StandResult",
    "Terrain",
    "TrotResult",
    "WalkResult",
    "WalkSpec",
    "Wrench",
    "WrenchSchedule",
    "parse_terrain",
    "parse_wrench",
    "pinocchio_configurations",
    "simulate_stand",
    "simulate_trot",
    "simulate_walk",
    "whole_robot_static_forces",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
