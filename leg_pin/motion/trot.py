"""The trot of the paper's energy study, seen from one leg (paper section 3.3).

Four identical legs, the diagonal pairs half a period apart; every leg cycle is a swing of T/2
followed by a stance of T/2 (duty factor 1/2). :class:`TrotSpec` holds the trot and gives the
leg cycle as a :class:`~leg_pin.motion.gait.GaitSpec`; the energy index
(:mod:`leg_pin.analysis.energy`) and the whole-robot trot (:mod:`leg_pin.quadruped.trot`) both
build on it.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import TrotError
from .bounds import MAX_DURATION_S, MAX_LENGTH_M, MAX_LOAD_N, MIN_DURATION_S, Bound, checked_number
from .gait import DIRECTIONS, GaitSpec

#: The paper's stance load per leg (validation case, section 3.1) [N].
STANCE_LOAD_N = 1200.0
#: Legs in stance at every instant of a trot (the two diagonal pairs alternate).
STANCE_LEGS_TROT = 2
#: Walking period of the paper's energy study (section 3.3) [s].
PERIOD_S = 1.0
#: Largest weight m g of robot and payload [N]: four legs at the largest stance load.
MAX_WEIGHT_N = 4.0 * MAX_LOAD_N
#: TrotSpec field -> (what it is, its documented range); the period's range keeps its halves (the
#: swing and the stance) within the gait's duration range [1e-3, 1e3] s.
TROT_BOUNDS = {
    "step_m": ("step length lambda", Bound(0.0, MAX_LENGTH_M, "m", lo_open=True)),
    "lift_m": ("lift height H", Bound(0.0, MAX_LENGTH_M, "m")),
    "period_s": ("walking period T", Bound(2.0 * MIN_DURATION_S, 2.0 * MAX_DURATION_S, "s")),
    "load_n": ("stance load", Bound(0.0, MAX_LOAD_N, "N", lo_open=True)),
    "height_m": ("nominal stance height", Bound(0.0, MAX_LENGTH_M, "m", lo_open=True)),
}


@dataclass(frozen=True)
class TrotSpec:
    """A trot of four identical legs, every leg with the same cycle (swing T/2, then stance T/2).

    Attributes:
        direction: "straight" (step along X) or "lateral" (step along Y).
        step_m: Step length lambda [m], in (0, 10] (the body advances lambda per period; paper's
            lambda).
        lift_m: Lift height H of the swing foot [m], in [0, 10] (paper's H).
        period_s: Leg cycle period T [s], in [2e-3, 2e3] (swing T/2, stance T/2).
        load_n: Vertical ground force on a stance foot [N], in (0, 1e6].
        height_m: Nominal stance height [m], in (0, 10] (the foot path is centred on (0, 0,
            -height)).
        weight_n: Weight m g of robot and payload [N], in (0, 4e6]; None for STANCE_LEGS_TROT x
            load_n.

    Raises:
        TrotError: A field that is not a finite number inside its range (:data:`TROT_BOUNDS`), named
            with its value and the limit.
    """

    direction: str
    step_m: float
    lift_m: float
    period_s: float = PERIOD_S
    load_n: float = STANCE_LOAD_N
    height_m: float = 0.80
    weight_n: float | None = None

    def __post_init__(self) -> None:
        """Validate every field, naming the bad value and the limit it breaks.

        Raises:
            TrotError: A field outside its documented range.
        """
        if not isinstance(self.direction, str) or self.direction not in DIRECTIONS:
            raise TrotError(
                f"trot direction must be one of {sorted(DIRECTIONS)}, got {self.direction!r}"
            )
        bounds = dict(TROT_BOUNDS)
        if self.weight_n is not None:
            bounds["weight_n"] = ("weight m g", Bound(0.0, MAX_WEIGHT_N, "N", lo_open=True))
        for name, (what, bound) in bounds.items():
            object.__setattr__(
                self, name, checked_number(getattr(self, name), name, what, bound, TrotError)
            )
        if not self.weight * self.distance_m > 0.0:  # both > 0, but their product can underflow
            raise TrotError(
                f"weight m g = {self.weight!r} N times step length lambda = {self.distance_m!r} m "
                "underflows to 0: the energy index divides by it (use values that are not both "
                "tiny)"
            )

    @property
    def weight(self) -> float:
        """M g [N] (explicit ``weight_n`` or STANCE_LEGS_TROT x load_n)."""
        return self.weight_n if self.weight_n is not None else STANCE_LEGS_TROT * self.load_n

    @property
    def distance_m(self) -> float:
        """Distance the body travels in one period, L1 = lambda [m]."""
        return self.step_m

    def gait(self) -> GaitSpec:
        """The leg cycle: swing T/2 then stance T/2."""
        half = 0.5 * self.period_s
        return GaitSpec(
            direction=self.direction,
            step_m=self.step_m,
            lift_m=self.lift_m,
            swing_s=half,
            stance_s=half,
            load_n=self.load_n,
            height_m=self.height_m,
        )
