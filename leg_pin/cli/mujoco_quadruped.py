"""``scripts/mujoco_quadruped.py``: the quadruped in MuJoCo: standing on its four feet, then a trot.

Standing: cylinders servoed to the nominal stance, a settling time, then a hold: trunk height
change, sum of the vertical contact forces against m g, cylinder forces against leg_pin's
whole-robot static forces. Trot: every leg's cylinders servoed along its trot foot path (no balance
control, no feed-forward): how far it walks, how much it slips and tips, peak forces against the
whole-robot inverse dynamics. ``--html`` writes the MuJoCo trot as a self-contained viewer page.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from ..errors import LegPinError
from ..model.quadruped import load_quadruped
from ..motion.gait import DIRECTIONS
from ..motion.trot import TrotSpec
from ..quadruped.mujoco_stand import (
    TrotResult,
    simulate_stand,
    simulate_trot,
    stand_report,
    trot_report,
)
from ..viewer.recording import GroundPlane, check_output_path, load_visual_model, record_motion


def pinocchio_configurations(result: TrotResult, robot=None) -> np.ndarray:
    """The MuJoCo trot's qpos as the Pinocchio quadruped's q (free flyer xyz + quaternion xyzw, joints by name).

    Args:
        result: The MuJoCo trot.
        robot: The Pinocchio quadruped (default: :func:`~leg_pin.model.quadruped.load_quadruped`).

    Returns:
        q, (N, 67).
    """
    from ..loaders.mujoco import load_mujoco

    robot = robot or load_quadruped()
    mj = load_mujoco("quadruped").model
    model = robot.model
    q = np.zeros((result.qpos.shape[0], model.nq))
    q[:, :3] = result.qpos[:, :3]
    q[:, 3:6], q[:, 6] = result.qpos[:, 4:7], result.qpos[:, 3]  # (w, x, y, z) -> (x, y, z, w)
    for j in range(2, model.njoints):
        q[:, model.joints[j].idx_q] = result.qpos[:, mj.joint(model.names[j]).qposadr[0]]
    return q


def write_trot_page(result: TrotResult, path: Path) -> Path:
    """Write the MuJoCo trot as a self-contained HTML page of the project's viewer."""
    robot = load_quadruped()
    qs = pinocchio_configurations(result, robot)
    centre = qs[:, :2].mean(axis=0)
    span = np.ptp(qs[:, :2], axis=0) + 2.5
    recording = record_motion(
        robot.model,
        load_visual_model(robot.model, robot.urdf_path),
        qs,
        result.t,
        extras=[GroundPlane(0.0, (float(centre[0]), float(centre[1])), (float(span[0]), float(span[1])))],
        root="quadruped",
        title=f"leg_pin: quadruped trot simulated in MuJoCo, {result.trot.direction}, step {result.trot.step_m:g} m",
        caption=trot_report(result).splitlines()[0] + "\n" + trot_report(result).splitlines()[1],
    )
    return recording.write_html(path)


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit code (0 ok, 2 an error)."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--settle", type=float, default=1.0, help="standing: settling time [s] (default %(default)g)")
    parser.add_argument("--hold", type=float, default=5.0, help="standing: recorded hold [s] (default %(default)g)")
    parser.add_argument("--direction", choices=sorted(DIRECTIONS), default="straight", help="trot direction")
    parser.add_argument("--step", type=float, default=0.1, help="trot step lambda [m] (default %(default)g)")
    parser.add_argument("--lift", type=float, default=0.05, help="trot lift H [m] (default %(default)g)")
    parser.add_argument("--period", type=float, default=1.0, help="trot period T [s] (default %(default)g)")
    parser.add_argument("--periods", type=float, default=3.0, help="trot periods simulated (default %(default)g)")
    parser.add_argument("--no-trot", action="store_true", help="only the standing test")
    parser.add_argument("--html", type=Path, default=None, help="write the MuJoCo trot as a viewer page here")
    args = parser.parse_args(argv)
    try:
        if args.html is not None:
            check_output_path(args.html)
        print(stand_report(simulate_stand(args.settle, args.hold)))
        if not args.no_trot:
            result = simulate_trot(TrotSpec(args.direction, args.step, args.lift, args.period), args.periods)
            print(trot_report(result))
            if args.html is not None:
                print(f"wrote {write_trot_page(result, args.html)}")
    except LegPinError as exc:
        print(f"mujoco-quadruped: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    return 0
