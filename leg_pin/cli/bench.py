"""``scripts/bench.py``: benchmarks measured side by side in one run, printed as ratios."""

from __future__ import annotations

import argparse
import json

from ..bench import format_report, run


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--samples", type=int, default=2001, help="gait samples per call (default 2001)")
    parser.add_argument("--repeats", type=int, default=7, help="repeats per timing, best kept (default 7)")
    parser.add_argument("--no-crosscheck", action="store_true", help="skip timing scripts/crosscheck.py")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args(argv)
    if args.samples < 2 or args.repeats < 1:
        parser.error(f"need --samples >= 2 and --repeats >= 1, got {args.samples} and {args.repeats}")
    measurements = run(args.samples, args.repeats, crosscheck=not args.no_crosscheck)
    print(json.dumps(measurements) if args.json else format_report(measurements))
    return 0
