"""Balance control of the quadruped's trot: schedule, leg maps, stance-force QP, swing legs.

No MuJoCo here.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .command import CommandSegment, VelocityCommand, parse_command
    from .controller import ControlOutput, Gains, Measurement, TrotController
    from .leg_maps import LegMaps
    from .schedule import TrotSchedule
    from .stance_qp import QPSettings, StanceQP

#: Public name -> submodule that defines it.
_EXPORTS = {
    "CommandSegment": "command",
    "ControlOutput": "controller",
    "Gains": "controller",
    "LegMaps": "leg_maps",
    "Measurement": "controller",
    "QPSettings": "stance_qp",
    "StanceQP": "stance_qp",
    "TrotController": "controller",
    "TrotSchedule": "schedule",
    "VelocityCommand": "command",
    "parse_command": "command",
}

__all__ = [
    "CommandSegment",
    "ControlOutput",
    "Gains",
    "LegMaps",
    "Measurement",
    "QPSettings",
    "StanceQP",
    "TrotController",
    "TrotSchedule",
    "VelocityCommand",
    "parse_command",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
