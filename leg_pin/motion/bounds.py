"""Documented bounds of the gait and trot numbers, and the one check that enforces them.

Every duration, length and load of a gait or trot must be a finite number inside a closed range
chosen so that every quantity derived from it (lambda / T0^2, the trot's energy, the forces) stays
a finite float: durations within [1e-3, 1e3] s (a thousandth of a second to a quarter of an hour:
no hydraulic leg steps faster or slower), lengths within [0, 10] m (ten times the packaged leg's
reach; the workspace check refuses what a given leg cannot reach), loads within [0, 1e6] N (a
hundred tonnes on one foot).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Shortest and longest swing or stance duration [s].
MIN_DURATION_S, MAX_DURATION_S = 1e-3, 1e3
#: Longest step length, lift height or stance height [m].
MAX_LENGTH_M = 10.0
#: Largest stance load (and, for a trot, weight per stance leg) [N].
MAX_LOAD_N = 1e6


@dataclass(frozen=True)
class Bound:
    """A closed or half-open range of one number.

    Attributes:
        lo: Lower limit (in the field's unit).
        hi: Upper limit (in the field's unit).
        unit: Unit shown in messages ("s", "m", "N").
        lo_open: True if ``lo`` itself is excluded (``lo < value``).
    """

    lo: float
    hi: float
    unit: str
    lo_open: bool = False

    def text(self, field: str) -> str:
        """The limit as text, e.g. ``0 < height_m <= 10 m``.

        Args:
            field: The field's name.

        Returns:
            The limit.
        """
        return f"{self.lo:g} {'<' if self.lo_open else '<='} {field} <= {self.hi:g} {self.unit}"

    def holds(self, value: float) -> bool:
        """Whether ``value`` is inside the range.

        Args:
            value: A finite number (in the field's unit).

        Returns:
            True inside.
        """
        above = value > self.lo if self.lo_open else value >= self.lo
        return above and value <= self.hi


def checked_number(
    value: object, field: str, what: str, bound: Bound, error: type[Exception]
) -> float:
    """``value`` as a float if it is a finite number inside ``bound``.

    Else raise ``error`` naming it.

    Args:
        value: The given value (in the field's unit).
        field: The field's name (e.g. ``swing_s``).
        what: What it is (e.g. ``swing duration T0``).
        bound: Its range.
        error: Exception class raised with the message.

    Returns:
        The value as a float.

    Raises:
        Exception: Of class ``error``: not a number, not finite or outside the range (value and
            limit named).
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise error(f"{what} ({field}) must be a number, got {value!r}")
    try:
        number = float(value)
    except OverflowError:  # an integer beyond the float range
        digits = int(int(value).bit_length() * math.log10(2.0)) + 1
        raise error(
            f"{what} ({field}) = an integer of about {digits} digits breaks the limit "
            f"{bound.text(field)}"
        ) from None
    if not math.isfinite(number):
        raise error(f"{what} ({field}) must be finite, got {number!r}")
    if not bound.holds(number):
        raise error(f"{what} ({field}) = {number!r} breaks the limit {bound.text(field)}")
    return number
