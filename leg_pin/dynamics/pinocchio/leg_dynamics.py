"""Constrained inverse and forward dynamics of the closed-loop leg with Pinocchio.

Batched over samples.

The dynamics level of :mod:`leg_pin.dynamics.pinocchio` on the joint motion of
:class:`~leg_pin.dynamics.pinocchio.kinematics.LegKinematics`: rnea, the actuation solve
(:func:`~leg_pin.dynamics.pinocchio.actuation.actuation_forces`) and the loop forces, the forward
check with ``pin.constraintDynamics``, and the energies and foot-coordinate maps the crosscheck
compares with the hand-derived model.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from ..._util.samples import sample_array
from ...errors import SingularityError
from ...model.loader import ClosedLoopLeg
from ...model.params import LegParameters
from ._batch import rnea_batch
from ._row_program import ForceProgram
from .actuation import check_singular
from .kinematics import CHUNK_SAMPLES, LegKinematics
from .results import ForwardDynamicsResult, InverseDynamicsResult, merge_trajectories

__all__ = ["LegDynamics"]

#: pin.constraintDynamics proximal settings. Its absolute residual includes the undetermined
#: plane-normal rows and never vanishes, so convergence is judged by the change of the loop forces
#: between iterations [N]. PROX_MU is the proximal regularisation added to the Delassus matrix,
#: large enough that the loop forces converge despite the files' ~6e-13 m loop gaps. Tuning:
#: docs/results.md#pinocchios-proximal-regularisation.
PROX_ABSOLUTE_ACCURACY = 1e-14
PROX_LAMBDA_STEP_N = 1e-6
PROX_MU = 1e-4
PROX_MAX_ITER = 30

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class LegDynamics(LegKinematics):
    """Pinocchio dynamics of the closed-loop leg, batched over samples.

    Build once and reuse: construction copies the model (gravity set from the parameters),
    allocates Pinocchio data and a model pool for ``pin.rneaInParallel``, locates the redundant
    loop rows and the block structure of the foot-coordinate map (:class:`LegKinematics`), and
    sets up ``pin.constraintDynamics`` for :meth:`forward_dynamics`.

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
        super().__init__(leg, params, num_threads, chunk_samples)
        self._cmodels = pin.StdVec_RigidConstraintModel()
        self._cdatas = pin.StdVec_RigidConstraintData()
        for cm in self.leg.constraint_models:
            self._cmodels.append(cm)
            self._cdatas.append(cm.createData())
        self._forward_data = self.model.createData()
        pin.initConstraintDynamics(self.model, self._forward_data, self._cmodels, self._cdatas)
        idx = self._index
        self._forces = ForceProgram(
            self.model.nv,
            self.idx_v,
            self._foot_index.blocks,
            self._inverse.entries,
            self._inverse.z_entries,
            [divmod(int(k), self.model.nv) for k in idx.jfoot_dst],
            self.kept_rows,
            idx.jc_rows,
            idx.entry_flat_col[idx.jc_src],
        )

    # ------------------------------------------------------------------------------- dynamics
    def rnea(
        self,
        q: npt.NDArray[np.float64],
        qdot: npt.NDArray[np.float64],
        qddot: npt.NDArray[np.float64],
    ) -> npt.NDArray[np.float64]:
        """Unconstrained inverse dynamics of every sample, (N, nv) [N or N m].

        In one pin.rneaInParallel call.

        Args:
            q: Joint coordinates, (N, 15).
            qdot: Joint velocities, (N, 15).
            qddot: Joint accelerations, (N, 15).
        """
        return rnea_batch(self.pool, q, qdot, qddot, self.num_threads)

    def inverse_dynamics(
        self,
        p: npt.ArrayLike,
        v: npt.ArrayLike,
        a: npt.ArrayLike,
        f_ground: npt.ArrayLike | None = None,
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
        v, a = (
            sample_array(v, 3, "foot velocity v", n),
            sample_array(a, 3, "foot acceleration a", n),
        )
        f = (
            np.zeros((n, 3))
            if f_ground is None
            else sample_array(f_ground, 3, "ground force f_ground", n)
        )
        parts = self._in_chunks(lambda sl: self._inverse_dynamics(p[sl], v[sl], a[sl], f[sl]), n)
        if len(parts) == 1:
            return parts[0]
        traj = merge_trajectories([r.trajectory for r in parts])
        merged = {
            name: np.concatenate([getattr(r, name) for r in parts])
            for name in ("tau", "lam", "residual", "rnea")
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
        traj, fm = self._joint_trajectory(p, v, a)
        b0 = self.rnea(traj.q, traj.qdot, traj.qddot)
        # tau = GV^-T Z^T b (GV = S Z checked), lam = A^-T (b - S^T tau), the residual, with
        # b = rnea - J_foot^T F_ground
        tau, cond, lam, residual = self._forces(
            b0, f, fm.foot_hip, fm.z_rows, fm.t_inv_rows, traj.loop_entries
        )
        check_singular(cond, "the actuation map GV = d l / d p", p)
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
        self,
        q: npt.ArrayLike,
        qdot: npt.ArrayLike,
        tau: npt.ArrayLike,
        f_ground: npt.ArrayLike | None = None,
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
        f = (
            np.zeros((n, 3))
            if f_ground is None
            else sample_array(f_ground, 3, "ground force f_ground", n)
        )
        fid = self.leg.foot_frame_id
        qddot = np.empty((n, model.nv))
        acc = np.empty((n, 3))
        iterations = np.empty(n, dtype=int)
        step = np.empty(n)  # the loop forces' last proximal step [N]
        settings = pin.ProximalSettings(
            PROX_ABSOLUTE_ACCURACY, PROX_LAMBDA_STEP_N, PROX_MU, PROX_MAX_ITER
        )
        loaded = (f != 0.0).any(axis=1).tolist()  # J_foot^T f_ground only where it is not zero
        zero = np.zeros(model.nv)
        for i, (q_i, v_i) in enumerate(zip(list(q), list(qdot), strict=True)):
            if loaded[i]:
                pin.computeJointJacobians(model, data, q_i)
                tau_full = pin.getFrameJacobian(model, data, fid, _LWA)[:3].T @ f[i]
            else:
                tau_full = zero.copy()
            tau_full[self.idx_v] += tau[i]
            qddot[i] = pin.constraintDynamics(
                model, data, q_i, v_i, tau_full, self._cmodels, self._cdatas, settings
            )
            iterations[i], step[i] = settings.iter, settings.relative_residual
            pin.forwardKinematics(model, data, q_i, v_i, qddot[i])
            acc[i] = pin.getFrameClassicalAcceleration(model, data, fid, _LWA).linear
        bad = ~(np.isfinite(qddot).all(axis=1) & (step <= PROX_LAMBDA_STEP_N))
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise SingularityError(
                f"sample {i}: pin.constraintDynamics did not converge in {iterations[i]} "
                f"proximal iterations (loop-force step {step[i]:.3e} N > "
                f"{PROX_LAMBDA_STEP_N:g} N)"
            )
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
        return np.array(
            [pin.computeKineticEnergy(model, data, qi, vi) for qi, vi in zip(q, qdot, strict=True)]
        )

    def potential_energy(self, q: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """U = g sum m_i z_Ci per sample (pin.computePotentialEnergy), (N,) [J], zero at z = 0.

        Args:
            q: Joint coordinates, (N, 15).
        """
        q = sample_array(q, self.model.nq, "q")
        return np.array([pin.computePotentialEnergy(self.model, self.data, qi) for qi in q])

    def foot_maps(
        self, foot: npt.ArrayLike
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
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
        upper = np.array(
            [pin.crba(self.model, self.data, qi) for qi in q]
        )  # crba fills the upper triangle
        strict = np.triu(np.ones((self.model.nv, self.model.nv), dtype=bool), 1)
        return np.where(strict.T, np.swapaxes(upper, -1, -2), upper)

    def foot_mass_matrix(self, foot: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """D_pin = Z^T M Z, the mass matrix in foot coordinates (T = 1/2 v^T D v), (N, 3, 3) [kg].

        Args:
            foot: Foot points, (N, 3) [m], hip frame.
        """
        z, q = self.foot_maps(foot)
        return np.swapaxes(z, -1, -2) @ self.mass_matrix(q) @ z
