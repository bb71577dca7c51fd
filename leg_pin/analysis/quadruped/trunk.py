"""Trot, trunk carried or at rest: peak cylinder forces, energy index, unbalanced base wrench.

An analysis on the whole-robot inverse dynamics of
:class:`leg_pin.quadruped.dynamics.QuadrupedDynamics` (the robot's model), for the ``quadruped``
report.

Energy. PE = sum over the four legs and three cylinders of int_0^T |tau l_dot| dt over one period
with the quadrature of :func:`leg_pin.motion.quadrature.quadrature` and the kink-aware
:func:`leg_pin.motion.quadrature.abs_integral` (the same rule and nodes as the single-leg energy
index: its segment edges, the touchdowns and mid-stances, are where the trunk's acceleration jumps
too). eta = PE / (m g L1) with m g = ``trot.weight`` and L1 = lambda (the single-leg bookkeeping of
:mod:`leg_pin.analysis.energy`); ``eta_travelled`` divides by the distance the trunk really covers
per period (2 lambda when it moves, see :mod:`leg_pin.quadruped.trot`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...model.quadruped_description import LEG_NAMES
from ...motion.quadrature import DEFAULT_NODES, abs_integral, quadrature
from ...motion.trot import TrotSpec
from ...quadruped.dynamics import PEAK_SAMPLES, QuadrupedDynamics
from ...quadruped.trot import peak_instants, trot_motion

__all__ = [
    "NEGLIGIBLE_FORCE_RTOL",
    "TrotDynamics",
    "TrunkComparison",
    "compare_trunk_motion",
    "relative_change",
    "trot_dynamics",
]

#: Peak forces below this fraction of the largest peak are round-off (e.g. the swing cylinder in
#: straight walking, ~1e-14 N): their relative change is not reported.
NEGLIGIBLE_FORCE_RTOL = 1e-9


@dataclass(frozen=True)
class TrotDynamics:
    """Peak forces, energy index and unbalanced base wrench of one trot with one trunk mode.

    Attributes:
        trot: The trot.
        trunk: "moving" or "fixed".
        peak_tau_n: max |tau| per leg and cylinder over the peak instants, (4, 3) [N].
        peak_time_s: Instant of each peak (robot time in [0, T]), (4, 3) [s].
        peak_cycle_time_s: The leg's own cycle time at the peak (swing from 0 to T/2, touchdown at
            T/2, lift-off at T), (4, 3) [s].
        peak_phase: Where each peak falls: "touchdown", "lift-off", "stance" or "swing", (4, 3).
        leg_abs_J: int |tau l_dot| dt per leg and cylinder over one period, (4, 3) [J].
        leg_signed_J: int tau l_dot dt per leg and cylinder over one period, (4, 3) [J].
        distance_per_period_m: Distance the trunk travels per period [m].
        base_wrench_peak: max over the period of |W| per component, (6,) [N, N m].
        base_force_peak_n: max over the period of the norm of W's force [N].
        base_moment_peak_nm: max over the period of the norm of W's moment about the trunk origin [N
            m].
        base_force_rms_n: RMS over the period of that norm [N].
        base_moment_rms_nm: RMS over the period of that norm [N m].
        base_wrench_mean: Mean of W over the period, (6,) [N, N m].
        energy_samples: Quadrature nodes per period.
        peak_samples: Instants of the peak search and of the wrench statistics.
    """

    trot: TrotSpec
    trunk: str
    peak_tau_n: np.ndarray
    peak_time_s: np.ndarray
    peak_cycle_time_s: np.ndarray
    peak_phase: np.ndarray
    leg_abs_J: np.ndarray
    leg_signed_J: np.ndarray
    distance_per_period_m: float
    base_wrench_peak: np.ndarray
    base_force_peak_n: float
    base_moment_peak_nm: float
    base_force_rms_n: float
    base_moment_rms_nm: float
    base_wrench_mean: np.ndarray
    energy_samples: int
    peak_samples: int

    @property
    def energy_abs_J(self) -> float:
        """PE with |tau l_dot|, four legs, one period [J] (eq. 108, no recovery)."""
        return float(self.leg_abs_J.sum())

    @property
    def energy_signed_J(self) -> float:
        """PE with tau l_dot, four legs, one period [J]."""
        return float(self.leg_signed_J.sum())

    @property
    def eta(self) -> float:
        """Energy index eta = PE / (m g lambda) [-].

        The single-leg bookkeeping of :mod:`leg_pin.analysis.energy` (L1 = lambda).
        """
        return self.energy_abs_J / (self.trot.weight * self.trot.step_m)

    @property
    def eta_travelled(self) -> float | None:
        """Energy index eta = PE / (m g x distance the trunk travels per period) [-].

        ``None`` if the trunk does not move.
        """
        if self.distance_per_period_m <= 0.0:
            return None
        return self.energy_abs_J / (self.trot.weight * self.distance_per_period_m)

    @property
    def peak_cylinder_n(self) -> np.ndarray:
        """Largest |tau| per cylinder over the four legs, (3,) [N]."""
        return self.peak_tau_n.max(axis=0)


def _phase_name(cycle_time: float, half: float, period: float, stance: bool) -> str:
    if stance and cycle_time == half:
        return "touchdown"
    if stance and cycle_time == period:
        return "lift-off"
    return "stance" if stance else "swing"


def trot_dynamics(
    trot: TrotSpec,
    dynamics: QuadrupedDynamics | None = None,
    trunk: str = "moving",
    energy_samples: int = DEFAULT_NODES,
    peak_samples: int = PEAK_SAMPLES,
) -> TrotDynamics:
    """Peak cylinder forces, energy index and unbalanced base wrench of a trot.

    Peaks: over :func:`leg_pin.quadruped.trot.peak_instants` (a uniform grid of ``peak_samples``
    instants per period plus the one-sided states at the switch instants, so every leg's touchdown
    and lift-off are sampled exactly). Energy: on the ``energy_samples`` nodes of
    :func:`leg_pin.motion.quadrature.quadrature`.
    Wrench statistics: on the uniform grid (one consistent state per instant).

    Args:
        trot: The trot.
        dynamics: A :class:`QuadrupedDynamics` to reuse (default: a new one on the packaged model).
        trunk: "moving" or "fixed".
        energy_samples: Quadrature nodes per period (multiple of 8).
        peak_samples: Uniform instants per period of the peak search (even).

    Raises:
        TrotError, EnergyError: Bad trunk mode or sample counts.
        WorkspaceError: A foot path outside its leg's workspace.
        SingularityError: A singular sample.
    """
    dynamics = dynamics or QuadrupedDynamics()
    params = dynamics.params
    t_nodes, weights = quadrature(trot.gait(), energy_samples)
    t_peak, left = peak_instants(trot, peak_samples)
    t_all = np.concatenate([t_nodes, t_peak])
    left_all = np.concatenate([np.zeros(t_nodes.shape, dtype=bool), left])
    # trot_motion checks clearance and workspaces (leg, time, limit); no second check
    result = dynamics.inverse_dynamics(
        trot_motion(trot, t_all, params, trunk, left_all), check_workspace=False
    )
    n_e = t_nodes.shape[0]
    power = result.power[:n_e]
    leg_abs = abs_integral(power.reshape(n_e, 12), weights).reshape(4, 3)
    leg_signed = np.einsum("n,nlc->lc", weights, power)
    tau_peak = np.abs(result.tau[n_e:])
    idx = tau_peak.argmax(axis=0)  # (4, 3)
    motion = result.motion
    half, period = 0.5 * trot.period_s, trot.period_s
    peak_time = np.empty((4, 3))
    cycle_time = np.empty((4, 3))
    phase = np.empty((4, 3), dtype=object)
    for k, leg in enumerate(LEG_NAMES):
        for c in range(3):
            i = n_e + int(idx[k, c])
            peak_time[k, c] = motion.t[i]
            cycle_time[k, c] = motion.feet[leg].t[i]
            phase[k, c] = _phase_name(
                cycle_time[k, c], half, period, bool(motion.feet[leg].stance[i])
            )
    grid = slice(n_e, n_e + peak_samples)
    wrench = result.base_wrench[grid]
    force_norm = np.linalg.norm(wrench[:, :3], axis=1)
    moment_norm = np.linalg.norm(wrench[:, 3:], axis=1)
    return TrotDynamics(
        trot=trot,
        trunk=trunk,
        peak_tau_n=tau_peak.max(axis=0),
        peak_time_s=peak_time,
        peak_cycle_time_s=cycle_time,
        peak_phase=phase,
        leg_abs_J=leg_abs,
        leg_signed_J=leg_signed,
        distance_per_period_m=motion.distance_per_period_m,
        base_wrench_peak=np.abs(wrench).max(axis=0),
        base_force_peak_n=float(force_norm.max()),
        base_moment_peak_nm=float(moment_norm.max()),
        base_force_rms_n=float(np.sqrt(np.mean(force_norm**2))),
        base_moment_rms_nm=float(np.sqrt(np.mean(moment_norm**2))),
        base_wrench_mean=wrench.mean(axis=0),
        energy_samples=int(energy_samples),
        peak_samples=int(peak_samples),
    )


def relative_change(value: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """Relative change value / reference - 1 per entry [-].

    Args:
        value: The changed values.
        reference: The reference values, same shape and unit as ``value``.

    Returns:
        The relative change; nan where the reference is below :data:`NEGLIGIBLE_FORCE_RTOL` x its
        largest entry (round-off) [-].
    """
    value, reference = np.asarray(value, dtype=float), np.asarray(reference, dtype=float)
    significant = reference > NEGLIGIBLE_FORCE_RTOL * np.abs(reference).max()
    return np.where(significant, value / np.where(significant, reference, 1.0) - 1.0, np.nan)


@dataclass(frozen=True)
class TrunkComparison:
    """The same trot with the trunk at rest (the fixed-hip single-leg analysis) and carried.

    Attributes:
        fixed: Trunk at rest.
        moving: Trunk carried so that the stance feet do not slip.
    """

    fixed: TrotDynamics
    moving: TrotDynamics

    @property
    def peak_change(self) -> np.ndarray:
        """Relative peak-force change per cylinder (max over legs), moving vs fixed, (3,) [-].

        nan where the fixed peak is round-off (:func:`relative_change`).
        """
        f, m = self.fixed.peak_cylinder_n, self.moving.peak_cylinder_n
        return relative_change(m, f)

    @property
    def eta_change(self) -> float:
        """Relative change of eta (same L1 = lambda), moving vs fixed [-]."""
        return self.moving.eta / self.fixed.eta - 1.0


def compare_trunk_motion(
    trot: TrotSpec,
    dynamics: QuadrupedDynamics | None = None,
    energy_samples: int = DEFAULT_NODES,
    peak_samples: int = PEAK_SAMPLES,
) -> TrunkComparison:
    """:func:`trot_dynamics` with the trunk fixed and moving."""
    dynamics = dynamics or QuadrupedDynamics()
    return TrunkComparison(
        fixed=trot_dynamics(trot, dynamics, "fixed", energy_samples, peak_samples),
        moving=trot_dynamics(trot, dynamics, "moving", energy_samples, peak_samples),
    )
