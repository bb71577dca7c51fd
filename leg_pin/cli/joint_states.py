"""Every joint position of the leg or the quadruped from its cylinder lengths (ROS joint states).

A closed-loop robot's robot_state_publisher needs the position of every moving joint of the URDF
(15 per leg), while ros2_control reports only the cylinders': these are the joint positions that
close every loop at the given lengths. Prints one "joint position" line per joint (metres for the
cylinders and the foot slide, radians for the rest), or one JSON object joint -> position.

--lengths L1,L2,L3 gives the upper, lower and swing cylinder lengths [m], each within the stroke
(0.255-0.340 m for the packaged leg); with --robot quadruped, three lengths (the same on every
leg) or twelve in the URDF's cylinder order (lf, rf, lh, rh; upper, lower, swing each). Default:
the stance lengths, the foot at (0, 0, -nominal_height) in the hip frame.
"""

from __future__ import annotations

import argparse
import json

from . import _options as opt
from ._finite import require_finite
from ._values import finite_numbers

#: What --robot can name.
ROBOTS = ("leg", "quadruped")


def parse_lengths(text: str) -> tuple[float, ...]:
    """An argparse ``type``: comma-separated finite cylinder lengths [m].

    The count is checked in :func:`run`.

    Args:
        text: The option's value, e.g. ``0.29,0.29,0.2975``.
    """
    values = finite_numbers(text)
    if not values:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not L1,L2,... (comma-separated finite lengths in metres)"
        )
    return values


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the lengths, robot, parameter and output options.

    Args:
        parser: The subcommand's parser.
    """
    parser.add_argument(
        "--lengths",
        type=parse_lengths,
        default=None,
        metavar="L1,L2,L3",
        help="cylinder lengths upper,lower,swing [m] (quadruped: 3, the same on every leg, "
        "or 12 in the URDF's "
        "cylinder order); default: the stance lengths",
    )
    parser.add_argument(
        "--robot",
        choices=ROBOTS,
        default="leg",
        help="the single leg or the quadruped (default %(default)s)",
    )
    opt.add_params_option(parser)
    parser.add_argument(
        "--json", action="store_true", help="print one JSON object, joint name -> position"
    )


def _lengths(args: argparse.Namespace, stance: tuple[float, ...]) -> tuple[float, ...]:
    """The lengths to convert: ``--lengths`` (three repeated on the four legs) or the stance's [m].

    Raises:
        LegPinValueError: A count of lengths the robot does not take.
    """
    from ..errors import LegPinValueError

    lengths = stance if args.lengths is None else args.lengths
    wanted = (3,) if args.robot == "leg" else (3, 12)
    if len(lengths) not in wanted:
        counts = " or ".join(map(str, wanted))
        raise LegPinValueError(
            f"--lengths: the {args.robot} takes {counts} cylinder lengths, got {len(lengths)}"
        )
    return lengths * 4 if args.robot == "quadruped" and len(lengths) == 3 else lengths


def run(args: argparse.Namespace) -> int:
    """Print the joint positions of the given cylinder lengths.

    Args:
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        0.
    """
    from ..model.joint_states import (
        joint_positions_from_cylinders,
        quadruped_joint_positions_from_cylinders,
        stance_cylinder_lengths,
    )

    params = opt.leg_parameters(args)
    stance = tuple(stance_cylinder_lengths(params).values()) if args.lengths is None else ()
    lengths = _lengths(args, stance)
    if args.robot == "leg":
        found = joint_positions_from_cylinders(lengths, params)
    else:
        found = quadruped_joint_positions_from_cylinders(lengths, params)
    positions = {name: float(value) for name, value in found.items()}
    require_finite(positions, "joint positions")
    if args.json:
        print(json.dumps(positions))
        return 0
    for name, value in positions.items():
        print(f"{name} {value!r}")
    return 0
