"""Record the quadruped trotting off-screen into one self-contained HTML page (see --help).

The same as ``leg-pin view-quadruped`` (``python -m leg_pin view-quadruped``); ``--help`` lists the
options.
"""

import sys

from leg_pin.cli import console_main

console_main(["view-quadruped", *sys.argv[1:]])
