"""Build the closed-loop Pinocchio models: a URDF tree plus one loop constraint per sidecar pair.

The building blocks of :func:`leg_pin.loaders.load_pinocchio` (the public way to load a model,
which uses these): the leg from its files or built in memory from parameters, and
the tree-plus-sidecar assembly the quadruped's loader shares. Each loop becomes one
``pin.RigidConstraintModel`` (CONTACT_3D for a point, CONTACT_6D for a weld).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin

from .._util.text import read_text_file, short_repr
from ..errors import ModelFileError, ParameterError
from ._closed_loop import (
    MAX_URDF_BYTES,
    ClosedLoopLeg,
    ClosedLoopModel,
    LoopSidecar,
    read_sidecar,
    urdf_dir,
)
from .description import ACTUATED_JOINTS, FOOT_FRAME, LOOP_CLOSURES, POINT_FRAMES
from .params import LegParameters, validate
from .urdf import URDF_NAME, build_urdf
from .urdf_check import check_model_inertias, read_urdf_inertials


def _frame_id(model: pin.Model, name: str, where: str) -> int:
    if not model.existFrame(name):
        raise ModelFileError(f"{where}: frame {short_repr(name)} is not in the URDF")
    return model.getFrameId(name)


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
        model = (
            pin.buildModelFromXML(text)
            if root_joint is None
            else pin.buildModelFromXML(text, root_joint)
        )
    except (RuntimeError, ValueError) as exc:
        raise ModelFileError(
            f"{where}: Pinocchio cannot build a model: {' '.join(str(exc).split())[:200]}"
        ) from None
    check_model_inertias(model, where, file_mass_kg)
    return assemble_closed_loop_model(model, sidecar, f"loop sidecar {sidecar_path}")


def assemble_closed_loop_model(
    model: pin.Model, sidecar: LoopSidecar, where: str = "loop sidecar"
) -> ClosedLoopModel:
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
            contact,
            model,
            f1.parentJoint,
            f1.placement,
            f2.parentJoint,
            f2.placement,
            pin.ReferenceFrame.LOCAL,
        )
        cm.name = f"{name1}__{name2}"
        constraint_models.append(cm)
    idx_q, idx_v = [], []
    for name in sidecar.name_mot:
        if not model.existJointName(name):
            raise ModelFileError(f"{where}: actuated joint {name!r} is not in the URDF")
        joint = model.joints[model.getJointId(name)]
        if joint.nq != 1 or joint.nv != 1:
            raise ModelFileError(
                f"actuated joint {name!r} must have one coordinate, has nq = {joint.nq}"
            )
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
        raise ParameterError(
            f"leg_from_parameters: expected LegParameters, got {type(params).__name__}"
        )
    validate(params, "leg_from_parameters")
    text = build_urdf(params)
    model = pin.buildModelFromXML(text)
    check_model_inertias(model, "generated URDF")
    sidecar = LoopSidecar(list(LOOP_CLOSURES), ["3d"] * len(LOOP_CLOSURES), list(ACTUATED_JOINTS))
    built = assemble_closed_loop_model(model, sidecar, "generated sidecar")
    return _leg_from_built(built, Path("<generated>"), text)


def leg_from_files(
    urdf_path: str | Path | None = None, sidecar_path: str | Path | None = None
) -> ClosedLoopLeg:
    """Load the leg from its URDF and loop sidecar.

    Args:
        urdf_path: URDF file (default: the packaged ``hybrid_leg.urdf``).
        sidecar_path: Loop sidecar (default: ``<urdf stem>.loops.yaml`` next to the URDF).

    Raises:
        ModelFileError: A missing file, or a sidecar naming a frame or joint the URDF lacks.
    """
    urdf_path = Path(urdf_path) if urdf_path is not None else urdf_dir() / URDF_NAME
    sidecar_path = (
        Path(sidecar_path) if sidecar_path is not None else urdf_path.with_suffix(".loops.yaml")
    )
    return _leg_from_built(build_closed_loop_model(urdf_path, sidecar_path), urdf_path)
