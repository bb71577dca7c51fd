"""One form for every deprecated leg_pin name: a ``DeprecationWarning`` at the caller's line naming the replacement."""

from __future__ import annotations

import warnings


def deprecated(old: str, new: str) -> None:
    """Warn (``DeprecationWarning``, at the deprecated function's caller) that ``old`` is replaced by ``new``.

    Call it from the deprecated function itself. The message ends the way the test suite's warning
    filter expects ("is deprecated and will be removed"), so that nothing in leg_pin calls it unseen.

    Args:
        old: The deprecated call, e.g. ``"load_leg()"``.
        new: Its replacement in :mod:`leg_pin.loaders`, e.g. ``'load_pinocchio("leg")'``.
    """
    warnings.warn(
        f"{old} is deprecated and will be removed: use leg_pin.loaders.{new}", DeprecationWarning, stacklevel=3
    )
