"""Print every joint position of the leg or quadruped from its cylinder lengths (ROS joint states).

The same as ``leg-pin joint-states`` (``python -m leg_pin joint-states``); ``--help`` lists the
options.
"""

import sys

from leg_pin.cli import console_main

console_main(["joint-states", *sys.argv[1:]])
