"""SIGINT, SIGTERM, SIGHUP, SIGQUIT in a subcommand: unwind through every ``finally`` and ``with``.

While :func:`signals_unwind` is active, SIGINT raises ``KeyboardInterrupt`` and SIGTERM, SIGHUP
(the terminal closed) and SIGQUIT (Ctrl-backslash) raise :class:`Terminated` in the main thread, so
temporary files are removed, worker processes and servers are stopped on the way out; the command
line then prints one line and exits 128 + the signal's number (130, 143, 129, 131). After the
first signal all of them are ignored until the block ends, so a second Ctrl-C cannot interrupt the
clean-up. A process forked meanwhile (a pool worker) that receives one of the signals before
installing its own handlers exits at once with 128 + the signal's number.

The signal that arrived is also recorded (:class:`CaughtSignal`): the exception the handler raises
may reach the command line as another one, or not at all, when it lands inside C code that
replaces or swallows it (numpy's import, say, turns it into an ``ImportError``); the command line
(:func:`leg_pin.cli.main`) reports the recorded signal then.

A signal the process inherited as ignored stays ignored, as a well-kept Unix command does: under
``nohup`` SIGHUP is ignored, and a background job of a non-interactive shell (``leg-pin ... &``)
ignores SIGINT and SIGQUIT, so that Ctrl-C in the terminal or closing it does not stop the job.
"""

from __future__ import annotations

import _thread
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

from .._util.atomic import WriteInterrupted

SIGNALS = (signal.SIGTERM, signal.SIGINT, signal.SIGHUP, signal.SIGQUIT)
#: What the command line prints for each signal (``leg-pin SUB: <word>``).
SIGNAL_WORDS: dict[int, str] = {
    signal.SIGTERM: "terminated",
    signal.SIGINT: "interrupted",
    signal.SIGHUP: "hung up",
    signal.SIGQUIT: "quit",
}


class Interrupted(KeyboardInterrupt):
    """Ctrl-C (SIGINT) turned into an exception: a ``KeyboardInterrupt``, caught as one everywhere.

    A subclass rather than ``KeyboardInterrupt`` itself: CPython 3.11 remembers a bare
    ``KeyboardInterrupt`` raised inside code run by ``exec`` (a dataclass being built while a
    module is imported) even when it is handled, and then ends the finished process by SIGINT at
    exit instead of with the exit code 130 the command returned; it checks the exact type only.
    """


class Terminated(BaseException):  # noqa: N818 (named like KeyboardInterrupt, which it mirrors)
    """SIGTERM, SIGHUP or SIGQUIT arrived.

    A BaseException like KeyboardInterrupt: ``except Exception`` lets it by.

    Attributes:
        signum: The signal's number.
    """

    def __init__(self, signum: int) -> None:
        """Record the signal.

        Args:
            signum: The signal's number.
        """
        super().__init__(f"signal {signum}")
        self.signum = signum


@dataclass
class CaughtSignal:
    """The first signal :func:`signals_unwind` turned into an exception.

    Attributes:
        signum: Its number (None: none arrived).
    """

    signum: int | None = None


def _send_later(pid: int, signum: int) -> None:
    """Send ``signum`` to ``pid`` a moment from now (run in a helper thread)."""
    time.sleep(0.001)  # the main thread leaves the callback the first delivery interrupted
    os.kill(pid, signum)


def _unraisable_hook(
    owner: int, handler: Callable[[int, object], None], fallback: Callable[[Any], object]
):
    """A ``sys.unraisablehook`` for the signals' exceptions that landed where nothing can raise.

    Python runs a signal handler between any two bytecodes of the main thread, also inside a weakref
    callback or a ``__del__`` (the import system's module-lock callback, say). The exception raised
    there cannot leave it: Python would print it as "Exception ignored in ..." with a traceback and
    carry on as if no signal had come. Instead the hook prints nothing and delivers the signal again
    from a helper thread, so that it is raised where the main thread is once the callback returned.
    A write's interruption (:mod:`leg_pin._util.atomic`) needs no second delivery: the write hands
    its signal on when it ends. Anything else goes to ``fallback``, the hook in place before.
    """

    def hook(info: Any) -> None:
        exc = info.exc_value
        if isinstance(exc, (Interrupted, Terminated)) and os.getpid() == owner:
            signum = int(signal.SIGINT) if isinstance(exc, Interrupted) else exc.signum
            signal.signal(signum, handler)  # the first delivery had set every signal to SIG_IGN
            _thread.start_new_thread(_send_later, (owner, signum))
            return
        if not isinstance(exc, WriteInterrupted):
            fallback(info)

    return hook


@contextmanager
def signals_unwind(caught: CaughtSignal | None = None) -> Iterator[None]:
    """Turn SIGINT into ``KeyboardInterrupt``, the other :data:`SIGNALS` into :class:`Terminated`.

    Main thread only; a signal ignored on entry is left ignored. A signal whose exception landed in
    a callback that cannot raise is delivered again (:func:`_unraisable_hook`).

    Args:
        caught: Where the first signal's number is recorded (before its exception is raised).

    Yields:
        Nothing; the previous handlers (and ``sys.unraisablehook``) are restored on exit.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    owner = os.getpid()

    def handler(signum: int, frame: object) -> None:
        if os.getpid() != owner:  # a forked child that has not set its own handlers yet
            os._exit(128 + signum)
        for sig in SIGNALS:
            signal.signal(sig, signal.SIG_IGN)
        if caught is not None:
            caught.signum = signum
        if signum == signal.SIGINT:
            raise Interrupted
        raise Terminated(signum)

    previous_hook = sys.unraisablehook
    sys.unraisablehook = _unraisable_hook(owner, handler, previous_hook)
    previous = {
        sig: signal.signal(sig, handler)
        for sig in SIGNALS
        if signal.getsignal(sig) is not signal.SIG_IGN
    }
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)
        sys.unraisablehook = previous_hook
