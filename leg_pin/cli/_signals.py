"""SIGTERM and SIGINT during a subcommand: unwind through every ``finally`` and ``with`` block.

While :func:`signals_unwind` is active, SIGTERM raises :class:`Terminated` and SIGINT raises
``KeyboardInterrupt`` in the main thread, so temporary files are removed, worker processes and
servers are stopped on the way out; the command line then prints one line and exits 128 + the
signal's number. After the first signal both are ignored until the block ends, so a second Ctrl-C
cannot interrupt the clean-up. A process forked meanwhile (a pool worker) that receives one of the
signals before installing its own handlers exits at once with 128 + the signal's number.
"""

from __future__ import annotations

import os
import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager

SIGNALS = (signal.SIGTERM, signal.SIGINT)


class Terminated(BaseException):  # noqa: N818 (named like KeyboardInterrupt, which it mirrors)
    """SIGTERM arrived (a BaseException, like KeyboardInterrupt, so ``except Exception`` lets it through).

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


@contextmanager
def signals_unwind() -> Iterator[None]:
    """Turn SIGTERM into :class:`Terminated` and SIGINT into ``KeyboardInterrupt`` (main thread only).

    Yields:
        Nothing; the previous handlers are restored on exit.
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
        if signum == signal.SIGINT:
            raise KeyboardInterrupt
        raise Terminated(signum)

    previous = {sig: signal.signal(sig, handler) for sig in SIGNALS}
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)
