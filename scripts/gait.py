"""One leg's gait cycle through a dynamics model: cylinder forces as CSV (--csv) or a summary."""

from leg_pin.cli.gait import main

raise SystemExit(main())
