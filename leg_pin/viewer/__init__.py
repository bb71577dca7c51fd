"""Off-screen meshcat recordings of the leg's and the quadruped's motion as self-contained HTML."""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

if TYPE_CHECKING:
    from .recording import LiveServer, Recording, record_foot_motion, record_motion

#: Public name -> submodule that defines it.
_EXPORTS = {
    "LiveServer": "recording",
    "Recording": "recording",
    "record_foot_motion": "recording",
    "record_motion": "recording",
}

__all__ = [
    "LiveServer",
    "Recording",
    "record_foot_motion",
    "record_motion",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
