"""The paper's analyses (section 3, Fig. 5-7), reproduced, judged and varied.

* Peak-force study (Fig. 5): for each cylinder the peak |tau| along a gait cycle, when it occurs
  (time, phase, fraction of the stance) and whether it is at touchdown; straight walking at lift
  0.15 m over steps 0.1-0.9 m, lateral walking at lift 0.20 m over steps 0.05-0.25 m (swing 1 s,
  stance 1 s, load 1200 N: the validation case's timing), and the same with the lift varied.
* Energy sweeps (Fig. 6a, 6b, 7a, 7b) of the index eta of :mod:`leg_pin.analysis.energy`, with the
  hydraulic index of :mod:`leg_pin.analysis.hydraulics` beside it.
* Claims verdicts (:func:`judge_claims`): one :class:`ClaimVerdict` per claim of the paper,
  computed from the runs with the criteria named below (no verdict is written by hand).
* Sensitivity (:func:`sensitivity_study`): the whole study again with the data the paper did not
  publish varied (l7, l9, l10; all masses x0.5 and x2; nominal height 0.70-0.90 m).

Sweep points whose foot path leaves the workspace (or meets a singular sample) are kept as
:class:`~leg_pin.analysis.energy.PointFailure` entries naming the point and the limit; the rest of the sweep
completes and the verdicts use the points that could be evaluated. All trajectories of a sweep
stage go through the dynamics model in as few calls as possible (batched over samples).

Verdict criteria (named constants, dimensionless unless stated):

* at touchdown: |tau| at the touchdown instant >= (1 - TOUCHDOWN_RTOL) x the cycle's peak;
* a force "is 0": its peak is below NEGLIGIBLE_RTOL x the largest cylinder's peak;
* independent of the lift: the peak varies by <= LIFT_RTOL (relative) over the lifts tested;
* increases / decreases: every step of the sweep changes the quantity in that direction;
* flattens at 700-900 mm: |slope over 0.7-0.9 m| < FLAT_RATIO x |mean slope over the sweep|;
* almost linear: coefficient of determination of a straight-line fit >= LINEAR_R2;
* minimum near 100 mm: an interior minimum whose location (vertex of the parabola through the
  smallest sample and its neighbours) is within MINIMUM_WINDOW_M = 25 mm of 0.10 m, i.e. the
  minimum the paper's 50 mm grid would have shown at 100 mm;
* a claim with several parts holds if all parts hold, partly if some do, does not hold if none.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from ..model.params import LegParameters, default_parameters
from ..motion.gait import FootTrajectory, GaitSpec, foot_trajectory, sample_times
from .energy import (
    DEFAULT_SAMPLES,
    LEGS,
    EnergyError,
    PointFailure,
    TrotSpec,
    abs_integral,
    batched_dynamics,
    dynamics_function,
    quadrature,
)
from .hydraulics import CylinderSpec, HydraulicSummary, summarize, supply_energy, supply_flow

#: Cylinder names (upper = AB, lower = CD, swing = KN).
CYLINDERS = ("upper", "lower", "swing")
#: The touchdown value counts as the peak if it is within this fraction of it.
TOUCHDOWN_RTOL = 0.01
#: A peak counts as independent of the lift if it varies by at most this fraction over the lifts.
LIFT_RTOL = 0.01
#: "Flattens": end-segment slope below this fraction of the mean slope.
FLAT_RATIO = 0.5
#: "Almost linear": R^2 of a straight-line fit at least this.
LINEAR_R2 = 0.99
#: "Minimum near 100 mm": the refined minimum within this distance of 0.10 m [m] (half the paper's 50 mm grid).
MINIMUM_WINDOW_M = 0.025
#: A cylinder whose |tau| stays below this fraction of the stance load carries no force.
ZERO_FORCE_RTOL = 1e-9
#: "Force 0" in the paper's sense: below this fraction of the largest cylinder's peak.
NEGLIGIBLE_RTOL = 0.01
#: Verdict words.
HOLDS, PARTLY, FAILS, UNTESTED = "holds", "partly", "does not hold", "not evaluated"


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
        lift_test_straight_steps_m, lift_test_lateral_steps_m: Steps at which the lift is varied [m].
        fig6a_lift_m, fig6a_steps_m: Straight energy sweep over the step [m].
        fig6b_step_m, fig6b_lifts_m: Straight energy sweep over the lift [m].
        fig7a_lift_m, fig7a_steps_m: Lateral energy sweep over the step [m].
        fig7b_step_m, fig7b_lifts_m: Lateral energy sweep over the lift [m] (the paper's fixed
            step is not legible; 0.10 m, the validation step, is used).
        convergence: Also run the energy sweeps with twice the nodes and record the change.
        cylinder: Hydraulic cylinder and supply data.
    """

    swing_s: float = 1.0
    stance_s: float = 1.0
    load_n: float = 1200.0
    period_s: float = 1.0
    peak_samples: int = 1001
    energy_samples: int = DEFAULT_SAMPLES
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
    cylinder: CylinderSpec = field(default_factory=CylinderSpec)

    def __post_init__(self) -> None:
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
                f"peak_samples = {n}: touchdown t = {self.swing_s:g} s is not on the grid of {n} instants over "
                f"{self.swing_s + self.stance_s:g} s (need (peak_samples - 1) x swing / period to be an integer)"
            )
        if isinstance(self.energy_samples, bool) or self.energy_samples % 8 or self.energy_samples < 8:
            raise EnergyError(f"energy_samples must be a positive multiple of 8, got {self.energy_samples!r}")


# --------------------------------------------------------------------------------------------
# Progress


class Progress:
    """Progress of a long computation on a stream (default stderr), shown once it lasts > 1 s.

    Args:
        label: What is being computed.
        total: Number of units.
        stream: Where to write (None: silent).
        delay_s: Nothing is shown before this much time has passed [s].
        interval_s: Smallest time between two lines [s].
    """

    def __init__(self, label: str, total: int, stream=sys.stderr, delay_s: float = 1.0, interval_s: float = 0.5):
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
        print(f"{self.label}: {self.done}/{self.total}{extra}, {elapsed:.1f} s", file=self.stream, flush=True)

    def finish(self) -> None:
        if self.stream is not None and self.shown and self.done < self.total:
            self.done = self.total
            print(f"{self.label}: done, {time.perf_counter() - self.start:.1f} s", file=self.stream, flush=True)


#: Largest number of samples per dynamics call (chunks also drive the progress display).
CHUNK_SAMPLES = 65536


def _evaluate(trajs: Sequence[FootTrajectory], params, dynamics, progress: Progress | None, per_point: bool):
    """batched_dynamics over chunks of trajectories (one chunk per point with ``per_point``)."""
    out: list = []
    chunk: list = []
    size = 0

    def flush():
        nonlocal chunk, size
        if chunk:
            out.extend(batched_dynamics(chunk, params, dynamics))
            if progress is not None:
                progress.advance(len(chunk))
        chunk, size = [], 0

    for traj in trajs:
        chunk.append(traj)
        size += len(traj)
        if per_point or size >= CHUNK_SAMPLES:
            flush()
    flush()
    return out


# --------------------------------------------------------------------------------------------
# Results


@dataclass(frozen=True)
class PeakPoint:
    """Peak forces of one gait cycle (per cylinder: upper, lower, swing).

    Attributes:
        spec: The gait.
        peak_n: Peak |tau| over the cycle, (3,) [N].
        peak_time_s: When it occurs, (3,) [s].
        peak_in_stance: Whether that instant is in stance, (3,).
        peak_stance_fraction: (t - T0)/Ts of the peak (0 = touchdown, 1 = lift-off; < 0 in swing), (3,).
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
        """Where cylinder j's peak sample is: "touchdown", "lift-off", "stance interior", "swing" or "no force"."""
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
        pairs = [(v, p) for v, p in zip(self.values, self.points, strict=True) if not isinstance(p, PointFailure)]
        return np.array([v for v, _ in pairs]), [p for _, p in pairs]

    def failures(self) -> list[tuple[float, PointFailure]]:
        return [(v, p) for v, p in zip(self.values, self.points, strict=True) if isinstance(p, PointFailure)]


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
        out = []
        for sweeps in (self.peak_sweeps, self.energy_sweeps):
            for name, sweep in sweeps.items():
                out.extend((name, v, f) for v, f in sweep.failures())
        return out

    def light(self) -> StudyResults:
        """A copy without the per-sample series (small to pass between processes)."""
        sweeps = {
            name: replace(
                s, points=tuple(p if isinstance(p, PointFailure) else replace(p, series=None) for p in s.points)
            )
            for name, s in self.peak_sweeps.items()
        }
        return replace(self, peak_sweeps=sweeps)


# --------------------------------------------------------------------------------------------
# Running the sweeps


def _peak_point(spec: GaitSpec, traj: FootTrajectory, tau, ldot, cylinder, keep_series: bool) -> PeakPoint:
    mag = np.abs(tau)
    cols = np.arange(3)
    i = np.argmax(mag, axis=0)
    t = traj.t
    itd = int(np.argmin(np.abs(t - spec.swing_s)))
    swing, stance = ~traj.stance, traj.stance
    return PeakPoint(
        spec=spec,
        peak_n=mag[i, cols],
        peak_time_s=t[i],
        peak_in_stance=traj.stance[i],
        peak_stance_fraction=(t[i] - spec.swing_s) / spec.stance_s,
        touchdown_n=mag[itd],
        liftoff_n=mag[-1],
        swing_peak_n=mag[swing].max(axis=0) if swing.any() else np.zeros(3),
        stance_min_n=mag[stance].min(axis=0),
        hydraulics=summarize(t, tau, ldot, cylinder),
        series=(t, tau, ldot) if keep_series else None,
    )


def _energy_point(trot: TrotSpec, traj: FootTrajectory, w, tau, ldot, cylinder: CylinderSpec, samples) -> EnergyPoint:
    power = tau * ldot
    leg_abs = abs_integral(power, w)
    stance_power = np.where(traj.stance[:, None], power, 0.0)
    supply = supply_energy(ldot, w, cylinder)
    distance_weight = trot.weight * trot.distance_m
    flow = supply_flow(ldot, cylinder).sum(axis=1)
    # The diagonal pairs are half a period apart; with swing = stance the nodes of the second half
    # of the period are those of the first shifted by T/2 (same segments, same panels).
    half = len(flow) // 2
    robot_flow = 2.0 * (flow + np.roll(flow, half))
    return EnergyPoint(
        trot=trot,
        eta_abs=LEGS * float(leg_abs.sum()) / distance_weight,
        eta_signed=LEGS * float((w @ power).sum()) / distance_weight,
        leg_abs_J=leg_abs,
        leg_signed_J=w @ power,
        leg_abs_stance_J=abs_integral(stance_power, w),
        ground_work_J=float(w @ np.einsum("ni,ni->n", traj.f_ground, traj.v)),
        supply_J=supply,
        eta_hydraulic=LEGS * float(supply.sum()) / distance_weight,
        robot_peak_flow_m3_s=float(robot_flow.max()),
        samples=samples,
    )


def _peak_specs(settings: StudySettings) -> dict[str, tuple[str, str, tuple, float]]:
    s = settings
    sweeps = {
        "fig5_straight": ("straight", "step_m", s.fig5_straight_steps_m, s.fig5_straight_lift_m),
        "fig5_lateral": ("lateral", "step_m", s.fig5_lateral_steps_m, s.fig5_lateral_lift_m),
    }
    for step in s.lift_test_straight_steps_m:
        sweeps[f"lift_straight_{step:g}"] = ("straight", "lift_m", s.lift_test_lifts_m, step)
    for step in s.lift_test_lateral_steps_m:
        sweeps[f"lift_lateral_{step:g}"] = ("lateral", "lift_m", s.lift_test_lifts_m, step)
    return sweeps


def _energy_specs(settings: StudySettings) -> dict[str, tuple[str, str, tuple, float]]:
    s = settings
    return {
        "6a": ("straight", "step_m", s.fig6a_steps_m, s.fig6a_lift_m),
        "6b": ("straight", "lift_m", s.fig6b_lifts_m, s.fig6b_step_m),
        "7a": ("lateral", "step_m", s.fig7a_steps_m, s.fig7a_lift_m),
        "7b": ("lateral", "lift_m", s.fig7b_lifts_m, s.fig7b_step_m),
    }


def _step_lift(variable: str, value: float, fixed: float) -> tuple[float, float]:
    return (value, fixed) if variable == "step_m" else (fixed, value)


def peak_sweeps(
    params: LegParameters,
    settings: StudySettings,
    dynamics,
    progress: Progress | None = None,
    per_point: bool = False,
    keep_series: bool = True,
) -> dict[str, Sweep]:
    """The Fig. 5 sweeps and the lift-independence sweeps (one batched evaluation).

    Args:
        params: Leg parameters; the gaits are centred on (0, 0, -params.nominal_height).
        settings: Sweeps and resolution.
        dynamics: A :func:`~leg_pin.analysis.energy.dynamics_function`.
        progress: Progress display (units: gaits).
        per_point: One dynamics call per gait (for slow models) instead of batches.
        keep_series: Keep the per-sample (t, tau, ldot) of each point (for figures).
    """
    specs, index = [], []
    for name, (direction, variable, values, fixed) in _peak_specs(settings).items():
        for value in values:
            step, lift = _step_lift(variable, value, fixed)
            specs.append(
                GaitSpec(
                    direction, step, lift, settings.swing_s, settings.stance_s, settings.load_n, params.nominal_height
                )
            )
            index.append(name)
    trajs = [foot_trajectory(spec, sample_times(spec, settings.peak_samples)) for spec in specs]
    outs = _evaluate(trajs, params, dynamics, progress, per_point)
    points: dict[str, list] = {}
    for name, spec, traj, out in zip(index, specs, trajs, outs, strict=True):
        if isinstance(out, PointFailure):
            point = out
        else:
            point = _peak_point(spec, traj, out[0], out[1], settings.cylinder, keep_series)
        points.setdefault(name, []).append(point)
    sweeps = {}
    for name, (direction, variable, values, fixed) in _peak_specs(settings).items():
        pts = [replace(p, index=k) if isinstance(p, PointFailure) else p for k, p in enumerate(points[name])]
        sweeps[name] = Sweep(name, direction, variable, tuple(values), fixed, tuple(pts))
    return sweeps


def energy_sweeps(
    params: LegParameters,
    settings: StudySettings,
    dynamics,
    samples: int | None = None,
    progress: Progress | None = None,
    per_point: bool = False,
) -> dict[str, Sweep]:
    """The Fig. 6a, 6b, 7a, 7b energy sweeps (one batched evaluation).

    Args:
        params: Leg parameters; the trots are centred on (0, 0, -params.nominal_height).
        settings: Sweeps and resolution.
        dynamics: A :func:`~leg_pin.analysis.energy.dynamics_function`.
        samples: Quadrature nodes per period (default: settings.energy_samples).
        progress: Progress display (units: trots).
        per_point: One dynamics call per trot instead of batches.
    """
    samples = samples or settings.energy_samples
    trots, index = [], []
    for name, (direction, variable, values, fixed) in _energy_specs(settings).items():
        for value in values:
            step, lift = _step_lift(variable, value, fixed)
            trots.append(TrotSpec(direction, step, lift, settings.period_s, settings.load_n, params.nominal_height))
            index.append(name)
    nodes = [quadrature(trot.gait(), samples) for trot in trots]
    trajs = [foot_trajectory(trot.gait(), t) for trot, (t, _) in zip(trots, nodes, strict=True)]
    outs = _evaluate(trajs, params, dynamics, progress, per_point)
    points: dict[str, list] = {}
    for name, trot, traj, (_, w), out in zip(index, trots, trajs, nodes, outs, strict=True):
        if isinstance(out, PointFailure):
            point = out
        else:
            point = _energy_point(trot, traj, w, out[0], out[1], settings.cylinder, samples)
        points.setdefault(name, []).append(point)
    sweeps = {}
    for name, (direction, variable, values, fixed) in _energy_specs(settings).items():
        pts = [replace(p, index=k) if isinstance(p, PointFailure) else p for k, p in enumerate(points[name])]
        sweeps[name] = Sweep(name, direction, variable, tuple(values), fixed, tuple(pts))
    return sweeps


def static_levers(params: LegParameters, points: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Cylinder force per newton of upward ground force on a foot at rest, gravity excluded.

    tau_load = -GV^{-T} (0, 0, 1): the lever (force transmission) ratio of each cylinder at the
    foot point, from the hand model's closed-form GV.

    Args:
        params: Leg parameters.
        points: Foot points by name, each (3,) [m].

    Returns:
        By name, (3,) [N/N] (upper, lower, swing); points outside the workspace are left out.
    """
    from ..dynamics.lagrangian import velocity_model
    from ..errors import LegPinError

    out = {}
    for name, foot in points.items():
        try:
            gv = velocity_model(np.asarray(foot, float), params).GV[0]
        except LegPinError:
            continue
        out[name] = -np.linalg.solve(gv.T, np.array([0.0, 0.0, 1.0]))
    return out


def run_study(
    params: LegParameters | None = None,
    settings: StudySettings | None = None,
    model: str = "hand",
    label: str = "baseline",
    stream=sys.stderr,
    keep_series: bool = True,
) -> StudyResults:
    """Run every sweep of the study for one parameter set.

    Args:
        params: Leg parameters (default: the packaged ones).
        settings: Sweeps and resolutions (default: :class:`StudySettings`).
        model: "hand" or "pinocchio" (the latter built from ``params``).
        label: Name of the parameter set.
        stream: Progress stream (None: silent).
        keep_series: Keep per-sample series of the Fig. 5 gaits (for figures).
    """
    start = time.perf_counter()
    params = params or default_parameters()
    settings = settings or StudySettings()
    dynamics = dynamics_function(model, params)
    per_point = model != "hand"
    n_peak = sum(len(v[2]) for v in _peak_specs(settings).values())
    n_energy = sum(len(v[2]) for v in _energy_specs(settings).values())
    total = n_peak + n_energy * (3 if settings.convergence else 1)
    progress = Progress(f"study [{label}, {model}]", total, stream)
    peaks = peak_sweeps(params, settings, dynamics, progress, per_point, keep_series)
    energies = energy_sweeps(params, settings, dynamics, None, progress, per_point)
    convergence = None
    if settings.convergence:
        doubled = energy_sweeps(params, settings, dynamics, 2 * settings.energy_samples, progress, per_point)
        convergence = {}
        for name, sweep in energies.items():
            _, base = sweep.ok()
            _, fine = doubled[name].ok()
            changes = [abs(b.eta_abs - f.eta_abs) / abs(f.eta_abs) for b, f in zip(base, fine, strict=True)]
            convergence[name] = max(changes) if changes else math.nan
    progress.finish()
    h = params.nominal_height
    half_lat = 0.5 * max(settings.fig5_lateral_steps_m)
    half_str = 0.5 * max(settings.fig5_straight_steps_m)
    levers = static_levers(
        params,
        {
            "nominal": np.array([0.0, 0.0, -h]),
            "straight_front": np.array([half_str, 0.0, -h]),
            "straight_rear": np.array([-half_str, 0.0, -h]),
            "lateral_side": np.array([0.0, half_lat, -h]),
        },
    )
    return StudyResults(
        label=label,
        params=params,
        settings=settings,
        model=model,
        peak_sweeps=peaks,
        energy_sweeps=energies,
        convergence=convergence,
        levers=levers,
        seconds=time.perf_counter() - start,
    )


def model_crosscheck(results: StudyResults, other_model: str = "pinocchio") -> dict[str, tuple[float, float, float]]:
    """eta of the middle point of every energy sweep recomputed with another dynamics model.

    Args:
        results: A study run (its parameters, settings and energy sweeps are used).
        other_model: The model to compare with.

    Returns:
        By sweep: (swept value [m], eta of the run, eta of ``other_model``); sweeps whose middle
        point could not be evaluated are left out.
    """
    dynamics = dynamics_function(other_model, results.params)
    out = {}
    for name, sweep in results.energy_sweeps.items():
        k = len(sweep.values) // 2
        point = sweep.points[k]
        if isinstance(point, PointFailure):
            continue
        trot = point.trot
        t, w = quadrature(trot.gait(), point.samples)
        traj = foot_trajectory(trot.gait(), t)
        tau, ldot = dynamics(traj.p, traj.v, traj.a, traj.f_ground)
        other = _energy_point(trot, traj, w, tau, ldot, results.settings.cylinder, point.samples)
        out[name] = (float(sweep.values[k]), point.eta_abs, other.eta_abs)
    return out


# --------------------------------------------------------------------------------------------
# Claims


@dataclass(frozen=True)
class ClaimVerdict:
    """The verdict on one claim of the paper.

    Attributes:
        claim: Identifier ("1", "2", "3", "4a" ... "4d").
        paper: What the paper says.
        model: What this model gives, with numbers.
        verdict: HOLDS, PARTLY, FAILS or UNTESTED.
        why: The reason, from the computed quantities.
        parts: Name -> True/False of each tested part.
    """

    claim: str
    paper: str
    model: str
    verdict: str
    why: str
    parts: dict[str, bool]


def _combine(parts: dict[str, bool | None]) -> str:
    """HOLDS / PARTLY / FAILS over the tested parts; a part that could not be tested (None, e.g.
    its sweep points left the workspace) is flagged in the verdict."""
    tested = [v for v in parts.values() if v is not None]
    if not tested:
        return UNTESTED
    verdict = HOLDS if all(tested) else PARTLY if any(tested) else FAILS
    return verdict if len(tested) == len(parts) else f"{verdict} ({len(parts) - len(tested)} part not evaluated)"


def _monotonic(y: np.ndarray, increasing: bool) -> bool:
    d = np.diff(y)
    return bool(len(d) > 0 and (np.all(d > 0) if increasing else np.all(d < 0)))


def flattening_ratio(x: np.ndarray, y: np.ndarray, start: float, end: float) -> float | None:
    """Slope over [start, end] divided by the mean slope over the whole sweep (None if not computable)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ia = np.flatnonzero(np.isclose(x, start))
    ib = np.flatnonzero(np.isclose(x, end))
    if len(x) < 3 or not len(ia) or not len(ib) or x[-1] == x[0]:
        return None
    mean = (y[-1] - y[0]) / (x[-1] - x[0])
    if mean == 0.0:
        return None
    return float((y[ib[0]] - y[ia[0]]) / (end - start) / mean)


def refined_minimum(x: np.ndarray, y: np.ndarray) -> float:
    """Abscissa of the vertex of the parabola through the smallest sample and its two neighbours.

    Needs an interior smallest sample; returns that sample's abscissa if the three points are
    collinear.
    """
    k = int(np.argmin(y))
    if not 0 < k < len(y) - 1:
        raise EnergyError("refined_minimum needs an interior minimum")
    coef = np.polyfit(x[k - 1 : k + 2], y[k - 1 : k + 2], 2)
    return float(-coef[1] / (2.0 * coef[0])) if coef[0] > 0 else float(x[k])


def linear_r2(x: np.ndarray, y: np.ndarray) -> float:
    """Coefficient of determination of the least-squares straight line through (x, y)."""
    coef = np.polyfit(x, y, 1)
    residual = y - np.polyval(coef, x)
    total = ((y - y.mean()) ** 2).sum()
    return float(1.0 - (residual**2).sum() / total) if total > 0 else 1.0


def _mm(x: float) -> str:
    return f"{1000 * x:.0f} mm"


def _claim1(r: StudyResults) -> ClaimVerdict:
    events, at_td, total = [], 0, 0
    for name in ("fig5_straight", "fig5_lateral"):
        sweep = r.peak_sweeps[name]
        _, pts = sweep.ok()
        for j, cyl in enumerate(CYLINDERS):
            kinds: dict[str, int] = {}
            for p in pts:
                if not p.carries_force[j]:
                    continue
                total += 1
                at_td += int(p.at_touchdown[j])
                kinds[p.peak_event(j)] = kinds.get(p.peak_event(j), 0) + 1
            if kinds:
                where = ", ".join(f"{k} {n}/{sum(kinds.values())}" for k, n in sorted(kinds.items()))
                events.append(f"{sweep.direction} {cyl} {where}")
    spread, swing_ratio = [], []
    for name, sweep in r.peak_sweeps.items():
        if not name.startswith("lift_"):
            continue
        _, pts = sweep.ok()
        if len(pts) < 2:
            continue
        peaks = np.array([p.peak_n for p in pts])
        scale = peaks.max(axis=0)
        force = scale > ZERO_FORCE_RTOL * r.settings.load_n
        spread.append(np.where(force, (peaks.max(axis=0) - peaks.min(axis=0)) / np.where(force, scale, 1.0), 0.0))
        swing_ratio.append(max(float((p.swing_peak_n / np.where(force, p.peak_n, 1.0))[force].max()) for p in pts))
    td = None if total == 0 else at_td == total
    part_td = None if total == 0 else at_td > 0
    max_spread = float(np.max(spread)) if spread else None
    lift_ok = None if max_spread is None else max_spread <= LIFT_RTOL
    parts = {"all peaks at touchdown": td, "independent of the lift": lift_ok}
    verdict = _combine(parts)
    if verdict == FAILS and part_td:
        verdict = PARTLY
    model = (
        f"touchdown force within {100 * TOUCHDOWN_RTOL:g} % of the cycle's peak in {at_td} of {total} (cylinder, "
        "step) cases of the Fig. 5 sweeps; instant of the peak sample: "
        + "; ".join(events)
        + (
            f". Over lifts {_mm(min(r.settings.lift_test_lifts_m))}-{_mm(max(r.settings.lift_test_lifts_m))} "
            f"the peaks vary by at most {100 * max_spread:.3g} %; the swing-phase peak is at most "
            f"{100 * max(swing_ratio):.3g} % of the cycle peak"
            if max_spread is not None
            else ""
        )
    )
    lev = r.levers
    why = (
        "the stance load dominates every force and the stance path is level, so each peak sits where the "
        "load's lever ratio is largest along the stance path, which is a pose property, not the touchdown event"
    )
    if "straight_front" in lev and "straight_rear" in lev:
        why += (
            f": in straight walking the lower cylinder's lever (force per N of load) is {lev['straight_front'][1]:.2f} "
            f"at the front end (touchdown) vs {lev['straight_rear'][1]:.2f} at the rear (lift-off), the upper "
            f"cylinder's {lev['straight_front'][0]:.2f} vs {lev['straight_rear'][0]:.2f}"
        )
    if "nominal" in lev and "lateral_side" in lev:
        why += (
            f"; in lateral walking the planar levers are {lev['nominal'][0]:.2f}/{lev['nominal'][1]:.2f} under the "
            f"hip (mid-stance) vs {lev['lateral_side'][0]:.2f}/{lev['lateral_side'][1]:.2f} at the stance ends, and "
            f"the swing cylinder's lever grows with |y| (0 at mid-stance, {abs(lev['lateral_side'][2]):.3f} at "
            f"y = {_mm(0.5 * max(r.settings.fig5_lateral_steps_m))}), equal at touchdown and lift-off"
        )
    why += (
        ". The lift only shapes the unloaded swing phase, whose forces (leg inertia and weight) stay below the "
        "stance forces, so the peaks do not depend on it"
        if lift_ok
        else ". The peaks change with the lift, so the swing phase matters"
    )
    return ClaimVerdict("1", CLAIM_TEXT["1"], model, verdict, why, parts)


def _claim2(r: StudyResults) -> ClaimVerdict:
    sweep = r.peak_sweeps["fig5_straight"]
    x, pts = sweep.ok()
    if len(pts) < 3:
        return ClaimVerdict("2", CLAIM_TEXT["2"], f"only {len(pts)} points evaluated", UNTESTED, "", {})
    peaks = np.array([p.peak_n for p in pts])
    swing_zero = bool(np.all(peaks[:, 2] <= NEGLIGIBLE_RTOL * peaks[:, :2].max(axis=1)))
    inc = [_monotonic(peaks[:, j], True) for j in (0, 1)]
    flat = [flattening_ratio(x, peaks[:, j], 0.7, 0.9) for j in (0, 1)]
    upper_flat = None if flat[0] is None else abs(flat[0]) < FLAT_RATIO
    parts = {
        "swing cylinder force 0": swing_zero,
        "both planar peaks increase with the step": inc[0] and inc[1],
        "upper peak flattens at 700-900 mm": upper_flat,
    }
    fr = ["n/a" if f is None else f"{f:.2f}" for f in flat]
    model = (
        f"max |tau_swing| = {peaks[:, 2].max():.3g} N ({100 * (peaks[:, 2] / peaks[:, :2].max(axis=1)).max():.2g} % of "
        f"the planar peak); upper peak {peaks[0, 0]:.0f} -> {peaks[-1, 0]:.0f} N, lower "
        f"{peaks[0, 1]:.0f} -> {peaks[-1, 1]:.0f} N over {_mm(x[0])}-{_mm(x[-1])} "
        f"({'increasing' if inc[0] else 'not monotonic'} / {'increasing' if inc[1] else 'not monotonic'}); "
        f"slope over 700-900 mm / mean slope: upper {fr[0]}, lower {fr[1]}"
    )
    lower_flat = flat[1] is not None and abs(flat[1]) < FLAT_RATIO
    if swing_zero:
        why = (
            "with phi = 0 the load acts in the leg plane through the hip axis, so the swing cylinder carries "
            f"(almost) nothing (at most {peaks[:, 2].max():.2g} N)"
        )
    else:
        why = f"the swing cylinder carries up to {peaks[:, 2].max():.0f} N"
    last = pts[-1]
    inside = [j for j in (0, 1) if 0.0 < last.peak_stance_fraction[j] < 1.0]
    if inside:
        t_peak = np.array([last.peak_time_s[j] for j in inside])
        x_peak = foot_trajectory(last.spec, t_peak).p[:, last.spec.axis]
        why += (
            f"; at the largest step ({_mm(x[-1])}) the "
            + " and the ".join(
                f"{CYLINDERS[j]} peak lies {100 * last.peak_stance_fraction[j]:.0f} % into the stance (foot at "
                f"x = {_mm(xp)})"
                for j, xp in zip(inside, x_peak, strict=True)
            )
            + ": the load's lever ratio along the level stance path has its maximum there, so longer steps add "
            "little to the peak"
        )
    else:
        why += "; the planar peaks sit at the stance ends, where the load's lever ratio grows with the foot's offset"
    if upper_flat and lower_flat:
        why += "; both planar cylinders flatten alike (the paper singles out the upper one)"
    elif upper_flat is False:
        why += "; the upper peak still grows at the end of the sweep"
    return ClaimVerdict("2", CLAIM_TEXT["2"], model, _combine(parts), why, parts)


def _claim3(r: StudyResults) -> ClaimVerdict:
    sweep = r.peak_sweeps["fig5_lateral"]
    x, pts = sweep.ok()
    if len(pts) < 3:
        return ClaimVerdict("3", CLAIM_TEXT["3"], f"only {len(pts)} points evaluated", UNTESTED, "", {})
    peaks = np.array([p.peak_n for p in pts])
    r2 = linear_r2(x, peaks[:, 2])
    linear = _monotonic(peaks[:, 2], True) and r2 >= LINEAR_R2
    planar = peaks[:, :2].max(axis=1)
    largest = bool(np.all(peaks[:, 2] > planar))
    parts = {"swing peak almost linear in the step": linear, "swing force the largest": largest}
    ratio = planar / peaks[:, 2]
    model = (
        f"swing peak {peaks[0, 2]:.0f} -> {peaks[-1, 2]:.0f} N over {_mm(x[0])}-{_mm(x[-1])} (R^2 of a line "
        f"{r2:.5f}); planar peaks {planar.min():.0f}-{planar.max():.0f} N, {ratio.min():.1f}-{ratio.max():.1f} "
        "times the swing peak"
    )
    lev = r.levers
    why = "the swing cylinder only balances the lateral moment of the load about the hip axis, which grows with |y|"
    if "nominal" in lev and "lateral_side" in lev:
        why += (
            f" (lever {abs(lev['lateral_side'][2]):.3f} N/N at y = {_mm(0.5 * max(r.settings.fig5_lateral_steps_m))}, "
            f"from the crank l7 = {_mm(r.params.geometry.l7)})"
            f", while the planar cylinders carry the full vertical load through the stroke amplifier, "
            f"whose force lever is {lev['nominal'][0]:.2f} (upper) and {lev['nominal'][1]:.2f} (lower) N/N under the "
            "hip: the amplifier that multiplies the cylinder stroke divides its force"
        )
    return ClaimVerdict("3", CLAIM_TEXT["3"], model, _combine(parts), why, parts)


def _eta(sweep: Sweep):
    x, pts = sweep.ok()
    return x, np.array([p.eta_abs for p in pts]), pts


def _percent_range(values: np.ndarray) -> str:
    lo, hi = f"{100 * values.min():.0f}", f"{100 * values.max():.0f}"
    return f"{lo} %" if lo == hi else f"{lo}-{hi} %"


def _energy_why_straight(pts) -> str:
    stance = np.array([p.leg_abs_stance_J.sum() / p.leg_abs_J.sum() for p in pts])
    neg = np.array([p.leg_negative_J.sum() / p.leg_abs_J.sum() for p in pts])
    net = np.array([abs(p.leg_signed_J.sum()) / p.leg_abs_J.sum() for p in pts])
    return (
        f"{_percent_range(stance)} of PE is spent in stance, where the foot moves level under a vertical load "
        f"(net cylinder work {net.max():.1e} of |PE|) while the two planar cylinders work against each other: "
        f"{_percent_range(neg)} of |PE| is work absorbed by a cylinder driven backwards, which |tau ldot| counts "
        "as spent"
    )


def _claim4a(r: StudyResults) -> ClaimVerdict:
    x, eta, pts = _eta(r.energy_sweeps["6a"])
    if len(pts) < 3:
        return ClaimVerdict("4a", CLAIM_TEXT["4a"], f"only {len(pts)} points evaluated", UNTESTED, "", {})
    dec = _monotonic(eta, False)
    ratio = flattening_ratio(x, eta, 0.7, 0.9)
    flat = None if ratio is None else abs(ratio) < FLAT_RATIO
    parts = {"eta decreases with the step": dec, "eta flat at 700-900 mm": flat}
    pe = np.array([4 * p.leg_abs_J.sum() for p in pts])
    model = (
        f"eta = {eta[0]:.3f} at {_mm(x[0])} -> {eta[-1]:.3f} at {_mm(x[-1])} "
        f"({'decreasing at every step' if dec else 'not monotonic'}); slope over 700-900 mm / mean slope = "
        + ("n/a" if ratio is None else f"{ratio:.2f}")
    )
    growth, span = pe[-1] / pe[0], x[-1] / x[0]
    why = (
        f"PE grows {growth:.2f}x ({pe[0]:.0f} J -> {pe[-1]:.0f} J) while the step grows {span:.0f}x, so "
        f"PE/(m g lambda) {'falls' if growth < span else 'does not fall'}; " + _energy_why_straight(pts)
    )
    if flat is False:
        why += "; PE's growth does not level off enough for eta to flatten at the end of the sweep"
    return ClaimVerdict("4a", CLAIM_TEXT["4a"], model, _combine(parts), why, parts)


def _lift_claim(r: StudyResults, claim: str, sweep_name: str) -> ClaimVerdict:
    x, eta, pts = _eta(r.energy_sweeps[sweep_name])
    if len(pts) < 3:
        return ClaimVerdict(claim, CLAIM_TEXT[claim], f"only {len(pts)} points evaluated", UNTESTED, "", {})
    inc = _monotonic(eta, True)
    parts = {"eta increases with the lift": inc}
    swing = np.array([p.leg_abs_J.sum() - p.leg_abs_stance_J.sum() for p in pts]) * 4
    model = (
        f"eta = {eta[0]:.4f} at {_mm(x[0])} -> {eta[-1]:.4f} at {_mm(x[-1])} lift "
        f"({'+' if eta[-1] >= eta[0] else ''}{100 * (eta[-1] / eta[0] - 1):.1f} %, "
        f"{'increasing at every step' if inc else 'not monotonic'})"
    )
    why = (
        f"only the swing phase depends on the lift: its share of PE (4 legs) goes {swing[0]:.1f} J -> "
        f"{swing[-1]:.1f} J (raising and lowering the leg, both counted since nothing is recovered)"
    )
    if sweep_name == "6b":
        why += f", beside a lift-independent stance part of {4 * pts[0].leg_abs_stance_J.sum():.0f} J"
    return ClaimVerdict(claim, CLAIM_TEXT[claim], model, _combine(parts), why, parts)


def _claim4c(r: StudyResults) -> ClaimVerdict:
    x, eta, pts = _eta(r.energy_sweeps["7a"])
    if len(pts) < 3:
        return ClaimVerdict("4c", CLAIM_TEXT["4c"], f"only {len(pts)} points evaluated", UNTESTED, "", {})
    k = int(np.argmin(eta))
    interior = 0 < k < len(eta) - 1
    x_min = refined_minimum(x, eta) if interior else float(x[k])
    near = bool(interior and abs(x_min - 0.10) <= MINIMUM_WINDOW_M)
    parts = {"interior minimum": interior, "minimum near 100 mm": near}
    pe = np.array([4 * p.leg_abs_J.sum() for p in pts])
    a, b, c = np.polyfit(x, pe, 2)[::-1]
    model = (
        f"eta = {eta[0]:.4f} at {_mm(x[0])}, smallest sample {eta[k]:.4f} at {_mm(x[k])}"
        + (f" (parabola through its neighbours: minimum at {_mm(x_min)})" if interior else " (sweep end)")
        + f", {eta[-1]:.4f} at {_mm(x[-1])}"
    )
    cyl = np.array([p.leg_abs_J for p in pts])
    swing_share = cyl[:, 2] / cyl.sum(axis=1)
    star = math.sqrt(a / c) if a > 0 and c > 0 else None
    why = (
        f"a quadratic fit PE = A + B lambda + C lambda^2 (A = {a:.2f} J, B = {b:.1f} J/m, C = {c:.0f} J/m^2) puts the "
        "minimum of PE/lambda at "
        + ("no positive step (A or C <= 0)" if star is None else f"sqrt(A/C) = {_mm(star)}")
        + f": the balance of the step-independent cost A (lifting the leg {_mm(r.settings.fig7a_lift_m)} and "
        "lowering it, set by the leg's masses) against the lateral cost growing as lambda^2 (the swing cylinder's "
        f"share of PE goes {100 * swing_share[0]:.0f} % -> {100 * swing_share[-1]:.0f} %) fixes where the minimum falls"
    )
    return ClaimVerdict("4c", CLAIM_TEXT["4c"], model, _combine(parts), why, parts)


#: What the paper says, per claim (section 3, as restated in the project's paper notes).
CLAIM_TEXT = {
    "1": "All three cylinders reach their maximum force at the instant of touchdown, independent of the lift height "
    "(Fig. 5).",
    "2": "Straight walking (lift 150 mm, step up to 900 mm): swing cylinder force 0; both planar cylinders' peak "
    "forces increase with the step; the upper one flattens at 700-900 mm.",
    "3": "Lateral walking (lift 200 mm, step up to 250 mm): the swing cylinder's peak force grows almost linearly "
    "with the step and is the largest of the three.",
    "4a": "Fig. 6a, straight, lift 100 mm, step 100-900 mm: eta decreases, flat at 700-900 mm.",
    "4b": "Fig. 6b, straight, step 600 mm, lift 50-300 mm: eta increases with the lift.",
    "4c": "Fig. 7a, lateral, lift 50 mm, step 50-250 mm: eta falls to a minimum near 100 mm, then rises.",
    "4d": "Fig. 7b, lateral, fixed step (100 mm here), lift 50-250 mm: eta increases with the lift.",
}


def judge_claims(results: StudyResults) -> list[ClaimVerdict]:
    """One verdict per claim of the paper, computed from the runs."""
    return [
        _claim1(results),
        _claim2(results),
        _claim3(results),
        _claim4a(results),
        _lift_claim(results, "4b", "6b"),
        _claim4c(results),
        _lift_claim(results, "4d", "7b"),
    ]


# --------------------------------------------------------------------------------------------
# Sensitivity


#: Relative variations of the assumed lateral four-bar lengths.
GEOMETRY_FACTORS = (0.9, 1.1)
#: Factors on every mass and inertia.
MASS_FACTORS = (0.5, 2.0)
#: Nominal stance heights tried [m].
HEIGHTS_M = (0.70, 0.75, 0.85, 0.90)


def sensitivity_variants(params: LegParameters | None = None) -> list[tuple[str, LegParameters]]:
    """The parameter sets of the sensitivity study: the baseline, then one change at a time.

    l7, l9, l10 x0.9 and x1.1; every mass and inertia x0.5 and x2; nominal height 0.70, 0.75,
    0.85, 0.90 m.
    """
    params = params or default_parameters()
    g = params.geometry
    out = [("baseline", params)]
    for name in ("l7", "l9", "l10"):
        for f in GEOMETRY_FACTORS:
            value = getattr(g, name) * f
            out.append((f"{name} x{f:g} ({_mm(value)})", params.replace(**{f"geometry__{name}": value})))
    for f in MASS_FACTORS:
        out.append((f"masses x{f:g}", params.with_mass_scale(f)))
    for h in HEIGHTS_M:
        out.append((f"height {h:.2f} m", params.replace(nominal_height=h)))
    return out


@dataclass(frozen=True)
class SensitivityRow:
    """The study of one parameter set, reduced to verdicts and key numbers."""

    label: str
    verdicts: list[ClaimVerdict]
    results: StudyResults


def _variant_job(args) -> SensitivityRow:
    label, params, settings, model = args
    results = run_study(params, settings, model, label, stream=None, keep_series=False)
    return SensitivityRow(label, judge_claims(results), results.light())


def _indexed_variant_job(item) -> tuple[int, SensitivityRow]:
    k, task = item
    return k, _variant_job(task)


def _worker_signals() -> None:
    """In a pool worker: die on SIGTERM (the pool's terminate), leave Ctrl-C to the parent, and get
    SIGTERM when the parent dies (Linux), so no worker outlives it."""
    import signal

    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        import ctypes

        try:
            ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG = 1
        except (OSError, AttributeError):
            pass


def light_settings(settings: StudySettings | None = None) -> StudySettings:
    """The study's settings at the sensitivity study's resolution (401 instants per Fig. 5 cycle,
    256 nodes per trot, no convergence re-run)."""
    settings = settings or StudySettings()
    return replace(settings, peak_samples=401, energy_samples=256, convergence=False)


def sensitivity_study(
    params: LegParameters | None = None,
    settings: StudySettings | None = None,
    model: str = "hand",
    jobs: int = 1,
    stream=sys.stderr,
    variants: list[tuple[str, LegParameters]] | None = None,
) -> list[SensitivityRow]:
    """Verdicts of every claim for each variant of :func:`sensitivity_variants`.

    Args:
        params: Baseline parameters (default: the packaged ones).
        settings: Study settings (default: :func:`light_settings`).
        model: "hand" or "pinocchio".
        jobs: Worker processes (> 1 runs the variants in parallel).
        stream: Progress stream (None: silent).
        variants: Parameter sets to run (default: :func:`sensitivity_variants`).
    """
    settings = settings or light_settings()
    variants = variants if variants is not None else sensitivity_variants(params)
    tasks = [(label, p, settings, model) for label, p in variants]
    progress = Progress(f"sensitivity [{model}]", len(tasks), stream)
    rows: list[SensitivityRow | None] = [None] * len(tasks)
    if jobs > 1 and len(tasks) > 1:
        import multiprocessing

        # Leaving the with block terminates the workers whatever happened (an error, Ctrl-C, SIGTERM
        # turned into an exception by the command line), so none outlives the study.
        context = multiprocessing.get_context("fork")
        with context.Pool(min(jobs, len(tasks)), initializer=_worker_signals) as pool:
            for k, row in pool.imap_unordered(_indexed_variant_job, enumerate(tasks)):
                rows[k] = row
                progress.advance(1, tasks[k][0])
    else:
        for k, task in enumerate(tasks):
            rows[k] = _variant_job(task)
            progress.advance(1, task[0])
    progress.finish()
    return rows  # type: ignore[return-value]


def robust_claims(rows: Sequence[SensitivityRow]) -> dict[str, bool]:
    """Per claim, True if every variant gives the same verdict as the first row (the baseline)."""
    base = {v.claim: v.verdict for v in rows[0].verdicts}
    return {
        claim: all({v.claim: v.verdict for v in row.verdicts}[claim] == verdict for row in rows)
        for claim, verdict in base.items()
    }
