"""One leg's gait cycle simulated in MuJoCo (virtual prototype): servo forces vs the hand-derived model."""

from leg_pin.cli.simulate import main

raise SystemExit(main())
