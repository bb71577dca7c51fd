"""The quadruped walking in MuJoCo under the trot controller: simulation, targets, report."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .metrics import WalkMetrics, walk_metrics
    from .report import WalkReport, report_text, walk_report
    from .simulate import Push, WalkResult, WalkSpec, simulate_walk

#: Public name -> submodule that defines it.
_EXPORTS = {
    "Push": "simulate",
    "WalkMetrics": "metrics",
    "WalkReport": "report",
    "WalkResult": "simulate",
    "WalkSpec": "simulate",
    "report_text": "report",
    "simulate_walk": "simulate",
    "walk_metrics": "metrics",
    "walk_report": "report",
}

__all__ = [
    "Push",
    "WalkMetrics",
    "WalkReport",
    "WalkResult",
    "WalkSpec",
    "report_text",
    "simulate_walk",
    "walk_metrics",
    "walk_report",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
