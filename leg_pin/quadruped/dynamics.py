"""Whole-robot inverse dynamics of the trotting quadruped (free-flyer model).

It gives the cylinder forces, the energy index and the base wrench the prescribed foot forces leave
unbalanced.

Prescribed. The trunk's motion and every foot's motion relative to its hip (:mod:`leg_pin.quadruped.trot`),
and the force of the ground on each foot, (0, 0, load) world in stance and 0 in swing (the paper's
per-leg load).

Joint trajectory. Each leg's joint coordinates, rates and accelerations come from the single leg's
constraint-consistent joint trajectory (:meth:`leg_pin.dynamics.pinocchio_model.LegDynamics.joint_trajectory`) of
its hip-frame foot motion, mirrored for the right legs (S = diag(1, -1, 1): a right leg's joints take
the single leg's values of the mirrored point S p). With the trunk level (no rotation), the
free-flyer coordinates are the trunk position and the identity quaternion, its velocity and
acceleration the trunk's linear velocity and acceleration (local = world axes). Together they give
the whole robot's q (67), v (66), a (66), every loop closed at position, velocity and
acceleration level.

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
  S^T tau_i + J_c,i^T lambda_i = b_i. As in :mod:`leg_pin.dynamics.pinocchio_model`, projecting on the loop
  null space Z_i (qdot_i = Z_i v_foot, J_c,i Z_i = 0) gives GV_i^T tau_i = Z_i^T b_i with
  GV_i = S Z_i (l_dot = GV v), so tau_i = GV_i^-T Z_i^T b_i. These rows depend only on the trunk's
  motion and leg i's own motion (a tree: a joint carries the bodies beyond it).

With the trunk at rest, leg i's rows are exactly the single leg's with the hip fixed, so the
cylinder forces equal :mod:`leg_pin.dynamics.pinocchio_model`'s (mirrored path for the right legs). A trunk
that only translates acts on the legs like a change of gravity, g -> g - a_trunk (the tests check
this), which is how the trunk's stop-and-go acceleration changes the peak forces and eta.

Energy. PE = sum over the four legs and three cylinders of int_0^T |tau l_dot| dt over one period
with the quadrature of :func:`leg_pin.motion.quadrature.quadrature` and the kink-aware
:func:`leg_pin.motion.quadrature.abs_integral` (the same rule and nodes as the single-leg energy index: its
segment edges, the touchdowns and mid-stances, are where the trunk's acceleration jumps too).
eta = PE / (m g L1) with m g = ``trot.weight`` and L1 = lambda (the single-leg bookkeeping of
:mod:`leg_pin.analysis.energy`); ``eta_travelled`` divides by the distance the trunk really covers per period
(2 lambda when it moves, see :mod:`leg_pin.quadruped.trot`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from ..dynamics._block_triangular import condition_estimate, inverse_small
from ..dynamics.pinocchio_model import SINGULAR_CONDITION, LegDynamics, rnea_batch
from ..errors import LegPinError, QuadrupedMotionError, SingularityError
from ..loaders import load_pinocchio
from ..model.kinematics import CYLINDERS
from ..model.quadruped import ClosedLoopQuadruped, load_quadruped
from ..model.quadruped_description import LEG_NAMES, MIRROR_Y, check_leg_name, is_mirrored
from ..motion.quadrature import DEFAULT_NODES, abs_integral, quadrature
from ..motion.trot import TrotSpec
from .clearance import check_clearance
from .trot import TrotMotion, check_leg_workspace, mirrored_trajectory, peak_instants, trot_motion

#: Default instants per period of the peak search (:func:`leg_pin.quadruped.trot.peak_instants`).
PEAK_SAMPLES = 2000
#: Peak forces below this fraction of the largest peak are round-off (e.g. the swing cylinder in
#: straight walking, ~1e-14 N): their relative change is not reported.
NEGLIGIBLE_FORCE_RTOL = 1e-9


@dataclass(frozen=True)
class QuadrupedDynamicsResult:
    """Whole-robot inverse dynamics along a motion (N samples; legs in :data:`LEG_NAMES` order).

    Attributes:
        motion: The prescribed motion.
        q: Whole-robot configurations, (N, 67).
        v: Velocities, (N, 66) (free-flyer part in trunk axes).
        a: Accelerations, (N, 66).
        tau: Cylinder forces (upper AB, lower CD, swing KN) per leg, (N, 4, 3) [N]; > 0 pushes apart.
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
        QuadrupedMotionError: An array of the wrong shape or with a non-finite value (naming the field,
            e.g. the trunk velocity, and the first bad sample), or feet of unknown or missing legs.
    """
    n = len(motion.t)
    _check_array(motion.t, (n,), "instants t [s]")
    _check_array(motion.trunk_position_m, (n, 3), "trunk position [m]")
    _check_array(motion.trunk_velocity_m_s, (n, 3), "trunk velocity [m/s]")
    _check_array(motion.trunk_acceleration_m_s2, (n, 3), "trunk acceleration [m/s^2]")
    missing = sorted(set(LEG_NAMES) - set(motion.feet))
    unknown = sorted(set(motion.feet) - set(LEG_NAMES))
    if missing or unknown:
        raise QuadrupedMotionError(f"feet: unknown leg(s) {unknown}, missing leg(s) {missing}; expected {LEG_NAMES}")
    for leg in LEG_NAMES:
        traj = motion.feet[leg]
        for name, unit in (("p", "m"), ("v", "m/s"), ("a", "m/s^2"), ("f_ground", "N")):
            _check_array(getattr(traj, name), (n, 3), f"{leg} foot {name} [{unit}]")


class QuadrupedDynamics:
    """Whole-robot inverse dynamics of the quadruped (free-flyer model), batched over samples.

    Build once and reuse: construction checks the legs' clearance at the nominal stance, copies the
    model (gravity from the leg parameters), allocates a model pool for ``pin.rneaInParallel`` and
    the single leg's :class:`~leg_pin.dynamics.pinocchio_model.LegDynamics` (built from the same parameters),
    and maps every leg's joints to the single leg's.
    """

    def __init__(self, robot: ClosedLoopQuadruped | None = None, num_threads: int = 1) -> None:
        """Check the clearance, copy the model and build the pool, the single leg and the index maps.

        Args:
            robot: The quadruped (default: :func:`~leg_pin.model.quadruped.load_quadruped`).
            num_threads: Threads of ``pin.rneaInParallel``.

        Raises:
            ClearanceError: Legs interfering with the trunk or each other at the nominal stance.
            LegPinError: A leg joint of the quadruped or the single leg without exactly one coordinate.
        """
        self.robot = robot or load_quadruped()
        self.params = self.robot.params
        check_clearance(self.params)
        self.legdyn = LegDynamics(load_pinocchio("leg", self.params.leg), self.params.leg)
        model = pin.Model(self.robot.model)
        model.gravity = pin.Motion(np.array([0.0, 0.0, -self.params.leg.gravity]), np.zeros(3))
        self.model = model
        self.data = model.createData()
        self.num_threads = int(num_threads)
        self.pool = pin.ModelPool(model, self.num_threads)
        single = self.legdyn.model
        # leg -> quadruped v index of each single-leg v index (same for q: every leg joint has nq = nv = 1)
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
        self.cylinder_idx_v = np.asarray(self.legdyn.idx_v)  # single-leg v indices of (upper, lower, swing)

    def rnea(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Joint forces of the whole model (recursive Newton-Euler) at every sample, in one parallel call.

        Args:
            q: Configurations, (N, 67).
            v: Velocities, (N, 66).
            a: Accelerations, (N, 66).

        Returns:
            rnea(q, v, a) by ``pin.rneaInParallel``, (N, 66) [N or N m].
        """
        return rnea_batch(self.pool, q, v, a, self.num_threads)

    def inverse_dynamics(self, motion: TrotMotion, check_workspace: bool = True) -> QuadrupedDynamicsResult:
        """Cylinder forces of all legs and the unbalanced base wrench along a prescribed motion.

        Args:
            motion: Trunk and feet motion (e.g. :func:`leg_pin.quadruped.trot.trot_motion`); the trunk is level.
            check_workspace: Check every foot path against its leg's workspace first (clear
                messages naming the leg, time and limit).

        Raises:
            QuadrupedMotionError: Wrong shapes or non-finite values (naming field and sample).
            WorkspaceError: A foot path outside its leg's workspace.
            SingularityError: A sample at a singular configuration or actuation.
        """
        check_motion(motion)
        n = len(motion.t)
        model = self.model
        if check_workspace:
            for leg in LEG_NAMES:
                check_leg_workspace(leg, motion.feet[leg], self.params)
        single = [mirrored_trajectory(leg, motion.feet[leg]) for leg in LEG_NAMES]
        traj = self.legdyn.joint_trajectory(
            np.concatenate([s.p for s in single]), np.concatenate([s.v for s in single]),
            np.concatenate([s.a for s in single]),
        )  # fmt: skip
        q = np.zeros((n, model.nq))
        v = np.zeros((n, model.nv))
        a = np.zeros((n, model.nv))
        q[:, :3] = motion.trunk_position_m
        q[:, 6] = 1.0  # identity quaternion (x, y, z, w): level trunk
        v[:, :3] = motion.trunk_velocity_m_s
        a[:, :3] = motion.trunk_acceleration_m_s2
        for k, leg in enumerate(LEG_NAMES):
            rows = slice(k * n, (k + 1) * n)
            q[:, self.leg_idx_q[leg]] = traj.q[rows]
            v[:, self.leg_idx_v[leg]] = traj.qdot[rows]
            a[:, self.leg_idx_v[leg]] = traj.qddot[rows]
        b0 = self.rnea(q, v, a)
        # sum_feet J_foot^T F. A foot's world position is trunk + hip + S p(q_leg), S = MIRROR_Y for a
        # right leg (else I), so its Jacobian is [I, -[r]x] on the free-flyer columns (level trunk,
        # r = foot - trunk origin) and S J_leg on its leg's columns (J_leg: the single leg's foot
        # Jacobian in hip axes); J^T F = (F, r x F) on the base rows and (S F) J_leg on the leg's.
        forces = np.stack([motion.feet[leg].f_ground for leg in LEG_NAMES], axis=1)  # (N, 4, 3) world
        jt_f = np.zeros((n, model.nv))
        for k, leg in enumerate(LEG_NAMES):
            rows = slice(k * n, (k + 1) * n)
            f = forces[:, k]
            r = motion.hips_m[leg] + motion.feet[leg].p
            jt_f[:, :3] += f
            jt_f[:, 3:6] += np.cross(r, f)
            f_single = f @ MIRROR_Y if is_mirrored(leg) else f
            jt_f[:, self.leg_idx_v[leg]] += (f_single[:, None, :] @ traj.foot_jacobian[rows])[:, 0]
        b = b0 - jt_f
        tau = np.empty((n, 4, 3))
        ldot = np.empty((n, 4, 3))
        for k, leg in enumerate(LEG_NAMES):
            rows = slice(k * n, (k + 1) * n)
            z = traj.z_map[rows]  # (N, 15, 3): qdot_leg = Z v_foot (single-leg hip axes)
            gv = z[:, self.cylinder_idx_v]  # l_dot = GV v_foot
            gv_inv = inverse_small(gv)
            cond = condition_estimate(gv, gv_inv)  # the single leg's estimate and threshold
            bad = ~(cond <= SINGULAR_CONDITION)
            if bad.any():
                i = int(np.flatnonzero(bad)[0])
                raise SingularityError(
                    f"{leg} leg, sample {i} (t = {motion.t[i]:.6g} s), foot point "
                    f"{np.round(motion.feet[leg].p[i], 6).tolist()} m: the actuation map GV = d l / d p is singular "
                    f"(condition estimate max|GV| max|GV^-1| = {cond[i]:.3e} > {SINGULAR_CONDITION:g})"
                )
            zb = (b[:, self.leg_idx_v[leg]][:, None, :] @ z)[:, 0]  # (Z^T b)^T, (N, 3)
            tau[:, k] = (zb[:, None, :] @ gv_inv)[:, 0]  # GV^T tau = Z^T b, so tau^T = (Z^T b)^T GV^-1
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


@dataclass(frozen=True)
class TrotDynamics:
    """Peak forces, energy index and unbalanced base wrench of one trot with one trunk mode.

    Attributes:
        trot: The trot.
        trunk: "moving" or "fixed".
        peak_tau_n: max |tau| per leg and cylinder over the peak instants, (4, 3) [N].
        peak_time_s: Instant of each peak (robot time in [0, T]), (4, 3) [s].
        peak_cycle_time_s: The leg's own cycle time at the peak (swing from 0 to T/2, touchdown at
            T/2, lift-off at T), (4, 3) [s].
        peak_phase: Where each peak falls: "touchdown", "lift-off", "stance" or "swing", (4, 3).
        leg_abs_J: int |tau l_dot| dt per leg and cylinder over one period, (4, 3) [J].
        leg_signed_J: int tau l_dot dt per leg and cylinder over one period, (4, 3) [J].
        distance_per_period_m: Distance the trunk travels per period [m].
        base_wrench_peak: max over the period of |W| per component, (6,) [N, N m].
        base_force_peak_n: max over the period of the norm of W's force [N].
        base_moment_peak_nm: max over the period of the norm of W's moment about the trunk origin [N m].
        base_force_rms_n: RMS over the period of that norm [N].
        base_moment_rms_nm: RMS over the period of that norm [N m].
        base_wrench_mean: Mean of W over the period, (6,) [N, N m].
        energy_samples: Quadrature nodes per period.
        peak_samples: Instants of the peak search and of the wrench statistics.
    """

    trot: TrotSpec
    trunk: str
    peak_tau_n: np.ndarray
    peak_time_s: np.ndarray
    peak_cycle_time_s: np.ndarray
    peak_phase: np.ndarray
    leg_abs_J: np.ndarray
    leg_signed_J: np.ndarray
    distance_per_period_m: float
    base_wrench_peak: np.ndarray
    base_force_peak_n: float
    base_moment_peak_nm: float
    base_force_rms_n: float
    base_moment_rms_nm: float
    base_wrench_mean: np.ndarray
    energy_samples: int
    peak_samples: int

    @property
    def energy_abs_J(self) -> float:
        """PE with |tau l_dot|, four legs, one period [J] (eq. 108, no recovery)."""
        return float(self.leg_abs_J.sum())

    @property
    def energy_signed_J(self) -> float:
        """PE with tau l_dot, four legs, one period [J]."""
        return float(self.leg_signed_J.sum())

    @property
    def eta(self) -> float:
        """Energy index eta = PE / (m g lambda) [-].

        The single-leg bookkeeping of :mod:`leg_pin.analysis.energy` (L1 = lambda).
        """
        return self.energy_abs_J / (self.trot.weight * self.trot.step_m)

    @property
    def eta_travelled(self) -> float | None:
        """Energy index eta = PE / (m g x distance the trunk travels per period) [-].

        ``None`` if the trunk does not move.
        """
        if self.distance_per_period_m <= 0.0:
            return None
        return self.energy_abs_J / (self.trot.weight * self.distance_per_period_m)

    @property
    def peak_cylinder_n(self) -> np.ndarray:
        """Largest |tau| per cylinder over the four legs, (3,) [N]."""
        return self.peak_tau_n.max(axis=0)


def _phase_name(cycle_time: float, half: float, period: float, stance: bool) -> str:
    if stance and cycle_time == half:
        return "touchdown"
    if stance and cycle_time == period:
        return "lift-off"
    return "stance" if stance else "swing"


def trot_dynamics(
    trot: TrotSpec,
    dynamics: QuadrupedDynamics | None = None,
    trunk: str = "moving",
    energy_samples: int = DEFAULT_NODES,
    peak_samples: int = PEAK_SAMPLES,
) -> TrotDynamics:
    """Peak cylinder forces, energy index and unbalanced base wrench of a trot.

    Peaks: over :func:`leg_pin.quadruped.trot.peak_instants` (a uniform grid of ``peak_samples`` instants per
    period plus the one-sided states at the switch instants, so every leg's touchdown and lift-off
    are sampled exactly). Energy: on the ``energy_samples`` nodes of :func:`leg_pin.motion.quadrature.quadrature`.
    Wrench statistics: on the uniform grid (one consistent state per instant).

    Args:
        trot: The trot.
        dynamics: A :class:`QuadrupedDynamics` to reuse (default: a new one on the packaged model).
        trunk: "moving" or "fixed".
        energy_samples: Quadrature nodes per period (multiple of 8).
        peak_samples: Uniform instants per period of the peak search (even).

    Raises:
        TrotError, EnergyError: Bad trunk mode or sample counts.
        WorkspaceError: A foot path outside its leg's workspace.
        SingularityError: A singular sample.
    """
    dynamics = dynamics or QuadrupedDynamics()
    params = dynamics.params
    t_nodes, weights = quadrature(trot.gait(), energy_samples)
    t_peak, left = peak_instants(trot, peak_samples)
    t_all = np.concatenate([t_nodes, t_peak])
    left_all = np.concatenate([np.zeros(t_nodes.shape, dtype=bool), left])
    # trot_motion checks clearance and workspaces (leg, time, limit); no second check
    result = dynamics.inverse_dynamics(trot_motion(trot, t_all, params, trunk, left_all), check_workspace=False)
    n_e = t_nodes.shape[0]
    power = result.power[:n_e]
    leg_abs = abs_integral(power.reshape(n_e, 12), weights).reshape(4, 3)
    leg_signed = np.einsum("n,nlc->lc", weights, power)
    tau_peak = np.abs(result.tau[n_e:])
    idx = tau_peak.argmax(axis=0)  # (4, 3)
    motion = result.motion
    half, period = 0.5 * trot.period_s, trot.period_s
    peak_time = np.empty((4, 3))
    cycle_time = np.empty((4, 3))
    phase = np.empty((4, 3), dtype=object)
    for k, leg in enumerate(LEG_NAMES):
        for c in range(3):
            i = n_e + int(idx[k, c])
            peak_time[k, c] = motion.t[i]
            cycle_time[k, c] = motion.feet[leg].t[i]
            phase[k, c] = _phase_name(cycle_time[k, c], half, period, bool(motion.feet[leg].stance[i]))
    grid = slice(n_e, n_e + peak_samples)
    wrench = result.base_wrench[grid]
    force_norm = np.linalg.norm(wrench[:, :3], axis=1)
    moment_norm = np.linalg.norm(wrench[:, 3:], axis=1)
    return TrotDynamics(
        trot=trot,
        trunk=trunk,
        peak_tau_n=tau_peak.max(axis=0),
        peak_time_s=peak_time,
        peak_cycle_time_s=cycle_time,
        peak_phase=phase,
        leg_abs_J=leg_abs,
        leg_signed_J=leg_signed,
        distance_per_period_m=motion.distance_per_period_m,
        base_wrench_peak=np.abs(wrench).max(axis=0),
        base_force_peak_n=float(force_norm.max()),
        base_moment_peak_nm=float(moment_norm.max()),
        base_force_rms_n=float(np.sqrt(np.mean(force_norm**2))),
        base_moment_rms_nm=float(np.sqrt(np.mean(moment_norm**2))),
        base_wrench_mean=wrench.mean(axis=0),
        energy_samples=int(energy_samples),
        peak_samples=int(peak_samples),
    )


def relative_change(value: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """Relative change value / reference - 1 per entry [-].

    Args:
        value: The changed values.
        reference: The reference values, same shape and unit as ``value``.

    Returns:
        The relative change; nan where the reference is below :data:`NEGLIGIBLE_FORCE_RTOL` x its
        largest entry (round-off) [-].
    """
    value, reference = np.asarray(value, dtype=float), np.asarray(reference, dtype=float)
    significant = reference > NEGLIGIBLE_FORCE_RTOL * np.abs(reference).max()
    return np.where(significant, value / np.where(significant, reference, 1.0) - 1.0, np.nan)


@dataclass(frozen=True)
class TrunkComparison:
    """The same trot with the trunk at rest (the fixed-hip single-leg analysis) and carried.

    Attributes:
        fixed: Trunk at rest.
        moving: Trunk carried so that the stance feet do not slip.
    """

    fixed: TrotDynamics
    moving: TrotDynamics

    @property
    def peak_change(self) -> np.ndarray:
        """Relative change of the peak force per cylinder (max over legs), moving vs fixed, (3,) [-].

        nan where the fixed peak is round-off (:func:`relative_change`).
        """
        f, m = self.fixed.peak_cylinder_n, self.moving.peak_cylinder_n
        return relative_change(m, f)

    @property
    def eta_change(self) -> float:
        """Relative change of eta (same L1 = lambda), moving vs fixed [-]."""
        return self.moving.eta / self.fixed.eta - 1.0


def compare_trunk_motion(
    trot: TrotSpec,
    dynamics: QuadrupedDynamics | None = None,
    energy_samples: int = DEFAULT_NODES,
    peak_samples: int = PEAK_SAMPLES,
) -> TrunkComparison:
    """:func:`trot_dynamics` with the trunk fixed and moving."""
    dynamics = dynamics or QuadrupedDynamics()
    return TrunkComparison(
        fixed=trot_dynamics(trot, dynamics, "fixed", energy_samples, peak_samples),
        moving=trot_dynamics(trot, dynamics, "moving", energy_samples, peak_samples),
    )


__all__ = [
    "CYLINDERS",
    "PEAK_SAMPLES",
    "QuadrupedDynamics",
    "QuadrupedDynamicsResult",
    "QuadrupedMotionError",
    "TrotDynamics",
    "TrunkComparison",
    "check_motion",
    "compare_trunk_motion",
    "relative_change",
    "trot_dynamics",
]
