"""Constrained inverse and forward dynamics of the leg with Pinocchio, along a foot trajectory.

Given a foot trajectory (p, v, a) in the hip frame and the force of the ground on the foot, this
module builds constraint-consistent joint trajectories of the closed-loop model of
:func:`~leg_pin.loaders.load_pinocchio` and solves for the three cylinder forces. Everything is batched
over samples: arrays are (N, ...), SI units, hip frame unless stated otherwise.

Position level
    q comes from the analytic pose (:func:`~leg_pin.model.configuration.configuration_from_pose`,
    every loop closed to round-off).

Velocity level
    One ``pin.computeJointJacobians`` call per sample gives the world-frame joint Jacobian J
    (column k: the spatial motion of joint k, linear part at the hip origin O). A point P
    carried by body j moves with ``J_P qdot``, ``J_P = J_lin - [P]x J_ang`` restricted to the
    columns supporting j (what ``pin.getFrameJacobian(..., LOCAL_WORLD_ALIGNED)`` returns). Each
    loop k is a pin shared by two bodies whose frames coincide at the mechanism point P_k (taken
    from the analytic pose; at construction each loop's frames are matched to a mechanism point
    against Pinocchio's frame placements, and the tests compare the Jacobians with
    ``pin.getConstraintsJacobian`` and ``pin.getFrameJacobian`` to round-off); its
    rows ``J_c,k = R_leg^T (J_P,1 - J_P,2)`` are expressed in the leg-frame axes (the hip frame
    rolled by the hip roll phi). Every loop is planar, so one row per loop, along its plane
    normal, is identically zero (18 rows, rank 12): leg-frame y for the five loops of the leg
    plane, x for the swing-cylinder loop K (lateral plane x = x_M). These rows are located, not
    assumed: at construction the row of each loop that vanishes at several configurations is
    found and the remaining 12 are checked to be independent. With the foot rows,

        A qdot = [J_sel; R_leg^T J_foot] qdot = [0; R_leg^T v],   Z = A^-1[:, 12:] R_leg^T,

    qdot = Z v: Z maps the foot velocity (hip axes) to qdot (J_c Z = 0, J_foot Z = I).

Acceleration level
    The classical acceleration of P at qddot = 0 (the drift) is
    ``gamma_P = a_j + alpha_j x P + omega_j x v_P``: (a_j, alpha_j) is body j's spatial
    acceleration at O at qddot = 0, ``sum_{k in support(j)} dJ_k qdot_k``, with
    ``dJ_k = V_parent(k) x J_k`` (spatial cross product, V the bodies' spatial velocities from J
    and qdot). This is Pinocchio's ``data.dJ`` of ``computeJointJacobiansTimeVariation`` (the
    tests compare the two to round-off), here obtained without a second Pinocchio pass. Then

        A qddot = [-gamma_sel; R_leg^T (a - gamma_foot)].

    Drift terms are used rather than a particular solution of ``pin.constraintDynamics`` plus a
    null-space correction because they are exact (no proximal iterations) and cost no extra
    Pinocchio call; ``pin.constraintDynamics`` stays as the independent forward check.

    A is block lower-triangular up to a permutation of rows and columns (the hip roll, the swing
    loop, the pantograph, and each planar cylinder loop form separate blocks), found once at
    construction from its sparsity (:mod:`leg_pin.dynamics._block_triangular`); A^-1 is then built
    block by block (one 8x8 block, inverted through a 2x2 border around three 2x2 rhombus blocks;
    the rest 1x1 and 2x2). Measured side by side on the same
    samples (``python -m leg_pin.dynamics._solver_comparison``), this costs about a third of the
    batched ``numpy.linalg.solve`` calls on the stacked (N, 15, 15) systems the model would need
    instead (three solves and the inverse for the singularity estimate) and less than the three
    solves alone, so the block form is kept. Entries outside that structure are exact zeros or
    round-off (|x| <= 1e-12 of the largest entry, checked on every call). Which entries of the
    Jacobians are computed and where they go is worked out once, at construction
    (:mod:`leg_pin.dynamics._constraint_index`).

Batching
    Every step is batched over samples, in chunks of :data:`CHUNK_SAMPLES` (the samples are
    independent: any chunk size gives the same numbers bit for bit). Sums over a body's
    supporting joints walk the tree rather than multiplying by a 0/1 matrix, so no large BLAS
    call starts BLAS threads, which on a shared 2-core machine cost more than they save.

Dynamics
    ``pin.rneaInParallel`` (one call for all samples) gives b0 = rnea(q, qdot, qddot). With S the
    selection of the three cylinder coordinates (upper AB, lower CD, swing KN),

        S^T tau + J_c^T lam = b0 - J_foot^T F_ground = b.

    [S^T, J_sel^T] is square and regular away from singularities, so tau and the 12 in-plane loop
    forces are unique; the six plane-normal components of lam multiply zero rows of J_c and are
    undetermined (returned as 0). Projecting on Z (J_c Z = 0): ``GV^T tau = Z^T b`` with
    ``GV = S Z`` (l_dot = GV v), so ``tau = GV^-T Z^T b``; the loop forces solve
    ``A^T [lam_sel; 0] = b - S^T tau``. tau > 0 pushes the cylinder apart (it is the generalised
    force on the prismatic coordinate = cylinder length). lam_k is the force on the body of the
    loop's first frame from the body of its second frame, leg-frame axes [N].

Forward direction
    :meth:`LegDynamics.forward_dynamics` feeds ``S^T tau + J_foot^T F_ground`` to
    ``pin.constraintDynamics`` (proximal settings: the zero rows make its plain Cholesky
    singular) and returns qddot and Pinocchio's classical foot acceleration.

Energies and foot-coordinate maps
    ``pin.computeKineticEnergy`` and ``pin.computePotentialEnergy`` per sample; GV_pin = S Z and
    D_pin = Z^T M Z (M from ``pin.crba``) for comparison with the hand-derived model.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from typing import TypeVar

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from .._samples import sample_array
from ..errors import LegPinError, ModelFileError, ParameterError, SingularityError
from ..loaders import load_pinocchio
from ..model.configuration import configuration_from_pose
from ..model.description import reference_angles
from ..model.kinematics import LegPose, inverse_kinematics
from ..model.loader import ClosedLoopLeg
from ..model.params import LegParameters, default_parameters
from ._block_triangular import condition_estimate, inverse_small
from ._constraint_index import STRUCTURAL_ZERO_RTOL, body_sums, entry_index, foot_map_index, kept_loop_rows
from .base import DynamicsResult

#: Condition estimate (max|a_ij| max|(a^-1)_ij|) of A or of GV above which a sample is reported as
#: singular. Over the workspace A stays below ~12 and GV below ~70; near a cylinder's dead point
#: GV's estimate grows like 3.7 / s with s the transmission sine, so 1e7 flags s < ~4e-7, close to
#: the hand-derived model's threshold (lagrangian.SINGULARITY_TOLERANCE = 1e-6 on s).
SINGULAR_CONDITION = 1e7
#: pin.constraintDynamics proximal settings. Its absolute residual includes the undetermined
#: plane-normal rows and never vanishes, so convergence is judged by the change of the loop forces
#: between iterations [N]. PROX_MU is the proximal regularisation added to the Delassus matrix.
PROX_ABSOLUTE_ACCURACY = 1e-14
PROX_LAMBDA_STEP_N = 1e-6
PROX_MU = 1e-6
PROX_MAX_ITER = 30
#: Samples per pass of the batched pipeline: small enough that the (chunk, 15, 15) temporaries stay
#: in cache, large enough that the per-pass Python overhead is small (measured on the validation gait).
CHUNK_SAMPLES = 512

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
_T = TypeVar("_T")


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


def _abs_max(x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Largest |x| per row of (N, m), without an |x| temporary (exact: max(max x, -min x))."""
    return np.maximum(x.max(axis=1), -x.min(axis=1))


def _cross(
    a: npt.NDArray[np.float64], b: npt.NDArray[np.float64], out: npt.NDArray[np.float64] | None = None
) -> npt.NDArray[np.float64]:
    """Cross product of component-major vectors (3, ...), broadcasting over the rest.

    Args:
        a: First factors, (3, ...).
        b: Second factors, (3, ...).
        out: Array to write into, (3, ...) of the broadcast shape (``None``: a new one).

    Returns:
        a x b, (3, ...); ``out`` if given.
    """
    if out is None:
        out = np.empty((3,) + np.broadcast_shapes(a.shape[1:], b.shape[1:]))
    tmp = np.empty(out.shape[1:])
    for k, (i, j) in enumerate(((1, 2), (2, 0), (0, 1))):  # (a x b)_k = a_i b_j - a_j b_i
        np.multiply(a[i], b[j], out=out[k])
        np.multiply(a[j], b[i], out=tmp)
        out[k] -= tmp
    return out


def _to_leg_axes(
    x: npt.NDArray[np.float64],
    c: npt.NDArray[np.float64],
    s: npt.NDArray[np.float64],
    out: npt.NDArray[np.float64] | None = None,
) -> npt.NDArray[np.float64]:
    """R_x(phi)^T x of component-major vectors (3, N, ...).

    Args:
        x: Vectors in hip axes, (3, N, ...).
        c: cos phi, broadcast to (N, ...).
        s: sin phi, broadcast to (N, ...).
        out: Array to write into, (3, N, ...) or a view of that shape (``None``: a new one).

    Returns:
        The vectors in leg-frame axes, (3, N, ...); ``out`` if given.
    """
    if out is None:
        out = np.empty(x.shape)
    tmp = np.empty(x.shape[1:])
    out[0] = x[0]
    np.multiply(c, x[1], out=out[1])
    np.multiply(s, x[2], out=tmp)
    out[1] += tmp
    np.multiply(c, x[2], out=out[2])
    np.multiply(s, x[1], out=tmp)
    out[2] -= tmp
    return out


def rnea_batch(
    pool: pin.ModelPool,
    q: npt.NDArray[np.float64],
    qdot: npt.NDArray[np.float64],
    qddot: npt.NDArray[np.float64],
    num_threads: int = 1,
) -> npt.NDArray[np.float64]:
    """rnea(q, qdot, qddot) of every sample in one ``pin.rneaInParallel`` call, (N, nv).

    Args:
        pool: A ``pin.ModelPool`` of the model.
        q: Joint coordinates, (N, nq).
        qdot: Joint velocities, (N, nv).
        qddot: Joint accelerations, (N, nv).
        num_threads: Threads of the parallel call.
    """
    out = np.empty((qdot.shape[1], q.shape[0]), order="F")
    pin.rneaInParallel(
        num_threads, pool, np.asfortranarray(q.T), np.asfortranarray(qdot.T), np.asfortranarray(qddot.T), out
    )
    return out.T


@dataclass(frozen=True)
class _FootMap:
    """Position-level quantities of N samples (internal).

    Attributes: q (N, nq); t, t_inv: A permuted to block-triangular form and its inverse
    (N, nv, nv); jw: joint Jacobians (6, N, nv); pts: tracked points (3, N, F) [m]; vals_hip:
    non-zero point-Jacobian entries, hip axes (3, N, E); flat_leg: the same in leg-frame axes,
    flattened to (N, 3E) with index r * E + e; c, s: cos, sin of the hip roll (N,);
    z: foot velocity -> qdot (N, nv, 3).
    """

    q: npt.NDArray[np.float64]
    t: npt.NDArray[np.float64]
    t_inv: npt.NDArray[np.float64]
    jw: npt.NDArray[np.float64]
    pts: npt.NDArray[np.float64]
    vals_hip: npt.NDArray[np.float64]
    flat_leg: npt.NDArray[np.float64]
    c: npt.NDArray[np.float64]
    s: npt.NDArray[np.float64]
    z: npt.NDArray[np.float64]


def _merge_trajectories(parts: list[JointTrajectory]) -> JointTrajectory:
    """One :class:`JointTrajectory` of consecutive chunks."""
    if len(parts) == 1:
        return parts[0]
    fields = ("q", "qdot", "qddot", "z_map", "foot_jacobian", "loop_entries")
    merged = {name: np.concatenate([getattr(t, name) for t in parts]) for name in fields}
    return JointTrajectory(**merged, loop_entry_index=parts[0].loop_entry_index)


class LegDynamics:
    """Pinocchio dynamics of the closed-loop leg, batched over samples.

    Build once and reuse: construction copies the model (gravity set from the parameters),
    allocates Pinocchio data and a model pool for ``pin.rneaInParallel``, locates the redundant
    loop rows and the block structure of the foot-coordinate map.

    Args:
        leg: The loaded model (default: :func:`~leg_pin.loaders.load_pinocchio`).
        params: The parameters the model was generated from (default: the packaged ones).
        num_threads: Threads of ``pin.rneaInParallel`` (default 1: on a 2-core machine the
            threading overhead outweighs the gain for this small model).
        chunk_samples: Samples processed per pass (results do not depend on it, bit for bit).

    Raises:
        ModelFileError: The loops are not planar point loops, or the model's frames do not sit
            on the analytic mechanism points of ``params``.
    """

    def __init__(
        self,
        leg: ClosedLoopLeg | None = None,
        params: LegParameters | None = None,
        num_threads: int = 1,
        chunk_samples: int = CHUNK_SAMPLES,
    ) -> None:
        """Set the model up (see the class docstring)."""
        self.leg = leg or load_pinocchio("leg")
        self.params = params or default_parameters()
        self._reference_angles = reference_angles(self.params)  # the tree's zero pose, kept for every call
        self.num_threads = int(num_threads)
        self.chunk_samples = int(chunk_samples)
        if self.chunk_samples < 1:
            raise ParameterError(f"chunk_samples must be >= 1, got {chunk_samples!r}")
        model = pin.Model(self.leg.model)
        model.gravity = pin.Motion(np.array([0.0, 0.0, -self.params.gravity]), np.zeros(3))
        self.model = model
        self.data = model.createData()
        self.pool = pin.ModelPool(model, self.num_threads)
        self.idx_q = np.asarray(self.leg.actuated_idx_q)
        self.idx_v = np.asarray(self.leg.actuated_idx_v)
        self.hip_idx_q = model.joints[model.getJointId("hip_roll")].idx_q
        cms = self.leg.constraint_models
        self.n_loops = len(cms)
        foot_joint = model.frames[self.leg.foot_frame_id].parentJoint
        self._index = entry_index(model, cms, foot_joint)
        self._loop_points, self._foot_point = self._match_points()
        pose, qs = self._reference()
        jw = self.joint_jacobians(qs)
        phi = qs[:, self.hip_idx_q]
        vals_hip, flat_leg = self._entry_values(jw, self._point_stack(pose.points), np.cos(phi), np.sin(phi))
        self.kept_rows = kept_loop_rows(*self._scatter_jacobians(vals_hip, flat_leg), [cm.name for cm in cms])
        self._foot_index = foot_map_index(self._index, self.kept_rows, flat_leg)
        self._cmodels = pin.StdVec_RigidConstraintModel()
        self._cdatas = pin.StdVec_RigidConstraintData()
        for cm in cms:
            self._cmodels.append(cm)
            self._cdatas.append(cm.createData())
        self._forward_data = model.createData()
        pin.initConstraintDynamics(model, self._forward_data, self._cmodels, self._cdatas)

    # ----------------------------------------------------------------------------------- set-up
    def _reference_feet(self) -> npt.NDArray[np.float64]:
        h = self.params.nominal_height
        return np.array([[0.0, 0.0, -h], [0.08, 0.05, -0.9 * h], [-0.1, -0.06, -1.05 * h]])

    def _reference(self) -> tuple[LegPose, npt.NDArray[np.float64]]:
        pose = inverse_kinematics(self._reference_feet(), self.params)
        return pose, configuration_from_pose(self.leg, pose, self.params, self._reference_angles)

    def _match_points(self) -> tuple[list[str], str]:
        """Analytic mechanism point of each loop (both frames) and of the foot frame.

        Checked against Pinocchio's frame placements at reference configurations.

        Returns:
            The point names of the loops and of the foot.

        Raises:
            ModelFileError: A frame pair sits on no analytic mechanism point.
        """
        pose, qs = self._reference()
        model, data = self.model, self.data
        cms = self.leg.constraint_models
        foot = model.frames[self.leg.foot_frame_id]
        pairs = [(cm.joint1_id, cm.joint1_placement, cm.joint2_id, cm.joint2_placement) for cm in cms]
        pairs.append((foot.parentJoint, foot.placement, foot.parentJoint, foot.placement))
        positions = np.empty((len(pairs), 2, len(qs), 3))
        for k, q in enumerate(qs):
            pin.forwardKinematics(model, data, q)
            for f, (j1, m1, j2, m2) in enumerate(pairs):
                positions[f, 0, k] = (data.oMi[j1] * m1).translation
                positions[f, 1, k] = (data.oMi[j2] * m2).translation
        names = []
        for f in range(len(pairs)):
            found = [n for n, pts in pose.points.items() if np.abs(positions[f] - pts[None]).max() < 1e-9]
            if not found:
                raise ModelFileError(
                    f"frame pair {f} of the loops/foot sits on no analytic mechanism point: "
                    "the model does not match the parameters"
                )
            names.append(found[0])
        return names[:-1], names[-1]

    # ---------------------------------------------------------------------------- kinematics
    def joint_jacobians(self, q: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """World-frame joint Jacobians ``data.J`` (pin.computeJointJacobians), component-major.

        Args:
            q: Joint coordinates, (N, nq).

        Returns:
            (6, N, nv): rows (linear at the hip origin, angular) [m or 1].
        """
        model, data = self.model, self.data
        out = np.empty((6, q.shape[0], model.nv))
        for i, q_i in enumerate(list(q)):  # iterating a list of row views is cheaper than indexing q
            out[:, i] = pin.computeJointJacobians(model, data, q_i)
        return out

    def jacobian_time_variation(
        self, jw: npt.NDArray[np.float64], qdot: npt.NDArray[np.float64]
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """dJ/dt of the world-frame joint Jacobians and the bodies' spatial velocities.

        Args:
            jw: Joint Jacobians, component-major (6, N, nv).
            qdot: Joint velocities, (N, nv).

        Returns:
            dJ (6, N, nv), column k = V_parent(k) x J_k (spatial cross product), and V (6, N,
            njoints), each body's spatial velocity (linear at the origin, angular).
        """
        v_body = body_sums(self._index, jw * qdot)
        vp = v_body[self._index.parent_of_column].transpose(1, 2, 0)
        dj = np.concatenate([_cross(vp[3:], jw[:3]) + _cross(vp[:3], jw[3:]), _cross(vp[3:], jw[3:])])
        return dj, v_body.transpose(1, 2, 0)

    def _tracked_motion(
        self, jw: npt.NDArray[np.float64], qdot: npt.NDArray[np.float64]
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Spatial velocity and drift acceleration of the bodies carrying the tracked frames.

        Same identity as :meth:`jacobian_time_variation`, with dJ_k qdot_k = V_parent(k) x (J_k qdot_k);
        the sums over each body's supporting columns walk the tree (:func:`body_sums`).

        Args:
            jw: Joint Jacobians, (6, N, nv).
            qdot: Joint velocities, (N, nv).

        Returns:
            V and the spatial acceleration at qddot = 0, sum_k dJ_k qdot_k, each (6, N, F)
            (linear at the origin, angular).
        """
        u = jw * qdot  # J_k qdot_k, (6, N, nv)
        v_body = body_sums(self._index, u)  # (njoints, 6, N)
        vp = v_body[self._index.parent_of_column].transpose(1, 2, 0)  # V_parent(k), (6, N, nv)
        bias = np.empty_like(u)
        _cross(vp[3:], u[:3], out=bias[:3])
        bias[:3] += _cross(vp[:3], u[3:], out=bias[3:])
        _cross(vp[3:], u[3:], out=bias[3:])
        a_body = body_sums(self._index, bias)
        frames = self._index.frame_joints
        return v_body[frames].transpose(1, 2, 0), a_body[frames].transpose(1, 2, 0)

    def _point_stack(self, points: dict[str, npt.NDArray[np.float64]]) -> npt.NDArray[np.float64]:
        """Points of the tracked frames (loops' first frames, second frames, foot), (3, N, F) [m]."""
        names = self._loop_points + self._loop_points + [self._foot_point]
        return np.stack([points[name] for name in names], axis=-1).transpose(1, 0, 2)

    def _entry_values(
        self,
        jw: npt.NDArray[np.float64],
        pts: npt.NDArray[np.float64],
        c: npt.NDArray[np.float64],
        s: npt.NDArray[np.float64],
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Non-zero entries of the loop and foot point Jacobians, hip and leg axes.

        Args:
            jw: Joint Jacobians, (6, N, nv) [m or 1].
            pts: Tracked points, (3, N, F) [m].
            c: cos of the hip roll, (N,).
            s: sin of the hip roll, (N,).

        Returns:
            The entries in hip axes, (3, N, E), and in leg-frame axes flattened per sample,
            (N, 3E) with index r * E + e [m or 1].
        """
        idx = self._index
        cols = jw.take(idx.entry_col, axis=2)  # (6, N, E)
        vals = _cross(cols[3:], pts.take(idx.entry_point, axis=2))
        vals += cols[:3]  # = J_lin + J_ang x P (addition commutes exactly)
        vals *= idx.entry_sign
        n = vals.shape[1]
        flat_leg = np.empty((n, 3, vals.shape[2]))
        _to_leg_axes(vals, c[:, None], s[:, None], out=flat_leg.transpose(1, 0, 2))
        return vals, flat_leg.reshape(n, -1)

    def jacobians_at(
        self, q: npt.NDArray[np.float64], points: dict[str, npt.NDArray[np.float64]]
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Loop rows J_c in leg-frame axes (N, 18, 15) and foot Jacobian in hip axes (N, 3, 15).

        Args:
            q: Closed-loop joint coordinates, (N, 15).
            points: The analytic mechanism points of the same samples, each (N, 3) [m].
        """
        phi = q[:, self.hip_idx_q]
        vals_hip, flat_leg = self._entry_values(
            self.joint_jacobians(q), self._point_stack(points), np.cos(phi), np.sin(phi)
        )
        return self._scatter_jacobians(vals_hip, flat_leg)

    def _scatter_jacobians(
        self, vals_hip: npt.NDArray[np.float64], flat_leg: npt.NDArray[np.float64]
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Dense J_c (N, 3 L, nv), leg-frame axes, and J_foot (N, 3, nv), hip axes, from their entries."""
        n, nv = vals_hip.shape[1], self.model.nv
        jc = np.zeros((n, 3 * self.n_loops * nv))
        jc[:, self._index.jc_dst] = flat_leg[:, self._index.jc_src]
        jfoot = np.zeros((n, 3 * nv))
        jfoot[:, self._index.jfoot_dst] = vals_hip.transpose(1, 0, 2).reshape(n, -1)[:, self._index.jfoot_src]
        return jc.reshape(n, 3 * self.n_loops, nv), jfoot.reshape(n, 3, nv)

    def _check_singular(self, cond: npt.NDArray[np.float64], what: str, foot: npt.NDArray[np.float64]) -> None:
        bad = ~(cond <= SINGULAR_CONDITION)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise SingularityError(
                f"sample {i}, foot point {np.round(foot[i], 6).tolist()} m: {what} is singular "
                f"(condition number estimate {cond[i]:.3e} > {SINGULAR_CONDITION:g})"
            )

    def _foot_map(self, p: npt.NDArray[np.float64]) -> _FootMap:
        """Configuration, Jacobians and the inverse foot-coordinate map of foot points p (N, 3)."""
        pose = inverse_kinematics(p, self.params)
        q = configuration_from_pose(self.leg, pose, self.params, self._reference_angles)
        jw = self.joint_jacobians(q)
        pts = self._point_stack(pose.points)
        c = np.cos(q[:, self.hip_idx_q])
        s = np.sin(q[:, self.hip_idx_q])
        vals_hip, flat = self._entry_values(jw, pts, c, s)  # flat: (N, 3E), index r * E + e
        n, nv = q.shape[0], self.model.nv
        abs_flat = np.abs(flat)
        scale = abs_flat.max(axis=1)
        off = abs_flat[:, self._foot_index.roundoff_src].max(axis=1)
        bad = ~(off <= STRUCTURAL_ZERO_RTOL * scale)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise SingularityError(
                f"sample {i}, foot point {np.round(p[i], 6).tolist()} m: a loop or foot Jacobian entry that is "
                f"zero by structure (plane-normal row or decoupled joint) is {off[i]:.3e}, not round-off"
            )
        t = np.zeros((n, nv * nv))
        t[:, self._foot_index.t_dst] = flat[:, self._foot_index.t_src]
        t = t.reshape(n, nv, nv)
        t_inv = self._foot_index.blocks.inverse(t, scale)  # scale = max|A| >= max|T_ij|
        with np.errstate(invalid="ignore"):
            cond = scale * _abs_max(t_inv.reshape(n, -1))  # = condition_estimate(A, A^-1)
        self._check_singular(cond, "the foot-coordinate map A = [J_loops; R_leg^T J_foot]", p)
        rot_t = np.zeros((n, 3, 3))  # R_leg^T
        rot_t[:, 0, 0] = 1.0
        rot_t[:, 1, 1], rot_t[:, 1, 2], rot_t[:, 2, 1], rot_t[:, 2, 2] = c, s, -s, c
        z = np.empty((n, nv, 3))
        z[:, self._foot_index.blocks.cols] = t_inv[:, :, self._foot_index.foot_t_rows]  # A^-1[:, foot rows]
        return _FootMap(q, t, t_inv, jw, pts, vals_hip, flat, c, s, z @ rot_t)

    def _solve(self, fm: _FootMap, rhs: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """A^-1 rhs for rhs (N, 15)."""
        x = np.empty_like(rhs)
        x[:, self._foot_index.blocks.cols] = (fm.t_inv @ rhs[:, self._foot_index.blocks.rows, None])[:, :, 0]
        return x

    def _solve_transposed(self, fm: _FootMap, rhs: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """A^-T rhs for rhs (N, 15)."""
        y = np.empty_like(rhs)
        y[:, self._foot_index.blocks.rows] = (rhs[:, None, self._foot_index.blocks.cols] @ fm.t_inv)[:, 0]
        return y

    def joint_trajectory(self, p: npt.ArrayLike, v: npt.ArrayLike, a: npt.ArrayLike) -> JointTrajectory:
        """Constraint-consistent q, qdot, qddot of a foot trajectory.

        Args:
            p: Foot positions, (N, 3) [m], hip frame.
            v: Foot velocities, (N, 3) [m/s].
            a: Foot accelerations, (N, 3) [m/s^2].

        Raises:
            WorkspaceError: Wrong shapes, non-finite samples, or a foot point outside the
                workspace (naming the sample and the limit).
            SingularityError: A sample at a singular configuration.
        """
        p = sample_array(p, 3, "foot position p")
        n = p.shape[0]
        v, a = sample_array(v, 3, "foot velocity v", n), sample_array(a, 3, "foot acceleration a", n)
        return _merge_trajectories(self._in_chunks(lambda sl: self._joint_trajectory(p[sl], v[sl], a[sl])[0], n))

    def _in_chunks(self, step: Callable[[slice], _T], n: int) -> list[_T]:
        """``step`` over consecutive slices of at most ``chunk_samples`` of N samples.

        Chunks keep the temporaries small (in cache, no BLAS threads); the samples are
        independent, so the results are those of one call on all N samples, bit for bit. If a chunk
        raises, the whole input is run once more so that the error names the sample's index in it.
        """
        slices = [slice(i, min(i + self.chunk_samples, n)) for i in range(0, max(n, 1), self.chunk_samples)]
        try:
            return [step(sl) for sl in slices]
        except LegPinError:
            if len(slices) > 1:
                step(slice(0, n))
            raise

    def _joint_trajectory(
        self, p: npt.NDArray[np.float64], v: npt.NDArray[np.float64], a: npt.NDArray[np.float64]
    ) -> tuple[JointTrajectory, _FootMap]:
        fm = self._foot_map(p)
        n, nl = p.shape[0], self.n_loops
        qdot = (fm.z @ v[:, :, None])[:, :, 0]
        vb, ab = self._tracked_motion(fm.jw, qdot)
        v_pt = vb[:3] + _cross(vb[3:], fm.pts)
        gamma = ab[:3] + _cross(ab[3:], fm.pts) + _cross(vb[3:], v_pt)  # drift of the tracked frames, (3, N, F)
        g_loops = _to_leg_axes(gamma[:, :, :nl] - gamma[:, :, nl : 2 * nl], fm.c[:, None], fm.s[:, None])
        g_loops = g_loops.transpose(1, 2, 0).reshape(n, 3 * nl)
        foot_rhs = _to_leg_axes(a.T - gamma[:, :, -1], fm.c, fm.s).T  # R_leg^T (a - gamma_foot)
        qddot = self._solve(fm, np.concatenate([-g_loops[:, self.kept_rows], foot_rhs], axis=1))
        jfoot = np.zeros((n, 3 * self.model.nv))
        jfoot[:, self._index.jfoot_dst] = fm.vals_hip.transpose(1, 0, 2).reshape(n, -1)[:, self._index.jfoot_src]
        loop_entries = fm.flat_leg[:, self._index.jc_src]
        traj = JointTrajectory(fm.q, qdot, qddot, fm.z, jfoot.reshape(n, 3, -1), loop_entries, self._index.jc_dst)
        return traj, fm

    # ------------------------------------------------------------------------------- dynamics
    def rnea(
        self, q: npt.NDArray[np.float64], qdot: npt.NDArray[np.float64], qddot: npt.NDArray[np.float64]
    ) -> npt.NDArray[np.float64]:
        """Unconstrained inverse dynamics of every sample in one pin.rneaInParallel call, (N, nv) [N or N m].

        Args:
            q: Joint coordinates, (N, 15).
            qdot: Joint velocities, (N, 15).
            qddot: Joint accelerations, (N, 15).
        """
        return rnea_batch(self.pool, q, qdot, qddot, self.num_threads)

    def inverse_dynamics(
        self, p: npt.ArrayLike, v: npt.ArrayLike, a: npt.ArrayLike, f_ground: npt.ArrayLike | None = None
    ) -> InverseDynamicsResult:
        """Cylinder forces along a foot trajectory.

        Args:
            p: Foot positions, (N, 3) [m], hip frame.
            v: Foot velocities, (N, 3) [m/s].
            a: Foot accelerations, (N, 3) [m/s^2].
            f_ground: Force of the ground on the foot, (N, 3) [N] (default 0).

        Returns:
            The :class:`InverseDynamicsResult`.

        Raises:
            WorkspaceError: Wrong shapes, non-finite samples, or a foot point outside the
                workspace (naming the sample and the limit).
            SingularityError: A sample at a singular configuration or actuation.
        """
        p = sample_array(p, 3, "foot position p")
        n = p.shape[0]
        v, a = sample_array(v, 3, "foot velocity v", n), sample_array(a, 3, "foot acceleration a", n)
        f = np.zeros((n, 3)) if f_ground is None else sample_array(f_ground, 3, "ground force f_ground", n)
        parts = self._in_chunks(lambda sl: self._inverse_dynamics(p[sl], v[sl], a[sl], f[sl]), n)
        if len(parts) == 1:
            return parts[0]
        traj = _merge_trajectories([r.trajectory for r in parts])
        merged = {
            name: np.concatenate([getattr(r, name) for r in parts]) for name in ("tau", "lam", "residual", "rnea")
        }
        return InverseDynamicsResult(
            **merged,
            q=traj.q,  # the chunks' q, qdot, qddot are their trajectories' arrays: merged once
            qdot=traj.qdot,
            qddot=traj.qddot,
            lengths=traj.q[:, self.idx_q],
            ldot=traj.qdot[:, self.idx_v],
            trajectory=traj,
        )

    def _inverse_dynamics(
        self,
        p: npt.NDArray[np.float64],
        v: npt.NDArray[np.float64],
        a: npt.NDArray[np.float64],
        f: npt.NDArray[np.float64],
    ) -> InverseDynamicsResult:
        """:meth:`inverse_dynamics` of validated (N, 3) arrays in one pass."""
        n = p.shape[0]
        idx = self._index
        traj, fm = self._joint_trajectory(p, v, a)
        b0 = self.rnea(traj.q, traj.qdot, traj.qddot)
        b = b0 - (f[:, None, :] @ traj.foot_jacobian)[:, 0]
        gv = traj.z_map[:, self.idx_v]  # l_dot = GV v
        gv_inv = inverse_small(gv)
        self._check_singular(condition_estimate(gv, gv_inv), "the actuation map GV = d l / d p", p)
        tau = ((b[:, None, :] @ traj.z_map) @ gv_inv)[:, 0]  # (GV^-T Z^T b)^T = b^T Z GV^-1
        s_tau = np.zeros_like(b)
        s_tau[:, self.idx_v] = tau
        y = self._solve_transposed(fm, b - s_tau)  # A^-T (b - S^T tau) = [lam_sel; 0]
        lam = np.zeros((n, 3 * self.n_loops))
        lam[:, self.kept_rows] = y[:, : len(self.kept_rows)]
        residual = s_tau - b
        residual[:, idx.jc_columns] += np.add.reduceat(  # J_c^T lam, column by column
            (traj.loop_entries * lam[:, idx.jc_rows])[:, idx.jc_by_column], idx.jc_column_starts, axis=1
        )
        return InverseDynamicsResult(
            tau=tau,
            lam=lam,
            q=traj.q,
            qdot=traj.qdot,
            qddot=traj.qddot,
            lengths=traj.q[:, self.idx_q],
            ldot=traj.qdot[:, self.idx_v],
            residual=residual,
            rnea=b0,
            trajectory=traj,
        )

    def forward_dynamics(
        self, q: npt.ArrayLike, qdot: npt.ArrayLike, tau: npt.ArrayLike, f_ground: npt.ArrayLike | None = None
    ) -> ForwardDynamicsResult:
        """``pin.constraintDynamics`` driven by cylinder forces and the ground force.

        The joint-space force is ``S^T tau + J_foot^T f_ground`` (J_foot from
        ``pin.getFrameJacobian``, LOCAL_WORLD_ALIGNED); the foot acceleration is
        ``pin.getFrameClassicalAcceleration`` at the returned qddot. Not batched: one
        constraintDynamics call per sample.

        Args:
            q: Joint coordinates, (N, 15).
            qdot: Joint velocities, (N, 15), satisfying the loop constraints.
            tau: Cylinder forces, (N, 3) [N].
            f_ground: Force of the ground on the foot, (N, 3) [N] (default 0).

        Raises:
            WorkspaceError: Wrong shapes or non-finite samples.
            SingularityError: The proximal solver did not converge at some sample.
        """
        model, data = self.model, self._forward_data
        q = sample_array(q, model.nq, "q")
        n = q.shape[0]
        qdot = sample_array(qdot, model.nv, "qdot", n)
        tau = sample_array(tau, 3, "cylinder forces tau", n)
        f = np.zeros((n, 3)) if f_ground is None else sample_array(f_ground, 3, "ground force f_ground", n)
        fid = self.leg.foot_frame_id
        qddot = np.empty((n, model.nv))
        acc = np.empty((n, 3))
        iterations = np.empty(n, dtype=int)
        for i in range(n):
            pin.computeJointJacobians(model, data, q[i])
            tau_full = pin.getFrameJacobian(model, data, fid, _LWA)[:3].T @ f[i]
            tau_full[self.idx_v] += tau[i]
            settings = pin.ProximalSettings(PROX_ABSOLUTE_ACCURACY, PROX_LAMBDA_STEP_N, PROX_MU, PROX_MAX_ITER)
            qddot[i] = pin.constraintDynamics(
                model, data, q[i], qdot[i], tau_full, self._cmodels, self._cdatas, settings
            )
            if not (np.isfinite(qddot[i]).all() and settings.relative_residual <= PROX_LAMBDA_STEP_N):
                raise SingularityError(
                    f"sample {i}: pin.constraintDynamics did not converge in {settings.iter} proximal iterations "
                    f"(loop-force step {settings.relative_residual:.3e} N > {PROX_LAMBDA_STEP_N:g} N)"
                )
            iterations[i] = settings.iter
            pin.forwardKinematics(model, data, q[i], qdot[i], qddot[i])
            acc[i] = pin.getFrameClassicalAcceleration(model, data, fid, _LWA).linear
        return ForwardDynamicsResult(qddot=qddot, foot_acceleration=acc, iterations=iterations)

    # ----------------------------------------------------------------- energies and foot maps
    def kinetic_energy(self, q: npt.ArrayLike, qdot: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """T = 1/2 qdot^T M(q) qdot per sample (pin.computeKineticEnergy), (N,) [J].

        Args:
            q: Joint coordinates, (N, 15).
            qdot: Joint velocities, (N, 15).
        """
        q = sample_array(q, self.model.nq, "q")
        qdot = sample_array(qdot, self.model.nv, "qdot", q.shape[0])
        model, data = self.model, self.data
        return np.array([pin.computeKineticEnergy(model, data, qi, vi) for qi, vi in zip(q, qdot, strict=True)])

    def potential_energy(self, q: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """U = g sum m_i z_Ci per sample (pin.computePotentialEnergy), (N,) [J], zero at z = 0.

        Args:
            q: Joint coordinates, (N, 15).
        """
        q = sample_array(q, self.model.nq, "q")
        return np.array([pin.computePotentialEnergy(self.model, self.data, qi) for qi in q])

    def foot_maps(self, foot: npt.ArrayLike) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Z (foot velocity, hip axes -> qdot), (N, 15, 3), and q, (N, 15), at foot points.

        Args:
            foot: Foot points, (N, 3) [m], hip frame.
        """
        p = sample_array(foot, 3, "foot position p")
        fm = self._foot_map(p)
        return fm.z, fm.q

    def velocity_map(self, foot: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """GV_pin = d l / d p = S Z, (N, 3, 3) [m/m]: l_dot = GV v.

        Args:
            foot: Foot points, (N, 3) [m], hip frame.
        """
        z, _ = self.foot_maps(foot)
        return z[:, self.idx_v]

    def mass_matrix(self, q: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Joint-space mass matrix M(q) (pin.crba, symmetrised), (N, 15, 15) [kg, kg m or kg m^2].

        Args:
            q: Joint coordinates, (N, 15).
        """
        q = sample_array(q, self.model.nq, "q")
        upper = np.array([pin.crba(self.model, self.data, qi) for qi in q])  # crba fills the upper triangle
        strict = np.triu(np.ones((self.model.nv, self.model.nv), dtype=bool), 1)
        return np.where(strict.T, np.swapaxes(upper, -1, -2), upper)

    def foot_mass_matrix(self, foot: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """D_pin = Z^T M Z, the mass matrix in foot coordinates (T = 1/2 v^T D v), (N, 3, 3) [kg].

        Args:
            foot: Foot points, (N, 3) [m], hip frame.
        """
        z, q = self.foot_maps(foot)
        return np.swapaxes(z, -1, -2) @ self.mass_matrix(q) @ z


class PinocchioModel:
    """The Pinocchio constrained model behind the one dynamics interface (registry name ``"pinocchio"``).

    It implements :class:`~leg_pin.dynamics.base.DynamicsModel`.

    Args:
        params: Leg parameters (``None``: the packaged ones and the packaged URDF; otherwise the
            closed-loop model is built in memory from ``params``).
        leg: An already loaded model to use instead (must match ``params``).
    """

    name = "pinocchio"

    def __init__(self, params: LegParameters | None = None, leg: ClosedLoopLeg | None = None) -> None:
        """Build the model (see the class docstring)."""
        self.params = params or default_parameters()
        if leg is None:
            leg = load_pinocchio("leg", params)
        self.dynamics = LegDynamics(leg, self.params)

    @property
    def leg(self) -> ClosedLoopLeg:
        """The closed-loop Pinocchio model."""
        return self.dynamics.leg

    def inverse_dynamics(
        self,
        p: npt.ArrayLike,
        v: npt.ArrayLike,
        a: npt.ArrayLike,
        f_ground: npt.ArrayLike | None = None,
        *,
        t: npt.ArrayLike | None = None,
    ) -> DynamicsResult:
        """Cylinder forces along a foot motion; see :meth:`LegDynamics.inverse_dynamics`.

        Args:
            p: Foot positions, (N, 3) [m], hip frame.
            v: Foot velocities, (N, 3) [m/s].
            a: Foot accelerations, (N, 3) [m/s^2].
            f_ground: Force of the ground on the foot, (N, 3) [N] (``None``: zero).
            t: Sample instants [s] (unused: the model is algebraic in p, v, a).
        """
        result = self.dynamics.inverse_dynamics(p, v, a, f_ground)
        lddot = result.qddot[:, self.dynamics.idx_v]
        return DynamicsResult(self.name, result.tau, result.lengths, result.ldot, lddot, result)
