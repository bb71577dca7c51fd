"""One leg's gait cycle through a dynamics model: cylinder forces as CSV (--csv) or a summary.

The same as ``leg-pin gait`` (``python -m leg_pin gait``); ``--help`` lists the options.
"""

import sys

from leg_pin.cli import console_main

console_main(["gait", *sys.argv[1:]])
