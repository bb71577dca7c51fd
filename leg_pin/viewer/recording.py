"""Off-screen meshcat recording of a motion into one self-contained HTML page, and a live view.

A :class:`Recording` is built entirely in-process (no browser, no display, no server): the
Pinocchio model's visual primitives (boxes, cylinders, spheres with their URDF colours) become
meshcat objects, every moving body gets a keyframe track of its pose at each recorded
configuration, and extras (ground plane, polylines such as the foot path, force arrows) are
added. :meth:`Recording.write_html` writes one HTML file holding meshcat's own JavaScript viewer
(the bundle shipped inside the meshcat package) and the scene: opened from disk it plays the
motion in a loop with meshcat's animation controls (play, pause, reset, time scrubber) and loads
nothing from any URL (a Content-Security-Policy forbids it).

:class:`LiveServer` serves the same scene from a meshcat server bound to 127.0.0.1 only, and
stops it (process group) when the ``with`` block ends, also on errors; the server also exits by
itself if the process that started it dies.

Scene layout (meshcat paths, world frame = the model's root frame, Z up):

* ``/meshcat/<root>/<body>``: one group per link frame carrying visuals, posed by forward
  kinematics (``data.oMf``); its children ``<body>/<geometry>`` hold the primitives at their
  placement relative to the link frame, so ``oMf @ offset == oMg`` of Pinocchio.
* ``/meshcat/extras/<name>``: ground plane, polylines, force arrows (``.../shaft``, ``.../head``).

Typical use for the leg::

    leg = load_leg()
    rec = record_foot_motion(leg, t_s, foot_m, ground_force_n=f_n, foot_path_m=path_m, ground_z_m=-0.8)
    rec.write_html("gait.html")
"""

from __future__ import annotations

import dataclasses
import math
import os
import queue
import signal
import subprocess
import sys
import tempfile
import threading
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import meshcat.geometry as mg
import numpy as np
import pinocchio as pin

from .._atomic import write_atomic
from ..errors import ViewerError, WorkspaceError
from . import _scene as scene
from .limits import check_frames

#: Default vertical field of view of the camera [deg].
DEFAULT_FOV_DEG = 45.0
#: Length drawn for the largest force of a :class:`ForceArrow` without an explicit scale [m].
DEFAULT_PEAK_ARROW_M = 0.25
#: Most points a :class:`Polyline` tube follows (keeps the page small).
TUBE_MAX_POINTS = 200
#: Loopback address every live-server socket binds to.
LIVE_HOST = "127.0.0.1"


# --------------------------------------------------------------------------------------------
# Scene description


@dataclass(frozen=True)
class Camera:
    """Perspective camera of the page.

    Attributes:
        position_m: Camera position in the world frame (Z up) [m].
        target_m: Point it looks at and orbits around [m].
        fov_deg: Vertical field of view [deg].
    """

    position_m: tuple[float, float, float]
    target_m: tuple[float, float, float]
    fov_deg: float = DEFAULT_FOV_DEG


@dataclass(frozen=True)
class GroundPlane:
    """A horizontal ground tile whose top face lies at ``z_m``, with grid lines on it.

    meshcat's own grid (at z = 0) is hidden.

    Attributes:
        z_m: Height of the ground surface in the world frame [m].
        center_xy_m: Centre of the tile (x, y) [m].
        size_xy_m: Size of the tile along x and y [m].
        grid_step_m: Spacing of the grid lines, through the world origin's x and y [m]; 0: none.
        rgba: Colour and opacity, components in [0, 1].
        name: Scene name under ``/meshcat/extras``.
    """

    z_m: float
    center_xy_m: tuple[float, float] = (0.0, 0.0)
    size_xy_m: tuple[float, float] = (1.2, 1.2)
    grid_step_m: float = 0.1
    rgba: tuple[float, float, float, float] = (0.78, 0.80, 0.74, 1.0)
    name: str = "ground"


@dataclass(frozen=True)
class Polyline:
    """A static line through points, e.g. a foot path.

    Attributes:
        name: Scene name under ``/meshcat/extras``.
        points_m: Vertices in the world frame, (M, 3) [m], M >= 2.
        rgb: Colour, components in [0, 1].
        radius_m: Radius of the tube drawn along the points [m]; 0 draws a one-pixel line
            (WebGL ignores line widths). The tube follows at most :data:`TUBE_MAX_POINTS` of the
            points (evenly picked, both ends kept).
    """

    name: str
    points_m: np.ndarray
    rgb: tuple[float, float, float] = (0.85, 0.05, 0.70)
    radius_m: float = 0.0


@dataclass(frozen=True)
class ForceArrow:
    """An arrow per recorded frame: tail at a point, along a force, length proportional to it.

    Frames where the force is exactly zero hide the arrow (e.g. a ground force during swing).

    Attributes:
        name: Scene name under ``/meshcat/extras``.
        force_n: Force at each recorded frame, (N, 3) [N], world axes.
        origin_m: Tail point at each frame, (N, 3) [m]; or None to use ``frame``.
        frame: Name of a model frame whose origin is the tail (e.g. the foot); or None.
        scale_m_per_n: Arrow length per newton [m/N]; None draws the largest force
            :data:`DEFAULT_PEAK_ARROW_M` long.
        rgb: Colour, components in [0, 1].
        shaft_radius_m: Shaft radius [m].
        head_radius_m: Radius of the cone head's base [m].
        head_length_m: Length of the cone head [m] (added after the shaft).
        label: Text naming the arrow in the page's caption (default: ``name``).
    """

    name: str
    force_n: np.ndarray
    origin_m: np.ndarray | None = None
    frame: str | None = None
    scale_m_per_n: float | None = None
    rgb: tuple[float, float, float] = (1.0, 0.80, 0.0)
    shaft_radius_m: float = 0.016
    head_radius_m: float = 0.032
    head_length_m: float = 0.05
    label: str | None = None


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


# --------------------------------------------------------------------------------------------
# Recording


def load_visual_model(model: pin.Model, urdf_path: str | Path) -> pin.GeometryModel:
    """The VISUAL geometry model of ``model`` from its URDF (primitives and materials)."""
    return pin.buildGeomFromUrdf(model, str(urdf_path), pin.GeometryType.VISUAL)


def _as_array(values, shape_tail: tuple[int, ...], what: str, n: int | None = None) -> np.ndarray:
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ViewerError(f"{what}: not a numeric array ({exc})") from None
    expected = ("N" if n is None else str(n),) + tuple(str(s) for s in shape_tail)
    if array.ndim != 1 + len(shape_tail) or array.shape[1:] != shape_tail or (n is not None and array.shape[0] != n):
        raise ViewerError(f"{what}: expected shape ({', '.join(expected)}), got {array.shape}")
    bad = ~np.isfinite(array.reshape(array.shape[0], -1)).all(axis=1)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ViewerError(f"{what}: entry {i} is not finite: {array[i].tolist()}")
    return array


def _check_times(times_s, n: int) -> np.ndarray:
    times = _as_array(times_s, (), "frame times [s]", n)
    if n < 2:
        raise ViewerError(f"a motion needs at least 2 frames, got {n}")
    check_frames(n)
    steps = np.diff(times)
    if (steps <= 0.0).any():
        i = int(np.flatnonzero(steps <= 0.0)[0])
        raise ViewerError(
            f"frame times must increase strictly: frame {i + 1} at t = {float(times[i + 1])!r} s follows "
            f"t = {float(times[i])!r} s"
        )
    return times


def _primitive(geometry, name: str):
    """meshcat geometry and intrinsic transform (geometry frame -> three.js object) of a coal shape."""
    kind = type(geometry).__name__
    if kind == "Box":
        return scene.with_uuid(mg.Box([float(2.0 * h) for h in geometry.halfSide]), name, "geometry"), np.eye(4)
    if kind == "Sphere":
        return scene.with_uuid(mg.Sphere(float(geometry.radius)), name, "geometry"), np.eye(4)
    if kind == "Cylinder":
        cyl = mg.Cylinder(float(2.0 * geometry.halfLength), float(geometry.radius))
        return scene.with_uuid(cyl, name, "geometry"), scene.homogeneous(scene.ROT_Y_TO_Z)
    raise ViewerError(f"visual geometry {name!r} is a {kind}: only Box, Sphere and Cylinder primitives can be recorded")


def _path_name(name: str, what: str) -> str:
    if not name or "/" in name or name.startswith("<"):
        raise ViewerError(f"{what} {name!r} cannot be a meshcat path element (empty, contains '/' or starts with '<')")
    return name


def _rotation_y_to(direction: np.ndarray) -> np.ndarray:
    """Rotation taking local +y onto the unit vector ``direction`` (smallest rotation)."""
    y = np.array([0.0, 1.0, 0.0])
    d = direction / np.linalg.norm(direction)
    axis = np.cross(y, d)
    s, c = np.linalg.norm(axis), float(np.dot(y, d))
    if s < 1e-12:
        return np.eye(3) if c > 0.0 else np.diag([1.0, -1.0, -1.0])
    k = axis / s
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + s * kx + (1.0 - c) * kx @ kx


def _fill_inactive(values: np.ndarray, active: np.ndarray, default: np.ndarray) -> np.ndarray:
    """Copy of ``values`` where inactive rows hold the nearest earlier (else later) active row."""
    idx = np.flatnonzero(active)
    if idx.size == 0:
        return np.broadcast_to(default, values.shape).copy()
    nearest = np.searchsorted(idx, np.arange(len(values)), side="right") - 1  # last active row <= i, or -1
    return values[idx[np.clip(nearest, 0, None)]]


def _arrow(arrow: ForceArrow, times: np.ndarray, origins: np.ndarray, scale: float) -> tuple[list[dict], dict, str]:
    """Commands, animation clips and caption line of a force arrow."""
    n = len(times)
    force = arrow.force_n
    magnitude = np.linalg.norm(force, axis=1)
    active = magnitude > 0.0
    up = np.array([0.0, 0.0, 1.0])
    safe = np.where(active[:, None], force, up)
    direction = _fill_inactive(safe / np.linalg.norm(safe, axis=1, keepdims=True), active, up)
    length = _fill_inactive((magnitude * scale)[:, None], active, np.array([1e-3]))[:, 0]
    length = np.maximum(length, 1e-6)
    rotations = np.array([_rotation_y_to(d) for d in direction])
    base = f"/meshcat/extras/{arrow.name}"
    material = scene.phong(f"{base}/material", (*arrow.rgb, 1.0), shininess=60.0)
    shaft = scene.PlacedMesh(
        scene.with_uuid(mg.Cylinder(1.0, arrow.shaft_radius_m), base, "shaft", "geometry"),
        material,
        scene.homogeneous(translation=(0.0, 0.5, 0.0)),
        scene.stable_uuid(base, "shaft"),
    )
    head = scene.PlacedMesh(
        scene.with_uuid(
            mg.Cylinder(arrow.head_length_m, radiusTop=0.0, radiusBottom=arrow.head_radius_m), base, "head", "geometry"
        ),
        material,
        scene.homogeneous(translation=(0.0, 0.5 * arrow.head_length_m, 0.0)),
        scene.stable_uuid(base, "head"),
    )
    shaft_poses = np.array(
        [scene.homogeneous(r, o, (1.0, l_, 1.0)) for r, o, l_ in zip(rotations, origins, length, strict=True)]
    )
    head_poses = np.array(
        [
            scene.homogeneous(r, o + l_ * d, None)
            for r, o, l_, d in zip(rotations, origins, length, direction, strict=True)
        ]
    )
    scales = np.column_stack([np.ones(n), length, np.ones(n)])
    rigid_shaft = shaft_poses.copy()
    rigid_shaft[:, :3, :3] = rotations
    visible = scene.Track("visible", "boolean", times, active)
    commands = [
        scene.set_object(f"{base}/shaft", shaft),
        scene.set_transform(f"{base}/shaft", shaft_poses[0]),
        scene.set_property(f"{base}/shaft", "visible", bool(active[0])),
        scene.set_object(f"{base}/head", head),
        scene.set_transform(f"{base}/head", head_poses[0]),
        scene.set_property(f"{base}/head", "visible", bool(active[0])),
    ]
    clips = {
        f"{base}/shaft": [*scene.pose_tracks(times, rigid_shaft, with_scale=scales), visible],
        f"{base}/head": [*scene.pose_tracks(times, head_poses), visible],
    }
    peak = float(magnitude.max())
    label = arrow.label or arrow.name
    caption = (
        f"{label}: arrow {1e3 * scale:.3g} mm per N (peak {peak:.4g} N drawn {peak * scale:.3g} m)"
        if peak > 0.0
        else f"{label}: zero throughout"
    )
    return commands, clips, caption


def default_camera(points_m: np.ndarray, motion_xy_m: tuple[float, float], fov_deg: float = DEFAULT_FOV_DEG) -> Camera:
    """A camera that frames ``points_m`` from the side of the motion.

    Looks from the -Y side (X forward to the right of the screen, Z up), 15 deg above the
    horizon, turned toward +X by 20 deg when the motion is along X and by up to 45 deg when it is
    along Y (so a lateral motion is not seen end-on).

    Args:
        points_m: Points to keep in view, (K, 3) [m].
        motion_xy_m: Extent of the motion along X and Y (e.g. summed peak-to-peak travel) [m].
        fov_deg: Vertical field of view [deg].
    """
    lo, hi = points_m.min(axis=0), points_m.max(axis=0)
    target = 0.5 * (lo + hi)
    radius = 0.5 * float(np.linalg.norm(hi - lo)) + 0.05
    ex, ey = (max(0.0, float(v)) for v in motion_xy_m)
    lateral = ey / (ex + ey) if ex + ey > 0.0 else 0.0
    azimuth = math.radians(20.0 + 25.0 * lateral)
    elevation = math.radians(15.0)
    direction = np.array(
        [math.sin(azimuth) * math.cos(elevation), -math.cos(azimuth) * math.cos(elevation), math.sin(elevation)]
    )
    distance = radius / math.sin(math.radians(0.5 * fov_deg))
    return Camera(_point(target + distance * direction), _point(target), float(fov_deg))


def _point(values) -> tuple[float, float, float]:
    x, y, z = (float(v) for v in values)
    return (x, y, z)


def record_motion(
    model: pin.Model,
    visual_model: pin.GeometryModel,
    qs,
    times_s,
    *,
    extras: Sequence[GroundPlane | Polyline | ForceArrow] = (),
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
        extras: Ground plane, polylines and force arrows (one force row per frame).
        camera: Camera; default :func:`default_camera` over everything recorded.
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
    root = _path_name(root, "root name")
    q_all = _as_array(qs, (model.nq,), f"configurations q (nq = {model.nq})")
    n = q_all.shape[0]
    times = _check_times(times_s, n)
    data = model.createData()

    # Bodies: the link frames that carry visuals, in visual-model order.
    groups: dict[int, list] = {}
    for geom in visual_model.geometryObjects:
        groups.setdefault(int(geom.parentFrame), []).append(geom)
    frame_poses = {fid: np.empty((n, 4, 4)) for fid in groups}
    for k in range(n):
        pin.framesForwardKinematics(model, data, q_all[k])
        for fid in groups:
            frame_poses[fid][k] = data.oMf[fid].homogeneous

    commands: list[dict] = [
        scene.set_property("/Background", "top_color", [0.93, 0.95, 0.98]),  # RGB in [0, 1]
        scene.set_property("/Background", "bottom_color", [0.60, 0.66, 0.74]),
    ]
    clips: dict[str, list[scene.Track]] = {}
    bodies: dict[str, Body] = {}
    view_points = []
    for fid, geoms in groups.items():
        frame = model.frames[fid]
        name = _path_name(frame.name, "frame name")
        path = f"/meshcat/{root}/{name}"
        moving = int(frame.parentJoint) != 0
        body = Body(name, path, fid, moving, frame_poses[fid])
        commands.append(scene.set_transform(path, body.poses[0]))
        for geom in geoms:
            gname = _path_name(geom.name, "geometry name")
            if int(geom.parentJoint) != int(frame.parentJoint):
                raise ViewerError(f"visual geometry {gname!r} is not on the joint of its frame {name!r}")
            offset = (frame.placement.inverse() * geom.placement).homogeneous
            body.geometry_offsets[gname] = offset
            shape, intrinsic = _primitive(geom.geometry, f"{path}/{gname}")
            material = scene.phong(f"{path}/{gname}", np.asarray(geom.meshColor, dtype=float))
            mesh = scene.PlacedMesh(shape, material, intrinsic, scene.stable_uuid(path, gname))
            commands.append(scene.set_object(f"{path}/{gname}", mesh))
            commands.append(scene.set_transform(f"{path}/{gname}", offset))
            view_points.append(np.einsum("nij,j->ni", body.poses, offset[:, 3])[:, :3])
        if moving:
            clips[path] = scene.pose_tracks(times, body.poses)
        bodies[name] = body

    captions = [caption] if caption else []
    for extra in extras:
        if isinstance(extra, GroundPlane):
            name = _path_name(extra.name, "extra name")
            values = [extra.z_m, *extra.center_xy_m, *extra.size_xy_m, extra.grid_step_m]
            z, cx, cy, sx, sy, step = _as_array([values], (6,), f"ground plane {name!r}")[0]
            if sx <= 0.0 or sy <= 0.0 or step < 0.0:
                raise ViewerError(
                    f"ground plane {name!r}: size must be > 0 m and grid step >= 0 m, got size {extra.size_xy_m}, "
                    f"grid step {extra.grid_step_m}"
                )
            thickness = 0.004
            path = f"/meshcat/extras/{name}"
            box = scene.with_uuid(mg.Box([sx, sy, thickness]), path, "geometry")
            mesh = scene.PlacedMesh(box, scene.phong(path, extra.rgba, 5.0), np.eye(4), scene.stable_uuid(path))
            commands.append(scene.set_object(path, mesh))
            commands.append(scene.set_transform(path, scene.homogeneous(translation=(cx, cy, z - 0.5 * thickness))))
            commands.append(scene.set_property("/Grid", "visible", False))  # meshcat's grid lies at z = 0
            if step > 0.0:
                segments = scene.grid_segments(cx, cy, sx, sy, step, z + 5e-4)
                geometry = scene.with_uuid(mg.PointsGeometry(segments.T.astype(np.float32)), path, "grid", "geometry")
                material = scene.with_uuid(mg.LineBasicMaterial(color=0x8A8F96), path, "grid", "material")
                grid = scene.with_uuid(mg.LineSegments(geometry, material), path, "grid")
                commands.append(scene.set_object(f"{path}_grid", grid))
        elif isinstance(extra, Polyline):
            name = _path_name(extra.name, "extra name")
            points = _as_array(extra.points_m, (3,), f"polyline {name!r} points [m]")
            if len(points) < 2:
                raise ViewerError(f"polyline {name!r} needs at least 2 points, got {len(points)}")
            radius = float(extra.radius_m)
            if not (math.isfinite(radius) and radius >= 0.0):
                raise ViewerError(f"polyline {name!r}: radius must be a finite number >= 0 m, got {extra.radius_m!r}")
            path = f"/meshcat/extras/{name}"
            if radius > 0.0:
                vertices, faces = scene.tube(points, radius, TUBE_MAX_POINTS)
                geometry = scene.with_uuid(mg.TriangularMeshGeometry(vertices, faces), path, "geometry")
                material = scene.phong(path, (*extra.rgb, 1.0))
                obj = scene.PlacedMesh(geometry, material, np.eye(4), scene.stable_uuid(path))
            else:
                geometry = scene.with_uuid(mg.PointsGeometry(points.T.astype(np.float32)), path, "geometry")
                material = scene.with_uuid(mg.LineBasicMaterial(color=scene.rgb_int(extra.rgb)), path, "material")
                obj = scene.with_uuid(mg.Line(geometry, material), path)
            commands.append(scene.set_object(path, obj))
            view_points.append(points)
        elif isinstance(extra, ForceArrow):
            name = _path_name(extra.name, "extra name")
            force = _as_array(extra.force_n, (3,), f"force arrow {name!r} force [N]", n)
            if (extra.origin_m is None) == (extra.frame is None):
                raise ViewerError(f"force arrow {name!r}: give exactly one of origin_m and frame")
            if extra.frame is not None:
                if not model.existFrame(extra.frame):
                    raise ViewerError(f"force arrow {name!r}: frame {extra.frame!r} is not in the model")
                fid = model.getFrameId(extra.frame)
                origins = np.empty((n, 3))
                for k in range(n):
                    pin.framesForwardKinematics(model, data, q_all[k])
                    origins[k] = data.oMf[fid].translation
            else:
                origins = _as_array(extra.origin_m, (3,), f"force arrow {name!r} origin [m]", n)
            peak = float(np.linalg.norm(force, axis=1).max())
            if extra.scale_m_per_n is None:
                scale = DEFAULT_PEAK_ARROW_M / peak if peak > 0.0 else 0.0
            else:
                scale = float(extra.scale_m_per_n)
                if not (math.isfinite(scale) and scale > 0.0):
                    raise ViewerError(f"force arrow {name!r}: scale must be a finite number > 0 m/N, got {scale!r}")
            arrow = dataclasses.replace(extra, name=name, force_n=force)
            arrow_commands, arrow_clips, line = _arrow(arrow, times, origins, scale)
            commands.extend(arrow_commands)
            clips.update(arrow_clips)
            captions.append(line)
            view_points.append(origins + force * scale)
        else:
            raise ViewerError(f"unknown scene extra {extra!r} (expected GroundPlane, Polyline or ForceArrow)")

    commands.append(scene.set_animation(clips, loop=loop))
    if camera is None:
        moving = [b.poses[:, :3, 3] for b in bodies.values() if b.moving]
        extent = np.sum([np.ptp(p, axis=0) for p in moving], axis=0) if moving else np.zeros(3)
        camera = default_camera(np.concatenate(view_points), (extent[0], extent[1]))
    return Recording(
        times_s=times,
        qs=q_all,
        bodies=bodies,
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

    foot = _as_array(foot_m, (3,), "foot points [m]")
    times = _check_times(times_s, len(foot))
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
    visual_model = visual_model or load_visual_model(leg.model, leg.urdf_path)
    extras: list = []
    if ground_z_m is not None:
        path_xy = foot[:, :2] if foot_path_m is None else _as_array(foot_path_m, (3,), "foot path [m]")[:, :2]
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


# --------------------------------------------------------------------------------------------
# Live view


def live_camera(camera: Camera) -> Camera:
    """The camera for the live view, whose orbit target is meshcat's fixed origin.

    meshcat's commands cannot move the orbit target (the page sets it from JavaScript), so the
    live camera keeps the page camera's viewing direction and backs off by |target| / sin(fov/2):
    what the page frames around its target stays in view around the origin.
    """
    position = np.asarray(camera.position_m, dtype=float)
    target = np.asarray(camera.target_m, dtype=float)
    offset = position - target
    distance = float(np.linalg.norm(offset)) + float(np.linalg.norm(target)) / math.sin(
        math.radians(0.5 * camera.fov_deg)
    )
    return Camera(_point(offset / np.linalg.norm(offset) * distance), (0.0, 0.0, 0.0), camera.fov_deg)


class LiveServer:
    """A meshcat server on 127.0.0.1 in its own process group, stopped by :meth:`stop` / ``with``.

    Usage::

        with LiveServer() as server:
            server.show(recording)
            print(server.web_url)
            ...  # keep serving
        # the server process (and its group) is gone here, also after an exception

    Attributes:
        startup_timeout_s: How long to wait for the server to report its URLs [s].
        reply_timeout_s: How long to wait for each command's acknowledgement [s].
    """

    def __init__(self, startup_timeout_s: float = 30.0, reply_timeout_s: float = 10.0):
        self.startup_timeout_s = startup_timeout_s
        self.reply_timeout_s = reply_timeout_s
        self._proc: subprocess.Popen | None = None
        self._drain: threading.Thread | None = None
        self._context = None
        self._socket = None
        self.zmq_url: str | None = None
        self.web_url: str | None = None

    @property
    def pid(self) -> int | None:
        """Process id of the server (also its process-group id), None before :meth:`start`."""
        return None if self._proc is None else self._proc.pid

    def __enter__(self) -> LiveServer:
        self.start()
        return self

    def __exit__(self, *exc_info) -> None:
        self.stop()

    def start(self) -> None:
        """Start the server and connect to it.

        Raises:
            ViewerError: The server did not start or report loopback URLs in time (it is stopped).
        """
        import zmq

        package_root = str(Path(__file__).resolve().parents[2])
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in (package_root, env.get("PYTHONPATH")) if p)
        stderr = tempfile.TemporaryFile()
        self._proc = subprocess.Popen(
            [sys.executable, "-u", "-m", "leg_pin.viewer._server", "--parent-pid", str(os.getpid())],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=stderr,
            env=env,
            start_new_session=True,
        )
        try:
            lines: queue.Queue = queue.Queue()

            def drain(stream) -> None:  # keep the pipe empty for the server's whole life
                for raw in iter(stream.readline, b""):
                    lines.put(raw.decode("utf-8", "replace").strip())
                lines.put(None)

            self._drain = threading.Thread(target=drain, args=(self._proc.stdout,), daemon=True)
            self._drain.start()
            urls: dict[str, str] = {}
            while len(urls) < 2:
                try:
                    line = lines.get(timeout=self.startup_timeout_s)
                except queue.Empty:
                    raise ViewerError(f"meshcat server did not start within {self.startup_timeout_s:g} s") from None
                if line is None:
                    stderr.seek(0)
                    tail = " ".join(stderr.read().decode("utf-8", "replace").split()[-30:])
                    raise ViewerError(f"meshcat server exited during start-up: {tail}")
                key, _, value = line.partition("=")
                if key in ("zmq_url", "web_url"):
                    urls[key] = value
            for key, value in urls.items():
                if f"//{LIVE_HOST}:" not in value:
                    raise ViewerError(f"meshcat server reported {key} {value}, not on {LIVE_HOST}")
            self.zmq_url, self.web_url = urls["zmq_url"], urls["web_url"]
            self._context = zmq.Context()
            self._socket = self._context.socket(zmq.REQ)
            self._socket.setsockopt(zmq.LINGER, 0)
            self._socket.setsockopt(zmq.RCVTIMEO, int(1000 * self.reply_timeout_s))
            self._socket.setsockopt(zmq.SNDTIMEO, int(1000 * self.reply_timeout_s))
            self._socket.connect(self.zmq_url)
        except BaseException:
            self.stop()
            raise
        finally:
            stderr.close()

    def send(self, command: dict) -> None:
        """Send one lowered meshcat command and wait for the server's acknowledgement."""
        import zmq

        if self._socket is None:
            raise ViewerError("the live server is not running")
        try:
            self._socket.send_multipart(
                [command["type"].encode("utf-8"), command["path"].encode("utf-8"), scene.pack(command)]
            )
            reply = self._socket.recv()
        except zmq.Again:
            raise ViewerError(f"meshcat server did not answer within {self.reply_timeout_s:g} s") from None
        if reply != b"ok":
            raise ViewerError(f"meshcat server refused a {command['type']} command: {reply!r}")

    def show(self, recording: Recording) -> None:
        """Send a recording's scene and animation; the camera orbits meshcat's origin (see
        :func:`live_camera`)."""
        for command in recording.commands(live_camera(recording.camera)):
            self.send(command)

    def stop(self) -> None:
        """Close the connection and terminate the server's process group (SIGTERM, then SIGKILL)."""
        if self._socket is not None:
            self._socket.close(0)
            self._socket = None
        if self._context is not None:
            self._context.term()
            self._context = None
        proc, self._proc = self._proc, None
        if proc is None:
            return
        try:
            if proc.poll() is None:
                try:
                    os.killpg(proc.pid, signal.SIGTERM)
                    proc.wait(timeout=5.0)
                except subprocess.TimeoutExpired:
                    os.killpg(proc.pid, signal.SIGKILL)
                    proc.wait()
                except ProcessLookupError:
                    proc.wait()
        finally:
            drain, self._drain = self._drain, None
            if drain is not None:
                drain.join(timeout=5.0)  # the pipe reaches end-of-file once the server is gone
            if proc.stdout is not None and (drain is None or not drain.is_alive()):
                proc.stdout.close()
