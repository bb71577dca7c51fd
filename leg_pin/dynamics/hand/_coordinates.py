"""Spherical coordinates of the foot and input checks of the hand-derived model (private helper).

The foot point p = R_x(phi) R_y(psi) (0, 0, -4 l cos(theta)) in the hip frame, its closed-form
derivatives with respect to (theta, psi, phi) and the crank drivers (alpha, beta, phi), and
:class:`FootCoordinates`, the pose and position-level data of N samples with the singularity
checks of :mod:`leg_pin.dynamics.hand.lagrangian`.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import numpy.typing as npt

from ...errors import SingularityError
from ...model.kinematics import LegPose, inverse_kinematics
from ...model.params import LegParameters, resolve_parameters
from ._mechanism import MechanismState

#: Conditioning threshold (dimensionless): a sample is singular when sin(theta), cos(psi) or a
#: cylinder's transmission sine has magnitude below it. Jacobian entries (or actuator forces)
#: grow like 1/sine, so at the threshold they are ~1e6 times their typical size and about six
#: of the sixteen significant digits are lost.
SINGULARITY_TOLERANCE = 1e-6


def angle_jacobian(
    foot: npt.NDArray[np.float64], pose: LegPose, l: float
) -> npt.NDArray[np.float64]:
    """d(theta, psi, phi)/dp in closed form, (3, N, 3): [angle, sample, foot component] [rad/m].

    |p| = 4 l cos(theta) gives theta_dot = -(p . v) / (|p| 4 l sin(theta)) (the radial rate; no
    division by sin(psi)); phi = atan2(p_y, -p_z); psi = atan2(-p_x, rho) with rho = |(p_y, p_z)|.
    """
    px, py, pz = foot.T
    r2 = px**2 + py**2 + pz**2
    rho2 = py**2 + pz**2
    rho = np.sqrt(rho2)
    k = -1.0 / (np.sqrt(r2) * 4.0 * l * np.sin(pose.theta))
    g_theta = foot * k[:, None]
    g_psi = np.stack([-rho, px * py / rho, px * pz / rho], axis=-1) / r2[:, None]
    g_phi = np.stack([0.0 * px, -pz, py], axis=-1) / rho2[:, None]
    return np.stack([g_theta, g_psi, g_phi])


def angle_rates(
    foot: npt.NDArray[np.float64],
    v: npt.NDArray[np.float64],
    a: npt.NDArray[np.float64],
    pose: LegPose,
    l: float,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Rates and accelerations of (theta, psi, phi), each (3, N), from the foot's p, v, a.

    With r = |p|: r_dot = p.v/r, r_ddot = (v.v + p.a - r_dot^2)/r, and r = 4 l cos(theta) gives
    theta_dot = -r_dot / (4 l sin(theta)), theta_ddot = -(r_ddot + r theta_dot^2) / (4 l
    sin(theta)); with rho = |(p_y, p_z)|: phi_dot = (p_y v_z - p_z v_y)/rho^2, phi_ddot = (p_y a_z -
    p_z a_y)/rho^2 - 2 rho_dot phi_dot/rho; psi_dot = (p_x rho_dot - rho v_x)/r^2, psi_ddot = (p_x
    rho_ddot - rho a_x)/r^2 - 2 r_dot psi_dot/r.
    """
    px, py, pz = foot.T
    vx, vy, vz = v.T
    ax, ay, az = a.T
    r2 = px**2 + py**2 + pz**2
    r = np.sqrt(r2)
    rho2 = py**2 + pz**2
    rho = np.sqrt(rho2)
    k = 4.0 * l * np.sin(pose.theta)
    r_dot = (px * vx + py * vy + pz * vz) / r
    r_ddot = (vx**2 + vy**2 + vz**2 + px * ax + py * ay + pz * az - r_dot**2) / r
    th_d = -r_dot / k
    th_dd = -(r_ddot + r * th_d**2) / k
    rho_dot = (py * vy + pz * vz) / rho
    rho_ddot = (vy**2 + vz**2 + py * ay + pz * az - rho_dot**2) / rho
    ph_d = (py * vz - pz * vy) / rho2
    ph_dd = (py * az - pz * ay) / rho2 - 2.0 * rho_dot * ph_d / rho
    ps_d = (px * rho_dot - rho * vx) / r2
    ps_dd = (px * rho_ddot - rho * ax) / r2 - 2.0 * r_dot * ps_d / r
    return np.stack([th_d, ps_d, ph_d]), np.stack([th_dd, ps_dd, ph_dd])


def foot_jacobian(pose: LegPose, l: float) -> npt.NDArray[np.float64]:
    """dp/d(theta, psi, phi) of p = R_x(phi) R_y(psi) (0, 0, -4 l cos(theta)).

    Shape (3, N, 3): [angle, sample, component].
    """
    p = pose.foot
    r = 4.0 * l * np.cos(pose.theta)
    sps, cps = np.sin(pose.psi), np.cos(pose.psi)
    sph, cph = np.sin(pose.phi), np.cos(pose.phi)
    d_theta = p * (-np.tan(pose.theta))[:, None]  # dr/dtheta = -4 l sin(theta) = -r tan(theta)
    d_psi = np.stack([-r * cps, -r * sps * sph, r * sps * cph], axis=-1)
    d_phi = np.stack([0.0 * r, -p[:, 2], p[:, 1]], axis=-1)
    return np.stack([d_theta, d_psi, d_phi])


def to_drivers(x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """(theta, psi, phi) components -> (alpha, beta, phi).

    alpha = 3pi/2 - psi + theta, beta = 3pi/2 - psi - theta.
    """
    return np.stack([x[0] - x[1], -x[0] - x[1], x[2]])


def raise_if_singular(
    pose: LegPose, checks: Iterable[tuple[npt.NDArray[np.float64], str]], what: str
) -> None:
    for values, reason in checks:
        bad = np.abs(values) < SINGULARITY_TOLERANCE
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            deg = np.degrees
            raise SingularityError(
                f"{what}: sample {i}, foot point {np.round(pose.foot[i], 9).tolist()} m (theta = "
                f"{deg(pose.theta[i]):.6g} deg, psi = {deg(pose.psi[i]):.6g} deg, "
                f"phi = {deg(pose.phi[i]):.6g} deg) is singular: {reason} = {values[i]:.3e}, "
                f"|.| < SINGULARITY_TOLERANCE = {SINGULARITY_TOLERANCE:g}"
            )


class FootCoordinates:
    """Pose, position-level data and the foot <-> generalised-speed maps of N samples."""

    def __init__(self, foot: npt.ArrayLike, params: LegParameters | None, what: str) -> None:
        self.params = resolve_parameters(params)
        self.pose = inverse_kinematics(foot, self.params)  # validates shape, finiteness, workspace
        self.foot = self.pose.foot
        self.n = len(self.pose)
        p = self.foot
        cos_psi = np.hypot(p[:, 1], p[:, 2]) / np.linalg.norm(p, axis=1)
        raise_if_singular(
            self.pose,
            (
                (np.sin(self.pose.theta), "pantograph stretched straight, sin(theta)"),
                (cos_psi, "leg axis on the hip axis (roll does not move the foot), cos(psi)"),
            ),
            what,
        )
        self.what = what
        self.l = self.params.geometry.l
        self.geo = MechanismState(self.pose, self.params)

    def check_cylinders(self) -> None:
        t = self.geo.transmission
        names = ("upper (AB)", "lower (CD)", "swing (KN)")
        checks = tuple(
            (t[:, j], f"{name} cylinder at its dead point, transmission sine")
            for j, name in enumerate(names)
        )
        raise_if_singular(self.pose, checks, self.what)

    def driver_jacobian(self) -> npt.NDArray[np.float64]:
        """d(alpha, beta, phi)/dp, (3, N, 3): [driver, sample, foot component] [rad/m]."""
        return to_drivers(angle_jacobian(self.foot, self.pose, self.l))

    def speeds(
        self, v: npt.NDArray[np.float64], a: npt.NDArray[np.float64]
    ) -> tuple[
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
    ]:
        """Generalised speeds (alpha_dot, beta_dot, phi_dot) and their rates, each (3, N)."""
        q_dot, q_ddot = angle_rates(self.foot, v, a, self.pose, self.l)
        return q_dot, q_ddot, to_drivers(q_dot), to_drivers(q_ddot)

    def foot_force(
        self, f_u: npt.NDArray[np.float64], ju: npt.NDArray[np.float64]
    ) -> npt.NDArray[np.float64]:
        """Generalised force on the foot coordinates, f = (du/dp)^T f_u, (N, 3) [N]."""
        return ju[0] * f_u[0][:, None] + ju[1] * f_u[1][:, None] + ju[2] * f_u[2][:, None]
