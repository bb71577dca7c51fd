"""Baselines the hybrid leg is compared with (IIT's HyQ serial leg)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .hyq import compare_with_hybrid, load_hyq_leg

#: Public name -> submodule that defines it.
_EXPORTS = {
    "compare_with_hybrid": "hyq",
    "load_hyq_leg": "hyq",
}

__all__ = [
    "compare_with_hybrid",
    "load_hyq_leg",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
