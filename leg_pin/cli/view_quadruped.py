"""Record the quadruped's trot, off-screen, into one self-contained HTML page.

The Pinocchio model drawn with meshcat, played in a loop: the trunk and four legs, the ground (z =
0), every foot's path in the world and the ground force on each stance foot; the camera follows the
trunk (its target moves with the trunk's horizontal position averaged over one period).

The trot is :mod:`leg_pin.quadruped.trot`'s (trot options as leg-pin energy's; default: straight,
step 0.6 m, lift 0.10 m, period 1 s, the parameter file's nominal height). With --trunk moving
(default) the trunk is carried so that stance feet do not slip (it advances stop-and-go, 2 lambda
per period); with --trunk fixed it is held still and the feet slide back in stance (the paper's
fixed-hip analysis). Frames are sampled at --fps over --periods periods (both ends included);
every frame is an exact closed-loop configuration. Prints the page size and the time taken.
"""

from __future__ import annotations

import argparse
import time

from ..motion.bounds import Bound
from ..quadruped.trot import TRUNK_MODES
from ..viewer.limits import MAX_FPS, MAX_FRAMES, MAX_PERIODS, frame_count
from . import _options as opt
from ._paths import output_file


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the output, trot, recording and parameter options.

    Args:
        parser: The subcommand's parser.
    """
    opt.add_html_option(parser, required=True)
    opt.add_gait_options(parser, "view-quadruped")
    parser.add_argument(
        "--trunk", choices=TRUNK_MODES, default="moving", help="default %(default)s"
    )
    parser.add_argument(
        "--periods",
        type=opt.count(1, MAX_PERIODS),
        default=2,
        metavar="N",
        help=f"periods recorded, 1..{MAX_PERIODS} (default %(default)d)",
    )
    opt.add_number_option(
        parser,
        "--fps",
        Bound(0.0, MAX_FPS, "1/s", lo_open=True),
        "fps",
        "frames per second",
        default=25.0,
        help_tail=f"(at most {MAX_FRAMES} frames in all; default %(default)g)",
    )
    opt.add_params_option(parser)
    opt.add_quadruped_params_option(parser)


def run(args: argparse.Namespace) -> int:
    """Record the trot and write the page.

    Args:
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        0.
    """
    from ..viewer.trot import record_trot

    inputs = opt.input_files(args)
    output_file(args.html, "--html", inputs)
    params = opt.leg_parameters(args)
    trot = opt.trot_spec(args, params)
    frame_count(
        args.periods * trot.period_s, args.fps
    )  # refuse too many frames before loading the robot
    start = time.perf_counter()
    robot = opt.quadruped_robot(args, params)
    recording = record_trot(robot, trot, trunk=args.trunk, periods=args.periods, fps=args.fps)
    recorded = time.perf_counter()
    recording.write_html(args.html)
    written = time.perf_counter()
    size = args.html.stat().st_size
    print(
        f"recorded {recording.frame_count} frames ({len(recording.moving_bodies)} moving bodies) "
        f"in {recorded - start:.3f} s; page of {size / 1e6:.2f} MB written "
        f"in {written - recorded:.3f} s"
    )
    print(f"wrote {args.html}")
    return 0
