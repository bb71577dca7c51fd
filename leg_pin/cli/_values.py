"""Option values: bounded numbers and counts (a usage error names the limit), and deprecated spellings.

A deprecated spelling (``--samples`` for ``--instants``, say) still works for a while: it stores
into the option it stands for and prints one ``leg-pin SUB: warning:`` line naming that option
and saying the spelling will be removed; its ``--help`` line says the same.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable, Sequence
from typing import Any

from ..motion._bounds import Bound

Parser = argparse.ArgumentParser | argparse._ArgumentGroup


def count(lo: int, hi: int, multiple: int = 1) -> Callable[[str], int]:
    """An argparse ``type``: an integer in [lo, hi] (and a multiple of ``multiple``), else a usage error.

    Args:
        lo: Smallest accepted value.
        hi: Largest accepted value (the documented bound on the work a command does).
        multiple: Accepted values are multiples of this.

    Returns:
        The parser of one option value; argparse names the option in its error.
    """

    def parse(text: str) -> int:
        value = int(text)  # a ValueError reads "invalid int value: '...'" (argparse uses this function's name)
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


class _DeprecatedSpelling(argparse.Action):
    """Store into the option this spelling stands for, after one warning line on stderr."""

    def __init__(self, option_strings: Sequence[str], dest: str, *, means: str, **kwargs: Any) -> None:
        super().__init__(option_strings, dest, **kwargs)
        self.means = means

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: Any,
        option_string: str | None = None,
    ) -> None:
        warned = vars(namespace).setdefault("_deprecated_warned", set())
        if option_string not in warned:
            warned.add(option_string)
            print(
                f"{parser.prog}: warning: {option_string} is deprecated and will be removed: it means "
                f"{self.means}, use that",
                file=sys.stderr,
            )
        setattr(namespace, self.dest, values)


def add_deprecated_spelling(parser: Parser, spelling: str, means: str, dest: str, type: Callable[[str], Any]) -> None:
    """Add a former spelling of an option, kept working for a while (see the module docstring).

    Args:
        parser: An ``argparse`` parser or argument group.
        spelling: The former option (``"--samples"``).
        means: The option it stands for (``"--instants"``), whose help and default apply.
        dest: That option's ``dest``.
        type: That option's value parser (its limit applies to the spelling too).
    """
    parser.add_argument(
        spelling,
        dest=dest,
        type=type,
        default=argparse.SUPPRESS,  # the real option's default stands
        metavar="N",
        action=_DeprecatedSpelling,
        means=means,
        help=f"deprecated, will be removed: the same as {means} (prints a warning)",
    )
