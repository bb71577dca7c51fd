"""What the study computes: peak points, energy points, sweeps of them, and one run's results."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ...model.params import LegParameters
from ...motion.gait import GaitSpec
from ..energy import PointFailure, TrotSpec
from ..energy.hydraulics import HydraulicSummary
from .criteria import TOUCHDOWN_RTOL, ZERO_FORCE_RTOL
from .settings import StudySettings


@dataclass(frozen=True)
class PeakPoint:
    """Peak forces of one gait cycle (per cylinder: upper, lower, swing).

    Attributes:
        spec: The gait.
        peak_n: Peak |tau| over the cycle, (3,) [N].
        peak_time_s: When it occurs, (3,) [s].
        peak_in_stance: Whether that instant is in stance, (3,).
        peak_stance_fraction: (t - T0)/Ts of the peak (0 = touchdown, 1 = lift-off; < 0 in swing),
            (3,).
        touchdown_n: |tau| at the touchdown instant (stance side), (3,) [N].
        liftoff_n: |tau| at the end of stance, (3,) [N].
        swing_peak_n: Peak |tau| in the swing phase, (3,) [N].
        stance_min_n: Smallest |tau| in stance, (3,) [N].
        hydraulics: Pressures, margins, flows along the cycle.
        series: (t, tau, ldot) arrays of the cycle, kept for figures (None in light results).
    """

    spec: GaitSpec
    peak_n: np.ndarray
    peak_time_s: np.ndarray
    peak_in_stance: np.ndarray
    peak_stance_fraction: np.ndarray
    touchdown_n: np.ndarray
    liftoff_n: np.ndarray
    swing_peak_n: np.ndarray
    stance_min_n: np.ndarray
    hydraulics: HydraulicSummary
    series: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None

    @property
    def carries_force(self) -> np.ndarray:
        """Cylinders whose force is not identically ~0, (3,)."""
        return self.peak_n > ZERO_FORCE_RTOL * self.spec.load_n

    @property
    def at_touchdown(self) -> np.ndarray:
        """Touchdown value within TOUCHDOWN_RTOL of the peak, (3,)."""
        return self.touchdown_n >= (1.0 - TOUCHDOWN_RTOL) * self.peak_n

    def peak_event(self, j: int) -> str:
        """Where cylinder j's peak sample is.

        One of "touchdown", "lift-off", "stance interior", "swing" or "no force".
        """
        if not self.carries_force[j]:
            return "no force"
        fraction = self.peak_stance_fraction[j]
        if abs(fraction) < 1e-9:
            return "touchdown"
        if abs(fraction - 1.0) < 1e-9:
            return "lift-off"
        return "stance interior" if self.peak_in_stance[j] else "swing"


@dataclass(frozen=True)
class Sweep:
    """One sweep: a parameter varied, the others fixed.

    Attributes:
        name: Identifier ("fig5_straight", "6a", ...).
        direction: "straight" or "lateral".
        variable: "step_m" or "lift_m" (the swept quantity).
        values: The swept values [m].
        fixed: The other of step/lift, held fixed [m].
        points: Per value, a PeakPoint / EnergyPoint, or a PointFailure.
    """

    name: str
    direction: str
    variable: str
    values: tuple[float, ...]
    fixed: float
    points: tuple

    def ok(self):
        """(values, points) of the points that could be evaluated."""
        pairs = [
            (v, p)
            for v, p in zip(self.values, self.points, strict=True)
            if not isinstance(p, PointFailure)
        ]
        return np.array([v for v, _ in pairs]), [p for _, p in pairs]

    def failures(self) -> list[tuple[float, PointFailure]]:
        """(value, failure) of the points that could not be evaluated."""
        return [
            (v, p)
            for v, p in zip(self.values, self.points, strict=True)
            if isinstance(p, PointFailure)
        ]


@dataclass(frozen=True)
class EnergyPoint:
    """Energy index of one trot, mechanical and hydraulic (one leg's integrals per cylinder).

    Attributes:
        trot: The trot.
        eta_abs: eta with |tau ldot| [-] (eq. 107-108, no recovery).
        eta_signed: eta with tau ldot [-].
        leg_abs_J: int |tau ldot| dt, one leg, (3,) [J].
        leg_signed_J: int tau ldot dt, one leg, (3,) [J].
        leg_abs_stance_J: Stance part of leg_abs_J, (3,) [J].
        ground_work_J: Work of the ground on one foot per period [J].
        supply_J: int p_s Q dt, one leg, (3,) [J].
        eta_hydraulic: Hydraulic index, 4 legs' supply energy / (m g L1) [-].
        robot_peak_flow_m3_s: Peak supply flow of the four legs in trot [m^3/s].
        samples: Quadrature nodes per period.
    """

    trot: TrotSpec
    eta_abs: float
    eta_signed: float
    leg_abs_J: np.ndarray
    leg_signed_J: np.ndarray
    leg_abs_stance_J: np.ndarray
    ground_work_J: float
    supply_J: np.ndarray
    eta_hydraulic: float
    robot_peak_flow_m3_s: float
    samples: int

    @property
    def leg_negative_J(self) -> np.ndarray:
        """Work absorbed by each cylinder (driven backwards), (|.| - signed)/2, (3,) [J]."""
        return 0.5 * (self.leg_abs_J - self.leg_signed_J)


@dataclass(frozen=True)
class StudyResults:
    """Everything the study computed for one parameter set.

    Attributes:
        label: Name of the parameter set ("baseline", "l7 x0.9", ...).
        params: The parameters.
        settings: The sweeps and resolutions.
        model: "hand" or "pinocchio".
        peak_sweeps: Fig. 5 sweeps and the lift-independence sweeps, by name.
        energy_sweeps: Fig. 6a, 6b, 7a, 7b sweeps, by name.
        convergence: Per energy sweep, the largest relative change of eta when the nodes are
            doubled (None if not run).
        levers: Static lever ratios tau / load (cylinder force per newton of vertical foot load),
            by the foot point's name, (3,) each.
        seconds: Wall time of the run [s].
    """

    label: str
    params: LegParameters
    settings: StudySettings
    model: str
    peak_sweeps: dict[str, Sweep]
    energy_sweeps: dict[str, Sweep]
    convergence: dict[str, float] | None
    levers: dict[str, np.ndarray]
    seconds: float

    def failures(self) -> list[tuple[str, float, PointFailure]]:
        """Every sweep point that could not be evaluated: (sweep, value, failure)."""
        out: list[tuple[str, float, PointFailure]] = []
        for sweeps in (self.peak_sweeps, self.energy_sweeps):
            for name, sweep in sweeps.items():
                out.extend((name, v, f) for v, f in sweep.failures())
        return out

    def light(self) -> StudyResults:
        """A copy without the per-sample series (small to pass between processes)."""
        sweeps = {
            name: replace(
                s,
                points=tuple(
                    p if isinstance(p, PointFailure) else replace(p, series=None) for p in s.points
                ),
            )
            for name, s in self.peak_sweeps.items()
        }
        return replace(self, peak_sweeps=sweeps)
