"""``scripts/view_quadruped.py``: record the quadruped's trot through the Pinocchio model with meshcat,
off-screen, into one self-contained HTML page that plays it in a loop: the trunk and four legs, the
ground (z = 0), every foot's path in the world and the ground force on each stance foot.

The trot is :mod:`leg_pin.quadruped.trot`'s (options as scripts/energy.py's: --direction, --step, --lift,
--period, --height; default: straight, step 0.3 m, lift 0.10 m, period 1 s). With --trunk moving
(default) the trunk is carried so that stance feet do not slip (it advances stop-and-go, 2 lambda
per period); with --trunk fixed it is held still and the feet slide back in stance (the paper's
fixed-hip analysis). Frames are sampled at --fps over --periods periods (both ends included);
every frame is an exact closed-loop configuration. Prints the page size and the time taken.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

from ..errors import LegPinError
from ..model.quadruped import load_quadruped
from ..model.quadruped_description import LEG_NAMES
from ..motion.gait import DIRECTIONS
from ..motion.trot import TrotSpec
from ..quadruped.trot import TRUNK_MODES, trot_configurations, trot_motion
from ..viewer.camera import Camera
from ..viewer.extras import ForceArrow, GroundPlane, Polyline
from ..viewer.recording import check_output_path, load_visual_model, record_motion

#: Colours of the feet's paths, per leg.
PATH_RGB = {"lf": (0.85, 0.05, 0.70), "rf": (0.05, 0.45, 0.85), "lh": (0.95, 0.50, 0.05), "rh": (0.10, 0.65, 0.20)}
#: Samples per period of the drawn foot paths.
PATH_SAMPLES = 200


def record_trot(
    robot, trot: TrotSpec, *, trunk: str = "moving", periods: int = 2, fps: float = 25.0, visual_model=None
):
    """Record the quadruped trotting.

    Args:
        robot: The loaded :class:`~leg_pin.model.quadruped.ClosedLoopQuadruped`.
        trot: The trot.
        trunk: "moving" or "fixed".
        periods: Number of periods recorded, >= 1.
        fps: Frames per second, > 0.
        visual_model: Visual geometry (default: from ``robot.urdf_path``).

    Returns:
        The :class:`~leg_pin.viewer.recording.Recording`.

    Raises:
        LegPinError: Bad options, feet outside the workspace, legs interfering.
    """
    if isinstance(periods, bool) or not isinstance(periods, int) or periods < 1:
        raise LegPinError(f"number of periods must be an integer >= 1, got {periods!r}")
    if not (math.isfinite(fps) and fps > 0.0):
        raise LegPinError(f"frames per second must be a finite number > 0, got {fps!r}")
    duration = periods * trot.period_s
    frames = max(2, round(duration * fps) + 1)
    t = np.linspace(0.0, duration, frames)
    motion = trot_motion(trot, t, robot.params, trunk)
    qs = trot_configurations(robot, motion)
    path_t = np.linspace(0.0, duration, periods * PATH_SAMPLES + 1)
    path = trot_motion(trot, path_t, robot.params, trunk, check=False)
    feet_world = {leg: motion.foot_world_m(leg) for leg in LEG_NAMES}
    everything = np.concatenate([path.foot_world_m(leg) for leg in LEG_NAMES] + [motion.trunk_position_m])
    lo, hi = everything.min(axis=0), everything.max(axis=0)
    centre = 0.5 * (lo + hi)
    size = (float(hi[0] - lo[0]) + 1.6, float(hi[1] - lo[1]) + 1.2)
    extras = [GroundPlane(0.0, (float(centre[0]), float(centre[1])), size)]
    for leg in LEG_NAMES:
        extras.append(Polyline(f"{leg}_foot_path", path.foot_world_m(leg), rgb=PATH_RGB[leg], radius_m=0.006))
    for leg in LEG_NAMES:
        extras.append(
            ForceArrow(
                f"{leg}_ground_force",
                motion.feet[leg].f_ground,
                origin_m=feet_world[leg],
                scale_m_per_n=0.25 / trot.load_n,
                label=f"ground force on the {leg} foot",
            )
        )
    target = np.array([centre[0], centre[1], 0.5 * trot.height_m])
    reach = float(np.linalg.norm(hi - lo)) + 1.5
    camera = Camera(tuple(float(x) for x in target + reach * np.array([0.45, -0.85, 0.35])), tuple(map(float, target)))
    visual_model = visual_model or load_visual_model(robot.model, robot.urdf_path)
    speed = motion.distance_per_period_m / trot.period_s
    caption = (
        f"hybrid quadruped trot ({trunk} trunk): {trot.direction}, step {trot.step_m:g} m, lift {trot.lift_m:g} m, "
        f"period {trot.period_s:g} s (swing {trot.period_s / 2:g} s, stance {trot.period_s / 2:g} s), diagonal pairs "
        f"lf+rh / rf+lh; mean trunk speed {speed:g} m/s (stop-and-go)\n"
        f"{len(t)} frames at {fps:g} fps over {duration:g} s, looping; foot paths: lf magenta, rf blue, lh orange, "
        "rh green"
    )
    return record_motion(
        robot.model,
        visual_model,
        qs,
        t,
        extras=extras,
        camera=camera,
        root="quadruped",
        title=f"leg_pin: quadruped trot, {trot.direction}, step {trot.step_m:g} m",
        caption=caption,
    )


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--html", type=Path, required=True, help="write the self-contained page here")
    parser.add_argument("--direction", choices=sorted(DIRECTIONS), default="straight", help="default %(default)s")
    parser.add_argument("--step", type=float, default=0.3, help="step lambda [m] (default %(default)g)")
    parser.add_argument("--lift", type=float, default=0.10, help="lift H [m] (default %(default)g)")
    parser.add_argument("--period", type=float, default=1.0, help="trot period T [s] (default %(default)g)")
    parser.add_argument("--height", type=float, default=0.80, help="nominal stance height [m] (default %(default)g)")
    parser.add_argument("--trunk", choices=TRUNK_MODES, default="moving", help="default %(default)s")
    parser.add_argument("--periods", type=int, default=2, help="periods recorded (default %(default)d)")
    parser.add_argument("--fps", type=float, default=25.0, help="frames per second (default %(default)g)")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        check_output_path(args.html)
        trot = TrotSpec(args.direction, args.step, args.lift, args.period, height_m=args.height)
        start = time.perf_counter()
        robot = load_quadruped()
        recording = record_trot(robot, trot, trunk=args.trunk, periods=args.periods, fps=args.fps)
        recorded = time.perf_counter()
        recording.write_html(args.html)
        written = time.perf_counter()
    except LegPinError as exc:
        print(f"view_quadruped: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    size = args.html.stat().st_size
    print(
        f"recorded {recording.frame_count} frames ({len(recording.moving_bodies)} moving bodies) in "
        f"{recorded - start:.3f} s; wrote {args.html} ({size / 1e6:.2f} MB) in {written - recorded:.3f} s"
    )
    return 0
