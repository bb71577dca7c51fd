"""Hand-derived Lagrangian dynamics of the leg (paper eq. 87-104) on its explicit velocity model.

The velocity model itself (GV, G_i, GC_i, eq. 31-86) is :mod:`leg_pin.dynamics.hand.velocity`.
Generalised coordinates are the foot point p = I in the hip frame (paper section 2). Every
Jacobian is a closed-form expression of the configuration (see
:mod:`leg_pin.dynamics.hand._mechanism` for the derivation); no finite differences or automatic
differentiation are used.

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

import functools
from dataclasses import InitVar, dataclass, field

import numpy as np
import numpy.typing as npt

from ..._util.samples import sample_array
from ...errors import LegPinError
from ...model.kinematics import LegPose, inverse_kinematics
from ...model.params import LegParameters
from ._bodies import BodyTable
from ._coordinates import SINGULARITY_TOLERANCE, FootCoordinates, foot_jacobian
from ._forces import generalized_force, gravity_force_u, potential_energy_u, track_motion
from ._mechanism import BODY_NAMES

__all__ = [
    "BODY_NAMES",
    "SINGULARITY_TOLERANCE",
    "HandDynamics",
    "gravity_force",
    "inverse_dynamics",
    "kinetic_energy",
    "mass_matrix",
    "potential_energy",
    "velocity_product",
]


@dataclass(frozen=True)
class HandDynamics:
    """Inverse dynamics of N samples from the hand-derived Lagrangian model.

    Its :attr:`pose` is computed from :attr:`foot` on first read, unless the constructor's
    init-only ``known_pose`` gives it (the reference path has it at hand).

    Attributes:
        tau: Cylinder forces (upper AB, lower CD, swing KN), (N, 3) [N]; > 0 pushes apart.
        lengths: Cylinder lengths (l2, l4, l8), (N, 3) [m].
        ldot: Cylinder rates, (N, 3) [m/s].
        lddot: Cylinder accelerations, (N, 3) [m/s^2].
        f: Generalised force at the foot, f = D a + H v + Wg, (N, 3) [N] (eq. 102).
        Wg: Its gravity part, (N, 3) [N].
        f_ground: Force of the ground on the foot used, (N, 3) [N].
        foot: The foot points of the samples, (N, 3) [m].
        params: The leg parameters of the model.
    """

    tau: npt.NDArray[np.float64]
    lengths: npt.NDArray[np.float64]
    ldot: npt.NDArray[np.float64]
    lddot: npt.NDArray[np.float64]
    f: npt.NDArray[np.float64]
    Wg: npt.NDArray[np.float64]
    f_ground: npt.NDArray[np.float64]
    foot: npt.NDArray[np.float64]
    params: LegParameters = field(repr=False)
    known_pose: InitVar[LegPose | None] = None

    def __post_init__(self, known_pose: LegPose | None) -> None:
        """Keep a pose given at construction (what :attr:`pose` would compute)."""
        if known_pose is not None:
            self.__dict__["pose"] = known_pose

    @functools.cached_property
    def pose(self) -> LegPose:
        """The analytic pose of the samples, computed on first read.

        :func:`~leg_pin.model.kinematics.inverse_kinematics` of :attr:`foot`.
        """
        return inverse_kinematics(self.foot, self.params)


def mass_matrix(
    foot: npt.ArrayLike, params: LegParameters | None = None
) -> npt.NDArray[np.float64]:
    """Generalised inertia matrix D(p) = sum_i G_i^T I_i G_i + m_i GC_i^T GC_i (eq. 90).

    Assembled on the crank speeds u = (alpha, beta, phi) (where it is block diagonal) and mapped
    to the foot coordinates, D = (du/dp)^T D_u (du/dp).

    Args:
        foot: Foot point, (3,) or (N, 3) [m].
        params: Leg parameters (default: the packaged ones).

    Returns:
        D, (N, 3, 3) [kg], symmetric positive definite.
    """
    model = FootCoordinates(foot, params, "mass matrix")
    d_aa, d_ab, d_bb, d_pp = BodyTable(model.geo).mass_matrix()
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

    Computed by Kane's method as sum_i G_i^T (I_i G_i_dot v + omega_i x I_i omega_i) + m_i GC_i^T
    GC_i_dot v with the analytic second-order kinematics (equal to the Lagrangian form for holonomic
    coordinates).

    Args:
        foot: Foot point, (3,) or (N, 3) [m].
        v: Foot velocity, (3,) or (N, 3) [m/s].
        params: Leg parameters (default: the packaged ones).

    Returns:
        H v, (N, 3) [N].
    """
    model = FootCoordinates(foot, params, "velocity-product force")
    v = sample_array(v, 3, "foot velocity v", model.n, broadcast=True, error=LegPinError)
    _, _, u_dot, u_ddot = model.speeds(v, np.zeros_like(v))
    tm = track_motion(model.geo, u_dot, u_ddot)
    return model.foot_force(generalized_force(model.geo, tm, gravity=0.0), model.driver_jacobian())


def gravity_force(
    foot: npt.ArrayLike, params: LegParameters | None = None
) -> npt.NDArray[np.float64]:
    """Gravity force Wg(p) = dU/dp = g sum_i m_i (row z of GC_i) (eq. 91, gravity along -Z).

    Args:
        foot: Foot point, (3,) or (N, 3) [m].
        params: Leg parameters (default: the packaged ones).

    Returns:
        Wg, (N, 3) [N].
    """
    model = FootCoordinates(foot, params, "gravity force")
    return model.foot_force(
        gravity_force_u(model.geo, model.params.gravity), model.driver_jacobian()
    )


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
    model = FootCoordinates(foot, params, "kinetic energy")
    v = sample_array(v, 3, "foot velocity v", model.n, broadcast=True, error=LegPinError)
    _, _, u_dot, _ = model.speeds(v, np.zeros_like(v))
    d_aa, d_ab, d_bb, d_pp = BodyTable(model.geo).mass_matrix()
    al_d, be_d, ph_d = u_dot
    return 0.5 * (d_aa * al_d**2 + 2.0 * d_ab * al_d * be_d + d_bb * be_d**2 + d_pp * ph_d**2)


def potential_energy(
    foot: npt.ArrayLike, params: LegParameters | None = None
) -> npt.NDArray[np.float64]:
    """Potential energy U = g sum_i m_i z_Ci (eq. 91), zero at the hip height.

    Args:
        foot: Foot point, (3,) or (N, 3) [m].
        params: Leg parameters (default: the packaged ones).

    Returns:
        U, (N,) [J].
    """
    model = FootCoordinates(foot, params, "potential energy")
    return potential_energy_u(model.geo, model.params.gravity)


def inverse_dynamics(
    foot: npt.ArrayLike,
    v: npt.ArrayLike,
    a: npt.ArrayLike,
    f_ground: npt.ArrayLike | None = None,
    params: LegParameters | None = None,
) -> HandDynamics:
    """Cylinder forces along a foot motion (eq. 102-104).

    tau = GV^{-T} (f - f_ground), f = D a + H v + Wg.

    f is evaluated by Kane's method on the crank speeds u = (alpha, beta, phi),
    f_u = sum_i (d omega_i/d u_dot)^T (I_i omega_dot_i + omega_i x I_i omega_i) + (d v_Ci/d u_dot)^T
    m_i (a_Ci + g Z), which equals (dp/du)^T (D a + H v + Wg) without forming D; f = (du/dp)^T f_u.
    Since GV = diag(k) d(beta, alpha, phi)/dp, the virtual work GV^T tau = f - f_ground reads
    tau_upper = g_beta / k2, tau_lower = g_alpha / k4, tau_swing = g_phi / k8 with g_u = f_u -
    (dp/du)^T f_ground.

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
    model = FootCoordinates(foot, params, "inverse dynamics")
    model.check_cylinders()
    n = model.n
    v = sample_array(v, 3, "foot velocity v", n, broadcast=True, error=LegPinError)
    a = sample_array(a, 3, "foot acceleration a", n, broadcast=True, error=LegPinError)
    f_ground = (
        np.zeros((n, 3))
        if f_ground is None
        else sample_array(
            f_ground, 3, "ground force f_ground", n, broadcast=True, error=LegPinError
        )
    )
    _, _, u_dot, u_ddot = model.speeds(v, a)
    tm = track_motion(model.geo, u_dot, u_ddot)
    f_u = generalized_force(model.geo, tm, model.params.gravity)
    # dp/du from dp/dq: theta = (alpha - beta)/2, psi = 3pi/2 - (alpha + beta)/2, (driver, N,
    # component).
    pq = foot_jacobian(model.pose, model.l)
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
        Wg=model.foot_force(gravity_force_u(model.geo, model.params.gravity), ju),
        f_ground=np.array(f_ground),
        foot=model.foot,
        params=model.params,
        known_pose=model.pose,
    )
