"""Generate urdf/hybrid_leg.urdf and its loop sidecar from the parameters (--check: verify only).

The same as ``leg-pin generate-urdf`` (``python -m leg_pin generate-urdf``); ``--help`` lists the
options.
"""

import sys

from leg_pin.cli import console_main

console_main(["generate-urdf", *sys.argv[1:]])
