"""Option values: bounded numbers and counts (a usage error names the limit)."""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable

from ..motion.bounds import Bound

Parser = argparse.ArgumentParser | argparse._ArgumentGroup


def finite_numbers(text: str) -> tuple[float, ...]:
    """The comma-separated numbers of ``text``; () when one does not parse or is not finite.

    The caller checks how many there are and says what it wanted in its own usage error.

    Args:
        text: An option's value, e.g. ``1000,0.1,2``.
    """
    try:
        values = tuple(float(part) for part in text.split(","))
    except ValueError:
        return ()
    return values if all(math.isfinite(v) for v in values) else ()


def count(lo: int, hi: int, multiple: int = 1) -> Callable[[str], int]:
    """An argparse ``type``: an integer in [lo, hi], multiple of ``multiple``, else a usage error.

    Args:
        lo: Smallest accepted value.
        hi: Largest accepted value (the documented bound on the work a command does).
        multiple: Accepted values are multiples of this.

    Returns:
        The parser of one option value; argparse names the option in its error.
    """

    def parse(text: str) -> int:
        value = int(
            text
        )  # a ValueError reads "invalid int value: '...'" (argparse uses this function's name)
        if not lo <= value <= hi or value % multiple:
            of = f", a multiple of {multiple}" if multiple > 1 else ""
            raise argparse.ArgumentTypeError(f"{value} breaks the limit {lo} <= N <= {hi}{of}")
        return value

    parse.__name__ = "int"
    return parse


def number(bound: Bound, symbol: str) -> Callable[[str], float]:
    """An argparse ``type``: a finite float inside ``bound``, else a usage error naming the limit.

    Args:
        bound: The documented range (and unit).
        symbol: The quantity's name in the message (the library field, e.g. ``swing_s``).

    Returns:
        The parser of one option value.
    """

    def parse(text: str) -> float:
        value = float(text)  # a ValueError reads "invalid float value: '...'"
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{text!r} is not finite (limit {bound.text(symbol)})")
        if not bound.holds(value):
            raise argparse.ArgumentTypeError(f"{value!r} breaks the limit {bound.text(symbol)}")
        return value

    parse.__name__ = "float"
    return parse


def bound_range(bound: Bound) -> str:
    """A bound as an interval for a help text, e.g. ``(0, 10]``.

    Args:
        bound: The documented range.
    """
    return f"{'(' if bound.lo_open else '['}{bound.lo:g}, {bound.hi:g}]"
