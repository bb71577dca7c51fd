"""``python -m leg_pin SUBCOMMAND ...``: the ``leg-pin`` command line."""

from leg_pin.cli import main

raise SystemExit(main())
