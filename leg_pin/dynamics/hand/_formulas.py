"""The hand-derived inverse dynamics as one flat set of formulas, run by numpy and by numba.

Private helper of :mod:`leg_pin.dynamics.hand`. The reference,
:func:`leg_pin.dynamics.hand.lagrangian.inverse_dynamics`, walks the mechanism through dictionaries
of tracks and bodies (:mod:`._mechanism`, :mod:`._forces`); this module writes the same equations
out track by track as straight-line arithmetic on the constants :func:`pack_constants` packs once
per :class:`~leg_pin.model.params.LegParameters`. Every function runs unchanged on (N,) numpy
arrays (the vectorised fast path, :mod:`._batch`) and on floats, one sample at a time, compiled by
numba (:mod:`._kernels`, which compiles every function of this file, the loops
:func:`affine_loop` and :func:`forward_loop` included). Nothing here imports numba, and the file
is the only source of the compiled code, so numba's cache (keyed on this file's content) never
serves stale code.

Only arithmetic, comparisons, ``np.sqrt``, ``np.arccos``, ``np.arcsin``, ``np.arctan2``,
``np.sin``, ``np.cos``, ``np.abs`` and ``np.isfinite`` appear. Departures from the reference's
arithmetic, all exact identities: the sines and cosines of psi, phi and the crank angles come from
the foot point and angle sums (cos(psi) = rho/|p|, cos(alpha) = sin(theta - psi), ...),
sin(theta) = sqrt((1 - c)(1 + c)) with c = cos(theta) = |p|/(4 l), the cylinder lengths are
in-plane distances, and the fixed track C (at z = 0, driven by nothing) is left out. The results
agree with the reference to round-off (tests/dynamics/hand/test_compiled.py).

Acceptance. The reference raises on any sample outside the workspace, past a limit or singular.
The fast paths flag every sample within :data:`GUARD` of such a border (a superset of the samples
the reference refuses: the two differ by round-off, far below the guard), and their callers then
hand the call to the reference, which raises its own error or accepts.
"""

from __future__ import annotations

import functools

import numpy as np

from ...model.kinematics import LIMIT_TOL, frame_points_in_plane
from ...model.params import LegParameters
from ._coordinates import SINGULARITY_TOLERANCE
from ._mechanism import _constants

#: Margin on every acceptance border of the fast paths [m, rad or -]: a sample this close to a
#: limit, a mode border or the singularity threshold is decided by the reference.
GUARD = 1e-9
#: Status codes of the compiled loops (the first flagged sample's): fine; a non-finite input; a
#: foot point out of reach or not below the hip; near or past a limit or mode border; near or at a
#: singularity; lengths that (nearly) cannot assemble the mechanism.
OK, NOT_FINITE, OUTSIDE, NEAR_LIMIT, NEAR_SINGULAR, NO_ASSEMBLY = 0, 1, 2, 3, 4, 5

_PI = np.pi
_1P5PI = 1.5 * np.pi
_2PI = 2.0 * np.pi
#: The reference's lumped track masses the formulas use, in order (the fixed track C's terms
#: vanish: it lies at z = 0 and no driver moves it).
_PLANE_PAIRS = (
    ("B", "B"),
    ("B", "u_upper"),
    ("A", "A"),
    ("A", "u_upper"),
    ("D", "D"),
    ("D", "u_lower"),
    ("E", "E"),
    ("E", "F"),
    ("F", "F"),
    ("u_upper", "u_upper"),
    ("u_lower", "u_lower"),
)
_PLANE_WEIGHTS = ("B", "A", "D", "E", "F", "u_upper", "u_lower")
_GROUPS = (
    ("beta", "e_beta"),
    ("alpha", "e_alpha"),
    ("upper", "u_upper"),
    ("lower", "u_lower"),
    ("axis", "e_axis"),
)
_LATERAL_PAIRS = {("K", "K"), ("K", "u_swing"), ("u_swing", "K"), ("u_swing", "u_swing")}


@functools.lru_cache(maxsize=16)
def pack_constants(params: LegParameters) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The constants of the formulas as four float arrays.

    Geometry (13): l, l1, l5, l6, l7, l9, l10 [m], B = (bx, bz) [m], cos/sin gamma, cos/sin
    gamma' [-]. Limits (8): theta_min, theta_max, phi_min, phi_max [rad], stroke_min, stroke_max
    [m], the kinematics' LIMIT_TOL [m or rad] and SINGULARITY_TOLERANCE [-] (arguments, not
    globals: numba's cache would not see a change in another file). Lumped inertia (37): the
    track masses of ``_PLANE_PAIRS`` [kg m^k], the track weights of ``_PLANE_WEIGHTS`` times
    gravity [N m^k], (i_t, mu) of the rotation groups ``_GROUPS`` [kg m^2], the swing cylinder's
    I_xx, the lateral track masses (K, K), (K, u_swing), (u_swing, u_swing) and weights, the leg
    frame's I_xx and g m y0, g m z0. Forward kinematics (12): the terms of
    :func:`leg_pin.model.kinematics.forward_kinematics` in its own order of operations.

    Args:
        params: Leg parameters.

    Raises:
        AssertionError: The reference's lumping no longer has the structure the formulas assume.
    """
    g, lim, k = params.geometry, params.limits, _constants(params)
    bx, bz = frame_points_in_plane(params)["B"]
    geometry = np.array(
        [g.l, g.l1, g.l5, g.l6, g.l7, g.l9, g.l10, bx, bz]
        + [np.cos(g.gamma), np.sin(g.gamma), np.cos(g.gamma_prime), np.sin(g.gamma_prime)]
    )
    limits = np.array(
        [lim.theta_min, lim.theta_max, lim.phi_min, lim.phi_max, lim.stroke_min, lim.stroke_max]
        + [LIMIT_TOL, SINGULARITY_TOLERANCE]
    )
    plane = {pair for pair in k.plane_mass if "C" not in pair}
    assert plane == set(_PLANE_PAIRS) | {(b, a) for a, b in _PLANE_PAIRS}, "plane lumping changed"
    assert all(k.plane_mass[a, b] == k.plane_mass[b, a] for a, b in _PLANE_PAIRS)
    assert tuple((angle, axis) for angle, axis, _, _ in k.groups) == _GROUPS, "groups changed"
    assert {pair for pair in k.lateral_mass if "N" not in pair} == _LATERAL_PAIRS
    gravity = params.gravity
    lumps = (
        [k.plane_mass[pair] for pair in _PLANE_PAIRS]
        + [k.plane_weight[t] * gravity for t in _PLANE_WEIGHTS]
        + [x for _, _, i_t, mu in k.groups for x in (i_t, mu)]
        + [k.swing_ixx, k.lateral_mass["K", "K"], k.lateral_mass["K", "u_swing"]]
        + [k.lateral_mass["u_swing", "u_swing"]]
        + [k.lateral_weight["K"] * gravity, k.lateral_weight["u_swing"] * gravity]
        + [k.frame_ixx, gravity * k.frame_my, gravity * k.frame_mz]
    )
    ob = np.hypot(bx, bz)
    forward = np.array(
        [g.l7**2, g.l9**2, g.l10**2, 2.0 * g.l7 * np.hypot(g.l10, g.l9), np.arctan2(g.l9, g.l10)]
        + [ob**2 + g.l1**2, 2.0 * g.l1 * ob, np.arctan2(bz, bx)]
        + [g.l6**2 + g.l5**2, 2.0 * g.l5 * g.l6, g.gamma, g.gamma_prime]
    )
    return geometry, limits, np.array(lumps, dtype=float), forward


def wrap(angle):
    """Angle(s) wrapped to [-pi, pi), as :func:`leg_pin.model.kinematics.wrap_angle` [rad]."""
    return (angle + _PI) % _2PI - _PI


def radial_terms(px, py, pz):
    """(|p|^2, |p|, rho^2, rho) of the foot point, rho = |(p_y, p_z)| [m^2, m]."""
    r2 = px * px + py * py + pz * pz
    rho2 = py * py + pz * pz
    return r2, np.sqrt(r2), rho2, np.sqrt(rho2)


def _cylinder(end_x, end_z, base_x, base_z):
    """(length, u, k, kappa) of a cylinder from its base to its rod end, a point on a crank.

    k = u . perp(end) and kappa = u_perp . perp(end) / length: L_dot = k driver_dot and
    sigma_dot = kappa driver_dot (u_perp = u turned by +90 deg).
    """
    wx, wz = end_x - base_x, end_z - base_z
    length = np.sqrt(wx * wx + wz * wz)
    ux, uz = wx / length, wz / length
    return length, ux, uz, uz * end_x - ux * end_z, (ux * end_x + uz * end_z) / length


def position_terms(px, py, pz, r, rho, geo):
    """Angles, tracks and cylinders of a foot point inside the reach (eq. 2-10).

    Returns:
        (pos, cyl): pos = (theta, phi, cos/sin theta, cos/sin phi, cos/sin psi, then E, F, A, D in
        the leg plane (x, z) and K in the lateral plane (y, z)); cyl = the upper (AB), lower (DC)
        and swing (KN) cylinders' (length, u, k, kappa) of :func:`_cylinder`, one after another.
    """
    l, l1, l5, l6, l7, l9, l10, bx, bz, cg, sg, cgp, sgp = geo
    c_th = r / (4.0 * l)
    s_th = np.sqrt((1.0 - c_th) * (1.0 + c_th))
    c_ph, s_ph = -pz / rho, py / rho
    c_ps, s_ps = rho / r, -px / r
    ca, sa = s_th * c_ps - c_th * s_ps, -(c_th * c_ps + s_th * s_ps)  # alpha = 3pi/2 - psi + theta
    cb, sb = -(s_ps * c_th + c_ps * s_th), s_ps * s_th - c_ps * c_th  # beta = 3pi/2 - psi - theta
    ax, az = l1 * (cb * cgp + sb * sgp), l1 * (sb * cgp - cb * sgp)  # theta1 = beta - gamma'
    dx, dz = l5 * (ca * cg + sa * sg), l5 * (sa * cg - ca * sg)  # theta5 = alpha - gamma
    ky, kz = -l7 * s_ph, l7 * c_ph
    pos = (np.arccos(c_th), np.arctan2(py, -pz), c_th, s_th, c_ph, s_ph, c_ps, s_ps)
    pos = pos + (l * ca, l * sa, l * cb, l * sb, ax, az, dx, dz, ky, kz)
    cyl = _cylinder(ax, az, bx, bz) + _cylinder(dx, dz, l6, 0.0) + _cylinder(ky, kz, l10, l9)
    return pos, cyl


def border_flags(pos, cyl, geo, lim):
    """(near a limit or mode border, near a singularity): booleans, or (N,) masks.

    A sample the reference refuses (:func:`leg_pin.model.kinematics.within_limits`,
    :data:`~leg_pin.dynamics.hand.SINGULARITY_TOLERANCE`) is always flagged, one within
    :data:`GUARD` of a border too.
    """
    theta, phi, s_th, c_ps, ax, az, dz = pos[0], pos[1], pos[3], pos[6], pos[12], pos[13], pos[15]
    l2, k2, l4, k4, l8, k8 = cyl[0], cyl[3], cyl[5], cyl[8], cyl[10], cyl[13]
    t_min, t_max, p_min, p_max, s_min, s_max, _, singular = lim
    lo, hi = s_min + GUARD, s_max - GUARD
    near_limit = (
        (theta < t_min + GUARD)
        | (theta > t_max - GUARD)
        | (phi < p_min + GUARD)
        | (phi > p_max - GUARD)
        | (l2 < lo)
        | (l2 > hi)
        | (l4 < lo)
        | (l4 > hi)
        | (l8 < lo)
        | (l8 > hi)
        | (az * geo[7] - ax * geo[8] < GUARD)  # l1 |OB| sin(theta1 - angle(OB)) > 0
        | (dz > -GUARD)  # l5 sin(theta5) < 0: D below OC
    )
    tol = singular + GUARD
    near_singular = (
        (s_th < tol)
        | (c_ps < tol)
        | (np.abs(k2) < tol * geo[1])
        | (np.abs(k4) < tol * geo[2])
        | (np.abs(k8) < tol * geo[4])
    )
    return near_limit, near_singular


def driver_rates(p, v, a, r2, r, rho2, rho, s_th, l):
    """Rates and accelerations of the drivers (alpha, beta, phi) from the foot motion.

    The radial, roll and swing rates of :func:`leg_pin.dynamics.hand._coordinates.angle_rates`,
    then alpha = 3pi/2 - psi + theta, beta = 3pi/2 - psi - theta.

    Returns:
        (alpha_dot, beta_dot, phi_dot, alpha_ddot, beta_ddot, phi_ddot) [rad/s, rad/s^2].
    """
    px, py, pz = p
    vx, vy, vz = v
    ax, ay, az = a
    k = 4.0 * l * s_th
    r_dot = (px * vx + py * vy + pz * vz) / r
    r_ddot = (vx * vx + vy * vy + vz * vz + px * ax + py * ay + pz * az - r_dot * r_dot) / r
    th_d = -r_dot / k
    th_dd = -(r_ddot + r * th_d * th_d) / k
    rho_dot = (py * vy + pz * vz) / rho
    rho_ddot = (vy * vy + vz * vz + py * ay + pz * az - rho_dot * rho_dot) / rho
    ph_d = (py * vz - pz * vy) / rho2
    ph_dd = (py * az - pz * ay) / rho2 - 2.0 * rho_dot * ph_d / rho
    ps_d = (px * rho_dot - rho * vx) / r2
    ps_dd = (px * rho_ddot - rho * ax) / r2 - 2.0 * r_dot * ps_d / r
    return th_d - ps_d, -th_d - ps_d, ph_d, th_dd - ps_dd, -th_dd - ps_dd, ph_dd


def _rotating(x, z, rate, acc):
    """Velocity and acceleration (x, z, x, z) of a point r e(a) with a_dot, a_ddot given."""
    rate2 = rate * rate
    return -z * rate, x * rate, -z * acc - x * rate2, x * acc - z * rate2


def _cylinder_rates(length, ux, uz, end):
    """(sigma_dot, sigma_ddot, L_ddot, u_dot, u_ddot) of a cylinder from its rod end's motion."""
    wdx, wdz, wddx, wddz = end
    l_dot = ux * wdx + uz * wdz
    s_d = (ux * wdz - uz * wdx) / length
    s_dd = ((ux * wddz - uz * wddx) - 2.0 * l_dot * s_d) / length
    s_d2 = s_d * s_d
    l_dd = ux * wddx + uz * wddz + length * s_d2
    return s_d, s_dd, l_dd, -uz * s_d, ux * s_d, -uz * s_dd - ux * s_d2, ux * s_dd - uz * s_d2


def moving_tracks(pos, cyl, u):
    """Motion of the moving tracks A, D, E, F, K and of the three cylinders.

    Returns:
        (tracks, cylinders): each track's velocity and acceleration (x, z, x, z) in its plane, in
        the order A, D, E, F, K; each cylinder's (upper, lower, swing) :func:`_cylinder_rates`.
    """
    ex, ez, fx, fz, ax, az, dx, dz, ky, kz = pos[8:]
    al_d, be_d, ph_d, al_dd, be_dd, ph_dd = u
    tracks = (
        _rotating(ax, az, be_d, be_dd),
        _rotating(dx, dz, al_d, al_dd),
        _rotating(ex, ez, al_d, al_dd),
        _rotating(fx, fz, be_d, be_dd),
        _rotating(ky, kz, ph_d, ph_dd),
    )
    cylinders = (
        _cylinder_rates(cyl[0], cyl[1], cyl[2], tracks[0]),
        _cylinder_rates(cyl[5], cyl[6], cyl[7], tracks[1]),
        _cylinder_rates(cyl[10], cyl[11], cyl[12], tracks[4]),
    )
    return tracks, cylinders


def _leg_frame_acceleration(z, vz, acc_x, acc_z, ph_d, ph_dd):
    """A leg-plane point's acceleration in leg-frame axes.

    (x_ddot, -2 phi_dot z_dot - phi_ddot z, z_ddot - phi_dot^2 z).
    """
    return acc_x, -2.0 * ph_d * vz - ph_dd * z, acc_z - ph_d * ph_d * z


def _group(i_t, mu, ux, uz, rate, acc, ph_d, ph_dd):
    """(tau_x, tau_y) of bodies turning together about the leg-plane normal (see _forces)."""
    muxz = mu * ux * uz
    return (i_t + mu * ux * ux) * ph_dd - 2.0 * muxz * rate * ph_d, -i_t * acc - muxz * ph_d * ph_d


def _row(m1, t1, m2, t2, w, s, c):
    """A track's inertial force and weight in leg-frame axes, (m1 t1 + m2 t2) + w (0, s, c)."""
    return (
        m1 * t1[0] + m2 * t2[0],
        w * s + (m1 * t1[1] + m2 * t2[1]),
        w * c + (m1 * t1[2] + m2 * t2[2]),
    )


def _track_forces(pos, cyl, u, tracks, cylinders, mass, bz):
    """Translational inertia and weight of the leg-plane tracks on (alpha, beta, phi) [N m].

    F_t = sum_t' M_tt' a_t' + mu_t g Z per track t, projected on the drivers (through the
    track's velocity per unit driver rate) and on phi (d v_t / d phi_dot = (0, -z_t, 0)).
    """
    ex, ez, fx, fz, ax, az, dx, dz = pos[8:16]
    c, s, uux, uuz, ulx, ulz = pos[4], pos[5], cyl[1], cyl[2], cyl[6], cyl[7]
    m_bb, m_bu, m_aa, m_au, m_dd, m_dl, m_ee, m_ef, m_ff, m_uu, m_ll = mass[:11]
    w_b, w_a, w_d, w_e, w_f, w_u, w_l = mass[11:18]
    ph_d, ph_dd = u[2], u[5]
    va, vd, ve, vf = tracks[0], tracks[1], tracks[2], tracks[3]
    cu, cl = cylinders[0], cylinders[1]
    b3 = (0.0, -ph_dd * bz, -ph_d * ph_d * bz)  # B is fixed in the leg frame
    a3 = _leg_frame_acceleration(az, va[1], va[2], va[3], ph_d, ph_dd)
    d3 = _leg_frame_acceleration(dz, vd[1], vd[2], vd[3], ph_d, ph_dd)
    e3 = _leg_frame_acceleration(ez, ve[1], ve[2], ve[3], ph_d, ph_dd)
    f3 = _leg_frame_acceleration(fz, vf[1], vf[2], vf[3], ph_d, ph_dd)
    uu3 = _leg_frame_acceleration(uuz, cu[4], cu[5], cu[6], ph_d, ph_dd)
    ul3 = _leg_frame_acceleration(ulz, cl[4], cl[5], cl[6], ph_d, ph_dd)
    fb_y = w_b * s + (m_bb * b3[1] + m_bu * uu3[1])
    fa = _row(m_aa, a3, m_au, uu3, w_a, s, c)
    fd = _row(m_dd, d3, m_dl, ul3, w_d, s, c)
    fe = _row(m_ee, e3, m_ef, f3, w_e, s, c)
    ff = _row(m_ef, e3, m_ff, f3, w_f, s, c)
    fu = _row(m_au, a3, m_uu, uu3, w_u, s, c)
    fl = _row(m_dl, d3, m_ll, ul3, w_l, s, c)
    fu_y, fu_z = fu[1] + m_bu * b3[1], fu[2] + m_bu * b3[2]
    f_phi = -(bz * fb_y + az * fa[1] + dz * fd[1] + ez * fe[1] + fz * ff[1])
    f_phi = f_phi - (uuz * fu_y + ulz * fl[1])
    f_alpha = (dx * fd[2] - dz * fd[0]) + (ex * fe[2] - ez * fe[0])
    f_alpha = f_alpha + cyl[9] * (ulx * fl[2] - ulz * fl[0])
    f_beta = (ax * fa[2] - az * fa[0]) + (fx * ff[2] - fz * ff[0])
    f_beta = f_beta + cyl[4] * (uux * fu_z - uuz * fu[0])
    return f_alpha, f_beta, f_phi


def crank_forces(pos, cyl, u, tracks, cylinders, geo, mass):
    """Kane's generalised force on (alpha, beta, phi) [N m].

    As :func:`leg_pin.dynamics.hand._forces.generalized_force`: the leg-plane tracks, the rotation
    groups, the swing cylinder and lateral tracks, the leg frame.
    """
    ex, ez, fx, fz = pos[8:12]
    c, s, l = pos[4], pos[5], geo[0]
    al_d, be_d, ph_d, al_dd, be_dd, ph_dd = u
    cu, cl, cs = cylinders
    f_alpha, f_beta, f_phi = _track_forces(pos, cyl, u, tracks, cylinders, mass, geo[8])
    g_len = 2.0 * l * pos[2]
    t_b = _group(mass[18], mass[19], fx / l, fz / l, be_d, be_dd, ph_d, ph_dd)
    t_a = _group(mass[20], mass[21], ex / l, ez / l, al_d, al_dd, ph_d, ph_dd)
    t_u = _group(mass[22], mass[23], cyl[1], cyl[2], cu[0], cu[1], ph_d, ph_dd)
    t_l = _group(mass[24], mass[25], cyl[6], cyl[7], cl[0], cl[1], ph_d, ph_dd)
    ux, uz, rate, acc = (
        (ex + fx) / g_len,
        (ez + fz) / g_len,
        0.5 * (al_d + be_d),
        0.5 * (al_dd + be_dd),
    )
    t_x = _group(mass[26], mass[27], ux, uz, rate, acc, ph_d, ph_dd)
    f_phi = f_phi + (t_b[0] + t_a[0] + t_u[0] + t_l[0] + t_x[0])
    f_alpha = f_alpha - (t_a[1] + cyl[9] * t_l[1] + 0.5 * t_x[1])
    f_beta = f_beta - (t_b[1] + cyl[4] * t_u[1] + 0.5 * t_x[1])
    swing_ixx, m_kk, m_ks, m_ss, w_k, w_s, frame_ixx, g_my, g_mz = mass[28:]
    ky, kz, usy, usz, kap8 = pos[16], pos[17], cyl[11], cyl[12], cyl[14]
    aky, akz = tracks[4][2], tracks[4][3]
    fk = (m_kk * aky + m_ks * cs[5], w_k + (m_kk * akz + m_ks * cs[6]))
    fs = (m_ks * aky + m_ss * cs[5], w_s + (m_ks * akz + m_ss * cs[6]))
    f_phi = f_phi + kap8 * swing_ixx * cs[1]
    f_phi = f_phi + (ky * fk[1] - kz * fk[0]) + kap8 * (usy * fs[1] - usz * fs[0])
    f_phi = f_phi + frame_ixx * ph_dd + (g_my * c - g_mz * s)
    return f_alpha, f_beta, f_phi


def gravity_forces(pos, cyl, geo, mass):
    """Gravity's generalised force dU/du on (alpha, beta, phi) [N m] (as ``gravity_force_u``)."""
    ex, ez, fx, fz, ax, az, dx, dz, ky = pos[8:17]
    c, s = pos[4], pos[5]
    w_b, w_a, w_d, w_e, w_f, w_u, w_l = mass[11:18]
    uux, uuz, ulx, ulz = cyl[1], cyl[2], cyl[6], cyl[7]
    heights = w_b * geo[8] + w_a * az + w_d * dz + w_e * ez + w_f * fz + w_u * uuz + w_l * ulz
    f_phi = -s * heights + mass[32] * ky + mass[33] * cyl[14] * cyl[11]
    f_phi = f_phi + (mass[35] * c - mass[36] * s)
    f_alpha = c * (w_d * dx + w_e * ex + w_l * cyl[9] * ulx)
    f_beta = c * (w_a * ax + w_f * fx + w_u * cyl[4] * uux)
    return f_alpha, f_beta, f_phi


def driver_gradients(p, r2, r, rho2, rho, s_th, l):
    """The gradients d(alpha, beta, phi)/dp, each (x, y, z) [rad/m].

    As :func:`leg_pin.dynamics.hand._coordinates.angle_jacobian`, mapped to the drivers.
    """
    px, py, pz = p
    k = -1.0 / (r * 4.0 * l * s_th)
    g_th = (px * k, py * k, pz * k)
    g_ps = (-rho / r2, px * py / (rho * r2), px * pz / (rho * r2))
    g_al = (g_th[0] - g_ps[0], g_th[1] - g_ps[1], g_th[2] - g_ps[2])
    g_be = (-g_th[0] - g_ps[0], -g_th[1] - g_ps[1], -g_th[2] - g_ps[2])
    return g_al, g_be, (0.0 * px, -pz / rho2, py / rho2)


def foot_force(gradients, f_u):
    """The generalised force on the foot, f = (du/dp)^T f_u, (x, y, z) [N]."""
    g_al, g_be, g_ph = gradients
    f_alpha, f_beta, f_phi = f_u
    return (
        g_al[0] * f_alpha + g_be[0] * f_beta + g_ph[0] * f_phi,
        g_al[1] * f_alpha + g_be[1] * f_beta + g_ph[1] * f_phi,
        g_al[2] * f_alpha + g_be[2] * f_beta + g_ph[2] * f_phi,
    )


def statics_rows(p, pos, cyl, l):
    """The statics map d tau / d f_ground, row by row (9 values) [N/N].

    tau = GV^-T (f - f_ground).

    With dp/du the columns of the foot's Jacobian on the drivers (dp/d(theta, psi, phi) of
    :func:`leg_pin.dynamics.hand._coordinates.foot_jacobian`), tau_upper = (f_beta - dp/dbeta .
    f_ground) / k2, tau_lower = (f_alpha - dp/dalpha . f_ground) / k4, tau_swing = (f_phi - dp/dphi
    . f_ground) / k8.
    """
    px, py, pz = p
    c_th, s_th, c_ph, s_ph, c_ps, s_ps = pos[2:8]
    k2, k4, k8 = cyl[3], cyl[8], cyl[13]
    big_r, t_th = 4.0 * l * c_th, s_th / c_th
    d_th = (-px * t_th, -py * t_th, -pz * t_th)
    d_ps = (-big_r * c_ps, -big_r * s_ps * s_ph, big_r * s_ps * c_ph)
    upper = (  # -dp/dbeta / k2
        0.5 * (d_th[0] + d_ps[0]) / k2,
        0.5 * (d_th[1] + d_ps[1]) / k2,
        0.5 * (d_th[2] + d_ps[2]) / k2,
    )
    lower = (  # -dp/dalpha / k4
        -0.5 * (d_th[0] - d_ps[0]) / k4,
        -0.5 * (d_th[1] - d_ps[1]) / k4,
        -0.5 * (d_th[2] - d_ps[2]) / k4,
    )
    return upper + lower + (0.0 * px, pz / k8, -py / k8)  # -dp/dphi / k8


def _affine_sample(i, p, v, a, geo, lim, mass, tau0, statics, lengths, rates):
    """One sample of :func:`affine_loop`: writes its rows, returns its status code."""
    px, py, pz = p[i, 0], p[i, 1], p[i, 2]
    pv = (px, py, pz)
    vv = (v[i, 0], v[i, 1], v[i, 2])
    av = (a[i, 0], a[i, 1], a[i, 2])
    finite = True
    for x in pv + vv + av:
        finite = finite and np.isfinite(x)
    r2, r, rho2, rho = radial_terms(px, py, pz)
    reach = 4.0 * geo[0]
    if not (finite and r < reach and rho > 0.0):
        for j in range(3):
            tau0[i, j] = lengths[i, j] = rates[i, j] = np.nan
            for m in range(3):
                statics[i, j, m] = np.nan
        return NOT_FINITE if not finite else OUTSIDE
    pos, cyl = position_terms(px, py, pz, r, rho, geo)
    u = driver_rates(pv, vv, av, r2, r, rho2, rho, pos[3], geo[0])
    tracks, cylinders = moving_tracks(pos, cyl, u)
    f_alpha, f_beta, f_phi = crank_forces(pos, cyl, u, tracks, cylinders, geo, mass)
    rows = statics_rows(pv, pos, cyl, geo[0])
    k2, k4, k8 = cyl[3], cyl[8], cyl[13]
    tau0[i, 0], tau0[i, 1], tau0[i, 2] = f_beta / k2, f_alpha / k4, f_phi / k8
    lengths[i, 0], lengths[i, 1], lengths[i, 2] = cyl[0], cyl[5], cyl[10]
    rates[i, 0], rates[i, 1], rates[i, 2] = k2 * u[1], k4 * u[0], k8 * u[2]
    for j in range(3):
        for m in range(3):
            statics[i, j, m] = rows[3 * j + m]
    if not (r < reach - GUARD and rho > GUARD and pz < -GUARD):
        return OUTSIDE
    near_limit, near_singular = border_flags(pos, cyl, geo, lim)
    return NEAR_LIMIT if near_limit else NEAR_SINGULAR if near_singular else OK


def affine_loop(p, v, a, geo, lim, mass, tau0, statics, lengths, rates):
    """Cylinder forces of n samples, affine in the ground force, with their lengths and rates.

    Args:
        p: Foot points, (n, 3) [m].
        v: Foot velocities, (n, 3) [m/s].
        a: Foot accelerations, (n, 3) [m/s^2].
        geo: Geometry constants (:func:`pack_constants`).
        lim: Limits (:func:`pack_constants`).
        mass: Lumped inertia (:func:`pack_constants`).
        tau0: (n, 3), written: cylinder forces with no ground force [N].
        statics: (n, 3, 3), written: d tau / d f_ground [N/N].
        lengths: (n, 3), written: cylinder lengths [m].
        rates: (n, 3), written: cylinder rates [m/s].

    Returns:
        (first flagged sample, its status code), (-1, OK) if none; every sample whose math is
        defined is written (the others with NaN).
    """
    first, code = -1, OK
    for i in range(p.shape[0]):
        status = _affine_sample(i, p, v, a, geo, lim, mass, tau0, statics, lengths, rates)
        if status != OK and first < 0:
            first, code = i, status
    return first, code


def _forward_sample(l2, l4, l8, geo, lim, fk):
    """Foot point (x, y, z) of one length triple and its status, as forward_kinematics."""
    l7sq, l9sq, l10sq, lat_den, delta, c1_num, c1_den, b_angle, c5_num, c5_den, gam, gam_p = fk
    finite = np.isfinite(l2) and np.isfinite(l4) and np.isfinite(l8)
    s_lo, s_hi = lim[4] - lim[6], lim[5] + lim[6]
    stroke = s_lo <= l2 <= s_hi and s_lo <= l4 <= s_hi and s_lo <= l8 <= s_hi
    s = (l8 * l8 - l7sq - l9sq - l10sq) / lat_den
    c1 = (c1_num - l2 * l2) / c1_den
    c5 = (c5_num - l4 * l4) / c5_den
    assembles = np.abs(s) < 1.0 - GUARD and np.abs(c1) < 1.0 - GUARD and np.abs(c5) < 1.0 - GUARD
    if not (finite and stroke and assembles):
        return np.nan, np.nan, np.nan, NOT_FINITE if not finite else NO_ASSEMBLY
    phi = delta + np.arcsin(s)
    alpha = -np.arccos(c5) + gam
    beta = b_angle + np.arccos(c1) + gam_p
    theta = 0.5 * wrap(alpha - beta)
    psi = wrap(_1P5PI - (beta + theta))
    alpha, beta = _1P5PI - psi + theta, _1P5PI - psi - theta
    l = geo[0]
    x = 2.0 * (l * np.cos(alpha) + l * np.cos(beta))
    z = 2.0 * (l * np.sin(alpha) + l * np.sin(beta))
    return x, -z * np.sin(phi), z * np.cos(phi), OK


def forward_loop(lengths, geo, lim, fk, foot):
    """Foot points of n cylinder-length triples (forward kinematics, no theta/phi limits).

    Args:
        lengths: (n, 3) cylinder lengths (l2, l4, l8) [m].
        geo: Geometry constants (:func:`pack_constants`).
        lim: Limits (:func:`pack_constants`).
        fk: Forward-kinematics constants (:func:`pack_constants`).
        foot: (n, 3), written: foot points in the hip frame [m] (NaN where not computed).

    Returns:
        (first flagged sample, its status code), (-1, OK) if none.
    """
    first, code = -1, OK
    for i in range(lengths.shape[0]):
        x, y, z, status = _forward_sample(lengths[i, 0], lengths[i, 1], lengths[i, 2], geo, lim, fk)
        foot[i, 0], foot[i, 1], foot[i, 2] = x, y, z
        if status != OK and first < 0:
            first, code = i, status
    return first, code
