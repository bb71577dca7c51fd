"""The helpers every leg_pin package shares: private to leg_pin, used by all its subpackages.

Atomic writes (``atomic``), figure formats and style (``figures``), folder units (``folder``),
child processes (``children``), lazy exports
(``lazy``), the quiet MuJoCo import (``mujoco``), progress bars (``progress``), sample arrays
(``samples``), the text, XML and strict YAML readers (``text``, ``xml``, ``yaml``).
"""
