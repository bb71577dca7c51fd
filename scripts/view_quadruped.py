"""Record the quadruped trotting off-screen into one self-contained HTML page (see --help)."""

from leg_pin.cli.view_quadruped import main

raise SystemExit(main())
