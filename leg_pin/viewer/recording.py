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

    params = load_parameters("my_leg.yaml")  # or default_parameters(), the packaged leg
    leg = load_pinocchio("leg", params)  # the leg of those parameters
    rec = record_foot_motion(leg, t_s, foot_m, params=params, ground_force_n=f_n,
                             ground_z_m=-params.nominal_height)
    rec.write_html("gait.html")
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from .._util.atomic import check_output_writable, write_atomic
from ..errors import OutputPathError, ViewerError, WorkspaceError
from . import _scene as scene
from ._checks import as_array, check_times, path_name
from .bodies import Body, RecordedBodies, record_bodies, visual_model_of
from .camera import Camera, default_camera, follow_camera
from .extras import ForceArrow, GroundPlane, MotionContext, Polyline, RenderedExtra, SceneExtra

if TYPE_CHECKING:
    from ..model.loader import ClosedLoopLeg
    from ..model.params import LegParameters


#: Scene path of the point a following camera keeps its orbit target on (an animated group).
FOLLOW_PATH = "/meshcat/camera_target"
#: Scene path of meshcat's lights, moved along with a following camera.
LIGHTS_PATH = "/Lights"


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
        follow_path: Scene path of the animated node the camera follows (:data:`FOLLOW_PATH`),
            None for a fixed camera.
    """

    times_s: np.ndarray
    qs: np.ndarray
    bodies: dict[str, Body]
    scene_commands: list[dict]
    camera: Camera
    title: str = "leg_pin motion"
    caption: str = ""
    loop: bool = True
    follow_path: str | None = None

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
        """Scene commands followed by the camera commands (:meth:`camera_commands`).

        Args:
            camera: The camera (default: the recording's).
        """
        return [*self.scene_commands, *self.camera_commands(camera)]

    def camera_commands(self, camera: Camera | None = None) -> list[dict]:
        """The camera's commands: field of view and position (its orbit target is the page's).

        Args:
            camera: The camera (default: the recording's).
        """
        camera = camera or self.camera
        path = "/Cameras/default/rotated/<object>"
        return [
            scene.set_property(path, "fov", float(camera.fov_deg)),
            scene.set_property(path, "position", scene.three_position(camera.position_m)),
        ]

    def html(self) -> str:
        """The self-contained HTML page (meshcat viewer + scene + animation) as text."""
        return scene.page(
            self.commands(),
            scene.three_position(self.camera.target_m),
            self.title,
            self.caption,
            follow_path=self.follow_path,
        )

    def live_html(self) -> str:
        """The live server's page: :meth:`html`'s title, caption and camera; the scene comes later.

        The page holds the camera's commands (run when it loads, as the self-contained page runs
        them); the meshcat bundle is loaded from the server and the scene (:attr:`scene_commands`)
        comes over its websocket. So the page opens with the camera of :meth:`html`, and a camera
        that follows the trunk starts from it when the animation arrives.
        """
        return scene.page(
            self.camera_commands(),
            scene.three_position(self.camera.target_m),
            self.title,
            self.caption,
            follow_path=self.follow_path,
            live=True,
        )

    def write_html(self, path: str | Path) -> Path:
        """Write :meth:`html` to ``path`` atomically (a temporary file beside it, then rename).

        Args:
            path: Output file; its folder must exist.

        Returns:
            The path written.

        Raises:
            ViewerError: The path cannot be written, checked before the page is built
                (:func:`leg_pin._util.atomic.check_output_writable`: a missing or read-only folder,
                a folder, a read-only or special file), or the write failed (the previous file, if
                any, is left untouched and no temporary file remains).
        """
        try:
            path = check_output_writable(path)
        except OutputPathError as exc:
            raise ViewerError(str(exc)) from exc
        data = self.html().encode("utf-8")
        try:
            write_atomic(path, data)
        except OutputPathError as exc:  # its message names the path and why
            raise ViewerError(str(exc)) from exc
        except OSError as exc:
            raise ViewerError(f"cannot write {path}: {exc.strerror or exc}") from exc
        return path


def _render_extra(extra: SceneExtra, motion: MotionContext) -> RenderedExtra:
    """``extra.render(motion)``, or a :class:`ViewerError` if it cannot render itself."""
    render = getattr(extra, "render", None)
    if not callable(render):
        raise ViewerError(
            f"unknown scene extra {extra!r} "
            "(expected an object with a render(motion) method: GroundPlane, "
            "Polyline, ForceArrow or another SceneExtra)"
        )
    return render(motion)


def record_motion(
    model: pin.Model,
    visual_model: pin.GeometryModel,
    qs: npt.ArrayLike,
    times_s: npt.ArrayLike,
    *,
    extras: Sequence[SceneExtra] = (),
    camera: Camera | None = None,
    root: str = "robot",
    title: str = "leg_pin motion",
    caption: str = "",
    loop: bool = True,
    follow_m: npt.ArrayLike | None = None,
) -> Recording:
    """Record configurations of a Pinocchio model as a meshcat animation (no server, no browser).

    Args:
        model: The kinematic model.
        visual_model: Its visual geometry (primitives only), e.g. from
            :func:`~leg_pin.viewer.bodies.load_visual_model`.
        qs: Configurations, (N, nq), N >= 2.
        times_s: Their instants, (N,) [s], strictly increasing; the animation plays in real time.
        extras: Scene extras, each rendering itself (:class:`~leg_pin.viewer.extras.SceneExtra`):
            ground plane, polylines, force arrows (one force row per frame).
        camera: Camera; default :func:`~leg_pin.viewer.camera.default_camera` over everything
            recorded, or with ``follow_m`` :func:`~leg_pin.viewer.camera.follow_camera` framing
            the model's bodies around the followed point.
        root: Scene name of the model under ``/meshcat``.
        title: Page title.
        caption: First lines of the text shown over the view (arrow scales are appended, a line
            repeated is shown once).
        loop: Repeat the animation forever (else play once).
        follow_m: Point the camera follows at each frame, (N, 3) [m] (e.g. the trunk's smoothed
            path, :func:`~leg_pin.viewer.camera.smooth_path`); None: a fixed camera. The point is
            animated at :data:`FOLLOW_PATH`, the page keeps the orbit target on it and the eye at
            its offset from the target (the lights move along); ``camera``'s target should be its
            first point.

    Returns:
        The :class:`Recording`.

    Raises:
        ViewerError: Wrong shapes, non-finite values, non-increasing times, unsupported visual
            geometry, unknown frame names or bad extras.
    """
    root = path_name(root, "root name")
    q_all = as_array(qs, (model.nq,), f"configurations q (nq = {model.nq})")
    times = check_times(times_s, q_all.shape[0])
    follow = (
        None if follow_m is None else as_array(follow_m, (3,), "followed point [m]", len(times))
    )
    recorded = record_bodies(model, visual_model, q_all, times, root)
    commands, clips = recorded.commands, recorded.clips
    view_points = list(recorded.view_points)  # the bodies' (kept apart for a follow camera)
    captions = [caption] if caption else []
    motion = MotionContext(model, model.createData(), q_all, times)
    for extra in extras:
        rendered = _render_extra(extra, motion)
        commands.extend(rendered.commands)
        clips.update(rendered.clips)
        captions.extend(rendered.caption)
        view_points.extend(rendered.view_points)
    if follow is not None:
        clips[FOLLOW_PATH] = [scene.Track("position", "vector3", times, follow)]
        clips[LIGHTS_PATH] = [scene.Track("position", "vector3", times, follow - follow[0])]
    commands.append(scene.set_animation(clips, loop=loop))
    if camera is None:
        camera = _camera_of(recorded, view_points, follow)
    return Recording(
        times_s=times,
        qs=q_all,
        bodies=recorded.bodies,
        scene_commands=commands,
        camera=camera,
        title=title,
        caption="\n".join(dict.fromkeys(captions)),
        loop=loop,
        follow_path=None if follow is None else FOLLOW_PATH,
    )


def _camera_of(
    recorded: RecordedBodies, view_points: list[np.ndarray], follow: np.ndarray | None
) -> Camera:
    """The default camera: everything in view, or the bodies around a followed point.

    Args:
        recorded: The recorded bodies.
        view_points: Every point to keep in view (bodies' and extras'), each (N, 3) or (K, 3) [m].
        follow: The followed point at each frame, (N, 3) [m]; None: a fixed camera.
    """
    moving = [b.poses[:, :3, 3] for b in recorded.bodies.values() if b.moving]
    if follow is None:
        extent = np.sum([np.ptp(p, axis=0) for p in moving], axis=0) if moving else np.zeros(3)
        return default_camera(np.concatenate(view_points), (extent[0], extent[1]))
    travel = np.ptp(follow, axis=0)
    around = [p - follow + follow[0] for p in recorded.view_points]  # as seen from the follower
    return follow_camera(np.concatenate(around), follow[0], (travel[0], travel[1]))


def _check_reachable(
    leg: ClosedLoopLeg, times: np.ndarray, foot: np.ndarray, params: LegParameters
) -> None:
    """Raise :class:`WorkspaceError` naming the first frame whose foot point is out of reach.

    Args:
        leg: The leg model.
        times: Frame instants, (N,) [s].
        foot: Foot points in the hip frame, (N, 3) [m].
        params: The leg's parameters.
    """
    from ..model.configuration import configuration_from_foot
    from ..model.kinematics import reachable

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


def _foot_motion_extras(
    leg: ClosedLoopLeg,
    foot: np.ndarray,
    ground_force_n: np.ndarray | None,
    foot_path_m: np.ndarray | None,
    ground_z_m: float | None,
) -> list[SceneExtra]:
    """Ground plane (if ``ground_z_m``), foot path and ground-force arrow (if a force is given).

    Args:
        leg: The leg model.
        foot: Foot points of the frames, (N, 3) [m].
        ground_force_n: As for :func:`record_foot_motion`.
        foot_path_m: As for :func:`record_foot_motion`.
        ground_z_m: As for :func:`record_foot_motion`.
    """
    extras: list[SceneExtra] = []
    if ground_z_m is not None:
        path_xy = (
            foot[:, :2]
            if foot_path_m is None
            else as_array(foot_path_m, (3,), "foot path [m]")[:, :2]
        )
        centre = 0.5 * (path_xy.min(axis=0) + path_xy.max(axis=0))
        extras.append(
            GroundPlane(float(ground_z_m), (float(centre[0]), float(centre[1])), (1.0, 1.0))
        )
    extras.append(
        Polyline("foot_path", foot if foot_path_m is None else foot_path_m, radius_m=0.004)
    )
    if ground_force_n is not None:
        extras.append(
            ForceArrow(
                "ground_force",
                ground_force_n,
                frame=leg.model.frames[leg.foot_frame_id].name,
                label="ground force on the foot",
            )
        )
    return extras


def record_foot_motion(
    leg: ClosedLoopLeg,
    times_s: npt.ArrayLike,
    foot_m: npt.ArrayLike,
    *,
    params: LegParameters,
    ground_force_n: np.ndarray | None = None,
    foot_path_m: np.ndarray | None = None,
    ground_z_m: float | None = None,
    visual_model: pin.GeometryModel | None = None,
    title: str = "leg_pin: hybrid leg motion",
    caption: str = "",
    camera: Camera | None = None,
) -> Recording:
    """Record the leg following foot points (exact closed-loop configurations at every frame).

    Args:
        leg: The loaded :class:`~leg_pin.model.loader.ClosedLoopLeg`.
        times_s: Frame instants, (N,) [s], strictly increasing.
        foot_m: Foot point I in the hip frame at each frame, (N, 3) [m].
        params: The leg parameters ``leg`` was built from (its inverse kinematics gives the joint
            coordinates). No default: the model does not carry them, and another leg's (e.g. the
            packaged one for a leg of your own) would draw joints that do not fit the links.
        ground_force_n: Force of the ground on the foot at each frame, (N, 3) [N] (drawn as an
            arrow from the foot where non-zero); None: no arrow.
        foot_path_m: Points of the foot path to draw as a line, (M, 3) [m]; None: the frames' feet.
        ground_z_m: Height of the ground plane [m] (the stance height, e.g. ``-height``); None:
            none.
        visual_model: Visual geometry (default: the leg's own,
            :func:`~leg_pin.viewer.bodies.visual_model_of`).
        title: Page title.
        caption: Text over the view.
        camera: Camera (default: :func:`default_camera`).

    Raises:
        WorkspaceError: A foot point outside the workspace (naming the instant and the limit).
        ViewerError: Bad shapes or values, or ``params`` are not the leg's (its loops do not close).
    """
    from ..model.configuration import configuration_from_foot

    foot = as_array(foot_m, (3,), "foot points [m]")
    times = check_times(times_s, len(foot))
    _check_reachable(leg, times, foot, params)
    qs = configuration_from_foot(leg, foot, params)
    _check_params_of(leg, qs[0])
    visual_model = visual_model or visual_model_of(leg)
    extras = _foot_motion_extras(leg, foot, ground_force_n, foot_path_m, ground_z_m)
    return record_motion(
        leg.model,
        visual_model,
        qs,
        times,
        extras=extras,
        camera=camera,
        root="leg",
        title=title,
        caption=caption,
    )


#: Largest loop gap [m] of a recorded leg configuration: the exact configurations of the leg's own
#: parameters close every loop to round-off (~1e-12 m with the packaged files), another leg's do
#: not.
PARAMS_LOOP_TOL_M = 1e-6


def _check_params_of(leg: ClosedLoopLeg, q: np.ndarray) -> None:
    """Raise :class:`ViewerError` unless the configuration ``q`` closes the leg's loops.

    ``q``, (nq,), is a configuration of the given parameters.

    Args:
        leg: The leg model.
        q: A configuration computed from the parameters passed with it, (nq,).
    """
    from ..model.loader import loop_residuals

    gap = float(np.linalg.norm(loop_residuals(leg, leg.model.createData(), q), axis=1).max())
    if not gap <= PARAMS_LOOP_TOL_M:
        raise ViewerError(
            "the leg parameters given are not those the leg model was built from: "
            f"its loops open by {gap:.3g} m at the first frame (limit {PARAMS_LOOP_TOL_M:g} m); "
            "pass the parameters of the leg drawn"
        )
