"""Record a leg gait off-screen into one self-contained HTML page, or serve it live (see --help).

The same as ``leg-pin view-motion`` (``python -m leg_pin view-motion``); ``--help`` lists the
options.
"""

import sys

from leg_pin.cli import console_main

console_main(["view-motion", *sys.argv[1:]])
