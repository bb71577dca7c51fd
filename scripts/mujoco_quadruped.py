"""The quadruped in MuJoCo: standing on its four feet (5 s), then a servoed trot (--html: a viewer page)."""

from leg_pin.cli.mujoco_quadruped import main

raise SystemExit(main())
