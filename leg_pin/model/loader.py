"""The closed-loop Pinocchio model: its types, the loop sidecar, the constraint diagnostics.

Load a model with :func:`leg_pin.loaders.load_pinocchio` (the packaged URDF, your own URDF, or
built in memory from :class:`~leg_pin.model.params.LegParameters`). The URDF holds the spanning
tree; the sidecar YAML names the loop closures (pairs of frames on the two bodies sharing a pin)
and the actuated joints. Each loop becomes one ``pin.RigidConstraintModel``. Planar loops closed
by 3-D point constraints have one redundant (out-of-plane) row each, so the stacked constraint
Jacobian is rank deficient by design: :func:`diagnose` reports its rank and the mechanism's mobility.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from .._deprecation import deprecated
from .._text import short_repr
from .._yaml import load_strict_yaml
from ..errors import ModelFileError
from ._files import generated_dir
from .urdf import URDF_NAME

if TYPE_CHECKING:
    from .params import LegParameters

#: Relative singular-value threshold used to count the constraint Jacobian's rank.
RANK_RTOL = 1e-9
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
    """Read and check the structure of a loop-closure sidecar (strict YAML, see :mod:`leg_pin._yaml`).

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
        isinstance(p, list) and len(p) == 2 and all(isinstance(name, str) for name in p) for p in pairs
    ):
        raise ModelFileError(f"loop sidecar {path}: closed_loop must be a list of [frame, frame] pairs of names")
    types = raw["type"]
    if not isinstance(types, list) or len(types) != len(pairs):
        raise ModelFileError(
            f"loop sidecar {path}: type must list one entry per closed_loop pair ({len(pairs)}), "
            f"got {short_repr(types)}"
        )
    kinds = [t.lower() if isinstance(t, str) else t for t in types]
    for t in kinds:
        if t not in ("3d", "6d"):
            raise ModelFileError(f"loop sidecar {path}: unknown loop type {short_repr(t)} (expected 3d or 6d)")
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


def load_leg(urdf_path: str | Path | None = None, sidecar_path: str | Path | None = None) -> ClosedLoopLeg:
    """Deprecated: use ``leg_pin.loaders.load_pinocchio("leg", urdf_path=..., sidecar_path=...)``.

    Args:
        urdf_path: URDF file (default: the packaged ``hybrid_leg.urdf``).
        sidecar_path: Loop sidecar (default: ``<urdf stem>.loops.yaml`` next to the URDF).

    Returns:
        The leg, as :func:`leg_pin.loaders.load_pinocchio` loads it.

    Raises:
        ModelFileError: A missing file, or a sidecar naming a frame or joint the URDF lacks.
    """
    from ._loader import leg_from_files

    deprecated("load_leg()", 'load_pinocchio("leg")')
    return leg_from_files(urdf_path, sidecar_path)


def leg_from_parameters(params: LegParameters) -> ClosedLoopLeg:
    """Deprecated: use ``leg_pin.loaders.load_pinocchio("leg", params)``.

    Args:
        params: The leg's parameters (SI units, radians).

    Returns:
        The leg built in memory, as :func:`leg_pin.loaders.load_pinocchio` builds it.

    Raises:
        ParameterError: ``params`` is not a :class:`~leg_pin.model.params.LegParameters` or fails validation.
    """
    from ._loader import leg_from_parameters as build

    deprecated("leg_from_parameters(params)", 'load_pinocchio("leg", params)')
    return build(params)


def loop_residuals(leg: ClosedLoopModel, data: pin.Data, q: np.ndarray) -> np.ndarray:
    """Position error of every loop at ``q``, frame 1 minus frame 2 in the hip frame [m].

    Args:
        leg: The closed-loop model.
        data: Its data (the forward kinematics is run into it).
        q: Configuration, (nq,).

    Returns:
        (n_loops, 3) residuals [m].
    """
    pin.framesForwardKinematics(leg.model, data, q)
    out = np.empty((len(leg.loop_frames), 3))
    for k, (a, b) in enumerate(leg.loop_frames):
        ia, ib = leg.model.getFrameId(a), leg.model.getFrameId(b)
        out[k] = data.oMf[ia].translation - data.oMf[ib].translation
    return out


def constraint_jacobian(leg: ClosedLoopModel, data: pin.Data, q: np.ndarray) -> np.ndarray:
    """Jacobian of the stacked loop residuals (3 rows per loop, hip axes) w.r.t. v."""
    pin.computeJointJacobians(leg.model, data, q)
    pin.updateFramePlacements(leg.model, data)
    rows = []
    world = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    for a, b in leg.loop_frames:
        ja = pin.getFrameJacobian(leg.model, data, leg.model.getFrameId(a), world)[:3]
        jb = pin.getFrameJacobian(leg.model, data, leg.model.getFrameId(b), world)[:3]
        rows.append(ja - jb)
    return np.vstack(rows)


@dataclass
class Diagnosis:
    """Constraint analysis at one configuration.

    Attributes:
        nv: Tree degrees of freedom.
        rows: Stacked constraint rows.
        rank: Rank of the constraint Jacobian (singular values above RANK_RTOL x largest).
        mobility: nv - rank, the mechanism's degrees of freedom.
        redundant_rows: rows - rank (one per planar loop closed with a 3-D point).
        singular_values: All singular values of the constraint Jacobian.
        max_residual_m: Largest loop position error [m].
        actuated_full_rank: The actuated coordinates (and a free-flyer base) parametrise the motion:
            the constraint Jacobian restricted to the passive columns has full column rank.
    """

    nv: int
    rows: int
    rank: int
    mobility: int
    redundant_rows: int
    singular_values: np.ndarray
    max_residual_m: float
    actuated_full_rank: bool

    def __str__(self) -> str:
        """One line: rows, rank, mobility, largest residual and whether the actuation is singular."""
        return (
            f"constraint rows {self.rows}, rank {self.rank} ({self.redundant_rows} redundant), tree dof {self.nv}, "
            f"mobility {self.mobility}, largest loop residual {self.max_residual_m:.3e} m, "
            f"actuation {'non-singular' if self.actuated_full_rank else 'SINGULAR'}"
        )


def diagnose(leg: ClosedLoopModel, q: np.ndarray, data: pin.Data | None = None) -> Diagnosis:
    """Rank of the constraint Jacobian and mobility of the mechanism at ``q``."""
    data = data or leg.create_data()
    residual = loop_residuals(leg, data, q)
    jac = constraint_jacobian(leg, data, q)
    sv = np.linalg.svd(jac, compute_uv=False)
    rank = int(np.sum(sv > RANK_RTOL * sv[0]))
    # Passive joints: neither actuated nor the free-flyer base (whose motion no loop constrains).
    base = np.arange(6) if leg.model.joints[1].shortname() == "JointModelFreeFlyer" else np.arange(0)
    passive = np.setdiff1d(np.arange(leg.model.nv), np.concatenate([leg.actuated_idx_v, base]))
    sv_p = np.linalg.svd(jac[:, passive], compute_uv=False)
    rank_p = int(np.sum(sv_p > RANK_RTOL * sv[0]))
    return Diagnosis(
        nv=leg.model.nv,
        rows=jac.shape[0],
        rank=rank,
        mobility=leg.model.nv - rank,
        redundant_rows=jac.shape[0] - rank,
        singular_values=sv,
        max_residual_m=float(np.abs(residual).max()),
        actuated_full_rank=rank_p == rank and len(passive) - rank_p == 0,
    )
