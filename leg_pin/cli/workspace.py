"""Sample the foot workspace, report its extent, write Fig. 3 as a PNG (--png)."""

from __future__ import annotations

import argparse
import json

from ..model.workspace import MAX_GRID
from . import _options as opt
from ._finite import require_finite
from ._paths import output_file

#: The paper's reported extent (section 1.3): about 1000 mm along X and 450 mm of height.
PAPER_EXTENT_MM = {"x": 1000.0, "z": 450.0}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the grid, parameter and output options.

    Args:
        parser: The subcommand's parser.
    """
    parser.add_argument(
        "--grid",
        type=opt.count(2, MAX_GRID),
        default=40,
        metavar="N",
        help=f"samples per cylinder stroke, 2..{MAX_GRID} (grid^3 poses; default %(default)s)",
    )
    opt.add_params_option(parser)
    opt.add_png_option(parser)
    parser.add_argument("--json", action="store_true", help="print the extent as one JSON object")


def run(args: argparse.Namespace) -> int:
    """Sample the workspace; print its extent, optionally write the figure.

    Args:
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        0.
    """
    from ..model.workspace import plot_workspace, sample_workspace

    if args.png is not None:
        output_file(args.png, "--png", opt.input_files(args))
    params = opt.leg_parameters(args)
    ws = sample_workspace(args.grid, params)
    extent = ws.extent()  # raises if nothing is reachable on this grid
    require_finite(extent, "workspace extent")
    if args.png is not None:
        plot_workspace(ws, args.png, params)
    span_mm = {axis: 1000.0 * (hi - lo) for axis, (lo, hi) in extent.items()}
    if args.json:
        record = {
            "extent_m": extent,
            "span_mm": span_mm,
            "samples": len(ws.foot),
            "fraction_reachable": ws.fraction_reachable,
        }
        print(json.dumps(record))
        return 0
    print(
        f"workspace from a {args.grid}^3 stroke grid: {len(ws.foot)} reachable samples "
        f"({100 * ws.fraction_reachable:.1f} % of the stroke cube)"
    )
    for axis, (lo, hi) in extent.items():
        paper = (
            f"   (paper: about {PAPER_EXTENT_MM[axis]:.0f} mm)" if axis in PAPER_EXTENT_MM else ""
        )
        print(
            f"  {axis.upper()}: {1000 * lo:8.1f} .. {1000 * hi:8.1f} mm, "
            f"span {span_mm[axis]:7.1f} mm{paper}"
        )
    if args.png is not None:
        print(f"wrote {args.png}")
    return 0
