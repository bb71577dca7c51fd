"""The limits docs/commands.md documents are the limits the commands take, option by option.

The commands' limits come from the parsers' own definitions: an option's argparse ``type`` made
by ``count(lo, hi, multiple)`` or ``number(bound, symbol)`` (:mod:`leg_pin.cli._values`) keeps
them as closure variables, read with :func:`inspect.getclosurevars`; an option checked later
(``design --budget``, ``--workers``) has them only in its help text. Each option's help must print
the range its parser holds, and docs/commands.md must document every ranged option of every
command with that range: ``--opt`` and ``--opt2`` followed by one range or several joined by
"or", each optionally qualified in parentheses; a qualifier naming commands (```study```) binds the
range to them, otherwise the documented ranges of an option must be the set its commands take.
"""

from __future__ import annotations

import argparse
import inspect
import re
from dataclasses import dataclass
from pathlib import Path

import pytest

from leg_pin.cli import build_parser
from leg_pin.cli.commands import COMMANDS

DOC = Path(__file__).resolve().parents[2] / "docs" / "commands.md"

#: A range as the parsers print it and the docs write it: "2..20001", "[0, 10]", "(0, 1e+06]".
_NUM = r"-?\d+(?:\.\d+)?(?:e[+-]?\d+)?"
_RANGE = rf"(?:(?P<lo>{_NUM})\.\.(?P<hi>{_NUM})|(?P<open>[\[(])(?P<ilo>{_NUM}), (?P<ihi>{_NUM})\])"
#: One documented alternative: "an even number in 2..20000 (`quadruped`)", "(0, 10] m (a trot)".
_KIND = r"(?:(?P<kind>an even number|a multiple of (?P<mult>\d+)) in )?"
_ALT = rf"{_KIND}{_RANGE}(?: [A-Za-z/]+)?(?: \((?P<qual>[^)]*)\))?"
_OPT = r"`(--[a-z][a-z-]*)`"
_ALTS = re.sub(r"\?P<\w+>", "?:", _ALT)  # the same without its named groups, to repeat it
_ENTRY = re.compile(
    rf"{_OPT}(?P<more>(?:(?:, | and )`--[a-z][a-z-]*`)*) (?P<alts>{_ALTS}(?: or {_ALTS})*)"
)


@dataclass(frozen=True)
class Limit:
    """A range of option values: [lo, hi] or (lo, hi], of multiples of ``multiple`` (1: any)."""

    lo: float
    hi: float
    lo_open: bool = False
    multiple: int = 1

    def __str__(self) -> str:
        of = f" (multiples of {self.multiple})" if self.multiple > 1 else ""
        return f"{'(' if self.lo_open else '['}{self.lo:g}, {self.hi:g}]{of}"


def _limit(match: re.Match, multiple: int = 1) -> Limit:
    if match["lo"] is not None:
        return Limit(float(match["lo"]), float(match["hi"]), False, multiple)
    return Limit(float(match["ilo"]), float(match["ihi"]), match["open"] == "(", multiple)


def _subparser(name: str) -> argparse.ArgumentParser:
    parser = build_parser(name)
    (subs,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return subs.choices[name]


def _from_type(action: argparse.Action) -> Limit | None:
    """The range the option's value parser holds (``count`` or ``number``), or None."""
    if not inspect.isfunction(action.type) or not action.type.__closure__:
        return None
    held = inspect.getclosurevars(action.type).nonlocals
    if {"lo", "hi", "multiple"} <= held.keys():
        return Limit(float(held["lo"]), float(held["hi"]), False, int(held["multiple"]))
    if "bound" in held:
        bound = held["bound"]
        return Limit(float(bound.lo), float(bound.hi), bool(bound.lo_open))
    return None


def _from_help(text: str) -> Limit | None:
    match = re.search(
        rf"(?:(?P<kind>an even number|a multiple of (?P<mult>\d+)).*?)?{_RANGE}", text
    )
    if match is None:
        return None
    return _limit(match, 2 if match["kind"] == "an even number" else int(match["mult"] or 1))


def command_limits() -> dict[tuple[str, str], Limit]:
    """(command, option) -> range, for every option of every command that has one.

    Raises:
        AssertionError: An option's help prints another range than its parser holds.
    """
    found: dict[tuple[str, str], Limit] = {}
    for name in COMMANDS:
        for action in _subparser(name)._actions:
            if not action.option_strings:
                continue
            option = max(action.option_strings, key=len)
            held, printed = _from_type(action), _from_help(action.help or "")
            if held is not None:
                assert printed == held, (
                    f"{name} {option}: --help prints {printed}, the parser takes {held}"
                )
            if held or printed:
                found[(name, option)] = held or printed  # type: ignore[assignment]
    return found


def documented_limits(text: str) -> list[tuple[str, Limit, frozenset[str]]]:
    """(option, range, commands it is bound to, empty: not bound) of every range the page
    documents."""
    flat = " ".join(text.split())
    out = []
    for entry in _ENTRY.finditer(flat):
        options = [entry[1], *re.findall(_OPT, entry["more"])]
        for alt in re.finditer(_ALT, entry["alts"]):
            multiple = 2 if alt["kind"] == "an even number" else int(alt["mult"] or 1)
            bound_to = frozenset(
                c for c in re.findall(r"`([a-z-]+)`", alt["qual"] or "") if c in COMMANDS
            )
            out.extend((option, _limit(alt, multiple), bound_to) for option in options)
    return out


@pytest.fixture(scope="module")
def limits() -> dict[tuple[str, str], Limit]:
    return command_limits()


def test_the_parsers_ranges_are_found(limits):
    assert limits[("quadruped", "--peak-instants")] == Limit(2, 20000, False, 2)
    assert limits[("study", "--peak-instants")] == Limit(2, 20001)
    assert limits[("gait", "--height")] == Limit(0, 10, True)
    assert limits[("design", "--budget")] == Limit(
        1, 100000
    )  # from its help: checked after parsing
    assert len(limits) >= 60


def test_every_documented_range_is_the_commands_range(limits):
    documented = documented_limits(DOC.read_text())
    assert len(documented) >= 25, "the page's limits were not found: has their wording changed?"
    by_option: dict[str, set[Limit]] = {}
    for option, limit, bound_to in documented:
        takes = {c: lim for (c, o), lim in limits.items() if o == option}
        assert takes, (
            f"docs/commands.md documents {option} {limit}, but no command has a ranged {option}"
        )
        for command in bound_to:
            assert takes.get(command) == limit, (
                f"docs: {command} {option} {limit}; --help: {takes.get(command)}"
            )
        by_option.setdefault(option, set()).add(limit)
    for option, documented_set in sorted(by_option.items()):
        taken = {lim for (c, o), lim in limits.items() if o == option}
        wrong = {
            f"{c}: {lim}"
            for (c, o), lim in limits.items()
            if o == option and lim not in documented_set
        }
        assert documented_set == taken, (
            f"{option}: docs/commands.md says {sorted(map(str, documented_set))}, "
            f"the commands take {sorted(map(str, taken))} (undocumented: {sorted(wrong)})"
        )


def test_every_ranged_option_is_documented(limits):
    documented = {option for option, _, _ in documented_limits(DOC.read_text())}
    missing = sorted(f"{c} {o} {lim}" for (c, o), lim in limits.items() if o not in documented)
    assert not missing, f"ranged options missing from docs/commands.md's limits: {missing}"
