"""One canonical text for every number the generated model files hold.

This keeps the files the same bytes on any machine.

The files are computed in floating point, and the last bits of a result depend on the platform: a
matrix product goes through the CPU's BLAS kernel (fused multiply-adds or not, another summation
order) and ``sin`` / ``atan2`` through the libm's build. A body that sits on the hip's axis is
``z = 5.18e-17`` m on one machine, ``5.55e-17`` or ``0.0`` on another; ``repr`` wrote all three, so
a regenerated file differed from the committed one by noise.

Rounding removes that noise. :func:`num` writes :data:`SIGNIFICANT_DIGITS` (13) significant digits
but no digit below the :data:`DECIMALS` (13th) decimal place, and every magnitude below
:data:`ZERO_BELOW` as ``0`` (never ``-0``). The noise is absolute (a few 1e-16 of the O(1) lengths
a result is computed from, amplified where an angle comes from a short arm), so the resolution is
absolute below 1: 1e-13 m or rad, three orders of magnitude above the noise, fine enough that the
loops of the parsed files close (measurements: docs/results.md#rounding-of-the-model-files-numbers).
A number whose exact value sits within the noise of a rounding boundary can still round either way.
:func:`same_meaning` compares two texts as their numbers mean: the same words, numbers equal to one
unit of the last place written, which is what ``generate-urdf --check`` asks, so a flipped last
digit is not drift.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable

from ..errors import ModelFileError

#: Significant digits of every number written ...
SIGNIFICANT_DIGITS = 13
#: ... and no digit below this place (an absolute resolution: 1e-13 m, rad, kg, kg m^2, N, s).
DECIMALS = 13
#: Magnitudes below this are written as 0.
ZERO_BELOW = 1e-12

#: The multiples of pi/2 up to a full turn, as floats: angles snapped to them are written in full,
#: so a rotation by a half or a quarter turn is exact after parsing (rounded, pi would tilt a body
#: by 2e-13 rad).
_RIGHT_ANGLES = frozenset(k * (0.5 * math.pi) for k in range(-4, 5) if k)

#: A decimal number standing alone: not part of a name (``rod_ji2``) or a version (``3.11.7``).
_NUMBER = re.compile(r"(?<![\w.\-])-?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?![\w.])")


def _decimals(x: float) -> int:
    """The decimal places :func:`num` keeps of a number ``|x| >= ZERO_BELOW``.

    Negative values round to tens, hundreds, ...
    """
    return min(SIGNIFICANT_DIGITS - 1 - math.floor(math.log10(abs(x))), DECIMALS)


def num(value: float) -> str:
    """The canonical text of a number.

    13 significant digits, none below 1e-13, 0 below 1e-12, no ``-0``.

    A multiple of pi/2 (exactly: an angle the writers snapped to it) is written in full. Any other
    number is rounded to its decimal places as Python rounds (correctly, the same on every
    machine) and written as the shortest text that reads back as that rounded number (``repr``),
    integers without ``.0``.

    Args:
        value: The number (any unit).

    Raises:
        ModelFileError: The number is not finite (no model file holds NaN or infinity).
    """
    x = float(value)
    if not math.isfinite(x):
        raise ModelFileError(f"cannot write the number {x!r} into a model file: it is not finite")
    if abs(x) < ZERO_BELOW:
        return "0"
    if x in _RIGHT_ANGLES:  # an exact multiple of pi/2 (a snapped angle) keeps every digit
        return repr(x)
    text = repr(round(x, _decimals(x)))
    return text.removesuffix(".0")


def vec(values: Iterable[float]) -> str:
    """Canonical numbers separated by single spaces (a URDF or MJCF vector attribute).

    Args:
        values: The numbers (any unit).
    """
    return " ".join(num(v) for v in values)


def _split(text: str) -> tuple[list[str], list[float]]:
    """The text around its numbers, and the numbers."""
    return _NUMBER.split(text), [float(m) for m in _NUMBER.findall(text)]


def _close(a: float, b: float) -> bool:
    """Equal to one unit of the last place :func:`num` writes.

    Both below :data:`ZERO_BELOW`: equal.
    """
    largest = max(abs(a), abs(b))
    if largest < ZERO_BELOW:
        return True
    return abs(a - b) <= 1.01 * 10.0 ** -_decimals(largest)


def same_meaning(a: str, b: str) -> bool:
    """Whether two generated texts mean the same.

    The same words, their numbers equal to the last digit written.

    A number that sits at a rounding boundary of the 12th digit can round either way on two
    machines; this comparison accepts that, and nothing larger.

    Args:
        a: One text.
        b: The other.
    """
    words_a, numbers_a = _split(a)
    words_b, numbers_b = _split(b)
    return words_a == words_b and all(
        _close(x, y) for x, y in zip(numbers_a, numbers_b, strict=True)
    )
