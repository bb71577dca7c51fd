"""Progress of a long computation on a stream, shown only once it lasts more than a second."""

from __future__ import annotations

import math
import sys
import time


class Progress:
    """Progress of a long computation on a stream (default stderr), shown once it lasts > 1 s.

    Args:
        label: What is being computed.
        total: Number of units.
        stream: Where to write (None: silent).
        delay_s: Nothing is shown before this much time has passed [s].
        interval_s: Smallest time between two lines [s].
    """

    def __init__(
        self,
        label: str,
        total: int,
        stream=sys.stderr,
        delay_s: float = 1.0,
        interval_s: float = 0.5,
    ):
        self.label, self.total, self.stream = label, max(int(total), 1), stream
        self.delay_s, self.interval_s = delay_s, interval_s
        self.start = time.perf_counter()
        self.last = -math.inf
        self.done = 0
        self.shown = False

    def advance(self, units: int = 1, note: str = "") -> None:
        self.done += units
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
        if self.stream is not None and self.shown and self.done < self.total:
            self.done = self.total
            print(
                f"{self.label}: done, {time.perf_counter() - self.start:.1f} s",
                file=self.stream,
                flush=True,
            )
