"""The bodies of a recording: a model's visual geometry, its meshcat primitives, poses and tracks.

:func:`visual_model_of` reads a robot's VISUAL geometry (its URDF file, or the URDF text it was
generated from); :func:`record_bodies` turns the link frames that carry visuals into meshcat
objects placed on their frames, with a pose track per moving frame along a motion
(:class:`Body`). :mod:`leg_pin.viewer.recording` assembles them with the extras into a page.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import meshcat.geometry as mg
import numpy as np
import pinocchio as pin

from ..errors import ViewerError
from . import _scene as scene
from ._checks import path_name


@dataclass
class Body:
    """One link frame carrying visuals, as recorded.

    Attributes:
        name: Frame (link) name.
        path: Its meshcat path.
        frame_id: Pinocchio frame id.
        moving: True if attached to a joint (it gets an animation track); False if fixed to the
            world.
        poses: World pose of the frame at each recorded frame, (N, 4, 4) (``data.oMf``).
        geometry_offsets: Visual geometry name -> its placement in the frame, 4x4
            (``oMf^-1 oMg``); the geometry's meshcat path is ``path + "/" + name``.
    """

    name: str
    path: str
    frame_id: int
    moving: bool
    poses: np.ndarray
    geometry_offsets: dict[str, np.ndarray] = field(default_factory=dict)


def load_visual_model(model: pin.Model, urdf_path: str | Path) -> pin.GeometryModel:
    """The VISUAL geometry model of ``model`` from its URDF file (primitives and materials).

    Args:
        model: The kinematic model built from that file.
        urdf_path: The URDF file.
    """
    return pin.buildGeomFromUrdf(model, str(urdf_path), pin.GeometryType.VISUAL)


def visual_model_of(robot: Any) -> pin.GeometryModel:
    """The VISUAL geometry model of a loaded leg or quadruped, from the URDF it was built from.

    A robot built in memory from parameter files (``--params``, ``--quadruped-params``) carries its
    generated URDF text (``urdf_text``): its visuals are read from that text, so they are the
    user's own leg and trunk, not the packaged files'.

    Args:
        robot: A :class:`~leg_pin.model.loader.ClosedLoopLeg` or
            :class:`~leg_pin.model.quadruped.ClosedLoopQuadruped` (``model``, ``urdf_path``,
            ``urdf_text``).
    """
    text = getattr(robot, "urdf_text", "")
    if text:
        return pin.buildGeomFromUrdfString(robot.model, text, pin.GeometryType.VISUAL)
    return load_visual_model(robot.model, robot.urdf_path)


def _primitive(geometry: Any, name: str) -> tuple[Any, np.ndarray]:
    """The meshcat geometry and intrinsic transform of a coal shape.

    The transform maps the geometry frame to the three.js object.
    """
    kind = type(geometry).__name__
    if kind == "Box":
        return scene.with_uuid(
            mg.Box([float(2.0 * h) for h in geometry.halfSide]), name, "geometry"
        ), np.eye(4)
    if kind == "Sphere":
        return scene.with_uuid(mg.Sphere(float(geometry.radius)), name, "geometry"), np.eye(4)
    if kind == "Cylinder":
        cyl = mg.Cylinder(float(2.0 * geometry.halfLength), float(geometry.radius))
        return scene.with_uuid(cyl, name, "geometry"), scene.homogeneous(scene.ROT_Y_TO_Z)
    raise ViewerError(
        f"visual geometry {name!r} is a {kind}: "
        "only Box, Sphere and Cylinder primitives can be recorded"
    )


@dataclass
class RecordedBodies:
    """The model's bodies as recorded: what :func:`record_bodies` gives.

    Attributes:
        bodies: Link frame name -> :class:`Body`.
        commands: Their meshcat commands (the background first).
        clips: Meshcat path -> pose tracks of each moving body.
        view_points: Geometry origins along the motion, each (N, 3) [m] (for the camera).
    """

    bodies: dict[str, Body]
    commands: list[dict]
    clips: dict[str, list[scene.Track]]
    view_points: list[np.ndarray]


def record_bodies(
    model: pin.Model,
    visual_model: pin.GeometryModel,
    q_all: np.ndarray,
    times: np.ndarray,
    root: str,
) -> RecordedBodies:
    """The link frames carrying visuals, in visual-model order: their primitives, poses and tracks.

    Args:
        model: The kinematic model.
        visual_model: Its visual geometry (primitives only).
        q_all: Configurations, (N, nq).
        times: Their instants, (N,) [s].
        root: Scene name of the model under ``/meshcat``.

    Returns:
        The bodies by name, their commands (first the background), pose tracks of the moving ones
        and the geometry origins along the motion as view points.

    Raises:
        ViewerError: Unsupported geometry, names unusable as meshcat paths, geometry off its frame's
            joint.
    """
    n = q_all.shape[0]
    data = model.createData()
    groups: dict[int, list] = {}
    for geom in visual_model.geometryObjects:
        groups.setdefault(int(geom.parentFrame), []).append(geom)
    frame_poses = {fid: np.empty((n, 4, 4)) for fid in groups}
    for k in range(n):
        pin.framesForwardKinematics(model, data, q_all[k])
        for fid in groups:
            frame_poses[fid][k] = data.oMf[fid].homogeneous

    background = [
        scene.set_property("/Background", "top_color", [0.93, 0.95, 0.98]),  # RGB in [0, 1]
        scene.set_property("/Background", "bottom_color", [0.60, 0.66, 0.74]),
    ]
    out = RecordedBodies(bodies={}, commands=background, clips={}, view_points=[])
    for fid, geoms in groups.items():
        frame = model.frames[fid]
        name = path_name(frame.name, "frame name")
        path = f"/meshcat/{root}/{name}"
        moving = int(frame.parentJoint) != 0
        body = Body(name, path, fid, moving, frame_poses[fid])
        out.commands.append(scene.set_transform(path, body.poses[0]))
        for geom in geoms:
            gname = path_name(geom.name, "geometry name")
            if int(geom.parentJoint) != int(frame.parentJoint):
                raise ViewerError(
                    f"visual geometry {gname!r} is not on the joint of its frame {name!r}"
                )
            offset = (frame.placement.inverse() * geom.placement).homogeneous
            body.geometry_offsets[gname] = offset
            shape, intrinsic = _primitive(geom.geometry, f"{path}/{gname}")
            material = scene.phong(f"{path}/{gname}", np.asarray(geom.meshColor, dtype=float))
            mesh = scene.PlacedMesh(shape, material, intrinsic, scene.stable_uuid(path, gname))
            out.commands.append(scene.set_object(f"{path}/{gname}", mesh))
            out.commands.append(scene.set_transform(f"{path}/{gname}", offset))
            out.view_points.append(np.einsum("nij,j->ni", body.poses, offset[:, 3])[:, :3])
        if moving:
            out.clips[path] = scene.pose_tracks(times, body.poses)
        out.bodies[name] = body
    return out
