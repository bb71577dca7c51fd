"""The quadruped's controlled walk measured: targets (speed, attitude, height, slip) and report.

The walk itself is simulated by :func:`leg_pin.sim.walk.simulate_walk`; these modules read its
:class:`~leg_pin.sim.walk.WalkResult`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .metrics import WalkMetrics, walk_metrics
    from .report import WalkReport, report_text, walk_report

#: Public name -> submodule that defines it.
_EXPORTS = {
    "WalkMetrics": "metrics",
    "WalkReport": "report",
    "report_text": "report",
    "walk_metrics": "metrics",
    "walk_report": "report",
}

__all__ = [
    "WalkMetrics",
    "WalkReport",
    "report_text",
    "walk_metrics",
    "walk_report",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
