"""Progress of a long computation on a stream, shown only once it lasts more than a second.

On a terminal it is a tqdm bar in ``design``'s style (:func:`leg_pin._util.progress.progress_bar`);
on any other stream (a log file) one line per interval, ``label: 3/40 (note), 2.5 s``, and a closing
``label: done, ...`` when a shown stage ends before its last unit. The command line passes a stream
only when stderr is a terminal and ``--quiet`` is not given.
"""

from __future__ import annotations

import math
import sys
import time

from ..._util.progress import is_terminal, progress_bar


class Progress:
    """Progress of a long computation on a stream (default stderr), shown once it lasts > 1 s.

    Args:
        label: What is being computed.
        total: Number of units.
        stream: Where to write (None: silent); a terminal gets a tqdm bar, any other stream lines.
        delay_s: Nothing is shown before this much time has passed [s] (a bar's delay is
            :data:`leg_pin._util.progress.DELAY_S`).
        interval_s: Smallest time between two lines [s] (a bar redraws as tqdm does).
        unit: The units' name on a bar (a case: a gait, a trot, a parameter variant).
    """

    def __init__(
        self,
        label: str,
        total: int,
        stream=sys.stderr,
        delay_s: float = 1.0,
        interval_s: float = 0.5,
        unit: str = "case",
    ):
        self.label, self.total, self.stream = label, max(int(total), 1), stream
        self.delay_s, self.interval_s = delay_s, interval_s
        self.start = time.perf_counter()
        self.last = -math.inf
        self.done = 0
        self.shown = False
        self.bar = (
            progress_bar(self.total, unit, label, show=True, stream=stream)
            if stream is not None and is_terminal(stream)
            else None
        )

    def advance(self, units: int = 1, note: str = "") -> None:
        """Count ``units`` more done.

        Args:
            units: Units just finished.
            note: What they were (shown after the count).
        """
        self.done += units
        if self.bar is not None:
            if note:
                self.bar.set_postfix_str(note, refresh=False)
            self.bar.update(units)
            return
        now = time.perf_counter()
        elapsed = now - self.start
        if self.stream is None or elapsed < self.delay_s:
            return
        if now - self.last < self.interval_s and self.done < self.total:
            return
        self.last = now
        self.shown = True
        extra = f" ({note})" if note else ""
        print(
            f"{self.label}: {self.done}/{self.total}{extra}, {elapsed:.1f} s",
            file=self.stream,
            flush=True,
        )

    def finish(self) -> None:
        """End the stage: close the bar, or say ``done`` if lines were shown and units are left."""
        if self.bar is not None:
            self.bar.close()
            return
        if self.stream is not None and self.shown and self.done < self.total:
            self.done = self.total
            print(
                f"{self.label}: done, {time.perf_counter() - self.start:.1f} s",
                file=self.stream,
                flush=True,
            )
