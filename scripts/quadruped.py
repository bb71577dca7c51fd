"""Whole-quadruped trot: forces, energy index, base wrench and the HyQ baseline into a Markdown report (see --help)."""

from leg_pin.cli.quadruped import main

raise SystemExit(main())
