"""Whole-quadruped trot: forces, energy index, base wrench and HyQ baseline in a Markdown report.

The same as ``leg-pin quadruped`` (``python -m leg_pin quadruped``); ``--help`` lists the options.
"""

import sys

from leg_pin.cli import console_main

console_main(["quadruped", *sys.argv[1:]])
