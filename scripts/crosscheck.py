"""The main job: hand-derived Lagrangian model vs Pinocchio's constrained dynamics along the
paper's gaits (table, Fig. 4, CSVs in out/crosscheck/; exit 1 on disagreement).

The same as ``leg-pin crosscheck`` (``python -m leg_pin crosscheck``); ``--help`` lists the options.
"""

import sys

from leg_pin.cli import main

raise SystemExit(main(["crosscheck", *sys.argv[1:]]))
