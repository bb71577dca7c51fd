"""One hip-fixed HyQ leg: model, foot position, inverse kinematics, joint motion, inverse dynamics.

See :mod:`leg_pin.baselines.hyq` for the model, the hip frame, the nominal foot point and the
conventions (tau = rnea(q, q_dot, q_ddot) - J^T F, F the force of the ground on the foot).
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..._util.samples import sample_array
from ...errors import LegPinError, ParameterError, SingularityError, WorkspaceError
from ...model.quadruped_description import LEG_NAMES
from . import _kinematics as _kin
from ._files import find_hyq_urdf, reduced_leg_model

#: Knee flexion [rad] of HyQ's ``standing`` posture in the package's SRDF (an alternative nominal;
#: the default nominal knee flexion is the middle of the KFE range).
SRDF_STANDING_KNEE_FLEXION_RAD = 1.5


#: Relative conditioning threshold: a foot Jacobian whose singular values have a ratio below it is
#: singular.
SINGULARITY_RTOL = 1e-8


#: Newton polish of the inverse kinematics: stop when the foot error is below this [m].
IK_TOL_M = 1e-13


@dataclass(frozen=True)
class HyQLeg:
    """One HyQ leg with the trunk fixed in the world (reduced Pinocchio model, nq = nv = 3).

    Attributes:
        leg: Leg prefix ("lf", "rf", "lh", "rh").
        model: Reduced model: joints HAA, HFE, KFE of the leg, the rest of the robot welded to the
            world.
        data: Its data (scratch space of every computation; not thread-safe).
        joint_names: (HAA, HFE, KFE) joint names.
        foot_frame: Name of the foot frame.
        foot_frame_id: Its index in ``model.frames``.
        hip_placement: Hip frame (origin HAA joint, trunk axes) in the model's world frame.
        geometry: Closed-form leg geometry (:class:`leg_pin.baselines.hyq._kinematics.LegGeometry`).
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


def load_hyq_leg(
    leg: str = "lf",
    urdf_path: str | os.PathLike | None = None,
    knee_flexion_rad: float | None = None,
    search_roots: Iterable[str | os.PathLike] | None = None,
) -> HyQLeg:
    """Load one HyQ leg with the trunk fixed (no geometry: meshes are not needed).

    Args:
        leg: Leg prefix, one of :data:`LEG_NAMES`.
        urdf_path: Location of ``hyq_no_sensors.urdf`` (file or folder); None to search (environment
            variable ``LEG_PIN_HYQ_URDF``, then the installed ``example-robot-data``).
        knee_flexion_rad: Knee flexion of the nominal stance [rad] (angle between the thigh's and
            the shank's directions), inside the KFE range; None for the middle of the KFE range
            (1.396 rad).
        search_roots: Passed to :func:`find_hyq_urdf` (folders holding a ``cmeel.prefix``).

    Returns:
        The :class:`HyQLeg`.

    Raises:
        LegPinError: Unknown leg name.
        ModelFileError: URDF missing (the message names every place looked at), unreadable, or
            without the expected joints and foot frame.
        ParameterError: Knee flexion outside the KFE range.
    """
    if not isinstance(leg, str) or leg not in LEG_NAMES:
        raise LegPinError(f"unknown HyQ leg {leg!r}; expected one of {list(LEG_NAMES)}")
    path = find_hyq_urdf(urdf_path, search_roots=search_roots)
    joint_names = (f"{leg}_haa_joint", f"{leg}_hfe_joint", f"{leg}_kfe_joint")
    foot_frame = f"{leg}_foot"
    model = reduced_leg_model(path, joint_names, foot_frame)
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
            f"knee flexion {knee_flexion_rad!r} rad is outside HyQ's KFE range "
            f"[{lower[2]:.6g}, {upper[2]:.6g}] rad"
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


def _failure_text(
    leg: HyQLeg, sol: _kin.Solution, i: int, q: np.ndarray | None = None
) -> tuple[str, str]:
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
            f"its distance {sol.distance_m[i]:.6g} m from the HFE axis needs a knee angle outside "
            f"the KFE limits [{lo[2]:.6g}, {hi[2]:.6g}] rad, "
            f"which allow [{leg.reach_m[0]:.6g}, {leg.reach_m[1]:.6g}] m"
        )
    k = {_kin.HAA_LIMIT: 0, _kin.HFE_LIMIT: 1}.get(code)
    if k is None:  # a limit broken after the Newton polish
        k = int(np.argmax(np.maximum(lo - qi, qi - hi)))
    return (
        f"{names[k]} limit",
        f"it needs {names[k]} = {qi[k]:.6g} rad, outside [{lo[k]:.6g}, {hi[k]:.6g}] rad",
    )


def _raise_unreachable(
    leg: HyQLeg, sol: _kin.Solution, foot: np.ndarray, prefix: str, where=None, q=None
):
    bad = np.flatnonzero(sol.code != _kin.OK)
    i = int(bad[0])
    limit, text = _failure_text(leg, sol, i, q)
    at = where(i) if where is not None else f"sample {i} of {len(foot)}"
    raise WorkspaceError(
        f"{prefix}: foot point {np.round(foot[i], 6).tolist()} m (hip frame) at {at} "
        "is out of reach of HyQ's "
        f"{leg.leg} leg: {text}; {len(bad)} of {len(foot)} samples are out of reach",
        sample=i,
        foot_m=foot[i].copy(),
        limit=limit,
    )


def _foot_jacobians(leg: HyQLeg, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Foot linear Jacobians (LOCAL_WORLD_ALIGNED), (N, 3, 3), and world foot points, (N, 3) [m]."""
    model, data, fid = leg.model, leg.data, leg.foot_frame_id
    J, pos = np.empty((q.shape[0], 3, 3)), np.empty((q.shape[0], 3))
    for i, qi in enumerate(q):
        J[i] = pin.computeFrameJacobian(model, data, qi, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
        pos[i] = data.oMf[fid].translation
    return J, pos


def _polish(leg: HyQLeg, q: np.ndarray, target_world: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Newton iterations on Pinocchio's forward kinematics; returns q and the foot Jacobians at q.

    The closed form is exact up to the URDF's rounding of pi/2, a few 1e-12 m.
    """
    q = q.copy()
    J, pos = _foot_jacobians(leg, q)
    for _ in range(8):
        err = target_world - pos
        if np.abs(err).max(initial=0.0) <= IK_TOL_M:
            break
        q += np.linalg.solve(J, err[..., None])[..., 0]
        J, pos = _foot_jacobians(leg, q)
    return q, J


def hyq_inverse_kinematics(
    leg: HyQLeg, foot_hip_m, *, where: Callable[[int], str] | None = None
) -> np.ndarray:
    """Joint angles placing the foot on the given points, within the URDF's joint limits.

    Args:
        leg: The HyQ leg.
        foot_hip_m: Foot points in the hip frame, (3,) or (N, 3) [m].
        where: Optional function describing sample i in error messages (e.g. its time and phase).

    Returns:
        q (HAA, HFE, KFE), (N, 3) [rad]; the foot is on the point to Pinocchio's precision (<= 1e-13
        m).

    Raises:
        WorkspaceError: A point out of reach (geometric reach, KFE limits) or needing a HAA/HFE
            angle outside its limits; names the first such sample, the limit, and how many samples
            fail. Carries ``sample``, ``foot_m`` and ``limit`` attributes.
        LegPinError: Non-finite or mis-shaped input.
    """
    return _ik(leg, foot_hip_m, where)[0]


def _ik(leg: HyQLeg, foot_hip_m, where=None) -> tuple[np.ndarray, np.ndarray]:
    """:func:`hyq_inverse_kinematics`, also returning the solution's foot Jacobians, (N, 3, 3)."""
    foot = sample_array(foot_hip_m, 3, "foot points", error=LegPinError)
    sol = _kin.solve(leg.geometry, foot)
    if (sol.code != _kin.OK).any():
        _raise_unreachable(leg, sol, foot, "inverse kinematics", where)
    q, J = _polish(leg, sol.q, _world_points(leg, foot))
    out = (q < leg.lower_rad) | (q > leg.upper_rad)
    if out.any():  # the polish moved a sample that sat on a limit to just beyond it
        code = sol.code.copy()
        code[out.any(axis=1)] = _kin.HFE_LIMIT + 1
        _raise_unreachable(
            leg, dataclasses.replace(sol, code=code), foot, "inverse kinematics", where, q
        )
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


def joint_motion(
    leg: HyQLeg, foot_hip_m, v_hip, a_hip, *, where: Callable[[int], str] | None = None
) -> JointMotion:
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
        WorkspaceError: Out of reach (see :func:`hyq_inverse_kinematics`).
        SingularityError: Singular foot Jacobian.
        LegPinError: Non-finite or mis-shaped input.
    """
    return _joint_motion(leg, foot_hip_m, v_hip, a_hip, where)[0]


def _joint_motion(
    leg: HyQLeg, foot_hip_m, v_hip, a_hip, where=None
) -> tuple[JointMotion, np.ndarray]:
    """:func:`joint_motion`, also returning the foot Jacobians, (N, 3, 3)."""
    q, J = _ik(leg, foot_hip_m, where)
    n = q.shape[0]
    v = _world_vectors(
        leg, sample_array(v_hip, 3, "foot velocity", n, broadcast=True, error=LegPinError)
    )
    a = _world_vectors(
        leg, sample_array(a_hip, 3, "foot acceleration", n, broadcast=True, error=LegPinError)
    )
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


def hyq_inverse_dynamics(leg: HyQLeg, q, qd, qdd, f_ground_hip=None) -> np.ndarray:
    """Joint torques tau = rnea(q, q_dot, q_ddot) - J_foot^T F_ground.

    Args:
        leg: The HyQ leg.
        q: Joint angles, (3,) or (N, 3) [rad].
        qd: Joint rates, (3,) or (N, 3) [rad/s].
        qdd: Joint accelerations, (3,) or (N, 3) [rad/s^2].
        f_ground_hip: Force of the ground on the foot (hip frame axes), (3,) or (N, 3) [N]; None for
            0.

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
        else _world_vectors(
            leg, sample_array(f_ground_hip, 3, "ground force", n, broadcast=True, error=LegPinError)
        )
    )
    return _torques(leg, q, qd, qdd, f, _foot_jacobians(leg, q)[0])


def _torques(leg: HyQLeg, q, qd, qdd, f_world: np.ndarray, J: np.ndarray) -> np.ndarray:
    """rnea(q, q_dot, q_ddot) - J^T F for (N, 3) arrays, J the foot Jacobians (N, 3, 3) at q."""
    rnea = np.empty_like(q)
    for i in range(q.shape[0]):
        rnea[i] = pin.rnea(leg.model, leg.data, q[i], qd[i], qdd[i])
    return rnea - np.einsum("nij,ni->nj", J, f_world)
