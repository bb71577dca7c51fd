"""Trot gait schedule: diagonal pairs, period T, swing T/2 then stance T/2 (paper section 3.3).

The pairs of :data:`leg_pin.quadruped.trot.PAIRS` alternate: lf + rh start their cycle (a swing of
T/2, then a stance of T/2) at the trot's start, rf + lh half a period later, so exactly one pair is
in stance at every instant. Before the trot starts every leg stands. The lift profile of the swing
is eq. 106 (:mod:`leg_pin.motion.gait`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import LegPinValueError
from ..model.quadruped_description import LEG_NAMES

#: Diagonal pairs (the trot of leg_pin.quadruped.trot): pair 0 swings first.
PAIRS = (("lf", "rh"), ("rf", "lh"))
#: Cycle offset of each leg in LEG_NAMES order, as a fraction of the period: 0 for pair 0, 1/2 for
#: pair 1.
LEG_OFFSET = np.array([0.0 if leg in PAIRS[0] else 0.5 for leg in LEG_NAMES])
_OFFSETS = tuple(float(x) for x in LEG_OFFSET)


@dataclass(frozen=True)
class LegPhase:
    """Where every leg is in its cycle at one instant (arrays in LEG_NAMES order).

    Attributes:
        stance: True for a leg in (scheduled) stance, (4,).
        phase_time_s: Time since the current phase (swing or stance) began, (4,) [s].
        phase_duration_s: Duration of the current phase, (4,) [s] (infinite while standing).
    """

    stance: np.ndarray
    phase_time_s: np.ndarray
    phase_duration_s: np.ndarray


@dataclass(frozen=True)
class TrotSchedule:
    """The trot's timing: stand until ``start_s``, trot at ``period_s``, stop at ``stop_s``.

    Attributes:
        period_s: Leg cycle period T [s] (swing T/2, then stance T/2).
        start_s: Instant the first pair lifts off [s].
        stop_s: Instant every leg stands again, a touchdown (:meth:`boundary_after`) [s]
            (infinite: never).
    """

    period_s: float
    start_s: float = 0.0
    stop_s: float = math.inf

    def __post_init__(self) -> None:
        """Check the period and the start.

        Raises:
            LegPinValueError: A period that is not a positive finite number, a start that is not
                finite, or a stop that is not a touchdown.
        """
        if not (np.isfinite(self.period_s) and self.period_s > 0.0):
            raise LegPinValueError(
                f"trot period = {self.period_s!r} s: must be a finite number > 0 s"
            )
        if not np.isfinite(self.start_s):  # before 0 s: a trot shifted by its step timing
            raise LegPinValueError(f"trot start = {self.start_s!r} s: must be a finite number")
        if math.isfinite(self.stop_s) and self.stop_s != self.boundary_after(self.stop_s):
            raise LegPinValueError(
                f"trot stop = {self.stop_s!r} s: must be a half-period boundary after the start "
                f"(a touchdown: start + k T/2, T = {self.period_s:g} s)"
            )

    def boundary_after(self, t_s: float) -> float:
        """The first half-period boundary (a pair's touchdown) at or after ``t_s`` [s].

        The start itself before it.
        """
        k = math.ceil((t_s - self.start_s) / self.swing_s - 1e-9)
        return self.start_s + max(k, 0) * self.swing_s

    @property
    def swing_s(self) -> float:
        """Swing duration T/2 [s]."""
        return 0.5 * self.period_s

    @property
    def stance_s(self) -> float:
        """Stance duration T/2 [s]."""
        return 0.5 * self.period_s

    def phase(self, t_s: float) -> LegPhase:
        """Every leg's phase at instant t.

        Args:
            t_s: Time [s].

        Returns:
            The :class:`LegPhase`. Before ``start_s`` every leg stands (stance, infinite duration);
            a leg of pair 1 stands until its own first lift-off, half a period later; from
            ``stop_s`` on (a touchdown) every leg stands again.
        """
        if t_s >= self.stop_s:
            return LegPhase(
                stance=np.ones(4, dtype=bool),
                phase_time_s=np.full(4, t_s - self.stop_s),
                phase_duration_s=np.full(4, math.inf),
            )
        # One leg at a time in plain floats (four legs: numpy's per-call overhead would dominate);
        # Python's float % is numpy's np.mod, so the phases are the same bits.
        stance, since, duration = [], [], []
        swing_s, cycles = self.swing_s, (t_s - self.start_s) / self.period_s
        for offset in _OFFSETS:
            cycle = cycles - offset  # cycles since the leg's first lift-off
            if cycle < 0.0:  # standing until its first lift-off
                stance.append(True)
                since.append(t_s)
                duration.append(math.inf)
                continue
            u = (cycle % 1.0) * self.period_s
            swing = u < swing_s
            stance.append(not swing)
            since.append(u if swing else u - swing_s)
            duration.append(swing_s)
        return LegPhase(
            stance=np.array(stance),
            phase_time_s=np.array(since),
            phase_duration_s=np.array(duration),
        )
