"""Off-screen meshcat recording of a motion into one self-contained HTML page, and a live view.

A :class:`Recording` is built entirely in-process (no browser, no display, no server): the
Pinocchio model's visual primitives (boxes, cylinders, spheres with their URDF colours) become
meshcat objects, every moving body gets a keyframe track of its pose at each recorded
configuration, and extras (ground plane, polylines such as the foot path, force arrows) are
added. :meth:`Recording.write_html` writes one HTML file holding meshcat's own JavaScript viewer
(the bundle shipped inside the meshcat package) and the scene: opened from disk it plays the
motion in a loop with meshcat's animation controls (play, pause, reset, time scrubber) and loads
nothing from any URL (a Content-Security-Policy forbids it).

:class:`~leg_pin.viewer.live.LiveServer` serves the same scene from a meshcat server bound to
127.0.0.1 only; the extras (:mod:`leg_pin.viewer.extras`) render themselves; the camera is
:mod:`leg_pin.viewer.camera`'s.

Scene layout (meshcat paths, world frame = the model's root frame, Z up):

* ``/meshcat/<root>/<body>``: one group per link frame carrying visuals, posed by forward
  kinematics (``data.oMf``); its children ``<body>/<geometry>`` hold the primitives at their
  placement relative to the link frame, so ``oMf @ offset == oMg`` of Pinocchio.
* ``/meshcat/extras/<name>``: ground plane, polylines, force arrows (``.../shaft``, ``.../head``).

Typical use for the leg::

    leg = load_pinocchio("leg")
    rec = record_foot_motion(leg, t_s, foot_m, ground_force_n=f_n, foot_path_m=path_m, ground_z_m=-0.8)
    rec.write_html("gait.html")
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import meshcat.geometry as mg
import numpy as np
import pinocchio as pin

from .._atomic import write_atomic
from ..errors import ViewerError, WorkspaceError
from . import _scene as scene
from ._checks import as_array, check_times, path_name
from .camera import Camera, default_camera
from .extras import ForceArrow, GroundPlane, MotionContext, Polyline, RenderedExtra, SceneExtra


@dataclass
class Body:
    """One link frame carrying visuals, as recorded.

    Attributes:
        name: Frame (link) name.
        path: Its meshcat path.
        frame_id: Pinocchio frame id.
        moving: True if attached to a joint (it gets an animation track); False if fixed to the world.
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


@dataclass
class Recording:
    """A recorded motion: meshcat scene commands plus the recorded data, ready to write or serve.

    Attributes:
        times_s: Instants of the recorded frames, (N,) [s], strictly increasing.
        qs: Configurations at those instants, (N, nq).
        bodies: Link name -> :class:`Body`.
        scene_commands: Lowered meshcat commands (objects, transforms, animation), camera excluded.
        camera: The page's camera.
        title: Page title.
        caption: Text over the view (what is shown, scales).
        loop: The animation repeats forever.
    """

    times_s: np.ndarray
    qs: np.ndarray
    bodies: dict[str, Body]
    scene_commands: list[dict]
    camera: Camera
    title: str = "leg_pin motion"
    caption: str = ""
    loop: bool = True

    @property
    def frame_count(self) -> int:
        """Number of recorded frames N."""
        return int(self.times_s.shape[0])

    @property
    def duration_s(self) -> float:
        """Time from the first to the last frame [s]."""
        return float(self.times_s[-1] - self.times_s[0])

    @property
    def moving_bodies(self) -> list[str]:
        """Names of the bodies that carry an animation track."""
        return [name for name, body in self.bodies.items() if body.moving]

    def commands(self, camera: Camera | None = None) -> list[dict]:
        """Scene commands followed by the camera commands (position and field of view)."""
        camera = camera or self.camera
        path = "/Cameras/default/rotated/<object>"
        return [
            *self.scene_commands,
            scene.set_property(path, "fov", float(camera.fov_deg)),
            scene.set_property(path, "position", scene.three_position(camera.position_m)),
        ]

    def html(self) -> str:
        """The self-contained HTML page (meshcat viewer + scene + animation) as text."""
        return scene.page(self.commands(), scene.three_position(self.camera.target_m), self.title, self.caption)

    def write_html(self, path: str | Path) -> Path:
        """Write :meth:`html` to ``path`` atomically (temporary file in the same folder, then rename).

        Args:
            path: Output file; its folder must exist.

        Returns:
            The path written.

        Raises:
            ViewerError: Missing output folder, path is a folder, or the write failed (the
                previous file, if any, is left untouched and no temporary file remains).
        """
        path = check_output_path(path)
        data = self.html().encode("utf-8")
        try:
            write_atomic(path, data)
        except OSError as exc:
            raise ViewerError(f"cannot write {path}: {exc.strerror or exc}") from exc
        return path


def check_output_path(path: str | Path) -> Path:
    """``path`` as a Path if a file can be created there, else :class:`ViewerError`."""
    path = Path(path)
    if not path.parent.is_dir():
        raise ViewerError(f"cannot write {path}: output folder {path.parent} does not exist")
    if path.is_dir():
        raise ViewerError(f"cannot write {path}: it is a folder")
    return path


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


def _primitive(geometry, name: str):
    """The meshcat geometry and intrinsic transform (geometry frame -> three.js object) of a coal shape."""
    kind = type(geometry).__name__
    if kind == "Box":
        return scene.with_uuid(mg.Box([float(2.0 * h) for h in geometry.halfSide]), name, "geometry"), np.eye(4)
    if kind == "Sphere":
        return scene.with_uuid(mg.Sphere(float(geometry.radius)), name, "geometry"), np.eye(4)
    if kind == "Cylinder":
        cyl = mg.Cylinder(float(2.0 * geometry.halfLength), float(geometry.radius))
        return scene.with_uuid(cyl, name, "geometry"), scene.homogeneous(scene.ROT_Y_TO_Z)
    raise ViewerError(f"visual geometry {name!r} is a {kind}: only Box, Sphere and Cylinder primitives can be recorded")


@dataclass
class _Bodies:
    """The model's bodies as recorded: what :func:`_record_bodies` gives."""

    bodies: dict[str, Body]
    commands: list[dict]
    clips: dict[str, list[scene.Track]]
    view_points: list[np.ndarray]


def _record_bodies(
    model: pin.Model, visual_model: pin.GeometryModel, q_all: np.ndarray, times: np.ndarray, root: str
) -> _Bodies:
    """The link frames that carry visuals, in visual-model order: their primitives, poses and tracks.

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
        ViewerError: Unsupported geometry, names unusable as meshcat paths, geometry off its frame's joint.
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
    out = _Bodies(bodies={}, commands=background, clips={}, view_points=[])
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
                raise ViewerError(f"visual geometry {gname!r} is not on the joint of its frame {name!r}")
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


def _render_extra(extra: SceneExtra, motion: MotionContext) -> RenderedExtra:
    """``extra.render(motion)``, or a :class:`ViewerError` if it cannot render itself."""
    render = getattr(extra, "render", None)
    if not callable(render):
        raise ViewerError(
            f"unknown scene extra {extra!r} (expected an object with a render(motion) method: GroundPlane, "
            "Polyline, ForceArrow or another SceneExtra)"
        )
    return render(motion)


def record_motion(
    model: pin.Model,
    visual_model: pin.GeometryModel,
    qs,
    times_s,
    *,
    extras: Sequence[SceneExtra] = (),
    camera: Camera | None = None,
    root: str = "robot",
    title: str = "leg_pin motion",
    caption: str = "",
    loop: bool = True,
) -> Recording:
    """Record configurations of a Pinocchio model as a meshcat animation (no server, no browser).

    Args:
        model: The kinematic model.
        visual_model: Its visual geometry (primitives only), e.g. from :func:`load_visual_model`.
        qs: Configurations, (N, nq), N >= 2.
        times_s: Their instants, (N,) [s], strictly increasing; the animation plays in real time.
        extras: Scene extras, each rendering itself (:class:`~leg_pin.viewer.extras.SceneExtra`): ground
            plane, polylines, force arrows (one force row per frame).
        camera: Camera; default :func:`~leg_pin.viewer.camera.default_camera` over everything recorded.
        root: Scene name of the model under ``/meshcat``.
        title: Page title.
        caption: First lines of the text shown over the view (arrow scales are appended).
        loop: Repeat the animation forever (else play once).

    Returns:
        The :class:`Recording`.

    Raises:
        ViewerError: Wrong shapes, non-finite values, non-increasing times, unsupported visual
            geometry, unknown frame names or bad extras.
    """
    root = path_name(root, "root name")
    q_all = as_array(qs, (model.nq,), f"configurations q (nq = {model.nq})")
    times = check_times(times_s, q_all.shape[0])
    recorded = _record_bodies(model, visual_model, q_all, times, root)
    commands, clips, view_points = recorded.commands, recorded.clips, recorded.view_points
    captions = [caption] if caption else []
    motion = MotionContext(model, model.createData(), q_all, times)
    for extra in extras:
        rendered = _render_extra(extra, motion)
        commands.extend(rendered.commands)
        clips.update(rendered.clips)
        captions.extend(rendered.caption)
        view_points.extend(rendered.view_points)
    commands.append(scene.set_animation(clips, loop=loop))
    if camera is None:
        moving = [b.poses[:, :3, 3] for b in recorded.bodies.values() if b.moving]
        extent = np.sum([np.ptp(p, axis=0) for p in moving], axis=0) if moving else np.zeros(3)
        camera = default_camera(np.concatenate(view_points), (extent[0], extent[1]))
    return Recording(
        times_s=times,
        qs=q_all,
        bodies=recorded.bodies,
        scene_commands=commands,
        camera=camera,
        title=title,
        caption="\n".join(captions),
        loop=loop,
    )


def record_foot_motion(
    leg,
    times_s,
    foot_m,
    *,
    ground_force_n=None,
    foot_path_m=None,
    ground_z_m: float | None = None,
    visual_model: pin.GeometryModel | None = None,
    params=None,
    title: str = "leg_pin: hybrid leg motion",
    caption: str = "",
    camera: Camera | None = None,
) -> Recording:
    """Record the leg following foot points (exact closed-loop configurations at every frame).

    Args:
        leg: The loaded :class:`~leg_pin.model.loader.ClosedLoopLeg`.
        times_s: Frame instants, (N,) [s], strictly increasing.
        foot_m: Foot point I in the hip frame at each frame, (N, 3) [m].
        ground_force_n: Force of the ground on the foot at each frame, (N, 3) [N] (drawn as an
            arrow from the foot where non-zero); None: no arrow.
        foot_path_m: Points of the foot path to draw as a line, (M, 3) [m]; None: the frames' feet.
        ground_z_m: Height of the ground plane [m] (the stance height, e.g. ``-height``); None: none.
        visual_model: Visual geometry (default: built from ``leg.urdf_path``).
        params: Leg parameters the model was generated from (default: the packaged ones).
        title: Page title.
        caption: Text over the view.
        camera: Camera (default: :func:`default_camera`).

    Raises:
        WorkspaceError: A foot point outside the workspace (naming the instant and the limit).
        ViewerError: Bad shapes or values.
    """
    from ..model.configuration import configuration_from_foot
    from ..model.kinematics import reachable

    foot = as_array(foot_m, (3,), "foot points [m]")
    times = check_times(times_s, len(foot))
    ok = reachable(foot, params)
    if not ok.all():
        i = int(np.flatnonzero(~ok)[0])
        try:
            configuration_from_foot(leg, foot[i], params)
            reason = "outside the workspace"
        except WorkspaceError as exc:
            reason = " ".join(str(exc).split())
        raise WorkspaceError(
            f"motion leaves the workspace at t = {times[i]:.6g} s (frame {i} of {len(foot)}), "
            f"foot point {np.round(foot[i], 6).tolist()} m: {reason}"
        )
    qs = configuration_from_foot(leg, foot, params)
    visual_model = visual_model or visual_model_of(leg)
    extras: list[SceneExtra] = []
    if ground_z_m is not None:
        path_xy = foot[:, :2] if foot_path_m is None else as_array(foot_path_m, (3,), "foot path [m]")[:, :2]
        centre = 0.5 * (path_xy.min(axis=0) + path_xy.max(axis=0))
        extras.append(GroundPlane(float(ground_z_m), (float(centre[0]), float(centre[1])), (1.0, 1.0)))
    extras.append(Polyline("foot_path", foot if foot_path_m is None else foot_path_m, radius_m=0.004))
    if ground_force_n is not None:
        extras.append(
            ForceArrow(
                "ground_force",
                ground_force_n,
                frame=leg.model.frames[leg.foot_frame_id].name,
                label="ground force on the foot",
            )
        )
    return record_motion(
        leg.model, visual_model, qs, times, extras=extras, camera=camera, root="leg", title=title, caption=caption
    )
