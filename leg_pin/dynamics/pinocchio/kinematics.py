"""Joint motion of the closed-loop leg from a foot motion: position, velocity, acceleration levels.

The Jacobian assembly, the foot-coordinate map A = [J_loops; R_leg^T J_foot] with its block
inverse, and the drift terms of the acceleration level, as derived in
:mod:`leg_pin.dynamics.pinocchio`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from ..._util.samples import sample_array
from ...errors import LegPinError, ModelFileError, ParameterError, SingularityError
from ...loaders import load_pinocchio
from ...model.configuration import configuration_from_pose
from ...model.description import reference_angles
from ...model.kinematics import LegPose, inverse_kinematics
from ...model.loader import ClosedLoopLeg
from ...model.params import LegParameters, resolve_parameters
from ._batch import cross, keep_heap_pages, to_leg_axes
from ._constraint_index import (
    STRUCTURAL_ZERO_RTOL,
    body_sums,
    entry_index,
    foot_map_index,
    kept_loop_rows,
)
from ._row_program import DriftProgram, EntryProgram, RowInverse
from .actuation import check_singular
from .results import JointTrajectory, merge_trajectories

__all__ = ["CHUNK_SAMPLES", "LegKinematics"]

#: Samples per pass of the batched pipeline: the 2001 of the validation gait in one pass, whose
#: ~3,000 row operations then cost ~1 µs of call overhead each for all the samples; a pass's
#: temporaries stay mapped (:func:`~leg_pin.dynamics.pinocchio._batch.keep_heap_pages`).
CHUNK_SAMPLES = 2048

_T = TypeVar("_T")


@dataclass(frozen=True)
class _FootMap:
    """Position-level quantities of N samples (internal).

    Attributes: q (N, nq); t_values: T's structural entries as rows, in the order of
    ``inverse`` (the :class:`RowInverse` that inverted them; :attr:`t` is T dense); t_inv: T^-1
    (N, nv, nv); jac: joint Jacobians as rows (6, nv, N); pts: tracked points (3, N, F) [m];
    foot_hip: the foot Jacobian's non-zero entries, hip axes, rows (in the order of the index's
    ``jfoot_src``); leg: every non-zero point-Jacobian entry in leg-frame axes, rows (3E, N) with
    index r * E + e; c, s: cos, sin of the hip roll (N,);
    z: foot velocity -> qdot (N, nv, 3); t_inv_rows: T^-1's structural entries as rows of N
    samples (in the order of ``RowInverse.entries``); z_rows: Z's the same way (``z_entries``).
    """

    q: npt.NDArray[np.float64]
    t_values: npt.NDArray[np.float64]
    inverse: RowInverse
    t_inv: npt.NDArray[np.float64]
    jac: npt.NDArray[np.float64]
    pts: npt.NDArray[np.float64]
    foot_hip: npt.NDArray[np.float64]
    leg: npt.NDArray[np.float64]
    c: npt.NDArray[np.float64]
    s: npt.NDArray[np.float64]
    z: npt.NDArray[np.float64]
    t_inv_rows: npt.NDArray[np.float64]
    z_rows: npt.NDArray[np.float64]

    @property
    def t(self) -> npt.NDArray[np.float64]:
        """A permuted to block-triangular form, dense (N, nv, nv) (built when asked for)."""
        return self.inverse.dense(self.t_values)


class LegKinematics:
    """Constraint-consistent joint motion of the closed-loop leg from a foot motion.

    Batched over samples.

    The position, velocity and acceleration levels of :mod:`leg_pin.dynamics.pinocchio` (the
    Jacobian assembly, the foot-coordinate map A and its block inverse);
    :class:`~leg_pin.dynamics.pinocchio.LegDynamics` adds the dynamics on top. Build once and reuse:
    construction copies the model (gravity set from the parameters), allocates Pinocchio data and a
    model pool for ``pin.rneaInParallel``, locates the redundant loop rows and the block structure
    of the foot-coordinate map.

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
        self.params = resolve_parameters(params)
        self._reference_angles = reference_angles(
            self.params
        )  # the tree's zero pose, kept for every call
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
        vals_hip, flat_leg = self._entry_values(
            jw, self._point_stack(pose.points), np.cos(phi), np.sin(phi)
        )
        self.kept_rows = kept_loop_rows(
            *self._scatter_jacobians(vals_hip, flat_leg), [cm.name for cm in cms]
        )
        self._foot_index = foot_map_index(self._index, self.kept_rows, flat_leg)
        self._inverse = RowInverse(
            self._foot_index.blocks, self._foot_index.t_dst, self._foot_index.foot_t_rows
        )
        self._drift = DriftProgram(self._index, self.kept_rows)
        self._entries = EntryProgram(self._index, self._index.jfoot_src)
        keep_heap_pages()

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
        pairs = [
            (cm.joint1_id, cm.joint1_placement, cm.joint2_id, cm.joint2_placement) for cm in cms
        ]
        pairs.append((foot.parentJoint, foot.placement, foot.parentJoint, foot.placement))
        positions = np.empty((len(pairs), 2, len(qs), 3))
        for k, q in enumerate(qs):
            pin.forwardKinematics(model, data, q)
            for f, (j1, m1, j2, m2) in enumerate(pairs):
                positions[f, 0, k] = (data.oMi[j1] * m1).translation
                positions[f, 1, k] = (data.oMi[j2] * m2).translation
        names = []
        for f in range(len(pairs)):
            found = [
                n for n, pts in pose.points.items() if np.abs(positions[f] - pts[None]).max() < 1e-9
            ]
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
            (6, N, nv): rows (linear at the hip origin, angular) [m or 1] (a view of
            :meth:`_jacobian_rows`).
        """
        return self._jacobian_rows(q).transpose(0, 2, 1)

    def _jacobian_rows(self, q: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """The joint Jacobians as rows of samples, (6, nv, N) (contiguous)."""
        model, data, jacobians = self.model, self.data, pin.computeJointJacobians
        # one (6, nv) copy per sample from a list of row views, then one transposing copy
        per_sample = np.array([jacobians(model, data, q_i) for q_i in list(q)])
        rows = np.ascontiguousarray(per_sample.reshape(-1, 6 * model.nv).T)
        return rows.reshape(6, model.nv, -1)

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
        dj = np.concatenate([cross(vp[3:], jw[:3]) + cross(vp[:3], jw[3:]), cross(vp[3:], jw[3:])])
        return dj, v_body.transpose(1, 2, 0)

    def _point_stack(self, points: dict[str, npt.NDArray[np.float64]]) -> npt.NDArray[np.float64]:
        """The tracked frames' points (loops' first frames, second frames, foot), (3, N, F) [m]."""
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
        vals = cross(cols[3:], pts.take(idx.entry_point, axis=2))
        vals += cols[:3]  # = J_lin + J_ang x P (addition commutes exactly)
        vals *= idx.entry_sign
        n = vals.shape[1]
        flat_leg = np.empty((n, 3, vals.shape[2]))
        to_leg_axes(vals, c[:, None], s[:, None], out=flat_leg.transpose(1, 0, 2))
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
        """Dense J_c (N, 3 L, nv), leg-frame axes, and J_foot (N, 3, nv), hip axes.

        From their entries.
        """
        n, nv = vals_hip.shape[1], self.model.nv
        jc = np.zeros((n, 3 * self.n_loops * nv))
        jc[:, self._index.jc_dst] = flat_leg[:, self._index.jc_src]
        jfoot = np.zeros((n, 3 * nv))
        jfoot[:, self._index.jfoot_dst] = vals_hip.transpose(1, 0, 2).reshape(n, -1)[
            :, self._index.jfoot_src
        ]
        return jc.reshape(n, 3 * self.n_loops, nv), jfoot.reshape(n, 3, nv)

    def _foot_map(self, p: npt.NDArray[np.float64]) -> _FootMap:
        """Configuration, Jacobians and the inverse foot-coordinate map of foot points p (N, 3)."""
        pose = inverse_kinematics(p, self.params)
        q = configuration_from_pose(self.leg, pose, self.params, self._reference_angles)
        jac = self._jacobian_rows(q)
        pts = self._point_stack(pose.points)
        c = np.cos(q[:, self.hip_idx_q])
        s = np.sin(q[:, self.hip_idx_q])
        leg, foot_hip = self._entries(jac, pts, c, s)  # leg-frame rows, index r * E + e
        abs_leg = np.abs(leg)
        scale = abs_leg.max(axis=0)
        off = abs_leg[self._foot_index.roundoff_src].max(axis=0)
        bad = ~(off <= STRUCTURAL_ZERO_RTOL * scale)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise SingularityError(
                f"sample {i}, foot point {np.round(p[i], 6).tolist()} m: "
                "a loop or foot Jacobian entry that is zero by structure "
                f"(plane-normal row or decoupled joint) is {off[i]:.3e}, not round-off"
            )
        values = leg[self._foot_index.t_src]  # T's structural entries, rows
        # T^-1, Z = A^-1[:, foot rows] R_leg^T and max|A^-1|; scale = max|A| >= max|T_ij|
        t_inv, z, inverse_max, t_inv_rows, z_rows = self._inverse.foot_map(values, scale, c, s)
        with np.errstate(invalid="ignore"):
            cond = scale * inverse_max  # = condition_estimate(A, A^-1)
        check_singular(cond, "the foot-coordinate map A = [J_loops; R_leg^T J_foot]", p)
        return _FootMap(
            q, values, self._inverse, t_inv, jac, pts, foot_hip, leg, c, s, z, t_inv_rows, z_rows
        )

    def _solve(self, fm: _FootMap, rhs: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """A^-1 rhs for rhs (N, 15)."""
        x = np.empty_like(rhs)
        x[:, self._foot_index.blocks.cols] = (
            fm.t_inv @ rhs[:, self._foot_index.blocks.rows, None]
        )[:, :, 0]
        return x

    def _solve_transposed(
        self, fm: _FootMap, rhs: npt.NDArray[np.float64]
    ) -> npt.NDArray[np.float64]:
        """A^-T rhs for rhs (N, 15)."""
        y = np.empty_like(rhs)
        y[:, self._foot_index.blocks.rows] = (
            rhs[:, None, self._foot_index.blocks.cols] @ fm.t_inv
        )[:, 0]
        return y

    def joint_trajectory(
        self, p: npt.ArrayLike, v: npt.ArrayLike, a: npt.ArrayLike
    ) -> JointTrajectory:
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
        v, a = (
            sample_array(v, 3, "foot velocity v", n),
            sample_array(a, 3, "foot acceleration a", n),
        )
        return merge_trajectories(
            self._in_chunks(lambda sl: self._joint_trajectory(p[sl], v[sl], a[sl])[0], n)
        )

    def _in_chunks(self, step: Callable[[slice], _T], n: int) -> list[_T]:
        """``step`` over consecutive slices of at most ``chunk_samples`` of N samples.

        Chunks keep the temporaries small (in cache, no BLAS threads); the samples are
        independent, so the results are those of one call on all N samples, bit for bit. If a chunk
        raises, the whole input is run once more so that the error names the sample's index in it.
        """
        slices = [
            slice(i, min(i + self.chunk_samples, n))
            for i in range(0, max(n, 1), self.chunk_samples)
        ]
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
        n = p.shape[0]
        qdot = (fm.z @ v[:, :, None])[:, :, 0]
        # [-R_leg^T (gamma_1 - gamma_2) of the kept loop rows; R_leg^T (a - gamma_foot)]
        qddot = self._solve(fm, self._drift(fm.jac, qdot, fm.pts, fm.c, fm.s, a))
        jfoot = np.zeros((n, 3 * self.model.nv))
        jfoot[:, self._index.jfoot_dst] = fm.foot_hip.T
        loop_entries = fm.leg[self._index.jc_src].T
        traj = JointTrajectory(
            fm.q, qdot, qddot, fm.z, jfoot.reshape(n, 3, -1), loop_entries, self._index.jc_dst
        )
        return traj, fm
