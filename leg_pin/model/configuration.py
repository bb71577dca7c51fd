"""Closed-loop configurations of the Pinocchio model.

* :func:`configuration_from_pose` (and the foot-point / cylinder-length shortcuts): the exact q
  of an analytic pose, every loop closed to round-off.
* :func:`close_loops`: generic Newton projection on the loop residuals, from any nearby q,
  optionally holding the actuated coordinates fixed.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from ..errors import SingularityError, WorkspaceError
from .description import joint_values
from .kinematics import LegPose, forward_kinematics, inverse_kinematics
from .loader import ClosedLoopLeg, constraint_jacobian, loop_residuals
from .params import LegParameters, resolve_parameters


def configuration_from_pose(
    leg: ClosedLoopLeg,
    pose: LegPose,
    params: LegParameters | None = None,
    reference: dict[str, float] | None = None,
) -> np.ndarray:
    """Joint coordinates q of the model for every sample of an analytic pose.

    Args:
        leg: The loaded model.
        pose: Analytic pose of N samples.
        params: The parameters the model was generated from (default: the packaged ones).
        reference: :func:`~leg_pin.model.description.reference_angles` of ``params``, for a caller
            that converts many poses of the same leg (computed here otherwise).

    Returns:
        q of shape (N, nq).
    """
    params = resolve_parameters(params)
    values = joint_values(pose, params, reference)
    model = leg.model
    q = np.zeros((len(pose), model.nq))
    for joint_id in range(1, model.njoints):
        name = model.names[joint_id]
        q[:, model.joints[joint_id].idx_q] = values[name]
    return q


def configuration_from_foot(
    leg: ClosedLoopLeg, foot: npt.ArrayLike, params: LegParameters | None = None
) -> np.ndarray:
    """Joint coordinates q of foot point(s) in the hip frame.

    Args:
        leg: The loaded model.
        foot: Foot point, shape (3,), or N of them, shape (N, 3) [m] (hip frame).
        params: The parameters the model was generated from (default: the packaged ones).

    Returns:
        q of shape (nq,) for one point, (N, nq) for N.

    Raises:
        WorkspaceError: A foot point lies outside the workspace.
    """
    single = np.ndim(foot) == 1
    q = configuration_from_pose(leg, inverse_kinematics(foot, params), params)
    return q[0] if single else q


def configuration_from_lengths(
    leg: ClosedLoopLeg, lengths, params: LegParameters | None = None
) -> np.ndarray:
    """Joint coordinates q of cylinder lengths (l2, l4, l8) [m], shape (3,) or (N, 3)."""
    single = np.ndim(lengths) == 1
    q = configuration_from_pose(leg, forward_kinematics(lengths, params), params)
    return q[0] if single else q


def close_loops(
    leg: ClosedLoopLeg,
    q0: np.ndarray,
    hold_actuated: bool = False,
    tol: float = 1e-13,
    max_iterations: int = 50,
    data: pin.Data | None = None,
) -> np.ndarray:
    """Project q0 onto the loop-closure manifold by Newton steps on the loop residuals.

    Each step is the minimum-norm least-squares correction ``dq = -J^+ r`` (the redundant
    out-of-plane rows make J rank deficient; the pseudo-inverse handles them), halved until the
    residual norm decreases.

    Args:
        leg: The loaded model.
        q0: Starting configuration (nq,), near a closed one.
        hold_actuated: Keep the actuated coordinates (cylinder lengths) at their q0 values and
            move only the passive joints.
        tol: Stop when the largest loop position error is below this [m].
        max_iterations: Give up after this many steps.
        data: Optional Pinocchio data to reuse.

    Raises:
        WorkspaceError: q0 is not finite or has the wrong size.
        SingularityError: No convergence (q0 too far, or a singular configuration).
    """
    q = np.array(q0, dtype=float)
    if q.shape != (leg.model.nq,) or not np.isfinite(q).all():
        raise WorkspaceError(
            f"q0 must be a finite vector of size nq = {leg.model.nq}, got shape {q.shape}"
        )
    data = data or leg.create_data()
    columns = np.arange(leg.model.nv)
    if hold_actuated:
        columns = np.setdiff1d(columns, leg.actuated_idx_v)
    r = loop_residuals(leg, data, q).ravel()
    error = float(np.abs(r).max())
    for _ in range(max_iterations):
        if error < tol:
            return q
        jac = constraint_jacobian(leg, data, q)[:, columns]
        step, *_ = np.linalg.lstsq(jac, -r, rcond=1e-10)
        dv = np.zeros(leg.model.nv)
        dv[columns] = step
        # Backtracking on the residual norm keeps the iteration from jumping to another branch.
        norm = float(np.linalg.norm(r))
        for _halving in range(20):
            trial = pin.integrate(leg.model, q, dv)
            r_trial = loop_residuals(leg, data, trial).ravel()
            if np.linalg.norm(r_trial) < norm or norm < 1e-14:
                break
            dv *= 0.5
        q, r = trial, r_trial
        error = float(np.abs(r).max())
    if error < tol:
        return q
    held = (
        f" with the cylinder lengths held at {q[leg.actuated_idx_q].tolist()} m"
        if hold_actuated
        else ""
    )
    raise SingularityError(
        f"loop closure did not converge in {max_iterations} Newton steps{held}: "
        f"largest loop residual {error:.3e} m > tolerance {tol:g} m "
        "(start too far from a closed configuration, lengths that cannot "
        "assemble the mechanism, or a singularity)"
    )
