"""Sample the foot workspace, print its extent and write the paper's Fig. 3 analogue (--png)."""

from leg_pin.cli.workspace import main

raise SystemExit(main())
