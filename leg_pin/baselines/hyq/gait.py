"""HyQ's leg along a gait cycle: dynamics, longest step, actuator figures, energy-index sweeps."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..._util.samples import sample_array
from ...errors import LegPinError, WorkspaceError
from ...motion.gait import FootTrajectory, GaitSpec, gait_trajectory
from ...motion.trot import TrotSpec
from . import _kinematics as _kin
from .leg import (
    HyQLeg,
    JointMotion,
    _failure_text,
    _joint_motion,
    _raise_unreachable,
    _torques,
    _world_vectors,
)

#: Energy-index defaults of the paper's trot (section 3.3): weight m g [N] and number of legs.
TROT_WEIGHT_N = 2400.0


TROT_LEGS = 4


def hyq_spec(leg: HyQLeg, spec: GaitSpec) -> GaitSpec:
    """The gait ``spec`` centred on HyQ's nominal foot point (same step, lift, timing and load)."""
    return dataclasses.replace(spec, height_m=leg.nominal_height_m)


@dataclass(frozen=True)
class HyQGait:
    """HyQ's leg along a gait.

    Attributes:
        trajectory: Foot trajectory in the hip frame.
        motion: Joint motion.
        tau: Joint torques, (N, 3) [N m].
        power_w: Mechanical power of each joint actuator tau_j q_dot_j, (N, 3) [W].
    """

    trajectory: FootTrajectory
    motion: JointMotion
    tau: np.ndarray
    power_w: np.ndarray


def _describe_gait(spec: GaitSpec) -> str:
    return (
        f"{spec.direction} gait, step {spec.step_m:g} m, lift {spec.lift_m:g} m, "
        f"height {spec.height_m:.6g} m, "
        f"swing {spec.swing_s:g} s, stance {spec.stance_s:g} s"
    )


def gait_dynamics(leg: HyQLeg, gait: GaitSpec | FootTrajectory, samples: int = 2001) -> HyQGait:
    """Joint motion, torques and powers of HyQ's leg along a gait.

    The gait is taken as given: see :func:`hyq_spec`.

    Args:
        leg: The HyQ leg.
        gait: A gait (sampled by :func:`leg_pin.motion.gait.gait_trajectory`) or a foot trajectory
            in the hip frame.
        samples: Number of samples over one period when ``gait`` is a GaitSpec.

    Returns:
        The :class:`HyQGait`.

    Raises:
        WorkspaceError: The gait leaves HyQ's reach or joint limits (time, phase, point and limit
            named).
        SingularityError: Singular foot Jacobian along the gait.
    """
    traj = gait_trajectory(gait, samples) if isinstance(gait, GaitSpec) else gait
    spec = traj.spec

    def where(i: int) -> str:
        phase = "stance" if traj.stance[i] else "swing"
        return f"t = {traj.t[i]:.6g} s ({phase} phase, sample {i} of {len(traj)})"

    try:
        motion, J = _joint_motion(leg, traj.p, traj.v, traj.a, where)
    except WorkspaceError as exc:
        raise WorkspaceError(
            f"HyQ {leg.leg} leg cannot follow the {_describe_gait(spec)}: {exc}",
            sample=exc.sample,
            time_s=None if exc.sample is None else float(traj.t[exc.sample]),
            foot_m=exc.foot_m,
            limit=exc.limit,
        ) from None
    f = _world_vectors(
        leg,
        sample_array(
            traj.f_ground, 3, "ground force", len(traj), broadcast=True, error=LegPinError
        ),
    )
    tau = _torques(leg, motion.q, motion.qd, motion.qdd, f, J)
    return HyQGait(trajectory=traj, motion=motion, tau=tau, power_w=tau * motion.qd)


def max_step(
    leg: HyQLeg, spec: GaitSpec, samples: int = 401, tol_m: float = 1e-5
) -> tuple[float, str]:
    """Longest step HyQ's leg can walk with the other settings of ``spec`` (closed-form kinematics).

    Bisection on the step from 0 (the set of reachable steps is taken to be an interval from 0).

    Args:
        leg: The HyQ leg.
        spec: Gait (its step is ignored; its height is used as given).
        samples: Samples per period checked.
        tol_m: Bisection tolerance on the step [m].

    Returns:
        (step [m], the limit met just beyond it), e.g. ``(0.91, "KFE limit")``; the limit is ""
        when the step reaches 10 m (no limit met).

    Raises:
        WorkspaceError: Even a zero step is out of reach (the message names the limit).
    """

    def failure(step: float):
        traj = gait_trajectory(dataclasses.replace(spec, step_m=step), samples)
        sol = _kin.solve(leg.geometry, traj.p)
        bad = np.flatnonzero(sol.code != _kin.OK)
        return (sol, traj, bad) if bad.size else None

    first = failure(0.0)
    if first is not None:
        sol, traj, bad = first
        _raise_unreachable(
            leg, sol, traj.p, f"max_step ({_describe_gait(dataclasses.replace(spec, step_m=0.0))})"
        )
    lo, hi = 0.0, 10.0
    if failure(hi) is None:
        return hi, ""
    while hi - lo > tol_m:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if failure(mid) is None else (lo, mid)
    sol, _, bad = failure(hi)
    return lo, _failure_text(leg, sol, int(bad[0]))[0]


@dataclass(frozen=True)
class ActuatorSummary:
    """Peak effort, power and energy of three actuators over one gait period.

    It also holds the trot's energy index.

    Attributes:
        names: Actuator names.
        effort_unit: Unit of the efforts ("N m" for joints, "N" for cylinders).
        rate_unit: Unit of the rates ("rad/s" or "m/s").
        peak_effort: max |effort| per actuator, (3,) [effort_unit].
        peak_effort_time_s: When it occurs (first instant), (3,) [s].
        peak_rate: max |rate| per actuator, (3,) [rate_unit].
        peak_power_w: max |effort rate| per actuator, (3,) [W].
        peak_total_power_w: max over time of sum_j |effort_j rate_j| [W].
        energy_j: PE = legs x integral of sum_j |effort_j rate_j| dt over the samples (signed
            integrand if ``signed``) [J].
        eta: Energy index PE / (weight distance) (paper eq. 107) [-].
        legs: Number of identical legs counted in PE.
        weight_n: m g [N].
        distance_m: L1, distance travelled per period [m].
        signed: Whether the integrand was signed.
        effort_limit: Actuator effort limits if known, (3,) [effort_unit], else None.
        rate_limit: Actuator rate limits if known, (3,) [rate_unit], else None.
    """

    names: tuple[str, ...]
    effort_unit: str
    rate_unit: str
    peak_effort: np.ndarray
    peak_effort_time_s: np.ndarray
    peak_rate: np.ndarray
    peak_power_w: np.ndarray
    peak_total_power_w: float
    energy_j: float
    eta: float
    legs: int
    weight_n: float
    distance_m: float
    signed: bool = False
    effort_limit: np.ndarray | None = None
    rate_limit: np.ndarray | None = None


def _check_summary_samples(t: np.ndarray, effort: np.ndarray, rate: np.ndarray) -> None:
    """Raise :class:`LegPinError` unless t (N,), effort and rate (N, 3) are finite, t increasing."""
    if (
        t.ndim != 1
        or t.shape[0] < 2
        or effort.shape != (t.shape[0], 3)
        or rate.shape != effort.shape
    ):
        raise LegPinError(
            "actuator summary: need t (N,), effort and rate (N, 3); "
            f"got {t.shape}, {effort.shape}, {rate.shape}"
        )
    if not (np.isfinite(t).all() and np.isfinite(effort).all() and np.isfinite(rate).all()):
        raise LegPinError("actuator summary: non-finite instants, efforts or rates")
    if not (np.diff(t) > 0).all():
        raise LegPinError("actuator summary: sample instants must be strictly increasing")


def _check_energy_index_inputs(distance_m: float, weight_n: float, legs: int) -> None:
    """Raise :class:`LegPinError` unless distance [m], weight [N] > 0 and legs an integer >= 1."""
    for what, value in (("distance L1", distance_m), ("weight m g", weight_n)):
        if not (math.isfinite(float(value)) and float(value) > 0.0):
            raise LegPinError(f"energy index: {what} = {value!r} must be > 0")
    if int(legs) != legs or legs < 1:
        raise LegPinError(f"energy index: number of legs {legs!r} must be an integer >= 1")


def actuator_summary(
    t_s,
    effort,
    rate,
    *,
    distance_m: float,
    names: Sequence[str],
    effort_unit: str,
    rate_unit: str,
    legs: int = TROT_LEGS,
    weight_n: float = TROT_WEIGHT_N,
    signed: bool = False,
    effort_limit=None,
    rate_limit=None,
) -> ActuatorSummary:
    """Peaks, energy and energy index of one leg's actuators sampled over one period.

    PE = legs x trapezoidal integral over ``t_s`` of sum_j |effort_j rate_j| (the legs being
    identical and shifted in phase, each contributes the same integral over a period);
    eta = PE / (weight_n distance_m).

    Args:
        t_s: Sample instants covering one period, (N,) [s], increasing.
        effort: Actuator efforts, (N, 3) [N m or N].
        rate: Actuator rates, (N, 3) [rad/s or m/s], conjugate to the efforts (effort x rate in W).
        distance_m: L1, distance travelled per period [m], > 0.
        names: Three actuator names.
        effort_unit: Unit label of the efforts.
        rate_unit: Unit label of the rates.
        legs: Number of legs, >= 1.
        weight_n: m g [N], > 0.
        signed: Integrate effort x rate with its sign instead of its magnitude.
        effort_limit: Optional effort limits (3,), reported only.
        rate_limit: Optional rate limits (3,), reported only.

    Returns:
        The :class:`ActuatorSummary`.

    Raises:
        LegPinError: Mismatched shapes, non-finite values, non-increasing instants, non-positive
            distance, weight or leg count.
    """
    t = np.asarray(t_s, dtype=float)
    effort, rate = np.asarray(effort, dtype=float), np.asarray(rate, dtype=float)
    _check_summary_samples(t, effort, rate)
    _check_energy_index_inputs(distance_m, weight_n, legs)
    power = effort * rate
    magnitude = np.abs(power)
    integrand = power.sum(axis=1) if signed else magnitude.sum(axis=1)
    energy = float(legs) * float(np.trapezoid(integrand, t))
    peak_idx = np.argmax(np.abs(effort), axis=0)
    return ActuatorSummary(
        names=tuple(names),
        effort_unit=effort_unit,
        rate_unit=rate_unit,
        peak_effort=np.abs(effort).max(axis=0),
        peak_effort_time_s=t[peak_idx],
        peak_rate=np.abs(rate).max(axis=0),
        peak_power_w=magnitude.max(axis=0),
        peak_total_power_w=float(magnitude.sum(axis=1).max()),
        energy_j=energy,
        eta=energy / (float(weight_n) * float(distance_m)),
        legs=int(legs),
        weight_n=float(weight_n),
        distance_m=float(distance_m),
        signed=bool(signed),
        effort_limit=None if effort_limit is None else np.asarray(effort_limit, dtype=float),
        rate_limit=None if rate_limit is None else np.asarray(rate_limit, dtype=float),
    )


def energy_sweep_specs() -> dict[str, list[GaitSpec]]:
    """The energy-index sweeps of Fig. 6a and 7a: one leg's cycle of the paper's trot at each step.

    Each is :meth:`TrotSpec(direction, step, lift).gait() <leg_pin.motion.trot.TrotSpec.gait>` (1 s
    period: swing 0.5 s, stance 0.5 s; 1200 N stance load) at the hybrid leg's nominal height
    (``default_parameters().nominal_height``).

    Returns:
        {"straight": lift 0.10 m, steps 0.1-0.9 m by 0.1; "lateral": lift 0.05 m, steps 0.05-0.25 m
        by 0.05}.
    """
    from ...model.params import default_parameters

    height_m = default_parameters().nominal_height
    return {
        "straight": [
            TrotSpec("straight", round(0.1 * k, 10), 0.10, height_m=height_m).gait()
            for k in range(1, 10)
        ],
        "lateral": [
            TrotSpec("lateral", round(0.05 * k, 10), 0.05, height_m=height_m).gait()
            for k in range(1, 6)
        ],
    }
