"""The ``leg-pin`` command line: ``leg-pin SUBCOMMAND ...`` or ``python -m leg_pin SUBCOMMAND ...``.

One error wrapper for every subcommand (:func:`main`):

* exit 0: done;
* exit 1: a failed check or a disagreement (the subcommand says which);
* exit 2: bad input (a :class:`~leg_pin.errors.LegPinError`, an unusable file, a usage error): one
  line ``leg-pin SUB: error: <message>`` on stderr, no traceback; a mistyped subcommand or option
  is named with the closest ones (``unknown subcommand 'wlak' (did you mean walk?)``);
* exit 130: interrupted (Ctrl-C, SIGINT): one line ``leg-pin SUB: interrupted``;
* exit 143: terminated (SIGTERM): one line ``leg-pin SUB: terminated``; likewise 129 ``hung up``
  (SIGHUP, the terminal closed) and 131 ``quit`` (SIGQUIT).

A missing runtime dependency (pinocchio, MuJoCo, ...) is bad input too: one line naming the
package and its install command (:mod:`leg_pin.cli._dependencies`). MuJoCo's warnings (an unstable
step, say) are printed as one ``leg-pin SUB: warning: MuJoCo: ...`` line each, never written to
``MUJOCO_LOG.TXT``.

On these signals the command unwinds (:mod:`leg_pin.cli._signals`): temporary files are
removed, worker processes and servers stopped, and each output is left as it was, or whole if
the signal came after it was written. The exit code is the signal's also when C code replaced the
exception the handler raised, or swallowed it (then for SIGTERM, SIGHUP and SIGQUIT: Ctrl-C is left
to the commands that stop on it by design); an error of bad input raised after the signal is
reported as that error. A signal the command inherited as ignored (``nohup``, a background job)
stays ignored.

An unexpected exception (a bug) still shows its traceback. The subcommands are listed in
:mod:`leg_pin.cli.commands`.
"""

from __future__ import annotations

import argparse
import difflib
import gc
import importlib
import importlib.metadata
import os
import re
import signal
import sys
import warnings
from collections.abc import Sequence
from types import ModuleType
from typing import NoReturn

from ..errors import LegPinError, LegPinValueError, MujocoWarning
from ._dependencies import missing_dependency_message
from ._signals import SIGNAL_WORDS, SIGNALS, CaughtSignal, Terminated, signals_unwind
from .commands import COMMANDS

PROG = "leg-pin"
#: Exit codes the wrapper itself returns (a subcommand returns 0 done or 1 failed check itself).
EXIT_BAD_INPUT = 2
#: Exit code after SIGTERM (128 + 15, as a shell reports a process killed by it).
EXIT_TERMINATED = 143
#: Least :func:`difflib.get_close_matches` ratio of a suggested subcommand.
COMMAND_CUTOFF = 0.6
#: Least ratio of a suggested option, its name compared without the leading ``--`` (which every
#: option shares). Above 0.64, so a former spelling (``--peak-samples``) is not answered with its
#: replacement (``--peak-instants``) but a typo (``--stpe``, ``--lfit``: 0.75) is.
OPTION_CUTOFF = 0.7


class UsageError(LegPinValueError):
    """The command line itself is wrong: an unknown option, a missing or malformed value."""


class _Parser(argparse.ArgumentParser):
    """An argument parser that raises :class:`UsageError` instead of printing usage and exiting."""

    def error(self, message: str) -> None:  # type: ignore[override]
        """Raise the usage error (the wrapper prints it as one line and exits 2).

        Args:
            message: argparse's description of the problem.
        """
        raise UsageError(message)


def version() -> str:
    """The installed ``leg_pin`` distribution's version (else ``leg_pin.__version__``, if any)."""
    try:
        return importlib.metadata.version("leg_pin")
    except importlib.metadata.PackageNotFoundError:
        return str(getattr(importlib.import_module("leg_pin"), "__version__", "unknown"))


class _Version(argparse.Action):
    """``--version``: print ``leg-pin <version>`` and exit 0 (the version looked up only then)."""

    def __init__(self, option_strings: Sequence[str], dest: str, **kwargs) -> None:
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        print(f"{PROG} {version()}")
        parser.exit()


def _selected(argv: Sequence[str]) -> str | None:
    """The subcommand named in ``argv`` (the first word that is not an option), if it is one."""
    for word in argv:
        if not word.startswith("-"):
            return word if word in COMMANDS else None
    return None


def _module(name: str) -> ModuleType:
    return importlib.import_module(COMMANDS[name][0])


def build_parser(selected: str | None = None) -> argparse.ArgumentParser:
    """The ``leg-pin`` parser; only the ``selected`` subcommand's options are added.

    Only that subcommand's module is imported.

    Args:
        selected: Subcommand whose options to add; ``None`` adds none (enough for ``--help``).

    Returns:
        The parser; a parsed namespace has ``command`` (the subcommand name).
    """
    parser = _Parser(
        prog=PROG,
        description="Models and analyses of the hydraulic serial-parallel hybrid quadruped leg.",
        epilog="exit codes: 0 done, 1 failed check or models disagree, 2 bad input, "
        "130 interrupted, 143 "
        "terminated. "
        "'leg-pin SUBCOMMAND --help' shows a subcommand's options.",
    )
    parser.add_argument("--version", action=_Version, help="print leg-pin's version and exit")
    sub = parser.add_subparsers(dest="command", metavar="SUBCOMMAND", parser_class=_Parser)
    for name, (_, summary) in COMMANDS.items():
        if name == selected:
            module = _module(name)
            child = sub.add_parser(
                name,
                help=summary,
                description=plain_text(module.__doc__ or ""),
                formatter_class=argparse.RawDescriptionHelpFormatter,
            )
            module.add_arguments(child)
        else:
            sub.add_parser(name, help=summary, add_help=False)
    return parser


#: reST roles in the commands' docstrings: ``:func:`~a.b.name```, ``:class:`a.B``` ...
_ROLE = re.compile(r":(?:func|class|mod|meth|attr|data|exc|obj):`~?([^`]+)`")


def plain_text(doc: str) -> str:
    """A docstring as a terminal shows it: reST's roles and literal quotes removed.

    ``:func:`~leg_pin.sim.walk.simulate_walk``` becomes ``simulate_walk`` (the ``~`` form keeps
    the last name, as Sphinx shows it), ``:mod:`leg_pin.sim``` becomes ``leg_pin.sim``, and
    ````--duration```` becomes ``--duration``; everything else is kept as written.

    Args:
        doc: The docstring.
    """

    def role(match: re.Match[str]) -> str:
        target = match.group(1)
        return target.rsplit(".", 1)[-1] if match.group(0).count("~") else target

    return _ROLE.sub(role, doc).replace("``", "")


def _did_you_mean(word: str, candidates: Sequence[str], cutoff: float) -> str:
    """`` (did you mean X or Y?)`` naming the candidates closest to ``word``, or ``""``."""
    matches = difflib.get_close_matches(word, candidates, n=3, cutoff=cutoff)
    return f" (did you mean {' or '.join(matches)}?)" if matches else ""


def _visible_options(parser: argparse.ArgumentParser, name: str | None) -> list[str]:
    """The ``--long`` options of the top level and of subcommand ``name`` shown in their help."""
    parsers = [parser]
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction) and name in action.choices:
            parsers.append(action.choices[name])
    return [
        option
        for each in parsers
        for action in each._actions
        if action.help is not argparse.SUPPRESS
        for option in action.option_strings
        if option.startswith("--")
    ]


def _option_suggestions(extras: Sequence[str], options: Sequence[str]) -> str:
    """The suggestions for the unknown ``--options`` among ``extras`` (argparse's leftovers)."""
    names = {option[2:]: option for option in options}
    unknown = [word.split("=", 1)[0] for word in extras if word.startswith("--") and word != "--"]
    found: dict[str, str] = {}
    for word in unknown:
        matches = difflib.get_close_matches(word[2:], list(names), n=3, cutoff=OPTION_CUTOFF)
        if matches:
            found[word] = " or ".join(names[match] for match in matches)
    if len(unknown) == 1 and found:
        return f" (did you mean {found[unknown[0]]}?)"
    parts = [f"{word}: did you mean {match}?" for word, match in found.items()]
    return f" ({'; '.join(parts)})" if parts else ""


def _parse(parser: argparse.ArgumentParser, argv: Sequence[str], name: str | None):
    """``parser.parse_args(argv)``, a mistyped subcommand or option named with the closest ones.

    Raises:
        UsageError: argparse's message (the suggestion appended to ``unrecognized arguments``), or
            ``unknown subcommand 'WORD' (did you mean ...?)`` when one is close.
    """
    try:
        args, extras = parser.parse_known_args(argv)
    except UsageError:
        word = next((w for w in argv if not w.startswith("-")), None)
        if name is None and word is not None:
            suggestion = _did_you_mean(word, list(COMMANDS), COMMAND_CUTOFF)
            if suggestion:
                raise UsageError(f"unknown subcommand {word!r}{suggestion}") from None
        raise
    if extras:
        suggestion = _option_suggestions(extras, _visible_options(parser, name))
        raise UsageError(f"unrecognized arguments: {' '.join(extras)}{suggestion}")
    return args


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


def _warning_printer(prog: str):
    """A ``warnings.showwarning`` printing MuJoCo's warnings as one line (others as Python does)."""
    default = warnings.showwarning

    def show(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, MujocoWarning):
            print(f"{prog}: warning: {_one_line(Warning(message))}", file=sys.stderr)
        else:
            default(message, category, filename, lineno, file, line)

    return show


def console_main(argv: Sequence[str] | None = None) -> NoReturn:
    """Entry point of ``leg-pin``, ``python -m leg_pin`` and ``scripts/*.py``: run, then exit.

    Once the subcommand has returned (its outputs complete, its clean-up done), SIGINT and SIGTERM
    are ignored while the interpreter shuts down: Python's finalisation would otherwise restore
    their default action, and a late signal would turn a finished run into a death by that signal.

    Args:
        argv: The arguments after the program name (default ``sys.argv[1:]``), the subcommand first.
    """
    # No command renders with MuJoCo (the viewer is meshcat's): without OpenGL its import skips the
    # window toolkit, whose version probe starts a second interpreter (about 0.15 s per command).
    os.environ.setdefault("MUJOCO_GL", "disable")
    code = main(argv)
    for sig in SIGNALS:
        signal.signal(sig, signal.SIG_IGN)
    # The objects left are freed by the process's end: the garbage collection at exit would walk
    # them all (about 0.1 s after a crosscheck) for nothing.
    gc.freeze()
    sys.exit(code)


def main(argv: Sequence[str] | None = None) -> int:
    """Run one ``leg-pin`` subcommand.

    Args:
        argv: The arguments after the program name (default ``sys.argv[1:]``), the subcommand first.

    Returns:
        The exit code: 0 done, 1 failed check or disagreement, 2 bad input, 130 interrupted, 143
            terminated.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    name = _selected(argv)
    prog = PROG if name is None else f"{PROG} {name}"
    caught = CaughtSignal()
    try:
        with signals_unwind(caught), warnings.catch_warnings():
            warnings.showwarning = _warning_printer(prog)
            parser = build_parser(name)
            args = _parse(parser, argv, name)
            if args.command is None:
                raise UsageError(f"give a subcommand: {', '.join(COMMANDS)} (see leg-pin --help)")
            code = int(_module(args.command).run(args))
    except BaseException as exc:
        signum = _signal_of(exc)
        if signum is None and not isinstance(exc, (LegPinError, OSError)):
            signum = (
                caught.signum
            )  # C code the signal landed in replaced its exception (an ImportError)
        if signum is not None:
            return _signal_exit(prog, signum)
        message = _bad_input_message(exc)
        if message is None:
            raise  # a bug (its traceback), or argparse's SystemExit
        print(f"{prog}: error: {message}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if caught.signum not in (None, signal.SIGINT) and code != 128 + caught.signum:
        # SIGTERM, SIGHUP or SIGQUIT whose exception was swallowed on the way (no command catches
        # them). Not Ctrl-C: a command may stop on it by design (view-motion --live exits 0, design
        # returns 130 with the results so far and its own line).
        return _signal_exit(prog, caught.signum)
    return code


def _signal_of(exc: BaseException) -> int | None:
    if isinstance(exc, KeyboardInterrupt):
        return int(signal.SIGINT)
    return exc.signum if isinstance(exc, Terminated) else None


def _signal_exit(prog: str, signum: int) -> int:
    print(f"{prog}: {SIGNAL_WORDS.get(signum, 'terminated')}", file=sys.stderr)
    return 128 + signum


def _bad_input_message(exc: BaseException) -> str | None:
    """The one line of an error that is the user's (bad input, a missing dependency), else None."""
    if isinstance(exc, (LegPinError, OSError)):
        return _one_line(exc)
    if isinstance(exc, ModuleNotFoundError):
        return missing_dependency_message(exc)
    return None
