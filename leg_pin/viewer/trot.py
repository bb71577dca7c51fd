"""The quadruped's trot recorded with meshcat, off-screen.

:func:`record_trot`: the trunk and four legs, the ground (z = 0), every foot's path in the world
and the ground force on each stance foot, every frame an exact closed-loop configuration;
:func:`mujoco_trot_recording` / :func:`write_mujoco_trot_page`: a trot simulated in MuJoCo,
replayed the same way. The camera follows the trunk (:func:`trunk_follow_path`): its orbit target
moves with the trunk's horizontal position smoothed over one trot period, so the robot stays in
the middle of the view however far it walks.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import ViewerError
from ..model.quadruped import ClosedLoopQuadruped
from ..model.quadruped_description import LEG_NAMES
from ..motion.trot import TrotSpec
from ..quadruped.trot import TrotMotion, trot_configurations, trot_motion
from ..sim.servo_trot import TrotResult, pinocchio_configurations
from .bodies import visual_model_of
from .camera import smooth_path
from .extras import ForceArrow, GroundPlane, Polyline
from .limits import MAX_PERIODS, frame_count
from .recording import Recording, record_motion

#: Colours of the feet's paths, per leg.
PATH_RGB = {
    "lf": (0.85, 0.05, 0.70),
    "rf": (0.05, 0.45, 0.85),
    "lh": (0.95, 0.50, 0.05),
    "rh": (0.10, 0.65, 0.20),
}
#: Samples per period of the drawn foot paths.
PATH_SAMPLES = 200
#: Ground beyond the trunk's path on every side of a MuJoCo trot's page [m] (what the following
#: camera sees around the robot at either end of the walk).
GROUND_MARGIN_M = 3.0


def record_trot(
    robot: ClosedLoopQuadruped,
    trot: TrotSpec,
    *,
    trunk: str = "moving",
    periods: int = 2,
    fps: float = 25.0,
    visual_model=None,
) -> Recording:
    """Record the quadruped trotting, the camera following the trunk (:func:`trunk_follow_path`).

    Args:
        robot: The loaded :class:`~leg_pin.model.quadruped.ClosedLoopQuadruped`.
        trot: The trot (step [m], lift [m], period [s], load [N], height [m]).
        trunk: "moving" (carried so that stance feet do not slip) or "fixed" (held still).
        periods: Number of periods recorded, in [1, MAX_PERIODS].
        fps: Frames per second [1/s], in (0, MAX_FPS]; at most MAX_FRAMES frames in all.
        visual_model: Visual geometry (default: the robot's own,
            :func:`~leg_pin.viewer.bodies.visual_model_of`).

    Returns:
        The :class:`~leg_pin.viewer.recording.Recording`.

    Raises:
        ViewerError: Bad periods or frames per second, or too many frames
            (:mod:`leg_pin.viewer.limits`).
        LegPinError: Feet outside the workspace, legs interfering.
    """
    if isinstance(periods, bool) or not isinstance(periods, int) or not 1 <= periods <= MAX_PERIODS:
        raise ViewerError(
            f"number of periods must be an integer in [1, {MAX_PERIODS}], got {periods!r}"
        )
    duration = periods * trot.period_s
    frames = frame_count(duration, fps)
    t = np.linspace(0.0, duration, frames)
    motion = trot_motion(trot, t, robot.params, trunk)
    qs = trot_configurations(robot, motion)
    path_t = np.linspace(0.0, duration, periods * PATH_SAMPLES + 1)
    path = trot_motion(trot, path_t, robot.params, trunk, check=False)
    everything = np.concatenate(
        [path.foot_world_m(leg) for leg in LEG_NAMES] + [motion.trunk_position_m]
    )
    lo, hi = everything.min(axis=0), everything.max(axis=0)
    centre = 0.5 * (lo + hi)
    size = (float(hi[0] - lo[0]) + 1.6, float(hi[1] - lo[1]) + 1.2)
    extras = _trot_extras(trot, motion, path, (float(centre[0]), float(centre[1])), size)
    visual_model = visual_model or visual_model_of(robot)
    caption = _trot_caption(motion, fps, duration)
    return record_motion(
        robot.model,
        visual_model,
        qs,
        t,
        extras=extras,
        root="quadruped",
        title=f"leg_pin: quadruped trot, {trot.direction}, step {trot.step_m:g} m",
        caption=caption,
        follow_m=trunk_follow_path(t, motion.trunk_position_m, trot.period_s, 0.5 * trot.height_m),
    )


def trunk_follow_path(
    times_s: np.ndarray, trunk_m: np.ndarray, period_s: float, height_m: float
) -> np.ndarray:
    """The point a camera following the trunk looks at: its horizontal position, smoothed.

    The trunk's (x, y) averaged over one trot period centred on each frame
    (:func:`~leg_pin.viewer.camera.smooth_path`, the ends continued by their periods), at a fixed
    height, so the view glides with the trunk's mean progress instead of jerking with each step
    (a held trunk's point stays put).

    Args:
        times_s: Frame instants, (N,) [s].
        trunk_m: Trunk centre at those instants, (N, 3) [m].
        period_s: Trot period [s] (the smoothing window).
        height_m: Height of the point [m].

    Returns:
        The followed point at each frame, (N, 3) [m].
    """
    step = float(np.median(np.diff(times_s))) if len(times_s) > 1 else period_s
    window = max(1, round(period_s / step)) if step > 0 else 1
    xy = smooth_path(np.asarray(trunk_m, dtype=float)[:, :2], window)
    return np.column_stack([xy, np.full(len(xy), float(height_m))])


def _trot_extras(
    trot: TrotSpec,
    motion: TrotMotion,
    path: TrotMotion,
    centre_xy: tuple[float, float],
    size: tuple[float, float],
) -> list[GroundPlane | Polyline | ForceArrow]:
    """The ground (z = 0), every foot's path in the world and the ground force on every foot.

    Args:
        trot: The trot.
        motion: The trot at the recorded frames (the arrows' forces and origins).
        path: The trot at the samples of the drawn foot paths.
        centre_xy: Centre of the ground plane [m].
        size: Its size along X and Y [m].
    """
    feet_world = {leg: motion.foot_world_m(leg) for leg in LEG_NAMES}
    extras: list[GroundPlane | Polyline | ForceArrow] = [GroundPlane(0.0, centre_xy, size)]
    for leg in LEG_NAMES:
        extras.append(
            Polyline(f"{leg}_foot_path", path.foot_world_m(leg), rgb=PATH_RGB[leg], radius_m=0.006)
        )
    for leg in LEG_NAMES:
        extras.append(
            ForceArrow(
                f"{leg}_ground_force",
                motion.feet[leg].f_ground,
                origin_m=feet_world[leg],
                scale_m_per_n=0.25 / trot.load_n,
                label="ground force on each foot",
            )
        )
    return extras


def _trot_caption(motion: TrotMotion, fps: float, duration: float) -> str:
    """Two caption lines of a recorded trot's page: the trot, then the frames and foot colours.

    Args:
        motion: The trot at the recorded frames.
        fps: Frames per second [1/s].
        duration: Time recorded [s].
    """
    trot, trunk, t = motion.trot, motion.trunk, motion.t
    if trunk == "fixed":
        progress, camera = "trunk held still, the stance feet sliding back", ""
    else:
        speed = motion.distance_per_period_m / trot.period_s
        progress = f"mean trunk speed {speed:g} m/s (stop-and-go)"
        camera = "; the camera follows the trunk"
    return (
        f"hybrid quadruped trot ({trunk} trunk): {trot.direction}, step {trot.step_m:g} m, "
        f"lift {trot.lift_m:g} m, "
        f"period {trot.period_s:g} s "
        f"(swing {trot.period_s / 2:g} s, stance {trot.period_s / 2:g} s), "
        f"diagonal pairs lf+rh / rf+lh; {progress}\n"
        f"{len(t)} frames at {fps:g} fps over {duration:g} s, looping; "
        f"foot paths: lf magenta, rf blue, lh orange, rh green{camera}"
    )


def mujoco_trot_recording(
    result: TrotResult, robot: ClosedLoopQuadruped, *, title: str, caption: str
) -> Recording:
    """A trot simulated in MuJoCo replayed through the Pinocchio model, the camera on the trunk.

    The robot, the ground (z = 0) around its path, a camera following the trunk
    (:func:`trunk_follow_path`, aimed at half the trunk's mean height).

    Args:
        result: The MuJoCo trot (:func:`leg_pin.sim.servo_trot.simulate_trot`, or a walk's
            :meth:`~leg_pin.analysis.walk.report.WalkReport.as_trot_result`).
        robot: The Pinocchio model of the simulated robot (see :func:`write_mujoco_trot_page`).
        title: Page title.
        caption: Text over the view.

    Raises:
        QuadrupedMotionError: ``robot`` is not the simulated robot.
    """
    qs = pinocchio_configurations(result, robot)
    centre = qs[:, :2].mean(axis=0)
    span = np.ptp(qs[:, :2], axis=0) + 2.0 * GROUND_MARGIN_M
    height = 0.5 * float(np.median(result.trunk_position_m[:, 2]))
    return record_motion(
        robot.model,
        visual_model_of(robot),
        qs,
        result.t,
        extras=[
            GroundPlane(0.0, (float(centre[0]), float(centre[1])), (float(span[0]), float(span[1])))
        ],
        root="quadruped",
        title=title,
        caption=caption,
        follow_m=trunk_follow_path(result.t, result.trunk_position_m, result.trot.period_s, height),
    )


def write_mujoco_trot_page(result: TrotResult, path: Path, robot: ClosedLoopQuadruped) -> Path:
    """Write a trot simulated in MuJoCo as a self-contained HTML page of the project's viewer.

    The camera follows the trunk (:func:`mujoco_trot_recording`); a walk's page, whose caption
    says what was commanded and met, is :func:`leg_pin.viewer.walk.write_walk_page`'s.

    Args:
        result: The MuJoCo trot (:func:`leg_pin.sim.servo_trot.simulate_trot`).
        path: Destination HTML file.
        robot: The Pinocchio model of the simulated robot, ``load_pinocchio("quadruped", params)``
            of the parameters simulated (drawn with its own trunk and legs). No default: the result
            holds no parameters, and the packaged robot would draw what was not simulated.

    Returns:
        The path written.

    Raises:
        QuadrupedMotionError: ``robot`` is not the simulated robot (its feet are not where MuJoCo
            had them, :func:`~leg_pin.sim.servo_trot.pinocchio_configurations`).
    """
    s = result.trot
    recording = mujoco_trot_recording(
        result,
        robot,
        title=(f"leg_pin: quadruped trot simulated in MuJoCo, {s.direction}, step {s.step_m:g} m"),
        caption=_mujoco_caption(result),
    )
    return recording.write_html(path)


def _mujoco_caption(result: TrotResult) -> str:
    """Three caption lines of a MuJoCo trot's page.

    The trot; how far the trunk went beside the distance the trot's foot paths carry it (the
    stance feet's slip makes up the difference); the frames.

    Args:
        result: The MuJoCo trot.
    """
    s = result.trot
    planned = result.planned_distance_m()
    share = f" ({100 * result.distance_m() / planned:.0f} %)" if planned > 0 else ""
    return (
        f"quadruped trot in MuJoCo, the cylinders servoed along the trot's foot paths: "
        f"{s.direction}, step {s.step_m:g} m, lift {s.lift_m:g} m, period {s.period_s:g} s, "
        f"{result.t[-1] - result.t[0]:g} s simulated\n"
        f"trunk travelled {result.distance_m():.3f} m along the walking direction{share} of the "
        f"{planned:.3f} m the foot paths carry it without slipping (2 x step per period)\n"
        f"{len(result.t)} frames, looping; the camera follows the trunk"
    )
