"""Benchmarks: hand model vs Pinocchio constrained inverse dynamics vs a bare rnea call, and the
main job end to end, measured side by side in one run (--json for one JSON object)."""

from leg_pin.cli.bench import main

raise SystemExit(main())
