"""Serial-leg baseline: one leg of IIT's HyQ (HAA, HFE, KFE) with the hip fixed, on the hybrid leg's foot task.

Model. ``hyq_no_sensors.urdf`` of the ``example-robot-data`` package (located by
:func:`find_hyq_urdf`) is loaded with ``pin.buildModelFromUrdf`` (kinematics and inertia only, no
geometry, so meshes are never opened) with its trunk fixed in the world; every joint but the chosen
leg's three is locked at 0 with ``pin.buildReducedModel``. The leg is then a 3-DOF serial chain:
hip abduction/adduction (HAA, roll about the trunk's X axis), hip and knee flexion/extension (HFE,
KFE, parallel pitch axes). The foot point is the origin of the ``<leg>_foot`` frame (centre of the
foot sphere). Joint damping in the URDF (0.1 N m s/rad) is not part of ``pin.rnea`` and is ignored,
as the hybrid leg's model ignores friction.

Hip frame. Origin at the HAA joint, axes of the trunk (X forward, Y left, Z up) — the counterpart
of the hybrid leg's hip frame (origin O on the roll axis, same axes). At q = 0 HyQ's leg hangs
straight down below the HAA axis (HFE 0.08 m below it, thigh 0.35 m, shank 0.346 m).

Nominal foot point. The gait (:mod:`leg_pin.motion.gait`) is centred on (0, 0, -height) in the hip frame.
For HyQ the height is the depth of the foot right below the HAA joint with the knee flexed to the
middle of its URDF range (|KFE| = (0.349 + 2.443)/2 = 1.396 rad, 80 deg); it gives 0.613 m. Why:
the hybrid leg's nominal point (0.80 m) is at 0.80 of its longest reach (1.005 m, pantograph at its
15 deg limit) with the pantograph half-angle (39.7 deg) inside its 15-75 deg range; HyQ's mid-range
knee puts the foot at 0.80 of its longest reach from the HAA axis (0.765 m, knee at its 0.349 rad
limit), so both legs can lengthen and shorten by comparable fractions about their nominal point.
The foot right below the hip mirrors the hybrid leg's path, centred below its hip O: the vertical
load then has no lever arm about the hip pitch axis and all of it about the knee. HyQ's own
``standing`` posture in the package's SRDF (knee 1.5 rad, 0.589 m) is close to it; pass
``knee_flexion_rad=1.5`` to :func:`load_hyq_leg` for it, or set the gait's ``height_m`` directly.

Out of reach. HyQ's leg is shorter than the hybrid leg (0.696 m of links against 1.04 m); every foot
point is checked against the URDF's joint limits and the leg's geometric reach and a gait that leaves
them raises :class:`~leg_pin.errors.WorkspaceError` naming the time, the point and the limit. Nothing
is clipped; :func:`max_step` finds the longest step HyQ can walk with a given lift.

Dynamics. q from the closed-form inverse kinematics (:mod:`leg_pin.baselines._hyq_kinematics`), polished by
Newton on the Pinocchio model; q_dot = J^-1 v, q_ddot = J^-1 (a - J_dot q_dot) with J the foot's
linear Jacobian (LOCAL_WORLD_ALIGNED) and J_dot q_dot Pinocchio's classical acceleration of the foot
at q_ddot = 0; tau = rnea(q, q_dot, q_ddot) - J^T F with F the force of the ground on the foot
((0, 0, load) in stance), the same convention as the hybrid leg's ``tau = GV^-T (f - f_ground)``.

Comparison (:func:`compare_with_hybrid`). HyQ's efforts are joint torques [N m], the hybrid leg's are
cylinder forces [N]: they are reported side by side but are not comparable. Power [W], energy [J] and
the energy index eta = PE / (m g L1) (paper eq. 107-108, PE = 4 legs x integral of
sum_j |tau_j rate_j| dt over one period, m g = 2400 N, L1 = step) are. The 1200 N stance load is
about 2.8 times what HyQ itself (86.8 kg in this URDF) puts on each of its two stance legs in a trot;
its knee torque then exceeds the URDF's 150 N m effort limit, which is reported, not enforced. The
trapezoidal rule on the uniform gait grid is used for both legs (peaks need the grid's exact
touchdown instant); with 2001 samples per period eta changes by < 1e-5 relative when doubled.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from .._samples import sample_array
from ..errors import LegPinError, ModelFileError, ParameterError, SingularityError, WorkspaceError
from ..motion.gait import FootTrajectory, GaitSpec, gait_trajectory
from . import _hyq_kinematics as _kin
from ._hyq_files import HYQ_URDF_ENV, HYQ_URDF_NAME, find_hyq_urdf, hyq_package_dir

__all__ = [
    "ACTUATORS_HYBRID",
    "HYQ_URDF_ENV",
    "HYQ_URDF_NAME",
    "LEGS",
    "SRDF_STANDING_KNEE_FLEXION_RAD",
    "ActuatorSummary",
    "ComparisonRow",
    "HyQGait",
    "HyQLeg",
    "JointMotion",
    "actuator_summary",
    "compare_with_hybrid",
    "comparison_markdown",
    "energy_sweep_specs",
    "find_hyq_urdf",
    "foot_position",
    "gait_dynamics",
    "hybrid_actuators",
    "hyq_package_dir",
    "hyq_spec",
    "inverse_dynamics",
    "inverse_kinematics",
    "joint_motion",
    "load_hyq_leg",
    "max_step",
    "trot_spec",
]

#: HyQ's leg prefixes (left/right, front/hind).
LEGS = ("lf", "rf", "lh", "rh")
#: Knee flexion [rad] of HyQ's ``standing`` posture in the package's SRDF (an alternative nominal; the default
#: nominal knee flexion is the middle of the KFE range).
SRDF_STANDING_KNEE_FLEXION_RAD = 1.5
#: Names of the hybrid leg's actuators, in the order of ``leg_pin.dynamics.lagrangian`` (upper AB, lower CD, swing KN).
ACTUATORS_HYBRID = ("cylinder_upper", "cylinder_lower", "cylinder_swing")
#: Relative conditioning threshold: a foot Jacobian whose singular values have a ratio below it is singular.
SINGULARITY_RTOL = 1e-8
#: Newton polish of the inverse kinematics: stop when the foot error is below this [m].
IK_TOL_M = 1e-13
#: Energy-index defaults of the paper's trot (section 3.3): weight m g [N] and number of legs.
TROT_WEIGHT_N = 2400.0
TROT_LEGS = 4


# --------------------------------------------------------------------------------------------
# Model


@dataclass(frozen=True)
class HyQLeg:
    """One HyQ leg with the trunk fixed in the world (reduced Pinocchio model, nq = nv = 3).

    Attributes:
        leg: Leg prefix ("lf", "rf", "lh", "rh").
        model: Reduced model: joints HAA, HFE, KFE of the leg, the rest of the robot welded to the world.
        data: Its data (scratch space of every computation; not thread-safe).
        joint_names: (HAA, HFE, KFE) joint names.
        foot_frame: Name of the foot frame.
        foot_frame_id: Its index in ``model.frames``.
        hip_placement: Hip frame (origin HAA joint, trunk axes) in the model's world frame.
        geometry: Closed-form leg geometry (:class:`leg_pin.baselines._hyq_kinematics.LegGeometry`).
        lower_rad: Lower joint limits from the URDF, (3,) [rad].
        upper_rad: Upper joint limits, (3,) [rad].
        effort_limit_nm: URDF effort limits, (3,) [N m] (reported, not enforced).
        velocity_limit_rad_s: URDF velocity limits, (3,) [rad/s] (reported, not enforced).
        knee_flexion_rad: Knee flexion of the nominal stance [rad].
        nominal_height_m: Depth of the nominal foot point below the HAA joint [m].
        urdf_path: The URDF loaded.
    """

    leg: str
    model: pin.Model
    data: pin.Data
    joint_names: tuple[str, str, str]
    foot_frame: str
    foot_frame_id: int
    hip_placement: pin.SE3
    geometry: _kin.LegGeometry
    lower_rad: np.ndarray
    upper_rad: np.ndarray
    effort_limit_nm: np.ndarray
    velocity_limit_rad_s: np.ndarray
    knee_flexion_rad: float
    nominal_height_m: float
    urdf_path: Path

    @property
    def mass_kg(self) -> float:
        """Mass of the moving links (hip assembly, thigh, shank with foot) [kg]."""
        return float(sum(self.model.inertias[j].mass for j in range(1, self.model.njoints)))

    @property
    def nominal_foot_m(self) -> np.ndarray:
        """Nominal foot point (0, 0, -nominal_height) in the hip frame [m]."""
        return np.array([0.0, 0.0, -self.nominal_height_m])

    @property
    def reach_m(self) -> tuple[float, float]:
        """HFE-foot distance range allowed by the KFE limits (min, max) [m]."""
        return self.geometry.reach_m


def load_hyq_leg(leg: str = "lf", urdf_path=None, knee_flexion_rad: float | None = None, search_roots=None) -> HyQLeg:
    """Load one HyQ leg with the trunk fixed (no geometry: meshes are not needed).

    Args:
        leg: Leg prefix, one of :data:`LEGS`.
        urdf_path: Location of ``hyq_no_sensors.urdf`` (file or folder); None to search (environment
            variable ``LEG_PIN_HYQ_URDF``, then the installed ``example-robot-data``).
        knee_flexion_rad: Knee flexion of the nominal stance [rad] (angle between the thigh's and the
            shank's directions), inside the KFE range; None for the middle of the KFE range (1.396 rad).
        search_roots: Passed to :func:`find_hyq_urdf` (folders holding a ``cmeel.prefix``).

    Returns:
        The :class:`HyQLeg`.

    Raises:
        LegPinError: Unknown leg name.
        ModelFileError: URDF missing (the message names every place looked at), unreadable, or without
            the expected joints and foot frame.
        ParameterError: Knee flexion outside the KFE range.
    """
    if not isinstance(leg, str) or leg not in LEGS:
        raise LegPinError(f"unknown HyQ leg {leg!r}; expected one of {list(LEGS)}")
    path = find_hyq_urdf(urdf_path, search_roots=search_roots)
    try:
        full = pin.buildModelFromUrdf(str(path))
    except (RuntimeError, ValueError) as exc:
        raise ModelFileError(f"cannot load HyQ's URDF {path}: {exc}") from exc
    joint_names = (f"{leg}_haa_joint", f"{leg}_hfe_joint", f"{leg}_kfe_joint")
    foot_frame = f"{leg}_foot"
    missing = [n for n in joint_names if not full.existJointName(n)]
    if missing or not full.existFrame(foot_frame) or not full.existFrame("trunk"):
        raise ModelFileError(f"HyQ URDF {path} lacks {missing or ''} {foot_frame!r} or 'trunk' (expected HyQ's names)")
    lock = [j for j in range(1, full.njoints) if full.names[j] not in joint_names]
    model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
    if model.nq != 3 or model.nv != 3:
        raise ModelFileError(f"HyQ leg {leg}: reduced model has nq = {model.nq}, nv = {model.nv}, expected 3")
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    ids = [model.getJointId(n) for n in joint_names]
    trunk = data.oMf[model.getFrameId("trunk")]
    hip = pin.SE3(trunk.rotation, data.oMi[ids[0]].translation.copy())
    foot_id = model.getFrameId(foot_frame)
    geometry = _kin.extract_geometry(model, ids, foot_id, hip)
    idx = [model.joints[j].idx_q for j in ids]
    lower = np.asarray(model.lowerPositionLimit)[idx].copy()
    upper = np.asarray(model.upperPositionLimit)[idx].copy()

    delta = np.angle(geometry.shank_m) - np.angle(geometry.thigh_m)
    if knee_flexion_rad is None:
        knee_flexion_rad = abs(geometry.kfe_sign * 0.5 * (lower[2] + upper[2]) + delta)
    knee_flexion_rad = float(knee_flexion_rad)
    q2 = [geometry.kfe_sign * (s * knee_flexion_rad - delta) for s in (1.0, -1.0)]
    if not math.isfinite(knee_flexion_rad) or not any(lower[2] <= x <= upper[2] for x in q2):
        raise ParameterError(
            f"knee flexion {knee_flexion_rad!r} rad is outside HyQ's KFE range [{lower[2]:.6g}, {upper[2]:.6g}] rad"
        )
    dist = geometry.distance_for_flexion(knee_flexion_rad)
    x_h, z_h = geometry.hfe_m.imag, geometry.hfe_m.real
    z_leg = z_h - math.sqrt(dist * dist - x_h * x_h)
    height = math.hypot(z_leg, geometry.lateral_offset_m)
    return HyQLeg(
        leg=leg,
        model=model,
        data=data,
        joint_names=joint_names,
        foot_frame=foot_frame,
        foot_frame_id=foot_id,
        hip_placement=hip,
        geometry=geometry,
        lower_rad=lower,
        upper_rad=upper,
        effort_limit_nm=np.asarray(model.effortLimit)[idx].copy(),
        velocity_limit_rad_s=np.asarray(model.velocityLimit)[idx].copy(),
        knee_flexion_rad=knee_flexion_rad,
        nominal_height_m=height,
        urdf_path=path,
    )


# --------------------------------------------------------------------------------------------
# Kinematics


def _world_points(leg: HyQLeg, foot_hip_m: np.ndarray) -> np.ndarray:
    return foot_hip_m @ leg.hip_placement.rotation.T + leg.hip_placement.translation


def _world_vectors(leg: HyQLeg, vec_hip: np.ndarray) -> np.ndarray:
    return vec_hip @ leg.hip_placement.rotation.T


def foot_position(leg: HyQLeg, q) -> np.ndarray:
    """Foot point in the hip frame from Pinocchio's forward kinematics.

    Args:
        leg: The HyQ leg.
        q: Joint angles (HAA, HFE, KFE), (3,) or (N, 3) [rad].

    Returns:
        Foot positions, (N, 3) [m].
    """
    q = sample_array(q, 3, "joint angles q", error=LegPinError)
    out = np.empty_like(q)
    inv = leg.hip_placement.inverse()
    for i, qi in enumerate(q):
        pin.framesForwardKinematics(leg.model, leg.data, qi)
        out[i] = (inv * leg.data.oMf[leg.foot_frame_id]).translation
    return out


def _failure_text(leg: HyQLeg, sol: _kin.Solution, i: int, q: np.ndarray | None = None) -> tuple[str, str]:
    """(limit name, sentence) for the failed sample i."""
    geo, lo, hi = leg.geometry, leg.lower_rad, leg.upper_rad
    code = int(sol.code[i])
    qi = sol.q[i] if q is None else q[i]
    names = ("HAA", "HFE", "KFE")
    if code == _kin.ON_AXIS:
        return "HAA axis", "the foot lies on the HAA axis (roll undefined)"
    if code == _kin.REACH:
        l1, l2 = abs(geo.thigh_m), abs(geo.shank_m)
        return "reach", (
            f"its distance {sol.distance_m[i]:.6g} m from the HFE axis is outside the links' reach "
            f"[{abs(l1 - l2):.6g}, {l1 + l2:.6g}] m "
            f"(the KFE limits allow [{leg.reach_m[0]:.6g}, {leg.reach_m[1]:.6g}] m)"
        )
    if code == _kin.KFE_LIMIT:
        return "KFE limit", (
            f"its distance {sol.distance_m[i]:.6g} m from the HFE axis needs a knee angle outside the KFE limits "
            f"[{lo[2]:.6g}, {hi[2]:.6g}] rad, which allow [{leg.reach_m[0]:.6g}, {leg.reach_m[1]:.6g}] m"
        )
    k = {_kin.HAA_LIMIT: 0, _kin.HFE_LIMIT: 1}.get(code)
    if k is None:  # a limit broken after the Newton polish
        k = int(np.argmax(np.maximum(lo - qi, qi - hi)))
    return f"{names[k]} limit", f"it needs {names[k]} = {qi[k]:.6g} rad, outside [{lo[k]:.6g}, {hi[k]:.6g}] rad"


def _raise_unreachable(leg: HyQLeg, sol: _kin.Solution, foot: np.ndarray, prefix: str, where=None, q=None):
    bad = np.flatnonzero(sol.code != _kin.OK)
    i = int(bad[0])
    limit, text = _failure_text(leg, sol, i, q)
    at = where(i) if where is not None else f"sample {i} of {len(foot)}"
    err = WorkspaceError(
        f"{prefix}: foot point {np.round(foot[i], 6).tolist()} m (hip frame) at {at} is out of reach of HyQ's "
        f"{leg.leg} leg: {text}; {len(bad)} of {len(foot)} samples are out of reach"
    )
    err.sample, err.foot_m, err.limit = i, foot[i].copy(), limit
    raise err


def _foot_jacobians(leg: HyQLeg, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Foot linear Jacobians (LOCAL_WORLD_ALIGNED), (N, 3, 3), and foot points in the world, (N, 3) [m]."""
    model, data, fid = leg.model, leg.data, leg.foot_frame_id
    J, pos = np.empty((q.shape[0], 3, 3)), np.empty((q.shape[0], 3))
    for i, qi in enumerate(q):
        J[i] = pin.computeFrameJacobian(model, data, qi, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
        pos[i] = data.oMf[fid].translation
    return J, pos


def _polish(leg: HyQLeg, q: np.ndarray, target_world: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Newton iterations on Pinocchio's forward kinematics (the closed form is exact up to the URDF's
    rounding of pi/2, a few 1e-12 m). Returns q and the foot Jacobians at q."""
    q = q.copy()
    J, pos = _foot_jacobians(leg, q)
    for _ in range(8):
        err = target_world - pos
        if np.abs(err).max(initial=0.0) <= IK_TOL_M:
            break
        q += np.linalg.solve(J, err[..., None])[..., 0]
        J, pos = _foot_jacobians(leg, q)
    return q, J


def inverse_kinematics(leg: HyQLeg, foot_hip_m, *, where: Callable[[int], str] | None = None) -> np.ndarray:
    """Joint angles placing the foot on the given points, within the URDF's joint limits.

    Args:
        leg: The HyQ leg.
        foot_hip_m: Foot points in the hip frame, (3,) or (N, 3) [m].
        where: Optional function describing sample i in error messages (e.g. its time and phase).

    Returns:
        q (HAA, HFE, KFE), (N, 3) [rad]; the foot is on the point to Pinocchio's precision (<= 1e-13 m).

    Raises:
        WorkspaceError: A point out of reach (geometric reach, KFE limits) or needing a HAA/HFE angle
            outside its limits; names the first such sample, the limit, and how many samples fail.
            Carries ``sample``, ``foot_m`` and ``limit`` attributes.
        LegPinError: Non-finite or mis-shaped input.
    """
    return _ik(leg, foot_hip_m, where)[0]


def _ik(leg: HyQLeg, foot_hip_m, where=None) -> tuple[np.ndarray, np.ndarray]:
    """:func:`inverse_kinematics`, also returning the foot Jacobians at the solution, (N, 3, 3)."""
    foot = sample_array(foot_hip_m, 3, "foot points", error=LegPinError)
    sol = _kin.solve(leg.geometry, foot)
    if (sol.code != _kin.OK).any():
        _raise_unreachable(leg, sol, foot, "inverse kinematics", where)
    q, J = _polish(leg, sol.q, _world_points(leg, foot))
    out = (q < leg.lower_rad) | (q > leg.upper_rad)
    if out.any():  # the polish moved a sample that sat on a limit to just beyond it
        code = sol.code.copy()
        code[out.any(axis=1)] = _kin.HFE_LIMIT + 1
        _raise_unreachable(leg, dataclasses.replace(sol, code=code), foot, "inverse kinematics", where, q)
    return q, J


@dataclass(frozen=True)
class JointMotion:
    """Joint motion of N samples.

    Attributes:
        q: Joint angles (HAA, HFE, KFE), (N, 3) [rad].
        qd: Joint rates, (N, 3) [rad/s].
        qdd: Joint accelerations, (N, 3) [rad/s^2].
    """

    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray


def _check_conditioning(leg: HyQLeg, q: np.ndarray, J: np.ndarray) -> None:
    s = np.linalg.svd(J, compute_uv=False)
    bad = s[:, -1] <= SINGULARITY_RTOL * s[:, 0]
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise SingularityError(
            f"HyQ {leg.leg} foot Jacobian singular at sample {i}, q = {q[i].tolist()} rad "
            f"(singular values {s[i].tolist()}, ratio below {SINGULARITY_RTOL:g})"
        )


def joint_motion(leg: HyQLeg, foot_hip_m, v_hip, a_hip, *, where: Callable[[int], str] | None = None) -> JointMotion:
    """Joint motion of a foot motion: q = IK(p), q_dot = J^-1 v, q_ddot = J^-1 (a - J_dot q_dot).

    Args:
        leg: The HyQ leg.
        foot_hip_m: Foot points, hip frame, (3,) or (N, 3) [m].
        v_hip: Foot velocities, hip frame axes, (3,) or (N, 3) [m/s].
        a_hip: Foot accelerations, hip frame axes, (3,) or (N, 3) [m/s^2].
        where: Optional description of sample i for error messages.

    Returns:
        The :class:`JointMotion`.

    Raises:
        WorkspaceError: Out of reach (see :func:`inverse_kinematics`).
        SingularityError: Singular foot Jacobian.
        LegPinError: Non-finite or mis-shaped input.
    """
    return _joint_motion(leg, foot_hip_m, v_hip, a_hip, where)[0]


def _joint_motion(leg: HyQLeg, foot_hip_m, v_hip, a_hip, where=None) -> tuple[JointMotion, np.ndarray]:
    """:func:`joint_motion`, also returning the foot Jacobians, (N, 3, 3)."""
    q, J = _ik(leg, foot_hip_m, where)
    n = q.shape[0]
    v = _world_vectors(leg, sample_array(v_hip, 3, "foot velocity", n, broadcast=True, error=LegPinError))
    a = _world_vectors(leg, sample_array(a_hip, 3, "foot acceleration", n, broadcast=True, error=LegPinError))
    _check_conditioning(leg, q, J)
    qd = np.linalg.solve(J, v[..., None])[..., 0]
    drift = np.empty_like(q)  # J_dot q_dot: classical acceleration of the foot at q_ddot = 0
    zero = np.zeros(leg.model.nv)
    for i in range(n):
        pin.forwardKinematics(leg.model, leg.data, q[i], qd[i], zero)
        drift[i] = pin.getFrameClassicalAcceleration(
            leg.model, leg.data, leg.foot_frame_id, pin.LOCAL_WORLD_ALIGNED
        ).linear
    qdd = np.linalg.solve(J, (a - drift)[..., None])[..., 0]
    return JointMotion(q=q, qd=qd, qdd=qdd), J


def inverse_dynamics(leg: HyQLeg, q, qd, qdd, f_ground_hip=None) -> np.ndarray:
    """Joint torques tau = rnea(q, q_dot, q_ddot) - J_foot^T F_ground.

    Args:
        leg: The HyQ leg.
        q: Joint angles, (3,) or (N, 3) [rad].
        qd: Joint rates, (3,) or (N, 3) [rad/s].
        qdd: Joint accelerations, (3,) or (N, 3) [rad/s^2].
        f_ground_hip: Force of the ground on the foot (hip frame axes), (3,) or (N, 3) [N]; None for 0.

    Returns:
        Joint torques (HAA, HFE, KFE), (N, 3) [N m]; > 0 along each joint's URDF axis.
    """
    q = sample_array(q, 3, "joint angles q", error=LegPinError)
    n = q.shape[0]
    qd, qdd = (
        sample_array(qd, 3, "joint rates", n, broadcast=True, error=LegPinError),
        sample_array(qdd, 3, "joint accelerations", n, broadcast=True, error=LegPinError),
    )
    f = (
        np.zeros((n, 3))
        if f_ground_hip is None
        else _world_vectors(leg, sample_array(f_ground_hip, 3, "ground force", n, broadcast=True, error=LegPinError))
    )
    return _torques(leg, q, qd, qdd, f, _foot_jacobians(leg, q)[0])


def _torques(leg: HyQLeg, q, qd, qdd, f_world: np.ndarray, J: np.ndarray) -> np.ndarray:
    """rnea(q, q_dot, q_ddot) - J^T F for (N, 3) arrays, J the foot Jacobians (N, 3, 3) at q."""
    rnea = np.empty_like(q)
    for i in range(q.shape[0]):
        rnea[i] = pin.rnea(leg.model, leg.data, q[i], qd[i], qdd[i])
    return rnea - np.einsum("nij,ni->nj", J, f_world)


# --------------------------------------------------------------------------------------------
# Gait


def hyq_spec(leg: HyQLeg, spec: GaitSpec) -> GaitSpec:
    """The gait ``spec`` centred on HyQ's nominal foot point (same step, lift, timing and load)."""
    return dataclasses.replace(spec, height_m=leg.nominal_height_m)


@dataclass(frozen=True)
class HyQGait:
    """HyQ's leg along a gait.

    Attributes:
        trajectory: Foot trajectory in the hip frame.
        motion: Joint motion.
        tau: Joint torques, (N, 3) [N m].
        power_w: Mechanical power of each joint actuator tau_j q_dot_j, (N, 3) [W].
    """

    trajectory: FootTrajectory
    motion: JointMotion
    tau: np.ndarray
    power_w: np.ndarray


def _describe_gait(spec: GaitSpec) -> str:
    return (
        f"{spec.direction} gait, step {spec.step_m:g} m, lift {spec.lift_m:g} m, height {spec.height_m:.6g} m, "
        f"swing {spec.swing_s:g} s, stance {spec.stance_s:g} s"
    )


def gait_dynamics(leg: HyQLeg, gait: GaitSpec | FootTrajectory, samples: int = 2001) -> HyQGait:
    """Joint motion, torques and powers of HyQ's leg along a gait (taken as given: see :func:`hyq_spec`).

    Args:
        leg: The HyQ leg.
        gait: A gait (sampled by :func:`leg_pin.motion.gait.gait_trajectory`) or a foot trajectory in the hip frame.
        samples: Number of samples over one period when ``gait`` is a GaitSpec.

    Returns:
        The :class:`HyQGait`.

    Raises:
        WorkspaceError: The gait leaves HyQ's reach or joint limits (time, phase, point and limit named).
        SingularityError: Singular foot Jacobian along the gait.
    """
    traj = gait_trajectory(gait, samples) if isinstance(gait, GaitSpec) else gait
    spec = traj.spec

    def where(i: int) -> str:
        phase = "stance" if traj.stance[i] else "swing"
        return f"t = {traj.t[i]:.6g} s ({phase} phase, sample {i} of {len(traj)})"

    try:
        motion, J = _joint_motion(leg, traj.p, traj.v, traj.a, where)
    except WorkspaceError as exc:
        err = WorkspaceError(f"HyQ {leg.leg} leg cannot follow the {_describe_gait(spec)}: {exc}")
        err.sample, err.foot_m, err.limit = exc.sample, exc.foot_m, exc.limit
        err.time_s = float(traj.t[exc.sample])
        raise err from None
    f = _world_vectors(
        leg, sample_array(traj.f_ground, 3, "ground force", len(traj), broadcast=True, error=LegPinError)
    )
    tau = _torques(leg, motion.q, motion.qd, motion.qdd, f, J)
    return HyQGait(trajectory=traj, motion=motion, tau=tau, power_w=tau * motion.qd)


def max_step(leg: HyQLeg, spec: GaitSpec, samples: int = 401, tol_m: float = 1e-5) -> tuple[float, str]:
    """Longest step HyQ's leg can walk with the other settings of ``spec`` (closed-form kinematics).

    Bisection on the step from 0 (the set of reachable steps is taken to be an interval from 0).

    Args:
        leg: The HyQ leg.
        spec: Gait (its step is ignored; its height is used as given).
        samples: Samples per period checked.
        tol_m: Bisection tolerance on the step [m].

    Returns:
        (step [m], the limit met just beyond it), e.g. ``(0.91, "KFE limit")``; the limit is ""
        when the step reaches 10 m (no limit met).

    Raises:
        WorkspaceError: Even a zero step is out of reach (the message names the limit).
    """

    def failure(step: float):
        traj = gait_trajectory(dataclasses.replace(spec, step_m=step), samples)
        sol = _kin.solve(leg.geometry, traj.p)
        bad = np.flatnonzero(sol.code != _kin.OK)
        return (sol, traj, bad) if bad.size else None

    first = failure(0.0)
    if first is not None:
        sol, traj, bad = first
        _raise_unreachable(leg, sol, traj.p, f"max_step ({_describe_gait(dataclasses.replace(spec, step_m=0.0))})")
    lo, hi = 0.0, 10.0
    if failure(hi) is None:
        return hi, ""
    while hi - lo > tol_m:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if failure(mid) is None else (lo, mid)
    sol, _, bad = failure(hi)
    return lo, _failure_text(leg, sol, int(bad[0]))[0]


# --------------------------------------------------------------------------------------------
# Actuator figures, energy index and the comparison with the hybrid leg


@dataclass(frozen=True)
class ActuatorSummary:
    """Peak effort, power and energy of three actuators along one gait period, and the trot's energy index.

    Attributes:
        names: Actuator names.
        effort_unit: Unit of the efforts ("N m" for joints, "N" for cylinders).
        rate_unit: Unit of the rates ("rad/s" or "m/s").
        peak_effort: max |effort| per actuator, (3,) [effort_unit].
        peak_effort_time_s: When it occurs (first instant), (3,) [s].
        peak_rate: max |rate| per actuator, (3,) [rate_unit].
        peak_power_w: max |effort rate| per actuator, (3,) [W].
        peak_total_power_w: max over time of sum_j |effort_j rate_j| [W].
        energy_j: PE = legs x integral of sum_j |effort_j rate_j| dt over the samples (signed integrand
            if ``signed``) [J].
        eta: Energy index PE / (weight distance) (paper eq. 107) [-].
        legs: Number of identical legs counted in PE.
        weight_n: m g [N].
        distance_m: L1, distance travelled per period [m].
        signed: Whether the integrand was signed.
        effort_limit: Actuator effort limits if known, (3,) [effort_unit], else None.
        rate_limit: Actuator rate limits if known, (3,) [rate_unit], else None.
    """

    names: tuple[str, ...]
    effort_unit: str
    rate_unit: str
    peak_effort: np.ndarray
    peak_effort_time_s: np.ndarray
    peak_rate: np.ndarray
    peak_power_w: np.ndarray
    peak_total_power_w: float
    energy_j: float
    eta: float
    legs: int
    weight_n: float
    distance_m: float
    signed: bool = False
    effort_limit: np.ndarray | None = None
    rate_limit: np.ndarray | None = None


def actuator_summary(
    t_s,
    effort,
    rate,
    *,
    distance_m: float,
    names: Sequence[str],
    effort_unit: str,
    rate_unit: str,
    legs: int = TROT_LEGS,
    weight_n: float = TROT_WEIGHT_N,
    signed: bool = False,
    effort_limit=None,
    rate_limit=None,
) -> ActuatorSummary:
    """Peaks, energy and energy index of one leg's actuators sampled over one period.

    PE = legs x trapezoidal integral over ``t_s`` of sum_j |effort_j rate_j| (the legs being
    identical and shifted in phase, each contributes the same integral over a period);
    eta = PE / (weight_n distance_m).

    Args:
        t_s: Sample instants covering one period, (N,) [s], increasing.
        effort: Actuator efforts, (N, 3) [N m or N].
        rate: Actuator rates, (N, 3) [rad/s or m/s], conjugate to the efforts (effort x rate in W).
        distance_m: L1, distance travelled per period [m], > 0.
        names: Three actuator names.
        effort_unit: Unit label of the efforts.
        rate_unit: Unit label of the rates.
        legs: Number of legs, >= 1.
        weight_n: m g [N], > 0.
        signed: Integrate effort x rate with its sign instead of its magnitude.
        effort_limit: Optional effort limits (3,), reported only.
        rate_limit: Optional rate limits (3,), reported only.

    Returns:
        The :class:`ActuatorSummary`.

    Raises:
        LegPinError: Mismatched shapes, non-finite values, non-increasing instants, non-positive
            distance, weight or leg count.
    """
    t = np.asarray(t_s, dtype=float)
    effort, rate = np.asarray(effort, dtype=float), np.asarray(rate, dtype=float)
    if t.ndim != 1 or t.shape[0] < 2 or effort.shape != (t.shape[0], 3) or rate.shape != effort.shape:
        raise LegPinError(
            f"actuator summary: need t (N,), effort and rate (N, 3); got {t.shape}, {effort.shape}, {rate.shape}"
        )
    if not (np.isfinite(t).all() and np.isfinite(effort).all() and np.isfinite(rate).all()):
        raise LegPinError("actuator summary: non-finite instants, efforts or rates")
    if not (np.diff(t) > 0).all():
        raise LegPinError("actuator summary: sample instants must be strictly increasing")
    for what, value in (("distance L1", distance_m), ("weight m g", weight_n)):
        if not (math.isfinite(float(value)) and float(value) > 0.0):
            raise LegPinError(f"energy index: {what} = {value!r} must be > 0")
    if int(legs) != legs or legs < 1:
        raise LegPinError(f"energy index: number of legs {legs!r} must be an integer >= 1")
    power = effort * rate
    magnitude = np.abs(power)
    integrand = power.sum(axis=1) if signed else magnitude.sum(axis=1)
    energy = float(legs) * float(np.trapezoid(integrand, t))
    peak_idx = np.argmax(np.abs(effort), axis=0)
    return ActuatorSummary(
        names=tuple(names),
        effort_unit=effort_unit,
        rate_unit=rate_unit,
        peak_effort=np.abs(effort).max(axis=0),
        peak_effort_time_s=t[peak_idx],
        peak_rate=np.abs(rate).max(axis=0),
        peak_power_w=magnitude.max(axis=0),
        peak_total_power_w=float(magnitude.sum(axis=1).max()),
        energy_j=energy,
        eta=energy / (float(weight_n) * float(distance_m)),
        legs=int(legs),
        weight_n=float(weight_n),
        distance_m=float(distance_m),
        signed=bool(signed),
        effort_limit=None if effort_limit is None else np.asarray(effort_limit, dtype=float),
        rate_limit=None if rate_limit is None else np.asarray(rate_limit, dtype=float),
    )


def trot_spec(direction: str, step_m: float, lift_m: float, height_m: float | None = None) -> GaitSpec:
    """The paper's energy-index trot for one leg: 1 s period (swing 0.5 s, stance 0.5 s), 1200 N stance load.

    Args:
        direction: "straight" or "lateral".
        step_m: Step length lambda [m] (= L1, the body advancing one step per period).
        lift_m: Lift height H [m].
        height_m: Nominal stance height [m]; None for the hybrid leg's (``default_parameters().nominal_height``).
    """
    if height_m is None:
        from ..model.params import default_parameters

        height_m = default_parameters().nominal_height
    return GaitSpec(direction, step_m, lift_m, 0.5, 0.5, 1200.0, height_m)


def energy_sweep_specs() -> dict[str, list[GaitSpec]]:
    """The energy-index sweeps of Fig. 6a and 7a (hybrid leg's nominal height).

    Returns:
        {"straight": lift 0.10 m, steps 0.1-0.9 m by 0.1; "lateral": lift 0.05 m, steps 0.05-0.25 m by 0.05}.
    """
    return {
        "straight": [trot_spec("straight", round(0.1 * k, 10), 0.10) for k in range(1, 10)],
        "lateral": [trot_spec("lateral", round(0.05 * k, 10), 0.05) for k in range(1, 6)],
    }


def hybrid_actuators(traj: FootTrajectory) -> tuple[np.ndarray, np.ndarray]:
    """The hybrid leg's cylinder forces and rates along a foot trajectory (hand-derived Lagrangian model).

    Args:
        traj: Foot trajectory in the hybrid leg's hip frame.

    Returns:
        (tau [N], l_dot [m/s]), each (N, 3), cylinders (upper AB, lower CD, swing KN).
    """
    from ..dynamics.lagrangian import inverse_dynamics as hybrid_inverse_dynamics

    result = hybrid_inverse_dynamics(traj.p, traj.v, traj.a, traj.f_ground)
    return result.tau, result.ldot


@dataclass(frozen=True)
class ComparisonRow:
    """One gait case, HyQ's leg and the hybrid leg side by side.

    Attributes:
        spec: The hybrid leg's gait (HyQ's is the same with ``height_m = hyq_height_m``).
        hyq_height_m: HyQ's nominal depth below the HAA joint [m].
        hybrid: Hybrid leg's summary (cylinder forces [N]), or None if it could not walk the gait.
        hybrid_error: Why not (the limit it breaks), else None.
        hyq: HyQ's summary (joint torques [N m]), or None if out of reach.
        hyq_error: Why not (time, point and limit), else None.
        hyq_max_step_m: HyQ's longest step with this gait's lift and height [m] (when out of reach), else None.
    """

    spec: GaitSpec
    hyq_height_m: float
    hybrid: ActuatorSummary | None
    hybrid_error: str | None
    hyq: ActuatorSummary | None
    hyq_error: str | None
    hyq_max_step_m: float | None = None


def compare_with_hybrid(
    specs: Iterable[GaitSpec] | None = None,
    *,
    samples: int = 2001,
    hyq: HyQLeg | None = None,
    hybrid: Callable[[FootTrajectory], tuple[np.ndarray, np.ndarray]]
    | Sequence[tuple[np.ndarray, np.ndarray]]
    | None = None,
    legs: int = TROT_LEGS,
    weight_n: float = TROT_WEIGHT_N,
    signed: bool = False,
) -> list[ComparisonRow]:
    """HyQ's leg and the hybrid leg on the same gaits: peak efforts, peak powers, energy and eta.

    Each case runs on its own: a gait one leg cannot walk is reported in that row (the limit named)
    and the others still complete. HyQ walks each gait centred on its own nominal point
    (:func:`hyq_spec`); the hybrid leg walks it as given.

    Args:
        specs: Gaits of the hybrid leg (GaitSpec, the height being the hybrid leg's); None for the
            sweeps of :func:`energy_sweep_specs` (straight then lateral).
        samples: Samples per period (both ends included).
        hyq: The HyQ leg (default: ``load_hyq_leg()``, the left front leg).
        hybrid: The hybrid leg's actuators: a function of the foot trajectory returning (tau [N],
            l_dot [m/s]) (default :func:`hybrid_actuators`), or a sequence of such pairs, one per spec,
            sampled on ``gait_trajectory(spec, samples)``.
        legs: Number of identical legs in PE.
        weight_n: m g [N].
        signed: Signed integrand for PE instead of |effort x rate|.

    Returns:
        One :class:`ComparisonRow` per spec, in order.
    """
    if specs is None:
        sweeps = energy_sweep_specs()
        specs = sweeps["straight"] + sweeps["lateral"]
    specs = list(specs)
    hyq = hyq or load_hyq_leg()
    if hybrid is None:
        hybrid = hybrid_actuators
    if not callable(hybrid) and len(hybrid) != len(specs):
        raise LegPinError(f"compare_with_hybrid: {len(hybrid)} hybrid results for {len(specs)} gaits")
    common = {"legs": legs, "weight_n": weight_n, "signed": signed}
    rows = []
    for k, spec in enumerate(specs):
        traj = gait_trajectory(spec, samples)
        hybrid_summary, hybrid_error = None, None
        try:
            tau, ldot = hybrid(traj) if callable(hybrid) else hybrid[k]
            hybrid_summary = actuator_summary(
                traj.t,
                tau,
                ldot,
                distance_m=spec.step_m,
                names=ACTUATORS_HYBRID,
                effort_unit="N",
                rate_unit="m/s",
                **common,
            )
        except (LegPinError, ImportError) as exc:
            hybrid_error = f"{type(exc).__name__}: {exc}"
        hyq_summary, hyq_error, reach = None, None, None
        try:
            run = gait_dynamics(hyq, hyq_spec(hyq, spec), samples)
            hyq_summary = actuator_summary(
                run.trajectory.t,
                run.tau,
                run.motion.qd,
                distance_m=spec.step_m,
                names=hyq.joint_names,
                effort_unit="N m",
                rate_unit="rad/s",
                effort_limit=hyq.effort_limit_nm,
                rate_limit=hyq.velocity_limit_rad_s,
                **common,
            )
        except LegPinError as exc:
            hyq_error = f"{type(exc).__name__}: {exc}"
            if isinstance(exc, WorkspaceError):
                try:
                    reach = max_step(hyq, hyq_spec(hyq, spec))[0]
                except WorkspaceError:
                    reach = 0.0
        rows.append(
            ComparisonRow(spec, hyq.nominal_height_m, hybrid_summary, hybrid_error, hyq_summary, hyq_error, reach)
        )
    return rows


def _triple(values, fmt: str = "{:.0f}") -> str:
    return " / ".join(fmt.format(v) for v in values)


def comparison_markdown(rows: Sequence[ComparisonRow]) -> str:
    """Markdown table of :func:`compare_with_hybrid` rows, with the notes needed to read it.

    Args:
        rows: Comparison rows.

    Returns:
        The table (GitHub Markdown) followed by notes on units and comparability.
    """
    head = (
        "| gait | step [m] | lift [m] | hybrid peak cylinder force [N] (upper / lower / swing) "
        "| HyQ peak joint torque [N m] (HAA / HFE / KFE) | hybrid peak power [W] (per cylinder; total) "
        "| HyQ peak power [W] (per joint; total) | PE hybrid / HyQ [J] | eta hybrid | eta HyQ |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n"
    )
    lines = []
    over_limit = False
    for row in rows:
        s, b, h = row.spec, row.hybrid, row.hyq
        if b is not None:
            b_force, b_power, b_eta = (
                _triple(b.peak_effort),
                f"{_triple(b.peak_power_w)}; {b.peak_total_power_w:.0f}",
                f"{b.eta:.4f}",
            )
        else:
            b_force = b_power = b_eta = "not walkable: " + (row.hybrid_error or "").split(": ", 1)[-1][:120]
        if h is not None:
            marks = [
                f"{v:.0f}" + ("*" if h.effort_limit is not None and v > h.effort_limit[j] else "")
                for j, v in enumerate(h.peak_effort)
            ]
            over_limit |= any(m.endswith("*") for m in marks)
            h_torque, h_power, h_eta = (
                " / ".join(marks),
                f"{_triple(h.peak_power_w)}; {h.peak_total_power_w:.0f}",
                f"{h.eta:.4f}",
            )
        else:
            limit = f" (HyQ's longest step here: {row.hyq_max_step_m:.3f} m)" if row.hyq_max_step_m is not None else ""
            h_torque = h_power = h_eta = "out of reach" + limit
        energy = f"{b.energy_j:.1f}" if b is not None else "-"
        energy += " / " + (f"{h.energy_j:.1f}" if h is not None else "-")
        lines.append(
            f"| {s.direction} | {s.step_m:g} | {s.lift_m:g} | {b_force} | {h_torque} | {b_power} | {h_power} "
            f"| {energy} | {b_eta} | {h_eta} |"
        )
    first = rows[0] if rows else None
    notes = [
        "",
        "Cylinder forces [N] and joint torques [N m] are different quantities and are not compared; power [W], "
        "energy PE [J] and eta are.",
    ]
    if first is not None:
        ref = first.hyq or first.hybrid
        legs, weight = (ref.legs, ref.weight_n) if ref is not None else (TROT_LEGS, TROT_WEIGHT_N)
        notes.append(
            f"PE = {legs} legs x integral over one period of sum_j |effort_j x rate_j| dt; eta = PE / (m g L1), "
            f"m g = {weight:g} N, L1 = step. Hybrid leg centred {first.spec.height_m:g} m below its hip, HyQ "
            f"{first.hyq_height_m:.3f} m below its HAA joint; stance load {first.spec.load_n:g} N on both."
        )
    if over_limit:
        notes.append("* above the URDF effort limit of HyQ's joint (150 N m): the load exceeds what HyQ is rated for.")
    return head + "\n".join(lines) + "\n" + "\n".join(notes) + "\n"
