"""Benchmarks measured side by side in one run (--json for one JSON object).

Hand model vs Pinocchio constrained inverse dynamics vs a bare rnea call, and the main job end to
end.

The same as ``leg-pin bench`` (``python -m leg_pin bench``); ``--help`` lists the options.
"""

import sys

from leg_pin.cli import console_main

if (
    __name__ == "__main__"
):  # a spawned worker process re-imports this file: it must not run the command
    console_main(["bench", *sys.argv[1:]])
