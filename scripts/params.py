"""Write the packaged leg (or quadruped) parameter file to a path, to edit and pass to --params.

The same as ``leg-pin params`` (``python -m leg_pin params``); ``--help`` lists the options.
"""

import sys

from leg_pin.cli import console_main

console_main(["params", *sys.argv[1:]])
