"""``scripts/generate_urdf.py``: write (or ``--check``) the URDFs and loop sidecars of the single
leg and of the quadruped, and their MJCF files (``--mjcf-out``)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..errors import LegPinError
from ..model.mjcf import stale_mjcf_files, write_mjcf_files
from ..model.params import load_parameters
from ..model.quadruped_description import load_quadruped_parameters
from ..model.urdf import stale_files, write_files

REPO_URDF_DIR = Path(__file__).resolve().parents[2] / "urdf"
REPO_MJCF_DIR = REPO_URDF_DIR.parent / "mjcf"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--params", type=Path, default=None, help="parameter YAML (default: the packaged one)")
    parser.add_argument(
        "--quadruped-params", type=Path, default=None, help="quadruped YAML (default: the packaged one)"
    )
    parser.add_argument("--out", type=Path, default=REPO_URDF_DIR, help="output folder (default: the repo's urdf/)")
    parser.add_argument(
        "--mjcf-out",
        type=Path,
        default=None,
        help="MJCF output folder (default: mjcf/ beside --out, i.e. the repo's mjcf/)",
    )
    parser.add_argument(
        "--check", action="store_true", help="write nothing; exit 1 if the files in --out differ from the generator"
    )
    args = parser.parse_args(argv)
    try:
        params = load_parameters(args.params)
        quadruped = load_quadruped_parameters(args.quadruped_params, leg=params)
        mjcf_out = args.mjcf_out if args.mjcf_out is not None else args.out.parent / "mjcf"
        if args.check:
            stale = [str(args.out / name) for name in stale_files(args.out, params, quadruped)]
            stale += [str(mjcf_out / name) for name in stale_mjcf_files(mjcf_out, params, quadruped)]
            if stale:
                print(f"out of date: {', '.join(stale)} (run scripts/generate_urdf.py)", file=sys.stderr)
                return 1
            print(f"{args.out}, {mjcf_out}: up to date")
            return 0
        written = write_files(args.out, params, quadruped)
        if args.mjcf_out is None:
            mjcf_out.mkdir(exist_ok=True)  # the default sibling of an existing --out folder
        for path in [*written, *write_mjcf_files(mjcf_out, params, quadruped)]:
            print(f"wrote {path}")
    except (LegPinError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0
