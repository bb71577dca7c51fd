"""Record a leg gait off-screen into one self-contained HTML page, or serve it live (see --help)."""

from leg_pin.cli.view_motion import main

raise SystemExit(main())
