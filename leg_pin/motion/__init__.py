"""Motions of one leg: the paper's gait (eq. 105-106), trot bookkeeping and the gait CSV format."""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .gait import FootTrajectory, GaitSpec, gait_trajectory
    from .trajectory_csv import read_csv, write_csv
    from .trot import TrotSpec

#: Public name -> submodule that defines it.
_EXPORTS = {
    "FootTrajectory": "gait",
    "GaitSpec": "gait",
    "gait_trajectory": "gait",
    "TrotSpec": "trot",
    "read_csv": "trajectory_csv",
    "write_csv": "trajectory_csv",
}

__all__ = [
    "FootTrajectory",
    "GaitSpec",
    "TrotSpec",
    "gait_trajectory",
    "read_csv",
    "write_csv",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
