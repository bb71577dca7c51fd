"""Write (or --check) the generated description files of the leg and the quadruped.

The URDFs and loop sidecars of the single leg and of the quadruped into --out (default ./urdf,
which from the repository root is the committed folder; created when missing) and their MJCF files
(the quadruped's in its three variants, precise, fast and learning, each with its scene) into
--mjcf-out (default: mjcf/ beside --out), generated from the parameter files (--params,
--quadruped-params; default: the packaged ones). --check writes nothing and exits 1 if any file
there differs from what the generator writes. Before writing, MuJoCo, Pinocchio and yourdfpy load
every generated model: a model one of them refuses (e.g. a mass below MuJoCo's minimum) is a
one-line error naming the tool, exit 2, and nothing is written.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..errors import OutputPathError
from . import _options as opt
from ._paths import FolderOutput, check_outputs


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the parameter, output and check options.

    Args:
        parser: The subcommand's parser.
    """
    opt.add_params_option(parser)
    opt.add_quadruped_params_option(parser)
    opt.add_out_option(parser, "urdf", "the URDFs and loop sidecars (created)")
    parser.add_argument(
        "--mjcf-out",
        type=Path,
        default=None,
        metavar="DIR",
        help="folder of the MJCF files, which must exist (default: mjcf/ beside --out, i.e. "
        "./mjcf, created)",
    )
    parser.add_argument(
        "--check",
        action="store_true",
        help="write nothing; exit 1 if the files in --out differ from the generator",
    )


def run(args: argparse.Namespace) -> int:
    """Write or check the files.

    Args:
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        0 written or up to date; 1 with --check if a file is out of date.
    """
    from ..loaders.generated import check_generated_models
    from ..model.mjcf import (
        MJCF_LEG_NAME,
        QUADRUPED_FILES,
        SCENE_NAMES,
        stale_mjcf_files,
        write_mjcf_files,
    )
    from ..model.quadruped_description import QUADRUPED_SIDECAR_NAME, QUADRUPED_URDF_NAME
    from ..model.urdf import SIDECAR_NAME, URDF_NAME, stale_files, write_files

    params = opt.leg_parameters(args)
    quadruped = opt.quadruped_parameters(args, params)
    mjcf_out = args.mjcf_out if args.mjcf_out is not None else args.out.parent / "mjcf"
    if args.check:
        stale = [str(args.out / name) for name in stale_files(args.out, params, quadruped)]
        stale += [str(mjcf_out / name) for name in stale_mjcf_files(mjcf_out, params, quadruped)]
        if stale:
            print(f"out of date: {', '.join(stale)} (run leg-pin generate-urdf)", file=sys.stderr)
            return 1
        print(f"{args.out}, {mjcf_out}: up to date")
        return 0
    # --out (and its parents) and the default mjcf/ beside it are created when missing; an explicit
    # --mjcf-out must exist. A file at --out, or in the way of creating it, is refused here.
    urdf_names = (URDF_NAME, SIDECAR_NAME, QUADRUPED_URDF_NAME, QUADRUPED_SIDECAR_NAME)
    outputs = {
        "--out": FolderOutput(args.out, urdf_names),
        "--mjcf-out": FolderOutput(
            mjcf_out, (MJCF_LEG_NAME, *QUADRUPED_FILES.values(), *SCENE_NAMES.values())
        ),
    }
    check_outputs(outputs, opt.input_files(args))
    if args.mjcf_out is not None and not args.mjcf_out.is_dir():
        raise OutputPathError(
            f"cannot write --mjcf-out {args.mjcf_out}: output folder {args.mjcf_out} does not exist"
        )
    # Nothing is written unless MuJoCo, Pinocchio and yourdfpy load what would be (a mass MuJoCo
    # refuses is one line naming MuJoCo, exit 2).
    check_generated_models(params, quadruped)
    args.out.mkdir(parents=True, exist_ok=True)
    mjcf_out.mkdir(parents=True, exist_ok=True)
    written = write_files(args.out, params, quadruped)
    for path in [*written, *write_mjcf_files(mjcf_out, params, quadruped)]:
        print(f"wrote {path}")
    return 0
