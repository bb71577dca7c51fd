"""Write (or --check) the URDFs and loop sidecars of the single leg and of the quadruped, generated
from the parameter files (--params, --quadruped-params; default: the packaged ones) into --out
(default ./urdf, which from the repository root is the committed folder). --check writes nothing
and exits 1 if the files in --out differ from what the generator writes.
"""

from __future__ import annotations

import argparse
import sys

from . import _options as opt
from ._paths import output_folder


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the parameter, output and check options.

    Args:
        parser: The subcommand's parser.
    """
    opt.add_params_option(parser)
    opt.add_quadruped_params_option(parser)
    opt.add_out_option(parser, "urdf", "the URDFs and loop sidecars")
    parser.add_argument(
        "--check", action="store_true", help="write nothing; exit 1 if the files in --out differ from the generator"
    )


def run(args: argparse.Namespace) -> int:
    """Write or check the files.

    Args:
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        0 written or up to date; 1 with --check if a file is out of date.
    """
    from ..model.quadruped_description import load_quadruped_parameters
    from ..model.urdf import stale_files, write_files

    params = opt.leg_parameters(args)
    quadruped = load_quadruped_parameters(args.quadruped_params, leg=params)
    if args.check:
        stale = stale_files(args.out, params, quadruped)
        if stale:
            print(f"out of date in {args.out}: {', '.join(stale)} (run leg-pin generate-urdf)", file=sys.stderr)
            return 1
        print(f"{args.out}: up to date")
        return 0
    output_folder(args.out, "--out", (), {"--params": args.params, "--quadruped-params": args.quadruped_params})
    for path in write_files(args.out, params, quadruped):
        print(f"wrote {path}")
    return 0
