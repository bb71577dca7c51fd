"""No non-finite number leaves a command: results are checked before being printed or written."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from ..errors import LegPinValueError


class NonFiniteResultError(LegPinValueError):
    """A computed result is NaN or infinite (the inputs reached the edge of floating point)."""


def _first_bad(
    value: Any, where: str, undefined: frozenset[str], nan_ok: bool = False
) -> str | None:
    if isinstance(value, Mapping):
        for key, item in value.items():
            bad = _first_bad(
                item, f"{where}.{key}" if where else str(key), undefined, nan_ok or key in undefined
            )
            if bad is not None:
                return bad
        return None
    if isinstance(value, (list, tuple)):
        for k, item in enumerate(value):
            bad = _first_bad(item, f"{where}[{k}]", undefined, nan_ok)
            if bad is not None:
                return bad
        return None
    if isinstance(value, np.ndarray):
        mask = (
            ~np.isfinite(value) & ~(np.isnan(value) & nan_ok) if value.dtype.kind in "fc" else None
        )
        if mask is not None and mask.any():
            index = tuple(int(i) for i in np.argwhere(mask)[0])
            return f"{where}{list(index)} = {value[index]!r}"
        return None
    if isinstance(value, (float, np.floating)):
        number = float(value)
        if math.isinf(number) or (math.isnan(number) and not nan_ok):
            return f"{where} = {number!r}"
    return None


def require_finite(value: Any, what: str, undefined: tuple[str, ...] = ()) -> None:
    """Raise if ``value`` (a number, an array, or nested dicts and lists of them) holds NaN or inf.

    Args:
        value: The result to check.
        what: What it is, for the message (e.g. ``"energy summary"``).
        undefined: Keys whose values may be NaN by definition (documented as "not defined", e.g. a
            relative change of a zero peak); infinity is refused there too.

    Raises:
        NonFiniteResultError: Naming the first non-finite entry (its key path and value).
    """
    bad = _first_bad(value, "", frozenset(undefined))
    if bad is not None:
        raise NonFiniteResultError(
            f"{what} is not finite ({bad.lstrip('.')}): "
            "the inputs are beyond what floating point can represent"
        )
