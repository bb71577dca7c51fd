"""The quadruped in MuJoCo: standing on its four feet, then a servoed trot.

The same as ``leg-pin mujoco-quadruped`` (``python -m leg_pin mujoco-quadruped``); ``--help`` lists
the options.
"""

import sys

from leg_pin.cli import console_main

console_main(["mujoco-quadruped", *sys.argv[1:]])
