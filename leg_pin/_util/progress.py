"""Progress bars of the long runs: one tqdm bar on stderr in ``design``'s style, on a terminal only.

``leg-pin design`` set the style: ``design:  42%|████▏     | 201/480 [00:31<00:43, 6.41design/s]``,
written to stderr, drawn only once the run has lasted :data:`DELAY_S` (a quick run shows nothing)
and never when stderr is not a terminal (a log file, a pipe, a test) nor with ``--quiet``: the
output of a command is the same with or without a bar. :func:`progress_bar` makes such a bar;
a run in simulated time counts seconds (``walk:  30%|███       | 3.60/12.0 [00:05<00:09,
0.71s/s]``: simulated seconds, and simulated seconds per wall-clock second).

A simulation whose function takes no progress callback reports its simulated time through
:func:`simulated_time`, which calls whatever :func:`reporting_simulated_time` installed for the
block that runs it (a :class:`~contextvars.ContextVar`: nothing at all when no one listens).

:func:`ending_bars` closes the bars a library function left open when Ctrl-C stopped it, so
that the command's last line starts a line of its own.

No bar starts tqdm's monitor thread (it tunes how often a bar whose updates are rare redraws):
a process that forks workers with a bar open (the sensitivity study's pool) copies no thread.
"""

from __future__ import annotations

import functools
import os
import sys
import weakref
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import TYPE_CHECKING, Any, TextIO

if TYPE_CHECKING:
    from tqdm import tqdm

#: A bar is drawn only once its run has lasted this long [s] (``design``'s delay).
DELAY_S = 1.0

#: The bars drawn and not yet garbage-collected (closed or not), for :func:`ending_bars`.
_DRAWN: weakref.WeakSet = weakref.WeakSet()
#: Who listens to :func:`simulated_time` in the running context (None: no one).
_LISTENER: ContextVar[Callable[[float], None] | None] = ContextVar(
    "leg_pin_simulated_time", default=None
)


def is_terminal(stream: TextIO | None = None) -> bool:
    """Whether ``stream`` (default: the current ``sys.stderr``) is a terminal.

    Args:
        stream: The stream a bar would be drawn on; a closed or detached one is no terminal.
    """
    stream = sys.stderr if stream is None else stream
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError, OSError):
        return False


@functools.cache
def _bar_class() -> type[tqdm]:
    """The bar's class: tqdm's without its monitor thread (imported when first used)."""
    from tqdm import tqdm

    class _Bar(tqdm):
        monitor_interval = 0
        drawn = False  # whether anything was drawn

        def display(self, *args: Any, **kwargs: Any) -> Any:
            self.drawn = True
            return super().display(*args, **kwargs)

        def close(self) -> None:
            # a bar stopped while it was being drawn (Ctrl-C) looks never drawn to tqdm, which
            # would then leave its line unended: the command's last line would follow on it
            if self.drawn and not self.disable:
                self.last_print_t = max(self.last_print_t, self.start_t + (self.delay or 0.0))
            super().close()

    return _Bar


def progress_bar(
    total: float,
    unit: str,
    desc: str,
    *,
    show: bool | None = None,
    stream: TextIO | None = None,
    seconds: bool = False,
) -> tqdm:
    """A tqdm bar in ``design``'s style: on stderr, after :data:`DELAY_S`, on a terminal only.

    Close it (``with`` or ``close()``, also on an exception): the terminal's line is then ended.

    Args:
        total: Units of the whole run (designs, sweep points, simulated seconds [s]).
        unit: Their name (``"design"``, ``"s"``).
        desc: The run's name, before the bar (``"walk"``).
        show: Draw the bar; None: if ``stream`` is a terminal (:func:`is_terminal`).
        stream: Where to draw it (default: the current ``sys.stderr``).
        seconds: The units are simulated seconds: counts are shown with three significant
            digits (``3.60/12.0``) instead of as Python prints the floats.
    """
    stream = sys.stderr if stream is None else stream
    shown = is_terminal(stream) if show is None else bool(show)
    size = _unsized(stream) if shown else {}
    bar = _bar_class()(
        total=total,
        unit=unit,
        desc=desc,
        file=stream,
        delay=DELAY_S,
        disable=not shown,
        unit_scale=seconds,
        ncols=size.get("ncols"),
        nrows=size.get("nrows"),
    )
    if shown:
        _DRAWN.add(bar)
    return bar


def _unsized(stream: TextIO) -> dict[str, int]:
    """The width and height tqdm gets for a terminal that reports a size of 0 x 0 (else none).

    A pseudo-terminal nobody sized (``script``, some CI runners) reports 0 rows and 0 columns, and
    tqdm then draws nothing (every bar would lie below its last row): it gets 80 x 24.
    """
    try:
        size = os.get_terminal_size(stream.fileno())
    except (AttributeError, ValueError, OSError):
        return {}
    return {} if size.columns and size.lines else {"ncols": 80, "nrows": 24}


def seconds_reporter(bar: tqdm, offset_s: float = 0.0) -> Callable[[float], None]:
    """A progress callback moving a bar of simulated seconds to ``offset_s + t`` [s].

    The bar never goes back nor past its total (a run's last step may overshoot it by a step). Its
    clock starts at the first call (when the bar has counted nothing yet): the time spent loading
    the model counts neither in the delay before it is drawn nor in its rate, which is then the
    simulation's real-time factor.

    Args:
        bar: A bar of :func:`progress_bar` counting simulated seconds.
        offset_s: Simulated time before the run that calls back (an earlier stage) [s].
    """
    total = float(bar.total or 0.0)

    def report(t_s: float) -> None:
        if not bar.n:
            bar.unpause()  # the clock from now on
        reached = min(offset_s + t_s, total)
        if reached > bar.n:
            bar.update(reached - bar.n)

    return report


@contextmanager
def ending_bars() -> Iterator[None]:
    """Close the bars still open when the block ends by an exception, then let it go on.

    A bar a library function opened and could not close (Ctrl-C in the middle of its stage) would
    leave the terminal's line unfinished: the command's last line (``leg-pin SUB: interrupted``)
    would be printed after the bar, on the same line.

    Yields:
        Nothing.
    """
    try:
        yield
    except BaseException:
        for bar in list(_DRAWN):
            bar.close()  # a bar closed already does nothing
        raise


@contextmanager
def reporting_simulated_time(listener: Callable[[float], None]) -> Iterator[None]:
    """Call ``listener`` with the simulated time each :func:`simulated_time` reports in the block.

    Args:
        listener: Called with the simulated time [s] of the running simulation.

    Yields:
        Nothing; the previous listener (if any) is back after the block.
    """
    token = _LISTENER.set(listener)
    try:
        yield
    finally:
        _LISTENER.reset(token)


def simulated_time(t_s: float) -> None:
    """Report that the running simulation has reached ``t_s``; nothing when no one listens.

    Args:
        t_s: Simulated time from the start of the simulation (or of its stage) [s].
    """
    listener = _LISTENER.get()
    if listener is not None:
        listener(t_s)
