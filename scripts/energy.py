"""Energy index eta = PE / (m g L1) of one trot (paper eq. 107-108); --json prints one JSON object."""

from leg_pin.cli.energy import main

raise SystemExit(main())
