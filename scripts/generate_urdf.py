"""Generate urdf/hybrid_leg.urdf and its loop sidecar from the parameters (--check: verify only)."""

from leg_pin.cli.generate_urdf import main

raise SystemExit(main())
