"""Energy index eta = PE / (m g L1) of one trot (paper eq. 107-108); --json prints one JSON object.

The same as ``leg-pin energy`` (``python -m leg_pin energy``); ``--help`` lists the options.
"""

import sys

from leg_pin.cli import console_main

console_main(["energy", *sys.argv[1:]])
