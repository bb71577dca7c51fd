"""The trot of the paper's energy study, seen from one leg (paper section 3.3).

Four identical legs, the diagonal pairs half a period apart; every leg cycle is a swing of T/2
followed by a stance of T/2 (duty factor 1/2). :class:`TrotSpec` holds the trot and gives the
leg cycle as a :class:`~leg_pin.motion.gait.GaitSpec`; the energy index
(:mod:`leg_pin.analysis.energy`) and the whole-robot trot (:mod:`leg_pin.quadruped.trot`) both
build on it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import TrotError
from .gait import DIRECTIONS, GaitSpec

#: The paper's stance load per leg (validation case, section 3.1) [N].
STANCE_LOAD_N = 1200.0
#: Legs in stance at every instant of a trot (the two diagonal pairs alternate).
STANCE_LEGS_TROT = 2
#: Walking period of the paper's energy study (section 3.3) [s].
PERIOD_S = 1.0


@dataclass(frozen=True)
class TrotSpec:
    """A trot of four identical legs, every leg with the same cycle (swing T/2, then stance T/2).

    Attributes:
        direction: "straight" (step along X) or "lateral" (step along Y).
        step_m: Step length lambda [m], > 0 (the body advances lambda per period; paper's lambda).
        lift_m: Lift height H of the swing foot [m], >= 0 (paper's H).
        period_s: Leg cycle period T [s], > 0 (swing T/2, stance T/2).
        load_n: Vertical ground force on a stance foot [N], > 0.
        height_m: Nominal stance height [m], > 0 (the foot path is centred on (0, 0, -height)).
        weight_n: Weight m g of robot and payload [N], > 0; None for STANCE_LEGS_TROT x load_n.
    """

    direction: str
    step_m: float
    lift_m: float
    period_s: float = PERIOD_S
    load_n: float = STANCE_LOAD_N
    height_m: float = 0.80
    weight_n: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.direction, str) or self.direction not in DIRECTIONS:
            raise TrotError(f"trot direction must be one of {sorted(DIRECTIONS)}, got {self.direction!r}")
        checks = [
            ("step_m", "step length lambda", "> 0 m (the distance L1 = lambda divides the index)", lambda v: v > 0),
            ("lift_m", "lift height H", ">= 0 m", lambda v: v >= 0),
            ("period_s", "walking period T", "> 0 s", lambda v: v > 0),
            ("load_n", "stance load", "> 0 N", lambda v: v > 0),
            ("height_m", "nominal stance height", "> 0 m", lambda v: v > 0),
        ]
        if self.weight_n is not None:
            checks.append(("weight_n", "weight m g", "> 0 N", lambda v: v > 0))
        for name, what, limit, ok in checks:
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
                raise TrotError(f"{what} ({name}) must be a number, got {value!r}")
            value = float(value)
            if not math.isfinite(value):
                raise TrotError(f"{what} ({name}) must be finite, got {value!r}")
            if not ok(value):
                raise TrotError(f"{what} ({name}) = {value!r} breaks the limit {name} {limit}")
            object.__setattr__(self, name, value)

    @property
    def weight(self) -> float:
        """m g [N] (explicit ``weight_n`` or STANCE_LEGS_TROT x load_n)."""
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
