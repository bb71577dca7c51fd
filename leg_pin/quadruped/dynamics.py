"""Whole-robot inverse dynamics of the trotting quadruped (free-flyer model).

It gives the cylinder forces, the energy index and the base wrench the prescribed foot forces leave
unbalanced.

Prescribed. The trunk's motion and every foot's motion relative to its hip
(:mod:`leg_pin.quadruped.trot`), and the force of the ground on each foot, (0, 0, load) world in
stance and 0 in swing (the paper's per-leg load).

Joint trajectory. Each leg's joint coordinates, rates and accelerations come from the single leg's
constraint-consistent joint trajectory
(:meth:`leg_pin.dynamics.pinocchio.LegDynamics.joint_trajectory`) of its hip-frame foot motion,
mirrored for the right legs (S = diag(1, -1, 1): a right leg's joints take the single leg's values
of the mirrored point S p). With the trunk level (no rotation), the free-flyer coordinates are the
trunk position and the identity quaternion, its velocity and acceleration the trunk's linear
velocity and acceleration (local = world axes). Together they give the whole robot's q (67), v (66),
a (66), every loop closed at position, velocity and acceleration level.

Dynamics. One ``pin.rneaInParallel`` call gives b0 = rnea(q, v, a) of the whole free-flyer model
(gravity -g Z); with the feet's Jacobians (the single leg's foot Jacobian, mirrored for the right
legs, on a leg's columns; the rigid-body map on the free-flyer columns; the tests compare them with
``pin.getFrameJacobian`` of the whole model) b = b0 - sum_feet J_foot^T F. The loop constraints do
not involve the free-flyer columns (both frames of a loop are carried by the same leg), so

* the six free-flyer rows of b are the **unbalanced base wrench** W: the wrench that would have to
  act on the trunk, in addition to the prescribed foot forces, for the trunk to follow its
  prescribed motion (force [N] and moment about the trunk origin [N m], trunk = world axes). It is
  the whole robot's Newton-Euler balance, W = m a_com - m g - sum F (force) and
  dL_com/dt - sum (p_foot - c) x F (moment about the centre of mass c, shifted to the trunk
  origin); W = 0 only for a physically consistent trot;
* the fifteen rows of leg i are balanced by its cylinder forces and loop forces alone:
  S^T tau_i + J_c,i^T lambda_i = b_i. As in :mod:`leg_pin.dynamics.pinocchio`, projecting on the
  loop null space Z_i (qdot_i = Z_i v_foot, J_c,i Z_i = 0) gives GV_i^T tau_i = Z_i^T b_i with GV_i
  = S Z_i (l_dot = GV v), so tau_i = GV_i^-T Z_i^T b_i, the leg's actuation solve
  :func:`leg_pin.dynamics.actuation_forces`. These rows depend only on the trunk's motion and leg
  i's own motion (a tree: a joint carries the bodies beyond it).

With the trunk at rest, leg i's rows are exactly the single leg's with the hip fixed, so the
cylinder forces equal :mod:`leg_pin.dynamics.pinocchio`'s (mirrored path for the right legs). A
trunk that only translates acts on the legs like a change of gravity, g -> g - a_trunk (the tests
check this), which is how the trunk's stop-and-go acceleration changes the peak forces and eta.

The peak forces, energy index and base-wrench statistics of a trot with the trunk carried or at
rest are analyses on this model: :mod:`leg_pin.analysis.quadruped.trunk`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import cast

import numpy as np
import pinocchio as pin

from ..dynamics import actuation_forces, get_model
from ..dynamics.pinocchio import JointTrajectory, LegDynamics, PinocchioModel, rnea_batch
from ..errors import LegPinError, QuadrupedMotionError
from ..loaders import load_pinocchio
from ..model.kinematics import CYLINDERS
from ..model.quadruped import ClosedLoopQuadruped
from ..model.quadruped_description import LEG_NAMES, MIRROR_Y, check_leg_name, is_mirrored
from ..motion.trot import TrotSpec
from .clearance import check_clearance
from .trot import TrotMotion, check_leg_workspace, mirrored_trajectory, peak_instants, trot_motion

#: Default instants per period of the peak search (:func:`leg_pin.quadruped.trot.peak_instants`).
PEAK_SAMPLES = 2000


@dataclass(frozen=True)
class QuadrupedDynamicsResult:
    """Whole-robot inverse dynamics along a motion (N samples; legs in :data:`LEG_NAMES` order).

    Attributes:
        motion: The prescribed motion.
        q: Whole-robot configurations, (N, 67).
        v: Velocities, (N, 66) (free-flyer part in trunk axes).
        a: Accelerations, (N, 66).
        tau: Cylinder forces (upper AB, lower CD, swing KN) per leg, (N, 4, 3) [N]; > 0 pushes
            apart.
        ldot: Cylinder rates, (N, 4, 3) [m/s].
        base_wrench: Unbalanced base wrench, the free-flyer rows of rnea - sum J_foot^T F,
            (N, 6): force [N], then moment about the trunk origin [N m], trunk (= world) axes.
        ground_force: Force of the ground on each foot, world, (N, 4, 3) [N].
        rnea: rnea(q, v, a) of the whole model, (N, 66).
    """

    motion: TrotMotion
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    tau: np.ndarray
    ldot: np.ndarray
    base_wrench: np.ndarray
    ground_force: np.ndarray
    rnea: np.ndarray = field(repr=False)

    @property
    def power(self) -> np.ndarray:
        """Mechanical power of every cylinder, tau l_dot, (N, 4, 3) [W]."""
        return self.tau * self.ldot

    def leg(self, name: str) -> int:
        """Index of a leg in the leg axis of the arrays (LegPinError for an unknown name)."""
        check_leg_name(name)
        return LEG_NAMES.index(name)


def _check_array(value, shape: tuple[int, ...], what: str) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    if array.shape != shape:
        raise QuadrupedMotionError(f"{what}: expected shape {shape}, got {array.shape}")
    bad = ~np.isfinite(array.reshape(shape[0], -1)).all(axis=1)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise QuadrupedMotionError(f"{what}: sample {i} is not finite: {array[i].tolist()}")
    return array


def check_motion(motion: TrotMotion) -> None:
    """Check that every array of the motion has the right shape and finite values.

    Args:
        motion: The trunk and feet motion of N samples.

    Raises:
        QuadrupedMotionError: An array of the wrong shape or with a non-finite value (naming the
            field, e.g. the trunk velocity, and the first bad sample), or feet of unknown or missing
            legs.
    """
    n = len(motion.t)
    _check_array(motion.t, (n,), "instants t [s]")
    _check_array(motion.trunk_position_m, (n, 3), "trunk position [m]")
    _check_array(motion.trunk_velocity_m_s, (n, 3), "trunk velocity [m/s]")
    _check_array(motion.trunk_acceleration_m_s2, (n, 3), "trunk acceleration [m/s^2]")
    missing = sorted(set(LEG_NAMES) - set(motion.feet))
    unknown = sorted(set(motion.feet) - set(LEG_NAMES))
    if missing or unknown:
        raise QuadrupedMotionError(
            f"feet: unknown leg(s) {unknown}, missing leg(s) {missing}; expected {LEG_NAMES}"
        )
    for leg in LEG_NAMES:
        traj = motion.feet[leg]
        for name, unit in (("p", "m"), ("v", "m/s"), ("a", "m/s^2"), ("f_ground", "N")):
            _check_array(getattr(traj, name), (n, 3), f"{leg} foot {name} [{unit}]")


class QuadrupedDynamics:
    """Whole-robot inverse dynamics of the quadruped (free-flyer model), batched over samples.

    Build once and reuse: construction checks the legs' clearance at the nominal stance, copies the
    model (gravity from the leg parameters), allocates a model pool for ``pin.rneaInParallel`` and
    the single leg's :class:`~leg_pin.dynamics.pinocchio.LegDynamics` (of the registry's
    ``"pinocchio"`` model, built from the same parameters),
    and maps every leg's joints to the single leg's.
    """

    def __init__(self, robot: ClosedLoopQuadruped | None = None, num_threads: int = 1) -> None:
        """Check the clearance, copy the model, build the pool, the single leg and the index maps.

        Args:
            robot: The quadruped (library default, when omitted: the packaged one,
                ``load_pinocchio("quadruped")``; a robot of your own must be passed, e.g.
                ``load_pinocchio("quadruped", params)``).
            num_threads: Threads of ``pin.rneaInParallel``.

        Raises:
            ClearanceError: Legs interfering with the trunk or each other at the nominal stance.
            LegPinError: A leg joint of the quadruped or the single leg without exactly one
                coordinate.
        """
        self.robot = robot or load_pinocchio("quadruped")
        self.params = self.robot.params
        check_clearance(self.params)
        single_leg = cast(PinocchioModel, get_model("pinocchio", self.params.leg))
        self.legdyn: LegDynamics = single_leg.dynamics  # the registry model's joint-level dynamics
        model = pin.Model(self.robot.model)
        model.gravity = pin.Motion(np.array([0.0, 0.0, -self.params.leg.gravity]), np.zeros(3))
        self.model = model
        self.data = model.createData()
        self.num_threads = int(num_threads)
        self.pool = pin.ModelPool(model, self.num_threads)
        single = self.legdyn.model
        # leg -> quadruped v index of each single-leg v index (same for q: every leg joint has nq =
        # nv = 1)
        self.leg_idx_v: dict[str, np.ndarray] = {}
        self.leg_idx_q: dict[str, np.ndarray] = {}
        for leg in LEG_NAMES:
            idx_v = np.empty(single.nv, dtype=int)
            idx_q = np.empty(single.nq, dtype=int)
            for j in range(1, single.njoints):
                sj = single.joints[j]
                qj = model.joints[model.getJointId(f"{leg}_{single.names[j]}")]
                if sj.nq != 1 or sj.nv != 1 or qj.nq != 1 or qj.nv != 1:
                    raise LegPinError(f"joint {single.names[j]!r}: expected one coordinate")
                idx_v[sj.idx_v] = qj.idx_v
                idx_q[sj.idx_q] = qj.idx_q
            self.leg_idx_v[leg] = idx_v
            self.leg_idx_q[leg] = idx_q
        self.cylinder_idx_v = np.asarray(
            self.legdyn.idx_v
        )  # single-leg v indices of (upper, lower, swing)

    def rnea(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Joint forces of the whole model (recursive Newton-Euler) at every sample.

        Computed in one parallel call.

        Args:
            q: Configurations, (N, 67).
            v: Velocities, (N, 66).
            a: Accelerations, (N, 66).

        Returns:
            rnea(q, v, a) by ``pin.rneaInParallel``, (N, 66) [N or N m].
        """
        return rnea_batch(self.pool, q, v, a, self.num_threads)

    def inverse_dynamics(
        self, motion: TrotMotion, check_workspace: bool = True
    ) -> QuadrupedDynamicsResult:
        """Cylinder forces of all legs and the unbalanced base wrench along a prescribed motion.

        Args:
            motion: Trunk and feet motion (e.g. :func:`leg_pin.quadruped.trot.trot_motion`); the
                trunk is level.
            check_workspace: Check every foot path against its leg's workspace first (clear
                messages naming the leg, time and limit).

        Raises:
            QuadrupedMotionError: Wrong shapes or non-finite values (naming field and sample).
            WorkspaceError: A foot path outside its leg's workspace.
            SingularityError: A sample at a singular configuration or actuation.
        """
        check_motion(motion)
        n = len(motion.t)
        if check_workspace:
            for leg in LEG_NAMES:
                check_leg_workspace(leg, motion.feet[leg], self.params)
        single = [mirrored_trajectory(leg, motion.feet[leg]) for leg in LEG_NAMES]
        traj = self.legdyn.joint_trajectory(
            np.concatenate([s.p for s in single]), np.concatenate([s.v for s in single]),
            np.concatenate([s.a for s in single]),
        )  # fmt: skip
        q, v, a = self._robot_motion(motion, traj)
        b0 = self.rnea(q, v, a)
        forces = np.stack(
            [motion.feet[leg].f_ground for leg in LEG_NAMES], axis=1
        )  # (N, 4, 3) world
        b = b0 - self._foot_forces(motion, traj, forces)
        tau = np.empty((n, 4, 3))
        ldot = np.empty((n, 4, 3))
        for k, leg in enumerate(LEG_NAMES):
            rows = slice(k * n, (k + 1) * n)
            feet = motion.feet[leg].p

            def where(i: int, leg: str = leg, feet: np.ndarray = feet) -> str:
                return (
                    f"{leg} leg, sample {i} (t = {motion.t[i]:.6g} s), foot point "
                    f"{np.round(feet[i], 6).tolist()} m"
                )

            # qdot_leg = Z v_foot (single-leg hip axes); tau = GV^-T Z^T b on the leg's rows
            tau[:, k] = actuation_forces(
                traj.z_map[rows],
                b[:, self.leg_idx_v[leg]],
                self.cylinder_idx_v,
                feet,
                describe=where,
            )
            ldot[:, k] = traj.qdot[rows][:, self.cylinder_idx_v]
        return QuadrupedDynamicsResult(
            motion=motion,
            q=q,
            v=v,
            a=a,
            tau=tau,
            ldot=ldot,
            base_wrench=b[:, :6].copy(),
            ground_force=forces,
            rnea=b0,
        )

    def _robot_motion(
        self, motion: TrotMotion, traj: JointTrajectory
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Whole-robot q (N, 67), v, a (N, 66): the level trunk and the legs' joint trajectories."""
        n = len(motion.t)
        q = np.zeros((n, self.model.nq))
        v = np.zeros((n, self.model.nv))
        a = np.zeros((n, self.model.nv))
        q[:, :3] = motion.trunk_position_m
        q[:, 6] = 1.0  # identity quaternion (x, y, z, w): level trunk
        v[:, :3] = motion.trunk_velocity_m_s
        a[:, :3] = motion.trunk_acceleration_m_s2
        for k, leg in enumerate(LEG_NAMES):
            rows = slice(k * n, (k + 1) * n)
            q[:, self.leg_idx_q[leg]] = traj.q[rows]
            v[:, self.leg_idx_v[leg]] = traj.qdot[rows]
            a[:, self.leg_idx_v[leg]] = traj.qddot[rows]
        return q, v, a

    def _foot_forces(
        self, motion: TrotMotion, traj: JointTrajectory, forces: np.ndarray
    ) -> np.ndarray:
        """sum_feet J_foot^T F, (N, 66) [N or N m], for the ground forces (N, 4, 3) world [N].

        A foot's world position is trunk + hip + S p(q_leg), S = MIRROR_Y for a right leg (else I),
        so its Jacobian is [I, -[r]x] on the free-flyer columns (level trunk, r = foot - trunk
        origin) and S J_leg on its leg's columns (J_leg: the single leg's foot Jacobian in hip
        axes); J^T F = (F, r x F) on the base rows and (S F) J_leg on the leg's.
        """
        n = len(motion.t)
        jt_f = np.zeros((n, self.model.nv))
        for k, leg in enumerate(LEG_NAMES):
            rows = slice(k * n, (k + 1) * n)
            f = forces[:, k]
            r = motion.hips_m[leg] + motion.feet[leg].p
            jt_f[:, :3] += f
            jt_f[:, 3:6] += np.cross(r, f)
            f_single = f @ MIRROR_Y if is_mirrored(leg) else f
            jt_f[:, self.leg_idx_v[leg]] += (f_single[:, None, :] @ traj.foot_jacobian[rows])[:, 0]
        return jt_f


def peak_forces(
    trot: TrotSpec,
    dynamics: QuadrupedDynamics | None = None,
    trunk: str = "moving",
    peak_samples: int = PEAK_SAMPLES,
) -> np.ndarray:
    """Max |tau| per leg and cylinder of a trot over its peak instants, (4, 3) [N].

    The peak instants are those of :func:`leg_pin.quadruped.trot.peak_instants`.

    The instants are a uniform grid of ``peak_samples`` per period plus the one-sided states at
    the switch instants, so every leg's touchdown and lift-off are sampled exactly (the peak
    search of :func:`leg_pin.analysis.quadruped.trunk.trot_dynamics`).

    Args:
        trot: The trot.
        dynamics: A :class:`QuadrupedDynamics` of the robot (library default, when omitted: a new
            one on the packaged quadruped; a robot of your own must be passed).
        trunk: "moving" or "fixed".
        peak_samples: Uniform instants per period (even).

    Raises:
        TrotError: Bad trunk mode or sample count.
        WorkspaceError: A foot path outside its leg's workspace.
        SingularityError: A singular sample.
    """
    dynamics = dynamics or QuadrupedDynamics()
    t_peak, left = peak_instants(trot, peak_samples)
    motion = trot_motion(
        trot, t_peak, dynamics.params, trunk, left
    )  # checks clearance and workspaces
    return np.abs(dynamics.inverse_dynamics(motion, check_workspace=False).tau).max(axis=0)


__all__ = [
    "CYLINDERS",
    "PEAK_SAMPLES",
    "QuadrupedDynamics",
    "QuadrupedDynamicsResult",
    "QuadrupedMotionError",
    "check_motion",
    "peak_forces",
]
