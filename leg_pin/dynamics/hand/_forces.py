"""Kane's generalised forces of the leg on its crank speeds: the fast path of the inverse dynamics.

Private helper of :mod:`leg_pin.dynamics.hand.lagrangian`. The track motion (velocities and
accelerations of every track, from the generalised speeds u = (alpha, beta, phi)) and the lumped
generalised force, gravity force and potential energy on the position-level data of
:mod:`._mechanism` (see its docstring for the tracks and the lumping).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ._mechanism import DRIVERS, LATERAL_TRACKS, PLANE_TRACKS, MechanismState


@dataclass(frozen=True)
class TrackMotion:
    """Velocities and accelerations of the tracks and rotation angles.

    Attributes:
        rate, acc: Rotation angle -> rate [rad/s] and acceleration [rad/s^2], for the drivers,
            "axis" and the cylinder angles "upper", "lower", "swing".
        vel, accel: Moving track -> in-plane velocity and acceleration (2-tuples).
        l_ddot: Cylinder accelerations (l2, l4, l8), (3, N) [m/s^2].
        slope: Rotation angle -> {driver: rate per unit driver rate}.
    """

    rate: dict
    acc: dict
    vel: dict
    accel: dict
    l_ddot: np.ndarray
    slope: dict


def track_motion(geo: MechanismState, u_dot: np.ndarray, u_ddot: np.ndarray) -> TrackMotion:
    """Velocities and accelerations of every track from the generalised speeds.

    Args:
        geo: Position-level data of the N samples.
        u_dot: (alpha_dot, beta_dot, phi_dot), (3, N) [rad/s].
        u_ddot: Their rates, (3, N) [rad/s^2].
    """
    rate = dict(zip(DRIVERS, u_dot, strict=True))
    acc = dict(zip(DRIVERS, u_ddot, strict=True))
    rate["axis"], acc["axis"] = (
        0.5 * (rate["alpha"] + rate["beta"]),
        0.5 * (acc["alpha"] + acc["beta"]),
    )
    vel, accel = {}, {}
    for name in (
        "A",
        "D",
        "E",
        "F",
        "K",
    ):  # rotating points r e(a): P_perp a_dot, P_perp a_ddot - P a_dot^2
        driver, (qx, qz) = geo.driver[name]
        px, pz = geo.track[name]
        r, r2, a = rate[driver], rate[driver] ** 2, acc[driver]
        vel[name] = (qx * r, qz * r)
        accel[name] = (qx * a - px * r2, qz * a - pz * r2)
    l_ddot = []
    slope = {"alpha": {"alpha": 1.0}, "beta": {"beta": 1.0}, "axis": {"alpha": 0.5, "beta": 0.5}}
    for name, cyl in geo.cylinder.items():
        sd, sdd, ldd, ud, udd = cyl.rates(vel[cyl.end], accel[cyl.end])
        rate[name], acc[name], vel[f"u_{name}"], accel[f"u_{name}"] = sd, sdd, ud, udd
        slope[name] = {cyl.driver: cyl.kappa}
        l_ddot.append(ldd)
    return TrackMotion(rate, acc, vel, accel, np.stack(l_ddot), slope)


def generalized_force(geo: MechanismState, tm: TrackMotion, gravity: float) -> np.ndarray:
    """Kane's generalised force on (alpha, beta, phi), (3, N) [N m] (the fast path).

    f_u = sum_i (d omega_i/d u_dot)^T (I_i omega_dot_i + omega_i x I_i omega_i) + (d v_Ci/d u_dot)^T
    m_i (a_Ci + g Z),

    the generalised force the actuators and the ground must supply. The translational sum is
    taken over tracks, sum_t J_t^T F_t with F_t = sum_t' M_tt' a_t' + mu_t g Z; the rotational
    one over groups of bodies turning together.

    Args:
        geo: Position-level data.
        tm: Track motion from :func:`track_motion`.
        gravity: Magnitude of gravity (along -Z of the hip) [m/s^2]; 0 to leave it out.
    """
    k = geo.constants
    c, s = geo.cos_phi, geo.sin_phi
    ph_d, ph_dd = tm.rate["phi"], tm.acc["phi"]
    ph_d2 = ph_d**2
    f = {"alpha": 0.0, "beta": 0.0, "phi": 0.0}
    # Leg-plane tracks: acceleration in leg-frame axes (x_ddot, -2 phi_dot z_dot - phi_ddot z,
    # z_ddot - phi_dot^2 z).
    a3 = {}
    for t in PLANE_TRACKS:
        z = geo.track[t][1]
        if t in tm.vel:
            a3[t] = (
                tm.accel[t][0],
                -2.0 * ph_d * tm.vel[t][1] - ph_dd * z,
                tm.accel[t][1] - ph_d2 * z,
            )
        else:  # fixed in the leg frame
            a3[t] = (0.0, -ph_dd * z, -ph_d2 * z)
    for t in PLANE_TRACKS:
        w = k.plane_weight[t] * gravity
        fx, fy, fz = 0.0, w * s, w * c
        for t2 in PLANE_TRACKS:
            m_tt = k.plane_mass.get((t, t2))
            if m_tt is not None:
                ax, ay, az = a3[t2]
                fx, fy, fz = fx + m_tt * ax, fy + m_tt * ay, fz + m_tt * az
        f["phi"] = f["phi"] - geo.track[t][1] * fy  # d v_t/d phi_dot = (0, -z, 0)
        if t in geo.driver:
            driver, (dx, dz) = geo.driver[t]
            f[driver] = f[driver] + dx * fx + dz * fz
    # Leg-plane rotations: I = i_t 1 + mu u u^T, u = (ux, 0, uz), omega = (phi_dot, -a_dot, 0):
    # tau_x = (i_t + mu ux^2) phi_ddot - 2 mu ux uz a_dot phi_dot, tau_y = -i_t a_ddot - mu ux uz
    # phi_dot^2.
    for angle, axis, i_t, mu in k.groups:
        ux, uz = geo.unit[axis]
        muxz = mu * ux * uz
        tau_x = (i_t + mu * ux**2) * ph_dd - 2.0 * muxz * tm.rate[angle] * ph_d
        tau_y = -i_t * tm.acc[angle] - muxz * ph_d2
        f["phi"] = f["phi"] + tau_x
        for driver, slope in tm.slope[angle].items():  # d omega/d u_dot = (0, -slope, 0)
            f[driver] = f[driver] - slope * tau_y
    # Swing barrel and rod (hip axes, lateral plane): rotation about X, translation of K, u_swing.
    f["phi"] = f["phi"] + tm.slope["swing"]["phi"] * k.swing_ixx * tm.acc["swing"]
    for t in ("K", "u_swing"):
        fy, fz = 0.0, k.lateral_weight[t] * gravity
        for t2 in ("K", "u_swing"):
            m_tt = k.lateral_mass.get((t, t2))
            if m_tt is not None:
                fy, fz = fy + m_tt * tm.accel[t2][0], fz + m_tt * tm.accel[t2][1]
        dy, dz = geo.driver[t][1]
        f["phi"] = f["phi"] + dy * fy + dz * fz
    # Leg frame: fixed-axis rotation about X; U = g m (sin(phi) y0 + cos(phi) z0).
    f["phi"] = f["phi"] + k.frame_ixx * ph_dd + gravity * (k.frame_my * c - k.frame_mz * s)
    zero = np.zeros(geo.n)
    return np.stack([f[d] + zero for d in DRIVERS])


def gravity_force_u(geo: MechanismState, gravity: float) -> np.ndarray:
    """Gravity's generalised force on (alpha, beta, phi), dU/du, (3, N) [N m]."""
    k = geo.constants
    c, s = geo.cos_phi, geo.sin_phi
    f: dict[str, npt.NDArray[np.float64] | float] = {"alpha": 0.0, "beta": 0.0, "phi": 0.0}
    for t in PLANE_TRACKS:  # U_t = g mu_t z_t cos(phi)
        w = k.plane_weight[t] * gravity
        f["phi"] = f["phi"] - w * s * geo.track[t][1]
        if t in geo.driver:
            driver, (_, dz) = geo.driver[t]
            f[driver] = f[driver] + w * c * dz
    for t in ("K", "u_swing"):
        f["phi"] = f["phi"] + k.lateral_weight[t] * gravity * geo.driver[t][1][1]
    f["phi"] = f["phi"] + gravity * (k.frame_my * c - k.frame_mz * s)
    zero = np.zeros(geo.n)
    return np.stack([f[d] + zero for d in DRIVERS])


def potential_energy_u(geo: MechanismState, gravity: float) -> np.ndarray:
    """U = g sum_i m_i z_Ci (hip frame), (N,) [J]."""
    k = geo.constants
    c, s = geo.cos_phi, geo.sin_phi
    plane = sum(k.plane_weight[t] * geo.track[t][1] for t in PLANE_TRACKS)
    lateral = sum(k.lateral_weight[t] * geo.track[t][1] for t in LATERAL_TRACKS)
    return gravity * (c * plane + lateral + k.frame_my * s + k.frame_mz * c)
