"""Viewer input validation: numeric arrays of a given shape, meshcat path elements, frame times."""

from __future__ import annotations

import numpy as np

from ..errors import ViewerError
from .limits import check_frames


def as_array(values, shape_tail: tuple[int, ...], what: str, n: int | None = None) -> np.ndarray:
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ViewerError(f"{what}: not a numeric array ({exc})") from None
    expected = ("N" if n is None else str(n),) + tuple(str(s) for s in shape_tail)
    if (
        array.ndim != 1 + len(shape_tail)
        or array.shape[1:] != shape_tail
        or (n is not None and array.shape[0] != n)
    ):
        raise ViewerError(f"{what}: expected shape ({', '.join(expected)}), got {array.shape}")
    bad = ~np.isfinite(array.reshape(array.shape[0], -1)).all(axis=1)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ViewerError(f"{what}: entry {i} is not finite: {array[i].tolist()}")
    return array


def path_name(name: str, what: str) -> str:
    if not name or "/" in name or name.startswith("<"):
        raise ViewerError(
            f"{what} {name!r} cannot be a meshcat path element "
            "(empty, contains '/' or starts with '<')"
        )
    return name


def check_times(times_s, n: int) -> np.ndarray:
    times = as_array(times_s, (), "frame times [s]", n)
    if n < 2:
        raise ViewerError(f"a motion needs at least 2 frames, got {n}")
    check_frames(n)
    steps = np.diff(times)
    if (steps <= 0.0).any():
        i = int(np.flatnonzero(steps <= 0.0)[0])
        raise ViewerError(
            f"frame times must increase strictly: frame {i + 1} at t = {float(times[i + 1])!r} s "
            f"follows t = {float(times[i])!r} s"
        )
    return times
