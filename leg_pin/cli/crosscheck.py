"""``scripts/crosscheck.py``: the project's main job. Runs the paper's validation gait and a
straight gait through the hand-derived Lagrangian model and Pinocchio's constrained dynamics,
prints their largest differences per quantity, writes Fig. 4 and the gait CSVs, and exits 1 if
the models disagree beyond tolerance."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from ..analysis.fig4 import FigureWorker
from ..errors import LegPinError


def main(argv: list[str] | None = None) -> int:
    start = time.perf_counter()
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=Path("out/crosscheck"), help="output folder (created)")
    parser.add_argument("--samples", type=int, default=2001, help="instants per gait period (default 2001)")
    args = parser.parse_args(argv)
    try:
        # The figure is drawn by a helper process that imports matplotlib while this one imports
        # Pinocchio and the models (hence the import here, after the helper has started) and runs them.
        with FigureWorker() as worker:
            from ..analysis.crosscheck import DEFAULT_CASES, format_table, run_case, write_outputs

            results = [run_case(name, spec, args.samples) for name, spec in DEFAULT_CASES.items()]
            print(format_table(results))
            written = write_outputs(results, args.out, worker)
    except (LegPinError, OSError) as exc:
        print(f"crosscheck: error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {len(written)} files into {args.out}/ (fig4_cylinder_forces.png, *_hand.csv, *_pinocchio.csv)")
    ok = all(r.passed for r in results)
    print(f"{'models agree' if ok else 'MODELS DISAGREE'} ({time.perf_counter() - start:.2f} s)")
    return 0 if ok else 1
