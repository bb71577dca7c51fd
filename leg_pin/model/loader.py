"""Load the leg as a closed-loop Pinocchio model: tree + loop constraints + actuation.

The URDF holds the spanning tree; the sidecar YAML names the loop closures (pairs of frames on
the two bodies sharing a pin) and the actuated joints. Each loop becomes one
``pin.RigidConstraintModel``. Planar loops closed by 3-D point constraints have one redundant
(out-of-plane) row each, so the stacked constraint Jacobian is rank deficient by design:
:func:`diagnose` reports its rank and the mechanism's mobility.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from .._text import read_text_file, short_repr
from .._yaml import load_strict_yaml
from ..errors import ModelFileError, ParameterError
from ._files import generated_dir
from .description import ACTUATED_JOINTS, FOOT_FRAME, LOOP_CLOSURES, POINT_FRAMES
from .params import LegParameters, validate
from .urdf import URDF_NAME, build_urdf
from .urdf_check import check_model_inertias, read_urdf_inertials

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


def _frame_id(model: pin.Model, name: str, where: str) -> int:
    if not model.existFrame(name):
        raise ModelFileError(f"{where}: frame {short_repr(name)} is not in the URDF")
    return model.getFrameId(name)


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


def build_closed_loop_model(
    urdf_path: str | Path, sidecar_path: str | Path, root_joint: pin.JointModel | None = None
) -> ClosedLoopModel:
    """Build the tree model from a URDF and one ``RigidConstraintModel`` per sidecar loop.

    Args:
        urdf_path: URDF file.
        sidecar_path: Loop sidecar (YAML).
        root_joint: Optional root joint (e.g. ``pin.JointModelFreeFlyer()``).

    Raises:
        ModelFileError: A missing, unreadable, binary or oversized file; an inertial that is not
            physical or that the URDF parser dropped (see :mod:`leg_pin.model.urdf_check`); a
            sidecar naming a frame or joint the URDF lacks.
    """
    urdf_path, sidecar_path = Path(urdf_path), Path(sidecar_path)
    if not urdf_path.is_file():
        raise ModelFileError(f"URDF file {urdf_path} does not exist")
    text = read_text_file(urdf_path, "URDF file", ModelFileError, MAX_URDF_BYTES)
    where = f"URDF {urdf_path}"
    file_mass_kg = sum(inertial.mass for inertial in read_urdf_inertials(text, where))
    sidecar = read_sidecar(sidecar_path)
    try:
        model = pin.buildModelFromXML(text) if root_joint is None else pin.buildModelFromXML(text, root_joint)
    except (RuntimeError, ValueError) as exc:
        raise ModelFileError(f"{where}: Pinocchio cannot build a model: {' '.join(str(exc).split())[:200]}") from None
    check_model_inertias(model, where, file_mass_kg)
    return assemble_closed_loop_model(model, sidecar, f"loop sidecar {sidecar_path}")


def assemble_closed_loop_model(model: pin.Model, sidecar: LoopSidecar, where: str = "loop sidecar") -> ClosedLoopModel:
    """Attach a sidecar's loop constraints and actuation to a tree model.

    Raises:
        ModelFileError: The sidecar names a frame or joint the model lacks.
    """
    constraint_models = []
    for (name1, name2), kind in zip(sidecar.closed_loop, sidecar.types, strict=True):
        f1 = model.frames[_frame_id(model, name1, where)]
        f2 = model.frames[_frame_id(model, name2, where)]
        contact = pin.ContactType.CONTACT_3D if kind == "3d" else pin.ContactType.CONTACT_6D
        cm = pin.RigidConstraintModel(
            contact, model, f1.parentJoint, f1.placement, f2.parentJoint, f2.placement, pin.ReferenceFrame.LOCAL
        )
        cm.name = f"{name1}__{name2}"
        constraint_models.append(cm)
    idx_q, idx_v = [], []
    for name in sidecar.name_mot:
        if not model.existJointName(name):
            raise ModelFileError(f"{where}: actuated joint {name!r} is not in the URDF")
        joint = model.joints[model.getJointId(name)]
        if joint.nq != 1 or joint.nv != 1:
            raise ModelFileError(f"actuated joint {name!r} must have one coordinate, has nq = {joint.nq}")
        idx_q.append(joint.idx_q)
        idx_v.append(joint.idx_v)
    return ClosedLoopModel(
        model,
        constraint_models,
        list(sidecar.closed_loop),
        list(sidecar.name_mot),
        np.array(idx_q, dtype=int),
        np.array(idx_v, dtype=int),
    )


def _leg_from_built(built: ClosedLoopModel, urdf_path: Path, urdf_text: str = "") -> ClosedLoopLeg:
    where = f"URDF {urdf_path}"
    return ClosedLoopLeg(
        **vars(built),
        foot_frame_id=_frame_id(built.model, FOOT_FRAME, where),
        point_frame_ids={p: _frame_id(built.model, f, where) for p, f in POINT_FRAMES.items()},
        urdf_path=urdf_path,
        urdf_text=urdf_text,
    )


def leg_from_parameters(params: LegParameters) -> ClosedLoopLeg:
    """Build the leg's closed-loop model in memory from (possibly varied) parameters.

    The URDF text is generated and parsed without touching the disk, so a parameter study can
    run the Pinocchio model for every variant. ``urdf_path`` is ``Path("<generated>")`` and
    ``urdf_text`` the generated URDF (the viewer reads the visuals from it).

    Args:
        params: :class:`~leg_pin.model.params.LegParameters`.

    Raises:
        ParameterError: ``params`` is not a :class:`~leg_pin.model.params.LegParameters` or fails
            :func:`~leg_pin.model.params.validate`.
    """
    if not isinstance(params, LegParameters):
        raise ParameterError(f"leg_from_parameters: expected LegParameters, got {type(params).__name__}")
    validate(params, "leg_from_parameters")
    text = build_urdf(params)
    model = pin.buildModelFromXML(text)
    check_model_inertias(model, "generated URDF")
    sidecar = LoopSidecar(list(LOOP_CLOSURES), ["3d"] * len(LOOP_CLOSURES), list(ACTUATED_JOINTS))
    built = assemble_closed_loop_model(model, sidecar, "generated sidecar")
    return _leg_from_built(built, Path("<generated>"), text)


def load_leg(urdf_path: str | Path | None = None, sidecar_path: str | Path | None = None) -> ClosedLoopLeg:
    """Load the leg from its URDF and loop sidecar.

    Args:
        urdf_path: URDF file (default: the packaged ``hybrid_leg.urdf``).
        sidecar_path: Loop sidecar (default: ``<urdf stem>.loops.yaml`` next to the URDF).

    Raises:
        ModelFileError: A missing file, or a sidecar naming a frame or joint the URDF lacks.
    """
    urdf_path = Path(urdf_path) if urdf_path is not None else urdf_dir() / URDF_NAME
    sidecar_path = Path(sidecar_path) if sidecar_path is not None else urdf_path.with_suffix(".loops.yaml")
    return _leg_from_built(build_closed_loop_model(urdf_path, sidecar_path), urdf_path)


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
