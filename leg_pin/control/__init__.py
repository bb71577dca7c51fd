"""Balance control of the quadruped's trot: schedule, leg maps, stance-force QP, swing legs.

The trunk's state from its sensors (:mod:`.estimation`), the command (:mod:`.command`), the
reference and the ground the feet find (:mod:`.reference`, :mod:`.ground`).

No MuJoCo here.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .command import CommandSegment, VelocityCommand, parse_command
    from .controller import ControlOutput, Gains, Measurement, TrotController
    from .estimation import (
        EstimatorSettings,
        ImuNoise,
        NoisySensors,
        SensorReading,
        StateEstimator,
    )
    from .leg_maps import LegMaps
    from .schedule import TrotSchedule
    from .stance_qp import QPSettings, StanceQP

#: Public name -> submodule that defines it.
_EXPORTS = {
    "CommandSegment": "command",
    "ControlOutput": "controller",
    "EstimatorSettings": "estimation",
    "Gains": "controller",
    "ImuNoise": "estimation",
    "LegMaps": "leg_maps",
    "Measurement": "controller",
    "NoisySensors": "estimation",
    "QPSettings": "stance_qp",
    "SensorReading": "estimation",
    "StanceQP": "stance_qp",
    "StateEstimator": "estimation",
    "TrotController": "controller",
    "TrotSchedule": "schedule",
    "VelocityCommand": "command",
    "parse_command": "command",
}

__all__ = [
    "CommandSegment",
    "ControlOutput",
    "EstimatorSettings",
    "Gains",
    "ImuNoise",
    "LegMaps",
    "Measurement",
    "NoisySensors",
    "QPSettings",
    "SensorReading",
    "StanceQP",
    "StateEstimator",
    "TrotController",
    "TrotSchedule",
    "VelocityCommand",
    "parse_command",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
