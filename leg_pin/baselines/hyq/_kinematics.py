"""Closed-form position kinematics of one HyQ leg (HAA, HFE, KFE), vectorised over samples.

Frames and structure (read from the Pinocchio model at q = 0 and checked, not assumed):

* hip frame: origin at the HAA joint, axes of the trunk (X forward, Y left, Z up);
* HAA axis along ``haa_sign`` X through the origin (HyQ: -X for every leg);
* HFE and KFE axes parallel, along ``hfe_sign`` Y and ``kfe_sign`` Y at q_haa = 0 (HyQ: +Y on the
  left legs, -Y on the right legs); the HFE origin, knee and foot lie in the leg plane
  y = ``lateral_offset`` (HyQ: 0, the foot is right below the HAA axis at q = 0).

In the leg plane a point (x, z) is the complex number zeta = z + i x, so that a rotation by theta
about +Y is zeta -> exp(i theta) zeta; in the lateral plane (y, z) is eta = y + i z, a rotation by
theta about +X is eta -> exp(i theta) eta. With theta_k = sign_k q_k the foot is

    zeta_foot = zeta_hfe + exp(i theta_1) (zeta_thigh + exp(i theta_2) zeta_shank),
    foot = R_x(theta_0) (x_foot, lateral_offset, z_foot).

Inverse: theta_0 from the lateral plane (foot below the HAA axis, z < 0 in the leg plane; the
folded branch above it only if the lower one breaks a limit), the knee from the distance HFE-foot
(law of cosines; of the two branches the one inside the KFE limits), theta_1 from the direction
HFE-foot.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ...errors import ModelFileError

#: Tolerance [m or dimensionless] on the structural checks of the model (axis directions,
#: planarity).
STRUCTURE_TOL = 1e-9

#: Failure codes of :func:`solve`, in the order they are tested.
OK, ON_AXIS, HAA_LIMIT, REACH, KFE_LIMIT, HFE_LIMIT = range(6)


@dataclass(frozen=True)
class LegGeometry:
    """Geometry of one HyQ leg in its hip frame, read from the model at q = 0 (SI units, radians).

    Attributes:
        haa_sign: HAA axis = haa_sign * X (+1 or -1).
        hfe_sign: HFE axis = hfe_sign * Y at q_haa = 0.
        kfe_sign: KFE axis = kfe_sign * Y at q_haa = 0.
        lateral_offset_m: y of the leg plane at q_haa = 0 [m].
        hfe_m: HFE origin, complex z + i x in the leg plane [m].
        thigh_m: KFE origin minus HFE origin, complex z + i x [m].
        shank_m: Foot minus KFE origin, complex z + i x [m].
        lower_rad: Lower joint limits (HAA, HFE, KFE) [rad].
        upper_rad: Upper joint limits [rad].
    """

    haa_sign: float
    hfe_sign: float
    kfe_sign: float
    lateral_offset_m: float
    hfe_m: complex
    thigh_m: complex
    shank_m: complex
    lower_rad: np.ndarray
    upper_rad: np.ndarray

    @property
    def reach_m(self) -> tuple[float, float]:
        """Range of the HFE-foot distance allowed by the KFE limits (min, max) [m]."""
        q2 = np.linspace(self.lower_rad[2], self.upper_rad[2], 2001)
        r = np.abs(self.thigh_m + np.exp(1j * self.kfe_sign * q2) * self.shank_m)
        return float(r.min()), float(r.max())

    def distance_for_flexion(self, flexion_rad: float) -> float:
        """HFE-foot distance [m] with the shank turned by ``flexion_rad`` from the thigh's line."""
        return float(
            np.abs(
                self.thigh_m
                + np.exp(1j * (flexion_rad + np.angle(self.thigh_m) - np.angle(self.shank_m)))
                * self.shank_m
            )
        )


def _unit_sign(axis: np.ndarray, reference: np.ndarray, what: str) -> float:
    dot = float(axis @ reference)
    if abs(abs(dot) - 1.0) > STRUCTURE_TOL:
        raise ModelFileError(
            f"HyQ leg model: the {what} axis {axis.tolist()} is not along {reference.tolist()}"
        )
    return 1.0 if dot > 0 else -1.0


def extract_geometry(
    model: pin.Model, joint_ids, foot_frame_id: int, hip_placement: pin.SE3
) -> LegGeometry:
    """Read a 3-joint leg's geometry from a Pinocchio model at q = 0 and check its structure.

    Args:
        model: Model whose joints ``joint_ids`` are HAA, HFE, KFE (revolute) of one leg.
        joint_ids: The three joint indices, proximal first.
        foot_frame_id: Index of the foot frame.
        hip_placement: Placement of the hip frame in the model's world frame.

    Returns:
        The :class:`LegGeometry`.

    Raises:
        ModelFileError: The leg is not a roll joint followed by two parallel pitch joints in one
            plane.
    """
    data = model.createData()
    q = pin.neutral(model)
    pin.framesForwardKinematics(model, data, q)
    inv = hip_placement.inverse()
    pos = [(inv * data.oMi[j]).translation for j in joint_ids] + [
        (inv * data.oMf[foot_frame_id]).translation
    ]
    axes = []
    for j in joint_ids:
        joint = model.joints[j]
        sub = joint.shortname()
        local: list[int] | np.ndarray | None = {
            "JointModelRX": [1, 0, 0],
            "JointModelRY": [0, 1, 0],
            "JointModelRZ": [0, 0, 1],
        }.get(sub)
        if local is None and sub == "JointModelRevoluteUnaligned":
            local = np.asarray(joint.extract().axis)
        if local is None:
            raise ModelFileError(
                f"HyQ leg model: joint {model.names[j]} is {sub}, expected a revolute joint"
            )
        axes.append(inv.rotation @ data.oMi[j].rotation @ np.asarray(local, dtype=float))
    ex, ey = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    s0 = _unit_sign(axes[0], ex, "HAA")
    s1 = _unit_sign(axes[1], ey, "HFE")
    s2 = _unit_sign(axes[2], ey, "KFE")
    if np.linalg.norm(pos[0]) > STRUCTURE_TOL:
        raise ModelFileError(
            f"HyQ leg model: the HAA joint is not at the hip frame origin ({pos[0].tolist()})"
        )
    d = pos[1][1]
    if max(abs(pos[2][1] - d), abs(pos[3][1] - d)) > STRUCTURE_TOL:
        raise ModelFileError(
            "HyQ leg model: HFE origin, knee and foot are not in one plane normal to the HFE axis"
        )

    def zeta(p):
        return complex(p[2], p[0])

    lower = np.asarray(model.lowerPositionLimit, dtype=float)[
        [model.joints[j].idx_q for j in joint_ids]
    ]
    upper = np.asarray(model.upperPositionLimit, dtype=float)[
        [model.joints[j].idx_q for j in joint_ids]
    ]
    return LegGeometry(
        haa_sign=s0,
        hfe_sign=s1,
        kfe_sign=s2,
        lateral_offset_m=float(d),
        hfe_m=zeta(pos[1]),
        thigh_m=zeta(pos[2] - pos[1]),
        shank_m=zeta(pos[3] - pos[2]),
        lower_rad=lower,
        upper_rad=upper,
    )


def _wrap(angle: np.ndarray) -> np.ndarray:
    """Angles wrapped into (-pi, pi]."""
    return np.pi - np.mod(np.pi - angle, 2.0 * np.pi)


def forward(geo: LegGeometry, q: np.ndarray) -> np.ndarray:
    """Foot position in the hip frame, (N, 3) [m], of joint angles q (N, 3) [rad]."""
    q = np.atleast_2d(np.asarray(q, dtype=float))
    t0, t1, t2 = geo.haa_sign * q[:, 0], geo.hfe_sign * q[:, 1], geo.kfe_sign * q[:, 2]
    zeta = geo.hfe_m + np.exp(1j * t1) * (geo.thigh_m + np.exp(1j * t2) * geo.shank_m)
    eta = np.exp(1j * t0) * (geo.lateral_offset_m + 1j * zeta.real)
    return np.stack([zeta.imag, eta.real, eta.imag], axis=-1)


@dataclass(frozen=True)
class Solution:
    """Result of :func:`solve` for N foot points.

    Attributes:
        q: Joint angles (HAA, HFE, KFE), (N, 3) [rad]; meaningless where ``code`` != OK.
        code: Failure code per sample (OK, ON_AXIS, HAA_LIMIT, REACH, KFE_LIMIT, HFE_LIMIT), (N,).
        distance_m: HFE-foot distance, (N,) [m].
    """

    q: np.ndarray
    code: np.ndarray
    distance_m: np.ndarray


def solve(geo: LegGeometry, foot: np.ndarray) -> Solution:
    """Closed-form inverse kinematics, every sample classified.

    No exception is raised, and valid samples hold no NaN.

    Args:
        geo: Leg geometry.
        foot: Foot positions in the hip frame, (N, 3) [m], finite.

    Returns:
        The :class:`Solution`; a sample's code is the first limit it breaks.
    """
    foot = np.atleast_2d(np.asarray(foot, dtype=float))
    d = geo.lateral_offset_m
    eta = foot[:, 1] + 1j * foot[:, 2]
    rho2 = np.abs(eta) ** 2 - d * d
    on_axis = rho2 <= 0.0
    # Two roll branches: foot below the HAA axis in the leg plane (z < 0, the walking one) or above
    # it (a folded leg). The first one inside every limit is kept; if neither is, the lower one is
    # reported.
    below = _solve_branch(geo, foot, eta, -np.sqrt(np.maximum(rho2, 0.0)))
    above = _solve_branch(geo, foot, eta, np.sqrt(np.maximum(rho2, 0.0)))
    use_above = (below.code != OK) & (above.code == OK)
    q = np.where(use_above[:, None], above.q, below.q)
    code = np.where(use_above, above.code, below.code)
    code[on_axis] = ON_AXIS
    return Solution(
        q=q, code=code, distance_m=np.where(use_above, above.distance_m, below.distance_m)
    )


def _solve_branch(
    geo: LegGeometry, foot: np.ndarray, eta: np.ndarray, z_leg: np.ndarray
) -> Solution:
    """:func:`solve` for one roll branch: ``z_leg`` is the foot's z in the leg plane, (N,) [m]."""
    n = foot.shape[0]
    code = np.full(n, OK)
    lo, hi = geo.lower_rad, geo.upper_rad
    t0 = _wrap(np.angle(eta) - np.angle(geo.lateral_offset_m + 1j * z_leg))
    q0 = geo.haa_sign * t0
    code[(q0 < lo[0]) | (q0 > hi[0])] = HAA_LIMIT

    r = (z_leg + 1j * foot[:, 0]) - geo.hfe_m
    dist = np.abs(r)
    l1, l2 = abs(geo.thigh_m), abs(geo.shank_m)
    cos_b = (dist**2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    code[(np.abs(cos_b) > 1.0) & (code == OK)] = REACH
    b = np.arccos(np.clip(cos_b, -1.0, 1.0))
    delta = np.angle(geo.shank_m) - np.angle(geo.thigh_m)
    # The two knee branches; keep the one inside the KFE limits (the one nearer the range centre if
    # both are).
    cands = geo.kfe_sign * _wrap(np.stack([b - delta, -b - delta], axis=-1))
    inside = (cands >= lo[2]) & (cands <= hi[2])
    centre = 0.5 * (lo[2] + hi[2])
    score = np.where(inside, -np.abs(cands - centre), -np.inf)
    pick = np.argmax(score, axis=-1)
    q2 = cands[np.arange(n), pick]
    code[(~inside.any(axis=-1)) & (code == OK)] = KFE_LIMIT

    t2 = geo.kfe_sign * q2
    t1 = _wrap(np.angle(r) - np.angle(geo.thigh_m + np.exp(1j * t2) * geo.shank_m))
    q1 = geo.hfe_sign * t1
    code[((q1 < lo[1]) | (q1 > hi[1])) & (code == OK)] = HFE_LIMIT
    return Solution(q=np.stack([q0, q1, q2], axis=-1), code=code, distance_m=dist)
