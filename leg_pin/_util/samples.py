"""Validation of per-sample input arrays, shared by every vectorised function."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..errors import LegPinError, WorkspaceError


def sample_array(
    values: npt.ArrayLike,
    width: int,
    what: str,
    n: int | None = None,
    *,
    broadcast: bool = False,
    error: type[LegPinError] = WorkspaceError,
) -> npt.NDArray[np.float64]:
    """A finite float (N, width) array from (width,) or (N, width) input.

    Args:
        values: Input samples.
        width: Entries per sample.
        what: Name used in error messages (with its unit where useful).
        n: Required number of samples (``None``: any).
        broadcast: With ``n``, repeat a single (width,) sample n times.
        error: Exception class raised on bad input.

    Raises:
        error: Wrong shape, or a non-finite entry (naming the first bad sample).
    """
    array = np.asarray(values, dtype=float)
    if array.ndim == 1:
        array = (
            np.broadcast_to(array, (n, array.shape[0]))
            if broadcast and n is not None
            else array[None, :]
        )
    if array.ndim != 2 or array.shape[1] != width or (n is not None and array.shape[0] != n):
        if n is None:
            want = f"({width},) or (N, {width})"
        else:
            want = f"({width},) or ({n}, {width})" if broadcast else f"({n}, {width})"
        raise error(f"{what}: expected shape {want}, got {np.shape(values)}")
    bad = ~np.isfinite(array).all(axis=1)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise error(f"{what}: sample {i} is not finite: {array[i].tolist()}")
    return array
