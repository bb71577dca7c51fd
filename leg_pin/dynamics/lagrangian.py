"""Hand-derived explicit velocity model and Lagrangian dynamics of the leg (paper eq. 11-104).

Generalised coordinates are the foot point p = I in the hip frame (paper section 2). Every
Jacobian is a closed-form expression of the configuration (see :mod:`leg_pin.dynamics._lagrangian_bodies`
for the derivation); no finite differences or automatic differentiation are used.

Symbols kept from the paper:

* ``GV``: linear-velocity Jacobian, l_dot = GV v with l = (l2, l4, l8) (eq. 31);
* ``G_theta``, ``G_psi``, ``G_phi``: theta_dot = G_theta . v etc. (eq. 32-34);
* ``G[i]``, ``GC[i]``: omega_i = G_i v and v_Ci = GC_i v of body i (eq. 35-86);
* ``D``: generalised inertia matrix, D = sum_i G_i^T I_i G_i + m_i GC_i^T GC_i (eq. 89-90);
* ``H v``: velocity-product (centrifugal/Coriolis) force, D_dot v - dT/dp (eq. 92-101);
* ``Wg``: gravity force dU/dp, U = g sum_i m_i z_Ci (eq. 91);
* ``f = D a + H v + Wg`` (eq. 102), the force the actuators must exert on the foot.

Departures from the printed derivation (see the project's paper notes): theta_dot follows from
the radial rate d|p|/dt = -4 l sin(theta) theta_dot, so psi = 0 is a regular configuration;
the crank rates come from this package's own vector loops; all 15 bodies (including the guide
collar) carry their full inertia, including the axial moment.

Sign conventions: tau > 0 pushes a cylinder apart (does positive work when it lengthens);
``f_ground`` is the force of the ground on the foot (stance: (0, 0, +load)), so

    GV^T tau + f_ground = f   (virtual work, eq. 87-88, 103-104),   tau = GV^{-T} (f - f_ground).

Singularities: the model is singular only where the mechanism is, namely with the pantograph
stretched straight (sin(theta) -> 0), with the leg axis on the hip axis (cos(psi) -> 0, roll no
longer moves the foot) and, for the actuator forces, at a cylinder's dead point (its
transmission sine -> 0: O, A, B aligned; O, D, C aligned; M, K, N aligned). Samples whose
sine falls below :data:`SINGULARITY_TOLERANCE` raise :class:`~leg_pin.errors.SingularityError`.
Note that with the default geometry l6 - l5 = stroke_min, so the lower cylinder's dead point
lies exactly on the border of its stroke: its force grows without bound as l4 -> stroke_min.

All functions are vectorised over N samples and accept one sample as shape (3,).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._samples import sample_array
from ..errors import LegPinError, SingularityError
from ..model.kinematics import LegPose, inverse_kinematics
from ..model.params import LegParameters, default_parameters
from . import _lagrangian_bodies as bodies
from ._lagrangian_bodies import BODY_NAMES, MechanismState
from .base import DynamicsResult

__all__ = [
    "BODY_NAMES",
    "HandModel",
    "SINGULARITY_TOLERANCE",
    "AccelerationModel",
    "HandDynamics",
    "VelocityModel",
    "body_accelerations",
    "gravity_force",
    "inverse_dynamics",
    "kinetic_energy",
    "mass_matrix",
    "potential_energy",
    "velocity_model",
    "velocity_product",
]

#: Conditioning threshold (dimensionless): a sample is singular when sin(theta), cos(psi) or a
#: cylinder's transmission sine has magnitude below it. Jacobian entries (or actuator forces)
#: grow like 1/sine, so at the threshold they are ~1e6 times their typical size and about six
#: of the sixteen significant digits are lost.
SINGULARITY_TOLERANCE = 1e-6


@dataclass(frozen=True)
class VelocityModel:
    """Explicit velocity model of N samples (paper eq. 31-86), hip frame.

    Attributes:
        pose: The analytic pose of the samples.
        GV: Linear-velocity Jacobian, l_dot = GV v, (N, 3, 3) [(m/s)/(m/s)] (eq. 31).
        G_theta: theta_dot = G_theta . v, (N, 3) [rad/m] (eq. 32).
        G_psi: psi_dot = G_psi . v, (N, 3) [rad/m] (eq. 33).
        G_phi: phi_dot = G_phi . v, (N, 3) [rad/m] (eq. 34).
        G: Angular-velocity Jacobian per body, omega_i = G_i v, (N, 3, 3) [rad/m] (eq. 35-53).
        GC: Centre-of-mass Jacobian per body, v_Ci = GC_i v, (N, 3, 3) [-] (eq. 54-86).
        com: Centre of mass per body, (N, 3) [m].
        inertia: Inertia tensor per body about its centre of mass, hip axes, (N, 3, 3) [kg m^2].
        mass: Mass per body [kg].
        transmission: Transmission sines of the cylinders (upper, lower, swing), (N, 3) [-]:
            l2_dot = l1 s theta1_dot, l4_dot = l5 s theta5_dot, l8_dot = l7 s phi_dot.
    """

    pose: LegPose
    GV: npt.NDArray[np.float64]
    G_theta: npt.NDArray[np.float64]
    G_psi: npt.NDArray[np.float64]
    G_phi: npt.NDArray[np.float64]
    G: dict[str, npt.NDArray[np.float64]]
    GC: dict[str, npt.NDArray[np.float64]]
    com: dict[str, npt.NDArray[np.float64]]
    inertia: dict[str, npt.NDArray[np.float64]]
    mass: dict[str, float]
    transmission: npt.NDArray[np.float64]


@dataclass(frozen=True)
class AccelerationModel:
    """Second-order kinematics of N samples along a foot motion (p, v, a), hip frame.

    Attributes:
        q_dot: Rates of (theta, psi, phi), (N, 3) [rad/s].
        q_ddot: Accelerations of (theta, psi, phi), (N, 3) [rad/s^2].
        ldot: Cylinder rates (l2, l4, l8), (N, 3) [m/s].
        lddot: Cylinder accelerations, (N, 3) [m/s^2].
        omega: Angular velocity per body, (N, 3) [rad/s].
        omega_dot: Angular acceleration per body, (N, 3) [rad/s^2] (= G_i a + G_i_dot v).
        v_com: Centre-of-mass velocity per body, (N, 3) [m/s].
        a_com: Centre-of-mass acceleration per body, (N, 3) [m/s^2] (= GC_i a + GC_i_dot v).
    """

    q_dot: npt.NDArray[np.float64]
    q_ddot: npt.NDArray[np.float64]
    ldot: npt.NDArray[np.float64]
    lddot: npt.NDArray[np.float64]
    omega: dict[str, npt.NDArray[np.float64]]
    omega_dot: dict[str, npt.NDArray[np.float64]]
    v_com: dict[str, npt.NDArray[np.float64]]
    a_com: dict[str, npt.NDArray[np.float64]]


@dataclass(frozen=True)
class HandDynamics:
    """Inverse dynamics of N samples from the hand-derived Lagrangian model.

    Attributes:
        tau: Cylinder forces (upper AB, lower CD, swing KN), (N, 3) [N]; > 0 pushes apart.
        lengths: Cylinder lengths (l2, l4, l8), (N, 3) [m].
        ldot: Cylinder rates, (N, 3) [m/s].
        lddot: Cylinder accelerations, (N, 3) [m/s^2].
        f: Generalised force at the foot, f = D a + H v + Wg, (N, 3) [N] (eq. 102).
        Wg: Its gravity part, (N, 3) [N].
        f_ground: Force of the ground on the foot used, (N, 3) [N].
        pose: The analytic pose of the samples.
    """

    tau: npt.NDArray[np.float64]
    lengths: npt.NDArray[np.float64]
    ldot: npt.NDArray[np.float64]
    lddot: npt.NDArray[np.float64]
    f: npt.NDArray[np.float64]
    Wg: npt.NDArray[np.float64]
    f_ground: npt.NDArray[np.float64]
    pose: LegPose


# --------------------------------------------------------------------------------------------
# Spherical coordinates of the foot: p <-> (theta, psi, phi) and their derivatives


def _angle_jacobian(foot: npt.NDArray[np.float64], pose: LegPose, l: float) -> npt.NDArray[np.float64]:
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


def _angle_rates(
    foot: npt.NDArray[np.float64], v: npt.NDArray[np.float64], a: npt.NDArray[np.float64], pose: LegPose, l: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Rates and accelerations of (theta, psi, phi), each (3, N), from the foot's p, v, a.

    With r = |p|: r_dot = p.v/r, r_ddot = (v.v + p.a - r_dot^2)/r, and r = 4 l cos(theta) gives
    theta_dot = -r_dot / (4 l sin(theta)), theta_ddot = -(r_ddot + r theta_dot^2) / (4 l sin(theta));
    with rho = |(p_y, p_z)|: phi_dot = (p_y v_z - p_z v_y)/rho^2,
    phi_ddot = (p_y a_z - p_z a_y)/rho^2 - 2 rho_dot phi_dot/rho; psi_dot = (p_x rho_dot - rho v_x)/r^2,
    psi_ddot = (p_x rho_ddot - rho a_x)/r^2 - 2 r_dot psi_dot/r.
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


def _foot_jacobian(pose: LegPose, l: float) -> npt.NDArray[np.float64]:
    """dp/d(theta, psi, phi) of p = R_x(phi) R_y(psi) (0, 0, -4 l cos(theta)), (3, N, 3): [angle, sample, component]."""
    p = pose.foot
    r = 4.0 * l * np.cos(pose.theta)
    sps, cps = np.sin(pose.psi), np.cos(pose.psi)
    sph, cph = np.sin(pose.phi), np.cos(pose.phi)
    d_theta = p * (-np.tan(pose.theta))[:, None]  # dr/dtheta = -4 l sin(theta) = -r tan(theta)
    d_psi = np.stack([-r * cps, -r * sps * sph, r * sps * cph], axis=-1)
    d_phi = np.stack([0.0 * r, -p[:, 2], p[:, 1]], axis=-1)
    return np.stack([d_theta, d_psi, d_phi])


def _to_drivers(x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """(theta, psi, phi) components -> (alpha, beta, phi): alpha = 3pi/2 - psi + theta, beta = 3pi/2 - psi - theta."""
    return np.stack([x[0] - x[1], -x[0] - x[1], x[2]])


# --------------------------------------------------------------------------------------------
# Input handling and singularity checks


def _raise_if_singular(pose: LegPose, checks: Iterable[tuple[npt.NDArray[np.float64], str]], what: str) -> None:
    for values, reason in checks:
        bad = np.abs(values) < SINGULARITY_TOLERANCE
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            deg = np.degrees
            raise SingularityError(
                f"{what}: sample {i}, foot point {np.round(pose.foot[i], 9).tolist()} m (theta = "
                f"{deg(pose.theta[i]):.6g} deg, psi = {deg(pose.psi[i]):.6g} deg, phi = {deg(pose.phi[i]):.6g} deg) "
                f"is singular: {reason} = {values[i]:.3e}, |.| < SINGULARITY_TOLERANCE = {SINGULARITY_TOLERANCE:g}"
            )


class _Model:
    """Pose, position-level data and the foot <-> generalised-speed maps of N samples."""

    def __init__(self, foot: npt.ArrayLike, params: LegParameters | None, what: str) -> None:
        self.params = params or default_parameters()
        self.pose = inverse_kinematics(foot, self.params)  # validates shape, finiteness, workspace
        self.foot = self.pose.foot
        self.n = len(self.pose)
        p = self.foot
        cos_psi = np.hypot(p[:, 1], p[:, 2]) / np.linalg.norm(p, axis=1)
        _raise_if_singular(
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
            (t[:, j], f"{name} cylinder at its dead point, transmission sine") for j, name in enumerate(names)
        )
        _raise_if_singular(self.pose, checks, self.what)

    def driver_jacobian(self) -> npt.NDArray[np.float64]:
        """d(alpha, beta, phi)/dp, (3, N, 3): [driver, sample, foot component] [rad/m]."""
        return _to_drivers(_angle_jacobian(self.foot, self.pose, self.l))

    def speeds(
        self, v: npt.NDArray[np.float64], a: npt.NDArray[np.float64]
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Generalised speeds (alpha_dot, beta_dot, phi_dot) and their rates, each (3, N)."""
        q_dot, q_ddot = _angle_rates(self.foot, v, a, self.pose, self.l)
        return q_dot, q_ddot, _to_drivers(q_dot), _to_drivers(q_ddot)

    def foot_force(self, f_u: npt.NDArray[np.float64], ju: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """Generalised force on the foot coordinates, f = (du/dp)^T f_u, (N, 3) [N]."""
        return ju[0] * f_u[0][:, None] + ju[1] * f_u[1][:, None] + ju[2] * f_u[2][:, None]


# --------------------------------------------------------------------------------------------
# Public API


def velocity_model(foot: npt.ArrayLike, params: LegParameters | None = None) -> VelocityModel:
    """Explicit velocity model at N foot points (paper eq. 31-86, closed form).

    Args:
        foot: Foot point I in the hip frame, (3,) or (N, 3) [m].
        params: Leg parameters (default: the packaged ones).

    Returns:
        The :class:`VelocityModel` (leading sample dimension N).

    Raises:
        WorkspaceError: Non-finite or mis-shaped input, or a foot outside the workspace.
        SingularityError: sin(theta) or cos(psi) below :data:`SINGULARITY_TOLERANCE`.
    """
    model = _Model(foot, params, "velocity model")
    geo = model.geo
    jq = _angle_jacobian(model.foot, model.pose, model.l)  # (angle, N, foot component)
    ju = _to_drivers(jq)  # gradients of alpha, beta, phi
    k = geo.crank_gain  # l2_dot = k2 beta_dot, l4_dot = k4 alpha_dot, l8_dot = k8 phi_dot
    gv = np.stack([k[:, 0, None] * ju[1], k[:, 1, None] * ju[0], k[:, 2, None] * ju[2]], axis=1)
    table = bodies.BodyTable(geo)
    jacobians = table.body_jacobians(ju)
    return VelocityModel(
        pose=model.pose,
        GV=gv,
        G_theta=jq[0],
        G_psi=jq[1],
        G_phi=jq[2],
        G={name: j[0] for name, j in jacobians.items()},
        GC={name: j[1] for name, j in jacobians.items()},
        com=table.body_com(),
        inertia=table.body_inertia(),
        mass=table.body_mass(),
        transmission=geo.transmission,
    )


def body_accelerations(
    foot: npt.ArrayLike, v: npt.ArrayLike, a: npt.ArrayLike, params: LegParameters | None = None
) -> AccelerationModel:
    """Analytic second-order kinematics along a foot motion.

    Args:
        foot: Foot point, (3,) or (N, 3) [m].
        v: Foot velocity, (3,) or (N, 3) [m/s].
        a: Foot acceleration, (3,) or (N, 3) [m/s^2].
        params: Leg parameters (default: the packaged ones).

    Returns:
        The :class:`AccelerationModel`; with a = 0 its omega_dot and a_com are G_i_dot v and GC_i_dot v.
    """
    model = _Model(foot, params, "acceleration model")
    v = sample_array(v, 3, "foot velocity v", model.n, broadcast=True, error=LegPinError)
    a = sample_array(a, 3, "foot acceleration a", model.n, broadcast=True, error=LegPinError)
    q_dot, q_ddot, u_dot, u_ddot = model.speeds(v, a)
    tm = bodies.track_motion(model.geo, u_dot, u_ddot)
    hip = bodies.BodyTable(model.geo).body_motion(tm)
    k = model.geo.crank_gain.T
    return AccelerationModel(
        q_dot=q_dot.T.copy(),
        q_ddot=q_ddot.T.copy(),
        ldot=np.stack([k[0] * u_dot[1], k[1] * u_dot[0], k[2] * u_dot[2]], axis=-1),
        lddot=tm.l_ddot.T.copy(),
        omega={name: x[0] for name, x in hip.items()},
        omega_dot={name: x[1] for name, x in hip.items()},
        v_com={name: x[2] for name, x in hip.items()},
        a_com={name: x[3] for name, x in hip.items()},
    )


def mass_matrix(foot: npt.ArrayLike, params: LegParameters | None = None) -> npt.NDArray[np.float64]:
    """Generalised inertia matrix D(p) = sum_i G_i^T I_i G_i + m_i GC_i^T GC_i (eq. 90).

    Assembled on the crank speeds u = (alpha, beta, phi) (where it is block diagonal) and mapped
    to the foot coordinates, D = (du/dp)^T D_u (du/dp).

    Args:
        foot: Foot point, (3,) or (N, 3) [m].
        params: Leg parameters (default: the packaged ones).

    Returns:
        D, (N, 3, 3) [kg], symmetric positive definite.
    """
    model = _Model(foot, params, "mass matrix")
    d_aa, d_ab, d_bb, d_pp = bodies.BodyTable(model.geo).mass_matrix()
    g_a, g_b, g_p = model.driver_jacobian()  # gradients of alpha, beta, phi, each (N, 3)
    d = np.empty((model.n, 3, 3))
    for i in range(3):
        for j in range(i, 3):
            d[:, i, j] = d[:, j, i] = (
                d_aa * g_a[:, i] * g_a[:, j]
                + d_ab * (g_a[:, i] * g_b[:, j] + g_b[:, i] * g_a[:, j])
                + d_bb * g_b[:, i] * g_b[:, j]
                + d_pp * g_p[:, i] * g_p[:, j]
            )
    return d


def velocity_product(
    foot: npt.ArrayLike, v: npt.ArrayLike, params: LegParameters | None = None
) -> npt.NDArray[np.float64]:
    """Velocity-product force H(p, v) v = D_dot v - dT/dp (eq. 92-101), in closed form.

    Computed by Kane's method as sum_i G_i^T (I_i G_i_dot v + omega_i x I_i omega_i) + m_i GC_i^T GC_i_dot v
    with the analytic second-order kinematics (equal to the Lagrangian form for holonomic coordinates).

    Args:
        foot: Foot point, (3,) or (N, 3) [m].
        v: Foot velocity, (3,) or (N, 3) [m/s].
        params: Leg parameters (default: the packaged ones).

    Returns:
        H v, (N, 3) [N].
    """
    model = _Model(foot, params, "velocity-product force")
    v = sample_array(v, 3, "foot velocity v", model.n, broadcast=True, error=LegPinError)
    _, _, u_dot, u_ddot = model.speeds(v, np.zeros_like(v))
    tm = bodies.track_motion(model.geo, u_dot, u_ddot)
    return model.foot_force(bodies.generalized_force(model.geo, tm, gravity=0.0), model.driver_jacobian())


def gravity_force(foot: npt.ArrayLike, params: LegParameters | None = None) -> npt.NDArray[np.float64]:
    """Gravity force Wg(p) = dU/dp = g sum_i m_i (row z of GC_i) (eq. 91, gravity along -Z).

    Args:
        foot: Foot point, (3,) or (N, 3) [m].
        params: Leg parameters (default: the packaged ones).

    Returns:
        Wg, (N, 3) [N].
    """
    model = _Model(foot, params, "gravity force")
    return model.foot_force(bodies.gravity_force(model.geo, model.params.gravity), model.driver_jacobian())


def kinetic_energy(
    foot: npt.ArrayLike, v: npt.ArrayLike, params: LegParameters | None = None
) -> npt.NDArray[np.float64]:
    """Kinetic energy T = 1/2 v^T D v = 1/2 sum_i (omega_i . I_i omega_i + m_i |v_Ci|^2) (eq. 89).

    Args:
        foot: Foot point, (3,) or (N, 3) [m].
        v: Foot velocity, (3,) or (N, 3) [m/s].
        params: Leg parameters (default: the packaged ones).

    Returns:
        T, (N,) [J].
    """
    model = _Model(foot, params, "kinetic energy")
    v = sample_array(v, 3, "foot velocity v", model.n, broadcast=True, error=LegPinError)
    _, _, u_dot, _ = model.speeds(v, np.zeros_like(v))
    d_aa, d_ab, d_bb, d_pp = bodies.BodyTable(model.geo).mass_matrix()
    al_d, be_d, ph_d = u_dot
    return 0.5 * (d_aa * al_d**2 + 2.0 * d_ab * al_d * be_d + d_bb * be_d**2 + d_pp * ph_d**2)


def potential_energy(foot: npt.ArrayLike, params: LegParameters | None = None) -> npt.NDArray[np.float64]:
    """Potential energy U = g sum_i m_i z_Ci (eq. 91), zero at the hip height.

    Args:
        foot: Foot point, (3,) or (N, 3) [m].
        params: Leg parameters (default: the packaged ones).

    Returns:
        U, (N,) [J].
    """
    model = _Model(foot, params, "potential energy")
    return bodies.potential_energy(model.geo, model.params.gravity)


def inverse_dynamics(
    foot: npt.ArrayLike,
    v: npt.ArrayLike,
    a: npt.ArrayLike,
    f_ground: npt.ArrayLike | None = None,
    params: LegParameters | None = None,
) -> HandDynamics:
    """Cylinder forces along a foot motion: tau = GV^{-T} (f - f_ground), f = D a + H v + Wg (eq. 102-104).

    f is evaluated by Kane's method on the crank speeds u = (alpha, beta, phi),
    f_u = sum_i (d omega_i/d u_dot)^T (I_i omega_dot_i + omega_i x I_i omega_i) + (d v_Ci/d u_dot)^T m_i (a_Ci + g Z),
    which equals (dp/du)^T (D a + H v + Wg) without forming D; f = (du/dp)^T f_u. Since
    GV = diag(k) d(beta, alpha, phi)/dp, the virtual work GV^T tau = f - f_ground reads
    tau_upper = g_beta / k2, tau_lower = g_alpha / k4, tau_swing = g_phi / k8 with
    g_u = f_u - (dp/du)^T f_ground.

    Args:
        foot: Foot point I, (3,) or (N, 3) [m].
        v: Foot velocity, (3,) or (N, 3) [m/s].
        a: Foot acceleration, (3,) or (N, 3) [m/s^2].
        f_ground: Force of the ground on the foot, (3,) or (N, 3) [N]; stance (0, 0, +load);
            None for zero (swing).
        params: Leg parameters (default: the packaged ones).

    Returns:
        The :class:`HandDynamics` of the N samples.

    Raises:
        WorkspaceError: A foot outside the workspace, or non-finite/mis-shaped foot points.
        LegPinError: Non-finite or mis-shaped v, a or f_ground.
        SingularityError: A singular sample (stretched pantograph, leg axis on the hip axis,
            cylinder at a dead point).
    """
    model = _Model(foot, params, "inverse dynamics")
    model.check_cylinders()
    n = model.n
    v = sample_array(v, 3, "foot velocity v", n, broadcast=True, error=LegPinError)
    a = sample_array(a, 3, "foot acceleration a", n, broadcast=True, error=LegPinError)
    f_ground = (
        np.zeros((n, 3))
        if f_ground is None
        else sample_array(f_ground, 3, "ground force f_ground", n, broadcast=True, error=LegPinError)
    )
    _, _, u_dot, u_ddot = model.speeds(v, a)
    tm = bodies.track_motion(model.geo, u_dot, u_ddot)
    f_u = bodies.generalized_force(model.geo, tm, model.params.gravity)
    # dp/du from dp/dq: theta = (alpha - beta)/2, psi = 3pi/2 - (alpha + beta)/2, (driver, N, component).
    pq = _foot_jacobian(model.pose, model.l)
    pu = np.stack([0.5 * (pq[0] - pq[1]), -0.5 * (pq[0] + pq[1]), pq[2]])
    g_u = f_u - (pu * f_ground).sum(axis=-1)
    k = model.geo.crank_gain.T
    ju = model.driver_jacobian()
    return HandDynamics(
        tau=np.stack([g_u[1] / k[0], g_u[0] / k[1], g_u[2] / k[2]], axis=-1),
        lengths=model.pose.lengths,
        ldot=np.stack([k[0] * u_dot[1], k[1] * u_dot[0], k[2] * u_dot[2]], axis=-1),
        lddot=tm.l_ddot.T.copy(),
        f=model.foot_force(f_u, ju),
        Wg=model.foot_force(bodies.gravity_force(model.geo, model.params.gravity), ju),
        f_ground=np.array(f_ground),
        pose=model.pose,
    )


class HandModel:
    """The hand-derived Lagrangian model behind the one dynamics interface (registry name ``"hand"``).

    It implements :class:`~leg_pin.dynamics.base.DynamicsModel`.

    Args:
        params: Leg parameters (``None``: the packaged ones).
    """

    name = "hand"

    def __init__(self, params: LegParameters | None = None) -> None:
        """Keep the parameters (see the class docstring)."""
        self.params = params or default_parameters()

    def inverse_dynamics(
        self,
        p: npt.ArrayLike,
        v: npt.ArrayLike,
        a: npt.ArrayLike,
        f_ground: npt.ArrayLike | None = None,
        *,
        t: npt.ArrayLike | None = None,
    ) -> DynamicsResult:
        """Cylinder forces along a foot motion; see :func:`inverse_dynamics` (``t`` is not used).

        Args:
            p: Foot positions, (N, 3) [m], hip frame.
            v: Foot velocities, (N, 3) [m/s].
            a: Foot accelerations, (N, 3) [m/s^2].
            f_ground: Force of the ground on the foot, (N, 3) [N] (``None``: zero).
            t: Sample instants [s] (unused: the model is algebraic in p, v, a).
        """
        result = inverse_dynamics(p, v, a, f_ground, params=self.params)
        return DynamicsResult(self.name, result.tau, result.lengths, result.ldot, result.lddot, result)
