"""The main job: hand-derived Lagrangian model vs Pinocchio's constrained dynamics.

It compares them along the paper's gaits, writes a table, Fig. 4 and CSVs in out/crosscheck/, and
exits 1 on disagreement.

The same as ``leg-pin crosscheck`` (``python -m leg_pin crosscheck``); ``--help`` lists the options.
"""

import sys

from leg_pin.cli import console_main

console_main(["crosscheck", *sys.argv[1:]])
