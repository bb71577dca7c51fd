"""MuJoCo, imported with its warnings routed to Python's ``warnings`` (no ``MUJOCO_LOG.TXT``).

MuJoCo's default warning handler prints the warning and appends it to ``MUJOCO_LOG.TXT`` in the
current directory, a file no leg_pin command names. :func:`import_mujoco` installs a handler once
per process that issues a :class:`~leg_pin.errors.MujocoWarning` instead; the command line prints
it as one ``warning:`` line on stderr. Every leg_pin module that uses MuJoCo imports it this way.
"""

from __future__ import annotations

import warnings
from types import ModuleType

from ..errors import MujocoWarning

_installed = False


def _warn(message: str) -> None:
    warnings.warn(f"MuJoCo: {' '.join(message.split())}", MujocoWarning, stacklevel=2)


def import_mujoco() -> ModuleType:
    """Import ``mujoco`` with leg_pin's warning handler installed (once per process).

    Returns:
        The ``mujoco`` module.

    Raises:
        ModuleNotFoundError: MuJoCo is not installed (the command line names the install command).
    """
    global _installed
    import mujoco

    if not _installed:
        mujoco.set_mju_user_warning(_warn)
        _installed = True
    return mujoco
