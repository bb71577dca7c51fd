"""The closed-loop Pinocchio model: its types, the loop sidecar, the constraint diagnostics.

Load a model with :func:`leg_pin.loaders.load_pinocchio` (the packaged URDF, your own URDF, or
built in memory from :class:`~leg_pin.model.params.LegParameters`). The URDF holds the spanning
tree; the sidecar YAML names the loop closures (pairs of frames on the two bodies sharing a pin)
and the actuated joints. Each loop becomes one ``pin.RigidConstraintModel``. Planar loops closed
by 3-D point constraints have one redundant (out-of-plane) row each, so the stacked constraint
Jacobian is rank deficient by design: :func:`diagnose` reports its rank and the mechanism's
    mobility.

The records and the sidecar's reader are defined in the private ``_closed_loop``, below both this
module and the builders (``builders``) that use them, and re-exported here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ._closed_loop import (
    MAX_URDF_BYTES as MAX_URDF_BYTES,
)  # the records and the sidecar, re-exported
from ._closed_loop import ClosedLoopLeg as ClosedLoopLeg
from ._closed_loop import ClosedLoopModel
from ._closed_loop import LoopSidecar as LoopSidecar
from ._closed_loop import read_sidecar as read_sidecar
from ._closed_loop import urdf_dir as urdf_dir

#: Relative singular-value threshold used to count the constraint Jacobian's rank.
RANK_RTOL = 1e-9


def loop_residuals(leg: ClosedLoopModel, data: pin.Data, q: np.ndarray) -> np.ndarray:
    """Position error of every loop at ``q``, frame 1 minus frame 2 in the hip frame [m].

    Args:
        leg: The closed-loop model.
        data: Its data (the forward kinematics is run into it).
        q: Configuration, (nq,).

    Returns:
        (n_loops, 3) residuals [m].
    """
    pin.framesForwardKinematics(leg.model, data, q)
    out = np.empty((len(leg.loop_frames), 3))
    for k, (a, b) in enumerate(leg.loop_frames):
        ia, ib = leg.model.getFrameId(a), leg.model.getFrameId(b)
        out[k] = data.oMf[ia].translation - data.oMf[ib].translation
    return out


def constraint_jacobian(leg: ClosedLoopModel, data: pin.Data, q: np.ndarray) -> np.ndarray:
    """Jacobian of the stacked loop residuals (3 rows per loop, hip axes) w.r.t. v."""
    pin.computeJointJacobians(leg.model, data, q)
    pin.updateFramePlacements(leg.model, data)
    rows = []
    world = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    for a, b in leg.loop_frames:
        ja = pin.getFrameJacobian(leg.model, data, leg.model.getFrameId(a), world)[:3]
        jb = pin.getFrameJacobian(leg.model, data, leg.model.getFrameId(b), world)[:3]
        rows.append(ja - jb)
    return np.vstack(rows)


@dataclass
class Diagnosis:
    """Constraint analysis at one configuration.

    Attributes:
        nv: Tree degrees of freedom.
        rows: Stacked constraint rows.
        rank: Rank of the constraint Jacobian (singular values above RANK_RTOL x largest).
        mobility: nv - rank, the mechanism's degrees of freedom.
        redundant_rows: rows - rank (one per planar loop closed with a 3-D point).
        singular_values: All singular values of the constraint Jacobian.
        max_residual_m: Largest loop position error [m].
        actuated_full_rank: The actuated coordinates (and a free-flyer base) parametrise the motion:
            the constraint Jacobian restricted to the passive columns has full column rank.
    """

    nv: int
    rows: int
    rank: int
    mobility: int
    redundant_rows: int
    singular_values: np.ndarray
    max_residual_m: float
    actuated_full_rank: bool

    def __str__(self) -> str:
        """One line: rows, rank, mobility, largest residual, whether the actuation is singular."""
        return (
            f"constraint rows {self.rows}, rank {self.rank} ({self.redundant_rows} redundant), "
            f"tree dof {self.nv}, "
            f"mobility {self.mobility}, largest loop residual {self.max_residual_m:.3e} m, "
            f"actuation {'non-singular' if self.actuated_full_rank else 'SINGULAR'}"
        )


def diagnose(leg: ClosedLoopModel, q: np.ndarray, data: pin.Data | None = None) -> Diagnosis:
    """Rank of the constraint Jacobian and mobility of the mechanism at ``q``."""
    data = data or leg.create_data()
    residual = loop_residuals(leg, data, q)
    jac = constraint_jacobian(leg, data, q)
    sv = np.linalg.svd(jac, compute_uv=False)
    rank = int(np.sum(sv > RANK_RTOL * sv[0]))
    # Passive joints: neither actuated nor the free-flyer base (whose motion no loop constrains).
    base = (
        np.arange(6) if leg.model.joints[1].shortname() == "JointModelFreeFlyer" else np.arange(0)
    )
    passive = np.setdiff1d(np.arange(leg.model.nv), np.concatenate([leg.actuated_idx_v, base]))
    sv_p = np.linalg.svd(jac[:, passive], compute_uv=False)
    rank_p = int(np.sum(sv_p > RANK_RTOL * sv[0]))
    return Diagnosis(
        nv=leg.model.nv,
        rows=jac.shape[0],
        rank=rank,
        mobility=leg.model.nv - rank,
        redundant_rows=jac.shape[0] - rank,
        singular_values=sv,
        max_residual_m=float(np.abs(residual).max()),
        actuated_full_rank=rank_p == rank and len(passive) - rank_p == 0,
    )
