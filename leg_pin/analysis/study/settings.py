"""The study's sweeps and resolutions (:class:`StudySettings`); defaults are the paper's figures."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ...hydraulics.spec import CylinderSpec
from ...model.params import LegParameters
from ..energy import DEFAULT_NODES, EnergyError


def _grid(start: float, stop: float, step: float) -> tuple[float, ...]:
    n = int(round((stop - start) / step))
    return tuple(round(start + k * step, 6) for k in range(n + 1))


@dataclass(frozen=True)
class StudySettings:
    """Sweeps and resolutions of the study (defaults: the paper's figures).

    Attributes:
        swing_s, stance_s: Durations of the Fig. 5 gaits [s] (the validation case: 1 s, 1 s).
        load_n: Stance load [N] (Fig. 5 and the trot).
        period_s: Trot period of the energy sweeps [s] (paper: 1 s).
        peak_samples: Equally spaced instants per Fig. 5 gait cycle, both ends included; touchdown
            must fall on the grid.
        energy_samples: Quadrature nodes per trot period (multiple of 8).
        fig5_straight_lift_m, fig5_straight_steps_m: Straight peak-force sweep [m].
        fig5_lateral_lift_m, fig5_lateral_steps_m: Lateral peak-force sweep [m].
        lift_test_lifts_m: Lifts of the lift-independence test [m].
        lift_test_straight_steps_m, lift_test_lateral_steps_m: Steps at which the lift is varied
            [m].
        fig6a_lift_m, fig6a_steps_m: Straight energy sweep over the step [m].
        fig6b_step_m, fig6b_lifts_m: Straight energy sweep over the lift [m].
        fig7a_lift_m, fig7a_steps_m: Lateral energy sweep over the step [m].
        fig7b_step_m, fig7b_lifts_m: Lateral energy sweep over the lift [m] (the paper's fixed
            step is not legible; 0.10 m, the validation step, is used).
        convergence: Also run the energy sweeps with twice the nodes and record the change.
        cylinder: Hydraulic cylinder and supply data; None (default): the leg parameters' own,
            ``params.hydraulics.cylinder`` (:meth:`cylinder_for`), so a parameter file with another
            bore or supply changes eta_hyd, the pressures and the flows.
    """

    swing_s: float = 1.0
    stance_s: float = 1.0
    load_n: float = 1200.0
    period_s: float = 1.0
    peak_samples: int = 1001
    energy_samples: int = DEFAULT_NODES
    fig5_straight_lift_m: float = 0.15
    fig5_straight_steps_m: tuple[float, ...] = _grid(0.1, 0.9, 0.1)
    fig5_lateral_lift_m: float = 0.20
    fig5_lateral_steps_m: tuple[float, ...] = _grid(0.05, 0.25, 0.025)
    lift_test_lifts_m: tuple[float, ...] = _grid(0.05, 0.30, 0.05)
    lift_test_straight_steps_m: tuple[float, ...] = (0.1, 0.5, 0.9)
    lift_test_lateral_steps_m: tuple[float, ...] = (0.05, 0.15, 0.25)
    fig6a_lift_m: float = 0.10
    fig6a_steps_m: tuple[float, ...] = _grid(0.1, 0.9, 0.1)
    fig6b_step_m: float = 0.60
    fig6b_lifts_m: tuple[float, ...] = _grid(0.05, 0.30, 0.05)
    fig7a_lift_m: float = 0.05
    fig7a_steps_m: tuple[float, ...] = _grid(0.05, 0.25, 0.025)
    fig7b_step_m: float = 0.10
    fig7b_lifts_m: tuple[float, ...] = _grid(0.05, 0.25, 0.025)
    convergence: bool = True
    cylinder: CylinderSpec | None = None

    def __post_init__(self) -> None:
        """Check the durations, load and resolutions.

        EnergyError names the bad value and its limit.
        """
        for name in ("swing_s", "stance_s", "period_s", "load_n"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise EnergyError(f"study setting {name} = {value!r} breaks the limit {name} > 0")
        n = self.peak_samples
        if isinstance(n, bool) or not isinstance(n, int) or n < 3:
            raise EnergyError(f"peak_samples must be an integer >= 3, got {n!r}")
        k = (n - 1) * self.swing_s / (self.swing_s + self.stance_s)
        if abs(k - round(k)) > 1e-9:
            raise EnergyError(
                f"peak_samples = {n}: touchdown t = {self.swing_s:g} s is not on the grid of {n} "
                f"instants over {self.swing_s + self.stance_s:g} s (need (peak_samples - 1) x "
                "swing / period to be an integer)"
            )
        if (
            isinstance(self.energy_samples, bool)
            or self.energy_samples % 8
            or self.energy_samples < 8
        ):
            raise EnergyError(
                f"energy_samples must be a positive multiple of 8, got {self.energy_samples!r}"
            )

    def cylinder_for(self, params: LegParameters) -> CylinderSpec:
        """The cylinder the study uses for a leg: :attr:`cylinder` if set, else the leg's own.

        Args:
            params: The leg parameters (their ``hydraulics.cylinder`` section).

        Returns:
            ``self.cylinder``, or ``params.hydraulics.cylinder`` when it is None.
        """
        return params.hydraulics.cylinder if self.cylinder is None else self.cylinder
