"""The quadruped in MuJoCo: standing on its four feet, then a trot.

Standing: cylinders servoed to the nominal stance, a settling time, then a hold: trunk height
change, sum of the vertical contact forces against m g, cylinder forces against leg_pin's
whole-robot static forces. Trot: every leg's cylinders servoed along its trot foot path (no balance
control, no feed-forward): how far it walks, how much it slips and tips, peak forces against the
whole-robot inverse dynamics. ``--html`` writes the MuJoCo trot as a self-contained viewer page.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ..errors import LegPinValueError
from ..motion._bounds import Bound
from ..motion.gait import DIRECTIONS
from ..quadruped.mujoco_stand import MAX_HOLD_S, MAX_PERIODS, MAX_SETTLE_S
from . import _options as opt
from ._paths import output_file


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the standing, trot and output options.

    Args:
        parser: The subcommand's parser.
    """
    parser.add_argument(
        "--settle",
        type=opt.number(Bound(0.0, MAX_SETTLE_S, "s"), "settle_s"),
        default=1.0,
        help=f"standing: settling time, 0..{MAX_SETTLE_S:g} s (default %(default)g)",
    )
    parser.add_argument(
        "--hold",
        type=opt.number(Bound(0.0, MAX_HOLD_S, "s", lo_open=True), "hold_s"),
        default=5.0,
        help=f"standing: recorded hold, (0, {MAX_HOLD_S:g}] s (default %(default)g)",
    )
    parser.add_argument("--direction", choices=sorted(DIRECTIONS), default="straight", help="trot direction")
    parser.add_argument("--step", type=float, default=0.1, help="trot step lambda [m] (default %(default)g)")
    parser.add_argument("--lift", type=float, default=0.05, help="trot lift H [m] (default %(default)g)")
    parser.add_argument("--period", type=float, default=1.0, help="trot period T [s] (default %(default)g)")
    parser.add_argument(
        "--periods",
        type=opt.number(Bound(0.0, MAX_PERIODS, "periods", lo_open=True), "periods"),
        default=3.0,
        help=f"trot periods simulated, (0, {MAX_PERIODS:g}] (default %(default)g)",
    )
    parser.add_argument("--no-trot", action="store_true", help="only the standing test")
    parser.add_argument("--html", type=Path, default=None, help="write the MuJoCo trot as a viewer page here")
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
    from ..model.quadruped_description import load_quadruped_parameters
    from ..motion.trot import TrotSpec
    from ..quadruped.mujoco_stand import simulate_stand, simulate_trot, stand_report, trot_report
    from ..viewer.trot import write_mujoco_trot_page

    if args.html is not None and args.no_trot:
        raise LegPinValueError("--html writes the trot's page: leave it out with --no-trot")
    params = load_quadruped_parameters(args.quadruped_params, leg=opt.leg_parameters(args))
    if args.html is not None:
        output_file(args.html, "--html", opt.input_files(args))
    stand = simulate_stand(args.settle, args.hold, params)
    print(stand_report(stand))
    if not args.no_trot:
        trot = TrotSpec(args.direction, args.step, args.lift, args.period)
        result = simulate_trot(trot, args.periods, params=params)
        print(trot_report(result))
        if args.html is not None:
            print(f"wrote {write_mujoco_trot_page(result, args.html)}")
    return 0 if stand.meets_targets else 1
