"""The quadruped walks in MuJoCo under the trot controller.

The same as ``leg-pin walk`` (``python -m leg_pin walk``); ``--help`` lists the options.
"""

import sys

from leg_pin.cli import console_main

console_main(["walk", *sys.argv[1:]])
