"""The closed-loop model's records and its loop sidecar.

They sit below the loader and the builders that share them.

:mod:`leg_pin.model.loader` (which re-exports every name here) and ``builders`` (which
builds the models) both use these: the :class:`ClosedLoopModel` / :class:`ClosedLoopLeg` records,
the sidecar's :class:`LoopSidecar` and its reader :func:`read_sidecar`, the URDF folder
(:func:`urdf_dir`) and the largest URDF file a loader reads (:data:`MAX_URDF_BYTES`, bytes).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from .._util.text import short_repr
from .._util.yaml import load_strict_yaml
from ..errors import ModelFileError
from .files import generated_dir
from .urdf import URDF_NAME

#: Largest URDF file a loader reads [bytes] (the packaged quadruped's is about 0.2 MB).
MAX_URDF_BYTES = 32 * 1024 * 1024


def urdf_dir() -> Path:
    """Folder holding the generated URDF files.

    In an installed wheel the files ship inside the package (``leg_pin/urdf``); in a source
    checkout (editable install) they are the repository's ``urdf/`` folder.
    """
    return generated_dir("urdf", URDF_NAME)


@dataclass
class LoopSidecar:
    """Contents of a loop-closure sidecar.

    Attributes:
        closed_loop: Pairs of frame names, one pair per loop.
        types: ``"3d"`` (point contact) or ``"6d"`` (weld) per pair.
        name_mot: Names of the actuated joints.
    """

    closed_loop: list[tuple[str, str]]
    types: list[str]
    name_mot: list[str]


def read_sidecar(path: str | Path) -> LoopSidecar:
    """Read and check the structure of a loop-closure sidecar.

    Strict YAML, see :mod:`leg_pin._util.yaml`.

    Args:
        path: The sidecar file.

    Returns:
        The loop pairs, their types and the actuated joints.

    Raises:
        ModelFileError: Missing, unreadable, binary or oversized file, invalid or non-strict YAML
            (anchors, aliases, merge keys, duplicate keys), missing or malformed keys.
    """
    path = Path(path)
    raw = load_strict_yaml(path, "loop sidecar", ModelFileError)
    if not isinstance(raw, dict):
        raise ModelFileError(f"loop sidecar {path}: expected a mapping at top level")
    for key in ("closed_loop", "type", "name_mot"):
        if key not in raw:
            raise ModelFileError(f"loop sidecar {path}: missing key {key!r}")
    pairs = raw["closed_loop"]
    if not isinstance(pairs, list) or not all(
        isinstance(p, list) and len(p) == 2 and all(isinstance(name, str) for name in p)
        for p in pairs
    ):
        raise ModelFileError(
            f"loop sidecar {path}: closed_loop must be a list of [frame, frame] pairs of names"
        )
    types = raw["type"]
    if not isinstance(types, list) or len(types) != len(pairs):
        raise ModelFileError(
            f"loop sidecar {path}: type must list one entry per closed_loop pair ({len(pairs)}), "
            f"got {short_repr(types)}"
        )
    kinds = [t.lower() if isinstance(t, str) else t for t in types]
    for t in kinds:
        if t not in ("3d", "6d"):
            raise ModelFileError(
                f"loop sidecar {path}: unknown loop type {short_repr(t)} (expected 3d or 6d)"
            )
    motors = raw["name_mot"]
    if not isinstance(motors, list) or not all(isinstance(m, str) for m in motors):
        raise ModelFileError(f"loop sidecar {path}: name_mot must be a list of joint names")
    return LoopSidecar([(a, b) for a, b in pairs], kinds, motors)


@dataclass
class ClosedLoopModel:
    """A spanning-tree Pinocchio model with its loop closures and actuation.

    Attributes:
        model: The spanning-tree model.
        constraint_models: One ``pin.RigidConstraintModel`` per loop.
        loop_frames: The frame-name pair of each loop.
        actuated_joints: Names of the actuated (cylinder) joints, in sidecar order.
        actuated_idx_q: Their indices in q.
        actuated_idx_v: Their indices in v.
    """

    model: pin.Model
    constraint_models: list
    loop_frames: list[tuple[str, str]]
    actuated_joints: list[str]
    actuated_idx_q: np.ndarray
    actuated_idx_v: np.ndarray

    def create_data(self) -> pin.Data:
        """A fresh ``pin.Data`` for the model."""
        return self.model.createData()

    @property
    def constraint_size(self) -> int:
        """Number of stacked constraint rows (3 per point loop, 6 per weld)."""
        return int(sum(cm.residualSize() for cm in self.constraint_models))


@dataclass
class ClosedLoopLeg(ClosedLoopModel):
    """The single leg (fixed base at the hip mount) with its loops and actuation.

    Attributes:
        foot_frame_id: Id of the foot frame (its origin is the foot point I).
        point_frame_ids: Mechanism point name -> frame id.
        urdf_path: File the model was built from (``<generated>``: built in memory).
        urdf_text: The URDF text of a model built in memory (its visuals are read from it); empty
            when the model was read from ``urdf_path``.
    """

    foot_frame_id: int
    point_frame_ids: dict[str, int]
    urdf_path: Path
    urdf_text: str = field(default="", repr=False)
