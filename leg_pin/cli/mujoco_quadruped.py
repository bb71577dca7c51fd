"""The quadruped in MuJoCo: standing on its four feet, then a trot.

Standing: cylinders servoed to the nominal stance, a settling time, then a hold: trunk height
change, sum of the vertical contact forces against m g, cylinder forces against leg_pin's
whole-robot static forces. Trot: every leg's cylinders servoed along its trot foot path (no balance
control, no feed-forward): how far it walks, how much it slips and tips, peak forces against the
whole-robot inverse dynamics. ``--html`` writes the MuJoCo trot as a self-contained viewer page
(``wrote PATH``). On a terminal a progress bar on stderr counts the simulated seconds of both
(none with ``--quiet``).
"""

from __future__ import annotations

import argparse
import sys

from ..errors import LegPinValueError
from ..motion.bounds import Bound
from ..sim.servo_trot import MAX_PERIODS, MAX_TROT_S
from ..sim.stand import MAX_HOLD_S, MAX_SETTLE_S
from . import _options as opt
from ._paths import file_path, output_file


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the standing, trot and output options.

    Args:
        parser: The subcommand's parser.
    """
    opt.add_number_option(
        parser,
        "--settle",
        Bound(0.0, MAX_SETTLE_S, "s"),
        "settle_s",
        "standing: settling time [s]",
        default=1.0,
        help_tail="(default %(default)g)",
    )
    opt.add_number_option(
        parser,
        "--hold",
        Bound(0.0, MAX_HOLD_S, "s", lo_open=True),
        "hold_s",
        "standing: recorded hold [s]",
        default=5.0,
        help_tail="(default %(default)g)",
    )
    gait = opt.add_gait_options(parser, "mujoco-quadruped", note="; not with --no-trot")
    opt.add_number_option(
        gait,
        "--periods",
        Bound(0.0, MAX_PERIODS, "periods", lo_open=True),
        "periods",
        "trot periods simulated",
        default=3.0,
        help_tail=f"(at most {MAX_TROT_S:g} s simulated in all, periods x period; "
        "default %(default)g)",
    )
    parser.add_argument("--no-trot", action="store_true", help="only the standing test")
    parser.add_argument(
        "--html",
        type=file_path,
        default=None,
        metavar="PATH",
        help="write the MuJoCo trot as a viewer page here",
    )
    opt.add_actuation_option(parser)
    opt.add_quiet_option(parser)
    opt.add_params_option(parser)
    opt.add_quadruped_params_option(parser)


def run(args: argparse.Namespace) -> int:
    """Stand, then trot, and print both reports.

    Args:
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        0 when the standing test meets its targets, 1 when it misses one (bad input and diverging
        simulations raise a :class:`~leg_pin.errors.LegPinError`).
    """
    from .._util.progress import progress_bar, reporting_simulated_time, seconds_reporter
    from ..analysis.quadruped import stand_report, trot_report
    from ..sim.servo_trot import check_trot_run, simulate_trot
    from ..sim.stand import simulate_stand
    from ..viewer.trot import write_mujoco_trot_page

    if args.html is not None and args.no_trot:
        raise LegPinValueError("--html writes the trot's page: leave it out with --no-trot")
    if args.html is not None:
        output_file(args.html, "--html", opt.input_files(args))
    leg = opt.leg_parameters(args)
    params = opt.quadruped_parameters(args, leg)
    trot = None
    if not args.no_trot:  # every check before the standing test
        trot = opt.trot_spec(args, leg)
        check_trot_run(trot, args.periods, params)
    stand_s = args.settle + args.hold
    total = stand_s + (0.0 if trot is None else args.periods * args.period)
    with progress_bar(
        total, "s", "mujoco-quadruped", show=opt.show_progress(args), seconds=True
    ) as bar:
        with reporting_simulated_time(seconds_reporter(bar)):
            stand = simulate_stand(args.settle, args.hold, params, args.actuation)
        bar.write(stand_report(stand), file=sys.stdout)  # above the bar, which goes on below
        result = None
        if trot is not None:  # its own clock starts after its settling: the bar's after the stand's
            with reporting_simulated_time(seconds_reporter(bar, stand_s)):
                result = simulate_trot(trot, args.periods, params=params, actuation=args.actuation)
    if result is not None:
        print(trot_report(result))
        if args.html is not None:
            robot = opt.quadruped_robot(args, leg)
            print(f"wrote {write_mujoco_trot_page(result, args.html, robot)}")
    return 0 if stand.meets_targets else 1
