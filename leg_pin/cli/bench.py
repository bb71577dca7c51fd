"""Benchmarks measured side by side in one run, printed as ratios (--json: one JSON object).

The hand model, Pinocchio's constrained inverse dynamics and one bare rnea call on the same gait,
the main job (leg-pin crosscheck) end to end in a fresh interpreter, the MuJoCo simulation of the
same gait (once that model is registered), the walk (one control step, 10 s of walking) and the
design optimisation (evaluations per second, scaling over two workers, two budgets).
"""

from __future__ import annotations

import argparse
import json

from ..errors import LegPinValueError
from . import _options as opt

#: Most repeats per timing.
MAX_REPEATS = 100


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the count, parameter and output options.

    Args:
        parser: The subcommand's parser.
    """
    opt.add_instants_option(parser, "instants of the validation gait per timed call")
    parser.add_argument(
        "--repeats",
        type=opt.count(1, MAX_REPEATS),
        default=7,
        metavar="N",
        help=f"repeats per timing, best kept, 1..{MAX_REPEATS} (default %(default)s)",
    )
    parser.add_argument(
        "--no-crosscheck", action="store_true", help="skip timing leg-pin crosscheck end to end"
    )
    parser.add_argument(
        "--no-design",
        action="store_true",
        help="skip the design optimisation benchmark (evaluations/s, scaling)",
    )
    parser.add_argument(
        "--no-simulate",
        action="store_true",
        help="skip timing the MuJoCo simulation of the validation gait",
    )
    parser.add_argument(
        "--no-walk",
        action="store_true",
        help="skip the walk benchmark (one control step of the trot controller, "
        "10 s of walking in MuJoCo)",
    )
    opt.add_params_option(parser)
    opt.add_json_option(parser)


def run(args: argparse.Namespace) -> int:
    """Measure and print.

    Args:
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        0.

    Raises:
        LegPinValueError: Fewer than 2 instants or 1 repeat.
    """
    if args.instants < 2 or args.repeats < 1:
        raise LegPinValueError(
            f"need --instants >= 2 and --repeats >= 1, got --instants {args.instants} "
            f"and --repeats {args.repeats}"
        )
    from ..bench import format_report
    from ..bench import run as measure

    params = None if args.params is None else opt.leg_parameters(args)
    measurements = measure(
        args.instants,
        args.repeats,
        crosscheck=not args.no_crosscheck,
        params=params,
        design=not args.no_design,
        simulate=not args.no_simulate,
        walk=not args.no_walk,
    )
    print(json.dumps(measurements) if args.json else format_report(measurements))
    return 0
