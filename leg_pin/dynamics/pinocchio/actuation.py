"""The leg's actuation solve: cylinder forces from the joint-space force on the loop null space.

On the constrained tree model of the leg, the 15 joint equations read
``S^T tau + J_c^T lam = b`` (b = rnea - J_foot^T F_ground, S the selection of the three cylinder
coordinates). Projecting on the loop null space Z (qdot = Z v, J_c Z = 0) removes the loop
forces: ``Z^T S^T tau = Z^T b``, and with ``GV = S Z`` (l_dot = GV v)

    tau = GV^-T Z^T b.

:func:`actuation_forces` does this for N samples, with the singularity check of the actuation map GV
(a cylinder at its dead point). Every leg of the whole quadruped (:mod:`leg_pin.quadruped.dynamics`)
uses it; the single leg (:class:`~leg_pin.dynamics.pinocchio.LegDynamics`) runs the same solve
written out as a row program (the tests compare the two). It needs numpy only.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from ...errors import SingularityError
from ._block_triangular import condition_estimate, inverse_small

__all__ = ["SINGULAR_CONDITION", "actuation_forces", "check_singular"]

#: Condition estimate (max|a_ij| max|(a^-1)_ij|) of A or of GV above which a sample is reported as
#: singular. Over the workspace A stays below ~12 and GV below ~70; near a cylinder's dead point
#: GV's estimate grows like 3.7 / s with s the transmission sine, so 1e7 flags s < ~4e-7, close to
#: the hand-derived model's threshold (``leg_pin.dynamics.hand.SINGULARITY_TOLERANCE`` = 1e-6 on s).
SINGULAR_CONDITION = 1e7


def _foot_point(foot_m: npt.NDArray[np.float64]) -> Callable[[int], str]:
    return lambda i: f"sample {i}, foot point {np.round(foot_m[i], 6).tolist()} m"


def check_singular(
    cond: npt.NDArray[np.float64],
    what: str,
    foot_m: npt.NDArray[np.float64],
    describe: Callable[[int], str] | None = None,
) -> None:
    """Raise for the first sample whose condition estimate exceeds :data:`SINGULAR_CONDITION`.

    A nan estimate counts as exceeding it.

    Args:
        cond: Condition estimates per sample, (N,) [-].
        what: The matrix, for the message (e.g. ``"the actuation map GV = d l / d p"``).
        foot_m: Foot points of the samples, hip frame, (N, 3) [m] (for the message).
        describe: Sample index -> where it is, for the message (default: its index and foot point).

    Raises:
        SingularityError: Naming the sample, the matrix, its estimate and the limit.
    """
    bad = ~(cond <= SINGULAR_CONDITION)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        where = (describe or _foot_point(foot_m))(i)
        raise SingularityError(
            f"{where}: {what} is singular "
            f"(condition number estimate {cond[i]:.3e} > {SINGULAR_CONDITION:g})"
        )


def actuation_forces(
    z_map: npt.NDArray[np.float64],
    joint_force: npt.NDArray[np.float64],
    actuated_idx_v: npt.ArrayLike,
    foot_m: npt.NDArray[np.float64],
    *,
    describe: Callable[[int], str] | None = None,
) -> npt.NDArray[np.float64]:
    """Cylinder forces tau = GV^-T Z^T b of N samples, GV = S Z checked for singularity.

    Args:
        z_map: Z, foot velocity (hip axes) -> joint velocities at fixed q, (N, nv, 3) [rad/m or 1].
        joint_force: b, the joint-space force the cylinders and loops balance,
            rnea(q, qdot, qddot) - J_foot^T F_ground, (N, nv) [N or N m].
        actuated_idx_v: Velocity indices of the three cylinder coordinates (upper AB, lower CD,
            swing KN), (3,).
        foot_m: Foot points of the samples, hip frame, (N, 3) [m] (for the error message).
        describe: Sample index -> where it is, for the error message (default: the index and
            the foot point).

    Returns:
        tau, (N, 3) [N]; > 0 pushes a cylinder apart.

    Raises:
        SingularityError: A sample whose GV has a condition estimate above
            :data:`SINGULAR_CONDITION` (a cylinder at its dead point).
    """
    gv = z_map[:, np.asarray(actuated_idx_v, dtype=np.intp)]  # l_dot = GV v
    gv_inv = inverse_small(gv)
    check_singular(
        condition_estimate(gv, gv_inv), "the actuation map GV = d l / d p", foot_m, describe
    )
    return ((joint_force[:, None, :] @ z_map) @ gv_inv)[:, 0]  # (GV^-T Z^T b)^T = b^T Z GV^-1
