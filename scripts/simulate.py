"""One leg's gait cycle in the MuJoCo virtual prototype: servo forces vs the hand-derived model.

The same as ``leg-pin simulate`` (``python -m leg_pin simulate``); ``--help`` lists the options.
"""

import sys

from leg_pin.cli import console_main

console_main(["simulate", *sys.argv[1:]])
