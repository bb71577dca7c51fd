"""Forces of many foot trajectories through one registry model, failures reported per trajectory.

The batching of the energy sweeps (:func:`leg_pin.analysis.energy.trot_energies`, the study's
sweeps): one dynamics call for every valid trajectory, a :class:`PointFailure` for each one
outside the workspace or at a singular sample, so that the rest of a sweep completes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ...dynamics.base import DynamicsModel
from ...errors import LegPinError, SingularityError, WorkspaceError
from ...model.params import LegParameters
from ...motion.gait import FootTrajectory, check_workspace

__all__ = ["PointFailure", "batched_dynamics", "foot_forces"]


def foot_forces(
    dynamics: DynamicsModel, p: np.ndarray, v: np.ndarray, a: np.ndarray, f_ground: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Cylinder forces [N] and rates [m/s], each (N, 3), of a registry model along foot samples.

    Args:
        dynamics: A model of the registry (``get_model(name, params)``).
        p: Foot positions, hip frame, (N, 3) [m].
        v: Foot velocities, (N, 3) [m/s].
        a: Foot accelerations, (N, 3) [m/s^2].
        f_ground: Force of the ground on the foot, (N, 3) [N].
    """
    result = dynamics.inverse_dynamics(p, v, a, f_ground)
    return np.asarray(result.tau), np.asarray(result.ldot)


@dataclass(frozen=True)
class PointFailure:
    """A sweep point that could not be evaluated.

    Attributes:
        index: Position of the point in the sweep.
        reason: "workspace" or "singular".
        message: The error's message (which sample, when, where, which limit).
        time_s: Instant of the first bad sample [s] (None if unknown).
        foot_m: Foot point of the first bad sample [m] (None if unknown).
    """

    index: int
    reason: str
    message: str
    time_s: float | None = None
    foot_m: tuple[float, float, float] | None = None

    @staticmethod
    def from_error(index: int, exc: LegPinError) -> PointFailure:
        """Record why the sweep point ``index`` failed.

        Args:
            index: Position of the point in the sweep.
            exc: The error the point raised (a :class:`SingularityError` or a workspace error that
                may carry ``time_s`` [s] and ``foot_m`` [m] of its first bad sample).

        Returns:
            The :class:`PointFailure` with the error's one-line message.
        """
        reason = "singular" if isinstance(exc, SingularityError) else "workspace"
        foot = getattr(exc, "foot_m", None)
        foot_m = None
        if foot is not None:
            x, y, z = (float(c) for c in foot)
            foot_m = (x, y, z)
        return PointFailure(
            index=index,
            reason=reason,
            message=" ".join(str(exc).split()),
            time_s=getattr(exc, "time_s", None),
            foot_m=foot_m,
        )


def batched_dynamics(
    trajectories: Sequence[FootTrajectory], params: LegParameters | None, dynamics: DynamicsModel
) -> list[tuple[np.ndarray, np.ndarray] | PointFailure]:
    """Forces and rates of many trajectories in one dynamics call, failures reported per trajectory.

    Each trajectory is first checked against the workspace; the valid ones are concatenated and
    evaluated in a single call. If that call meets a singular sample, the valid trajectories are
    evaluated one by one so that only the offending ones are reported.

    Args:
        trajectories: Foot trajectories (hip frame).
        params: Leg parameters (default: the packaged ones).
        dynamics: A model of the registry (``get_model(model, params)``).

    Returns:
        Per trajectory, (tau, ldot) each (N_k, 3), or a :class:`PointFailure`.
    """
    out: list = [None] * len(trajectories)
    valid = []
    for k, traj in enumerate(trajectories):
        try:
            check_workspace(traj, params)
        except WorkspaceError as exc:
            out[k] = PointFailure.from_error(k, exc)
            continue
        valid.append(k)
    if not valid:
        return out
    cat = [
        np.concatenate([getattr(trajectories[k], name) for k in valid])
        for name in ("p", "v", "a", "f_ground")
    ]
    try:
        tau, ldot = foot_forces(dynamics, *cat)
    except SingularityError:
        for k in valid:
            traj = trajectories[k]
            try:
                out[k] = foot_forces(dynamics, traj.p, traj.v, traj.a, traj.f_ground)
            except SingularityError as exc:
                out[k] = PointFailure.from_error(k, exc)
        return out
    bounds = np.cumsum([0] + [len(trajectories[k]) for k in valid])
    for k, lo, hi in zip(valid, bounds[:-1], bounds[1:], strict=True):
        out[k] = (tau[lo:hi], ldot[lo:hi])
    return out
