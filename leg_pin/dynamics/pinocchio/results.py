"""Result types of the Pinocchio model: joint trajectory, inverse and forward dynamics results."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import numpy.typing as npt

__all__ = [
    "ForwardDynamicsResult",
    "InverseDynamicsResult",
    "JointTrajectory",
    "merge_trajectories",
]


@dataclass(frozen=True)
class JointTrajectory:
    """Constraint-consistent joint trajectory of the tree model, with its foot-level maps.

    Attributes:
        q: Joint coordinates, (N, 15) [rad or m].
        qdot: Joint velocities, (N, 15) [rad/s or m/s].
        qddot: Joint accelerations, (N, 15) [rad/s^2 or m/s^2].
        z_map: Z, foot velocity (hip axes) -> qdot at fixed q, (N, 15, 3) [rad/m or 1].
        foot_jacobian: J_foot, the foot point's translation Jacobian in hip axes, (N, 3, 15).
        loop_entries: Non-zero entries of J_c, (N, n) [m or 1].
        loop_entry_index: Their flat indices in an (18, 15) matrix, (n,).
    """

    q: npt.NDArray[np.float64]
    qdot: npt.NDArray[np.float64]
    qddot: npt.NDArray[np.float64]
    z_map: npt.NDArray[np.float64]
    foot_jacobian: npt.NDArray[np.float64]
    loop_entries: npt.NDArray[np.float64]
    loop_entry_index: npt.NDArray[np.intp]

    @cached_property
    def loop_jacobian(self) -> npt.NDArray[np.float64]:
        """J_c, the 18 loop rows in leg-frame axes, (N, 18, 15) [m or 1].

        The six plane-normal rows are identically zero.
        """
        n, nv = self.q.shape
        jc = np.zeros((n, 18 * nv))
        jc[:, self.loop_entry_index] = self.loop_entries
        return jc.reshape(n, 18, nv)


@dataclass(frozen=True)
class InverseDynamicsResult:
    """Cylinder forces and loop forces along a foot trajectory.

    Attributes:
        tau: Cylinder forces (upper AB, lower CD, swing KN), (N, 3) [N]; > 0 pushes apart.
        lam: Loop forces, 3 per loop in the order of ``ClosedLoopLeg.constraint_models``, on the
            body of the loop's first frame, leg-frame axes, (N, 18) [N]; plane-normal entries 0.
        q: Joint coordinates, (N, 15).
        qdot: Joint velocities, (N, 15).
        qddot: Joint accelerations, (N, 15).
        lengths: Cylinder lengths (l2, l4, l8) = actuated q, (N, 3) [m].
        ldot: Cylinder rates, (N, 3) [m/s].
        residual: S^T tau + J_c^T lam - (rnea(q, qdot, qddot) - J_foot^T F_ground), (N, 15)
            [N or N m].
        rnea: rnea(q, qdot, qddot), (N, 15) [N or N m].
        trajectory: The joint trajectory and its Jacobians.
    """

    tau: npt.NDArray[np.float64]
    lam: npt.NDArray[np.float64]
    q: npt.NDArray[np.float64]
    qdot: npt.NDArray[np.float64]
    qddot: npt.NDArray[np.float64]
    lengths: npt.NDArray[np.float64]
    ldot: npt.NDArray[np.float64]
    residual: npt.NDArray[np.float64]
    rnea: npt.NDArray[np.float64]
    trajectory: JointTrajectory


@dataclass(frozen=True)
class ForwardDynamicsResult:
    """Output of ``pin.constraintDynamics`` per sample.

    Attributes:
        qddot: Joint accelerations, (N, 15).
        foot_acceleration: Classical acceleration of the foot point, hip axes, (N, 3) [m/s^2].
        iterations: Proximal iterations used per sample, (N,).
    """

    qddot: npt.NDArray[np.float64]
    foot_acceleration: npt.NDArray[np.float64]
    iterations: npt.NDArray[np.int_]


def merge_trajectories(parts: list[JointTrajectory]) -> JointTrajectory:
    """One :class:`JointTrajectory` of consecutive chunks."""
    if len(parts) == 1:
        return parts[0]
    fields = ("q", "qdot", "qddot", "z_map", "foot_jacobian", "loop_entries")
    merged = {name: np.concatenate([getattr(t, name) for t in parts]) for name in fields}
    return JointTrajectory(**merged, loop_entry_index=parts[0].loop_entry_index)
