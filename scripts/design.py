"""Multi-objective design of the leg (NSGA-II) on this machine or a Dask cluster.

It gives the Pareto set, its front and a report.

The same as ``leg-pin design`` (``python -m leg_pin design``); ``--help`` lists the options.
"""

import sys

from leg_pin.cli import console_main

if (
    __name__ == "__main__"
):  # a spawned worker process re-imports this file: it must not run the command
    console_main(["design", *sys.argv[1:]])
