"""Sample the foot workspace, print its extent and write the paper's Fig. 3 analogue (--png).

The same as ``leg-pin workspace`` (``python -m leg_pin workspace``); ``--help`` lists the options.
"""

import sys

from leg_pin.cli import console_main

console_main(["workspace", *sys.argv[1:]])
