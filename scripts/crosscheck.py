"""The main job: hand-derived Lagrangian model vs Pinocchio's constrained dynamics along the
paper's gaits (table, Fig. 4, CSVs in out/crosscheck/; exit 1 on disagreement)."""

from leg_pin.cli.crosscheck import main

raise SystemExit(main())
