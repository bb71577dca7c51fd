"""Scene extras beside the bodies: a ground plane, polylines (e.g. a foot path), force arrows.

Each extra renders itself (:class:`SceneExtra`): given the recorded motion (:class:`MotionContext`)
it returns its meshcat commands, its animation tracks, its caption line and the points the camera
should keep in view (:class:`RenderedExtra`). :func:`~leg_pin.viewer.recording.record_motion` only
collects them, so a new kind of extra is a new class with a ``render`` method, not a change of the
recorder. Extras live under ``/meshcat/extras/<name>``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Protocol

import meshcat.geometry as mg
import numpy as np
import pinocchio as pin

from ..errors import ViewerError
from . import _scene as scene
from ._checks import as_array, path_name

#: Length drawn for the largest force of a :class:`ForceArrow` without an explicit scale [m].
DEFAULT_PEAK_ARROW_M = 0.25
#: Most points a :class:`Polyline` tube follows (keeps the page small).
TUBE_MAX_POINTS = 200
#: Thickness of the ground tile [m] (its top face is at the ground height).
GROUND_THICKNESS_M = 0.004


@dataclass(frozen=True)
class MotionContext:
    """The recorded motion an extra is drawn along.

    Attributes:
        model: The kinematic model.
        data: Its data (scratch: an extra may run kinematics on it).
        qs: Configurations of the recorded frames, (N, nq).
        times_s: Their instants, (N,) [s].
    """

    model: pin.Model
    data: pin.Data
    qs: np.ndarray
    times_s: np.ndarray

    @property
    def frame_count(self) -> int:
        """Number of recorded frames N."""
        return int(self.times_s.shape[0])

    def frame_origins(self, frame: str, what: str) -> np.ndarray:
        """World position of a model frame's origin at every recorded frame.

        Args:
            frame: Model frame name.
            what: The extra asking, for the error message.

        Returns:
            (N, 3) [m].

        Raises:
            ViewerError: The frame is not in the model.
        """
        if not self.model.existFrame(frame):
            raise ViewerError(f"{what}: frame {frame!r} is not in the model")
        fid = self.model.getFrameId(frame)
        origins = np.empty((self.frame_count, 3))
        for k in range(self.frame_count):
            pin.framesForwardKinematics(self.model, self.data, self.qs[k])
            origins[k] = self.data.oMf[fid].translation
        return origins


@dataclass
class RenderedExtra:
    """What one extra adds to a recording.

    Attributes:
        commands: Lowered meshcat commands (objects, initial transforms and properties).
        clips: Animation tracks by meshcat path.
        caption: Lines for the page's caption (e.g. an arrow's scale).
        view_points: Points the default camera keeps in view, (K, 3) [m] each.
    """

    commands: list[dict] = field(default_factory=list)
    clips: dict[str, list[scene.Track]] = field(default_factory=dict)
    caption: list[str] = field(default_factory=list)
    view_points: list[np.ndarray] = field(default_factory=list)


class SceneExtra(Protocol):
    """Anything drawn beside the model's bodies: it renders itself along the recorded motion."""

    def render(self, motion: MotionContext) -> RenderedExtra:
        """The extra's commands, tracks, caption and view points along ``motion``.

        Args:
            motion: The recorded motion.

        Returns:
            The :class:`RenderedExtra`.
        """
        ...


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

    def render(self, motion: MotionContext) -> RenderedExtra:
        """The tile, meshcat's grid hidden, and the grid lines (the motion is not used).

        Args:
            motion: The recorded motion.

        Returns:
            Static commands only.

        Raises:
            ViewerError: Bad name, non-finite values, size <= 0 m or grid step < 0 m.
        """
        name = path_name(self.name, "extra name")
        values = [self.z_m, *self.center_xy_m, *self.size_xy_m, self.grid_step_m]
        z, cx, cy, sx, sy, step = as_array([values], (6,), f"ground plane {name!r}")[0]
        if sx <= 0.0 or sy <= 0.0 or step < 0.0:
            raise ViewerError(
                f"ground plane {name!r}: size must be > 0 m and grid step >= 0 m, "
                f"got size {self.size_xy_m}, "
                f"grid step {self.grid_step_m}"
            )
        path = f"/meshcat/extras/{name}"
        box = scene.with_uuid(mg.Box([sx, sy, GROUND_THICKNESS_M]), path, "geometry")
        mesh = scene.PlacedMesh(
            box, scene.phong(path, self.rgba, 5.0), np.eye(4), scene.stable_uuid(path)
        )
        commands = [
            scene.set_object(path, mesh),
            scene.set_transform(
                path, scene.homogeneous(translation=(cx, cy, z - 0.5 * GROUND_THICKNESS_M))
            ),
            scene.set_property("/Grid", "visible", False),  # meshcat's grid lies at z = 0
        ]
        if step > 0.0:
            segments = scene.grid_segments(cx, cy, sx, sy, step, z + 5e-4)
            geometry = scene.with_uuid(
                mg.PointsGeometry(segments.T.astype(np.float32)), path, "grid", "geometry"
            )
            material = scene.with_uuid(
                mg.LineBasicMaterial(color=0x8A8F96), path, "grid", "material"
            )
            grid = scene.with_uuid(mg.LineSegments(geometry, material), path, "grid")
            commands.append(scene.set_object(f"{path}_grid", grid))
        return RenderedExtra(commands=commands)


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

    def render(self, motion: MotionContext) -> RenderedExtra:
        """The tube (or line) through the points, kept in the camera's view (motion is not used).

        Args:
            motion: The recorded motion.

        Returns:
            One static object and its points.

        Raises:
            ViewerError: Bad name, shape or values, fewer than 2 points, or a negative radius.
        """
        name = path_name(self.name, "extra name")
        points = as_array(self.points_m, (3,), f"polyline {name!r} points [m]")
        if len(points) < 2:
            raise ViewerError(f"polyline {name!r} needs at least 2 points, got {len(points)}")
        radius = float(self.radius_m)
        if not (math.isfinite(radius) and radius >= 0.0):
            raise ViewerError(
                f"polyline {name!r}: radius must be a finite number >= 0 m, got {self.radius_m!r}"
            )
        path = f"/meshcat/extras/{name}"
        obj: mg.Object
        if radius > 0.0:
            vertices, faces = scene.tube(points, radius, TUBE_MAX_POINTS)
            geometry = scene.with_uuid(mg.TriangularMeshGeometry(vertices, faces), path, "geometry")
            material = scene.phong(path, (*self.rgb, 1.0))
            obj = scene.PlacedMesh(geometry, material, np.eye(4), scene.stable_uuid(path))
        else:
            geometry = scene.with_uuid(
                mg.PointsGeometry(points.T.astype(np.float32)), path, "geometry"
            )
            line_material = scene.with_uuid(
                mg.LineBasicMaterial(color=scene.rgb_int(self.rgb)), path, "material"
            )
            obj = scene.with_uuid(mg.Line(geometry, line_material), path)
        return RenderedExtra(commands=[scene.set_object(path, obj)], view_points=[points])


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

    def render(self, motion: MotionContext) -> RenderedExtra:
        """The arrow's shaft and head, their pose, length and visibility tracks, its scale caption.

        Args:
            motion: The recorded motion (one force row per frame; the tail follows ``frame``).

        Returns:
            Commands, two animated objects, one caption line and the tails and tips as view points.

        Raises:
            ViewerError: Bad name or shapes, both or neither of origin and frame, unknown frame,
                non-positive scale.
        """
        name = path_name(self.name, "extra name")
        n = motion.frame_count
        force = as_array(self.force_n, (3,), f"force arrow {name!r} force [N]", n)
        if (self.origin_m is None) == (self.frame is None):
            raise ViewerError(f"force arrow {name!r}: give exactly one of origin_m and frame")
        if self.frame is not None:
            origins = motion.frame_origins(self.frame, f"force arrow {name!r}")
        else:
            origins = as_array(self.origin_m, (3,), f"force arrow {name!r} origin [m]", n)
        scale = self._scale(force, name)
        arrow = dataclasses.replace(self, name=name, force_n=force)
        commands, clips, line = _arrow(arrow, motion.times_s, origins, scale)
        return RenderedExtra(commands, clips, [line], [origins + force * scale])

    def _scale(self, force: np.ndarray, name: str) -> float:
        """Arrow length per newton [m/N].

        The given one, or the largest force drawn DEFAULT_PEAK_ARROW_M long.
        """
        peak = float(np.linalg.norm(force, axis=1).max())
        if self.scale_m_per_n is None:
            return DEFAULT_PEAK_ARROW_M / peak if peak > 0.0 else 0.0
        scale = float(self.scale_m_per_n)
        if not (math.isfinite(scale) and scale > 0.0):
            raise ViewerError(
                f"force arrow {name!r}: scale must be a finite number > 0 m/N, got {scale!r}"
            )
        return scale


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
    nearest = (
        np.searchsorted(idx, np.arange(len(values)), side="right") - 1
    )  # last active row <= i, or -1
    return values[idx[np.clip(nearest, 0, None)]]


def _arrow(
    arrow: ForceArrow, times: np.ndarray, origins: np.ndarray, scale: float
) -> tuple[list[dict], dict, str]:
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
            mg.Cylinder(arrow.head_length_m, radiusTop=0.0, radiusBottom=arrow.head_radius_m),
            base,
            "head",
            "geometry",
        ),
        material,
        scene.homogeneous(translation=(0.0, 0.5 * arrow.head_length_m, 0.0)),
        scene.stable_uuid(base, "head"),
    )
    shaft_poses = np.array(
        [
            scene.homogeneous(r, o, (1.0, l_, 1.0))
            for r, o, l_ in zip(rotations, origins, length, strict=True)
        ]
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
