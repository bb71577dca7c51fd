"""Explicit velocity model and second-order kinematics of the hand-derived leg model.

Paper eq. 31-86.

Every Jacobian is a closed-form expression of the configuration (derivation in
:mod:`leg_pin.dynamics.hand._mechanism`); symbols as in :mod:`leg_pin.dynamics.hand.lagrangian`.
All functions are vectorised over N samples and accept one sample as shape (3,).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..._util.samples import sample_array
from ...errors import LegPinError
from ...model.kinematics import LegPose
from ...model.params import LegParameters
from ._bodies import BodyTable
from ._coordinates import FootCoordinates, angle_jacobian, to_drivers
from ._forces import track_motion

__all__ = ["AccelerationModel", "VelocityModel", "body_accelerations", "velocity_model"]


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
    model = FootCoordinates(foot, params, "velocity model")
    geo = model.geo
    jq = angle_jacobian(model.foot, model.pose, model.l)  # (angle, N, foot component)
    ju = to_drivers(jq)  # gradients of alpha, beta, phi
    k = geo.crank_gain  # l2_dot = k2 beta_dot, l4_dot = k4 alpha_dot, l8_dot = k8 phi_dot
    gv = np.stack([k[:, 0, None] * ju[1], k[:, 1, None] * ju[0], k[:, 2, None] * ju[2]], axis=1)
    table = BodyTable(geo)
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
        The :class:`AccelerationModel`; with a = 0 its omega_dot and a_com are G_i_dot v and
        GC_i_dot v.
    """
    model = FootCoordinates(foot, params, "acceleration model")
    v = sample_array(v, 3, "foot velocity v", model.n, broadcast=True, error=LegPinError)
    a = sample_array(a, 3, "foot acceleration a", model.n, broadcast=True, error=LegPinError)
    q_dot, q_ddot, u_dot, u_ddot = model.speeds(v, a)
    tm = track_motion(model.geo, u_dot, u_ddot)
    hip = BodyTable(model.geo).body_motion(tm)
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
