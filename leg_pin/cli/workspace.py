"""``scripts/workspace.py``: sample the foot workspace, report its extent, write Fig. 3 as a PNG."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ..errors import LegPinError
from ..model.workspace import plot_workspace, sample_workspace

#: The paper's reported extent (section 1.3): about 1000 mm along X and 450 mm of height.
PAPER_EXTENT_MM = {"x": 1000.0, "z": 450.0}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--grid", type=int, default=40, help="samples per cylinder stroke (default 40)")
    parser.add_argument("--png", type=Path, default=None, help="write the figure here")
    parser.add_argument("--json", action="store_true", help="print the extent as one JSON object")
    args = parser.parse_args(argv)
    try:
        ws = sample_workspace(args.grid)
        if args.png is not None:
            plot_workspace(ws, args.png)
    except LegPinError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    extent = ws.extent()
    span_mm = {axis: 1000.0 * (hi - lo) for axis, (lo, hi) in extent.items()}
    if args.json:
        print(
            json.dumps(
                {
                    "extent_m": extent,
                    "span_mm": span_mm,
                    "samples": len(ws.foot),
                    "fraction_reachable": ws.fraction_reachable,
                }
            )
        )
        return 0
    print(
        f"workspace from a {args.grid}^3 stroke grid: {len(ws.foot)} reachable samples "
        f"({100 * ws.fraction_reachable:.1f} % of the stroke cube)"
    )
    for axis, (lo, hi) in extent.items():
        paper = f"   (paper: about {PAPER_EXTENT_MM[axis]:.0f} mm)" if axis in PAPER_EXTENT_MM else ""
        print(f"  {axis.upper()}: {1000 * lo:8.1f} .. {1000 * hi:8.1f} mm, span {span_mm[axis]:7.1f} mm{paper}")
    if args.png is not None:
        print(f"wrote {args.png}")
    return 0
