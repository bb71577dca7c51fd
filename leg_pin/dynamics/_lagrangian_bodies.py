"""Closed-form kinematics and inertial forces of the leg's 15 bodies.

Private helper of :mod:`leg_pin.dynamics.lagrangian`.

Generalised speeds used inside: u_dot = (alpha_dot, beta_dot, phi_dot), the rates of the crank
angles of OE (alpha = theta5 + gamma) and OF (beta = theta1 + gamma') and of the hip roll
(theta = (alpha - beta)/2, psi = 3pi/2 - (alpha + beta)/2, paper eq. 4-5). Each cylinder is
driven by exactly one of them: l2_dot = k2 beta_dot, l4_dot = k4 alpha_dot, l8_dot = k8 phi_dot.

Tracks. Every centre of mass is a fixed linear combination of a few *tracks*: the mechanism
points A = l1 e(theta1), D = l5 e(theta5), E = l e(alpha), F = l e(beta), the frame points B, C
and the cylinder directions u_upper (A - B), u_lower (D - C), all in the leg plane; and, in the
lateral plane x = x_M, K = l7 e(phi + pi/2) (eq. 9), the body point N and u_swing (K - N). Each
moving track depends on one generalised speed only. For a rotating point P = r e(a):
P_dot = P_perp a_dot, P_ddot = P_perp a_ddot - P a_dot^2; for a cylinder w = L e(sigma):
L_dot = u . w_dot, sigma_dot = u_perp . w_dot / L, L_ddot = u . w_ddot + L sigma_dot^2,
sigma_ddot = (u_perp . w_ddot - 2 L_dot sigma_dot) / L.

Leg-plane bodies (cranks, upper and lower cylinders, pantograph rods, guide collar, foot) are
described in the leg-frame axes (X, R_x(phi) Y, R_x(phi) Z), which roll with phi: an in-plane
point (x, z) is (x, 0, z) there and (x, -z sin(phi), z cos(phi)) in the hip frame. A body with
in-plane angle a (from +X toward the rolled +Z: a rotation about -Y) has

    omega = (phi_dot, -a_dot, 0),          omega_dot = (phi_ddot, -a_ddot, -a_dot phi_dot),
    v_C   = (x_dot, -phi_dot z, z_dot),    a_C = (x_ddot, -2 phi_dot z_dot - phi_ddot z, z_ddot - phi_dot^2 z),

and hip +Z is (0, sin(phi), cos(phi)) in these axes. The leg frame and the swing cylinder's
barrel and rod turn about +X only (hip axes), and X is a principal axis of each, so their
inertial torque is I_xx a_ddot X.

Two evaluations of the same mechanics live here:

* :class:`BodyTable`, body by body (vectorised over each group of bodies): the Jacobians G_i,
  GC_i, centres of mass, inertias, body accelerations and the generalised inertia D_u;
* :func:`generalized_force`, the fast path of the inverse dynamics (Kane's equations), which
  lumps the bodies: bodies turning together share one inertia, and the translational inertia
  of all bodies is a constant mass matrix over the tracks, M_tt' = sum_i m_i c_it c_it' for
  CoM_i = sum_t c_it t. The tests check one against the other (f = D a + H v + Wg).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from ..model.kinematics import LegPose, frame_points_in_plane
from ..model.params import LegParameters

#: The 15 bodies, named as the URDF links.
BODY_NAMES = (
    "leg_frame",
    "crank_aof",
    "crank_ode",
    "barrel_upper",
    "rod_upper",
    "barrel_lower",
    "rod_lower",
    "barrel_swing",
    "rod_swing",
    "rod_fgj",
    "rod_egh",
    "rod_hi",
    "rod_ji",
    "guide_collar",
    "foot",
)
#: Bodies of the leg plane (leg-frame axes).
PLANE_BODIES = (
    "crank_aof",
    "crank_ode",
    "barrel_upper",
    "rod_upper",
    "barrel_lower",
    "rod_lower",
    "rod_fgj",
    "rod_egh",
    "rod_hi",
    "rod_ji",
    "guide_collar",
    "foot",
)
#: Bodies turning about +X (hip axes).
ROLL_BODIES = ("leg_frame", "barrel_swing", "rod_swing")
#: Generalised speeds used inside, in this order.
DRIVERS = ("alpha", "beta", "phi")
#: Tracks of the leg plane and of the lateral plane.
PLANE_TRACKS = ("B", "C", "A", "D", "E", "F", "u_upper", "u_lower")
LATERAL_TRACKS = ("N", "K", "u_swing")
#: In-plane angle -> its rate per unit (alpha_dot, beta_dot), for the angles linear in them.
_SLOPE = {"alpha": (1.0, 0.0), "beta": (0.0, 1.0), "axis": (0.5, 0.5)}


def _plane_recipes(params: LegParameters):
    """Per leg-plane body: (CoM as ((track, coefficient), ...), axis, rotation angle, inertial data).

    Axes are unit vectors: e_alpha (OE), e_beta (OF), e_axis (OI), u_upper, u_lower. Rotation
    angles: alpha, beta, axis (of OI, (alpha + beta)/2), upper and lower (the cylinder angles).
    """
    m, l = params.inertia, params.geometry.l
    cb, cr, cc = m.barrel.com_from_pivot_m, m.piston_rod.com_from_pivot_m, m.crank.com_from_pivot_m
    return {
        "crank_aof": ((("F", cc / l),), "e_beta", "beta", m.crank),  # CoM on OF, axis OF, turns with theta1
        "crank_ode": ((("E", cc / l),), "e_alpha", "alpha", m.crank),  # CoM on OE, axis OE, turns with theta5
        "barrel_upper": ((("B", 1.0), ("u_upper", cb)), "u_upper", "upper", m.barrel),
        "rod_upper": ((("A", 1.0), ("u_upper", -cr)), "u_upper", "upper", m.piston_rod),
        "barrel_lower": ((("C", 1.0), ("u_lower", cb)), "u_lower", "lower", m.barrel),
        "rod_lower": ((("D", 1.0), ("u_lower", -cr)), "u_lower", "lower", m.piston_rod),
        "rod_fgj": ((("E", 1.0), ("F", 1.0)), "e_alpha", "alpha", m.cross_rod),  # CoM at G, parallel to OE
        "rod_egh": ((("E", 1.0), ("F", 1.0)), "e_beta", "beta", m.cross_rod),  # CoM at G, parallel to OF
        "rod_hi": ((("E", 1.5), ("F", 2.0)), "e_alpha", "alpha", m.end_rod),  # mid-point of H = E + 2F and I
        "rod_ji": ((("E", 2.0), ("F", 1.5)), "e_beta", "beta", m.end_rod),  # mid-point of J = 2E + F and I
        "guide_collar": ((("E", 1.0), ("F", 1.0)), "e_axis", "axis", m.collar),  # at G, along OI
        "foot": ((("E", 2.0), ("F", 2.0)), "e_axis", "axis", m.foot),  # at I = 2(E + F), along OI
    }


@dataclass(frozen=True)
class _Constants:
    """Sample-independent data (depends on the parameters only)."""

    # Body by body (rows in PLANE_BODIES / ROLL_BODIES order).
    com_terms: tuple  # per leg-plane body: ((track, coefficient), ...)
    axes: tuple  # per leg-plane body: its axis unit vector
    angles: tuple  # per leg-plane body: its rotation angle
    k_alpha: np.ndarray  # (12, 1) constant slopes d a/d alpha, d a/d beta of the in-plane angles
    k_beta: np.ndarray
    sel_upper: np.ndarray  # (12, 1) 1 for the bodies turning with the upper cylinder
    sel_lower: np.ndarray  # (12, 1) 1 for the bodies turning with the lower cylinder
    mass: np.ndarray  # (12, 1) [kg]
    i_t: np.ndarray  # (12, 1) transverse moment [kg m^2]
    i_diff: np.ndarray  # (12, 1) i_axial - i_t [kg m^2]
    roll_x: np.ndarray  # (3, 1) constant x of the roll bodies' CoM [m]
    roll_mass: np.ndarray  # (3, 1) [kg]
    roll_ixx: np.ndarray  # (3, 1) moment about X [kg m^2]
    # Lumped: track mass matrices {(t, t'): M_tt'} [kg m^k], track weights mu_t = sum_i m_i c_it.
    plane_mass: dict
    plane_weight: dict
    lateral_mass: dict
    lateral_weight: dict
    groups: tuple  # leg-plane rotations: (angle, axis, sum i_t, sum (i_axial - i_t)) [kg m^2]
    swing_ixx: float  # swing barrel + rod, about X [kg m^2]
    frame_ixx: float  # leg frame about the hip axis X, I_xx + m (y0^2 + z0^2) [kg m^2]
    frame_my: float  # leg frame m y0, m z0 [kg m]
    frame_mz: float


def _lumped(bodies) -> tuple[dict, dict]:
    """Track mass matrix and weights of bodies given as (mass, ((track, coefficient), ...))."""
    mass: dict[tuple[str, str], float] = {}
    weight: dict[str, float] = {}
    for m, terms in bodies:
        for t, c in terms:
            weight[t] = weight.get(t, 0.0) + m * c
            for t2, c2 in terms:
                mass[t, t2] = mass.get((t, t2), 0.0) + m * c * c2
    return mass, weight


@functools.lru_cache(maxsize=16)
def _constants(params: LegParameters) -> _Constants:
    g, m = params.geometry, params.inertia
    recipes = [_plane_recipes(params)[name] for name in PLANE_BODIES]
    nb = len(PLANE_BODIES)
    k_alpha, k_beta, sel_upper, sel_lower, mass, i_t, i_diff = (np.zeros((nb, 1)) for _ in range(7))
    groups: dict[str, list] = {}
    for i, (_, axis, angle, body) in enumerate(recipes):
        if angle == "upper":
            sel_upper[i] = 1.0
        elif angle == "lower":
            sel_lower[i] = 1.0
        else:
            k_alpha[i], k_beta[i] = _SLOPE[angle]
        mass[i], i_t[i], i_diff[i] = body.mass, body.i_t, body.i_axial - body.i_t
        group = groups.setdefault(angle, [axis, 0.0, 0.0])
        assert group[0] == axis, "bodies turning together share their axis"
        group[1] += body.i_t
        group[2] += body.i_axial - body.i_t
    plane_mass, plane_weight = _lumped((r[3].mass, r[0]) for r in recipes)
    cb, cr = m.barrel.com_from_pivot_m, m.piston_rod.com_from_pivot_m
    lateral_mass, lateral_weight = _lumped(
        ((m.barrel.mass, (("N", 1.0), ("u_swing", cb))), (m.piston_rod.mass, (("K", 1.0), ("u_swing", -cr))))
    )
    lf = m.leg_frame
    _, y0, z0 = lf.com_xyz
    return _Constants(
        com_terms=tuple(r[0] for r in recipes),
        axes=tuple(r[1] for r in recipes),
        angles=tuple(r[2] for r in recipes),
        k_alpha=k_alpha,
        k_beta=k_beta,
        sel_upper=sel_upper,
        sel_lower=sel_lower,
        mass=mass,
        i_t=i_t,
        i_diff=i_diff,
        roll_x=np.array([lf.com_xyz[0], g.x_m, g.x_m])[:, None],
        roll_mass=np.array([lf.mass, m.barrel.mass, m.piston_rod.mass])[:, None],
        roll_ixx=np.array([lf.inertia_diag[0], m.barrel.i_t, m.piston_rod.i_t])[:, None],
        plane_mass=plane_mass,
        plane_weight=plane_weight,
        lateral_mass=lateral_mass,
        lateral_weight=lateral_weight,
        groups=tuple((angle, axis, it, mu) for angle, (axis, it, mu) in groups.items()),
        swing_ixx=m.barrel.i_t + m.piston_rod.i_t,
        frame_ixx=lf.inertia_diag[0] + lf.mass * (y0**2 + z0**2),
        frame_my=lf.mass * y0,
        frame_mz=lf.mass * z0,
    )


def _dot2(a, b):
    return a[0] * b[0] + a[1] * b[1]


def _perp(a):
    """In-plane vector turned by +90 deg: the derivative of r e(a) per unit rate of a."""
    return -a[1], a[0]


def _rows(com_terms: tuple, vectors: dict, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Per leg-plane body, sum of coefficient * vectors[track] over its CoM terms -> (x, z), each (12, N).

    Tracks missing from ``vectors`` count as zero (e.g. a fixed point in a velocity).
    """
    zero = np.zeros(n)
    xs, zs = [], []
    for terms in com_terms:
        x = z = zero
        for track, coef in terms:
            if track in vectors:
                vx, vz = vectors[track]
                x, z = x + coef * vx, z + coef * vz
        xs.append(x)
        zs.append(z)
    return np.stack(xs), np.stack(zs)


class Cylinder:
    """A cylinder at N samples: w = length u from its base pivot to its rod end, in its plane.

    Attributes:
        end: Track of the rod end ("A", "D" or "K"); driver: the speed moving it.
        length: |w|, (N,) [m]; u, u_perp: unit vector along w and turned by +90 deg (2-tuples).
        k: Length rate per unit driver rate, L_dot = k driver_dot, (N,) [m/rad].
        kappa: Angle rate per unit driver rate, sigma_dot = kappa driver_dot, (N,) [-].
    """

    def __init__(self, end: str, driver: str, w, d_end):
        self.end, self.driver = end, driver
        self.length = np.sqrt(_dot2(w, w))
        self.u = (w[0] / self.length, w[1] / self.length)
        self.u_perp = _perp(self.u)
        self.k = _dot2(self.u, d_end)
        self.kappa = _dot2(self.u_perp, d_end) / self.length

    def rates(self, w_dot, w_ddot):
        """(sigma_dot, sigma_ddot, L_ddot, u_dot, u_ddot) from the rod end's velocity and acceleration."""
        l_dot = _dot2(self.u, w_dot)
        sigma_dot = _dot2(self.u_perp, w_dot) / self.length
        l_ddot = _dot2(self.u, w_ddot) + self.length * sigma_dot**2
        sigma_ddot = (_dot2(self.u_perp, w_ddot) - 2.0 * l_dot * sigma_dot) / self.length
        (ux, uz), (px, pz) = self.u, self.u_perp
        u_dot = (px * sigma_dot, pz * sigma_dot)
        u_ddot = (px * sigma_ddot - ux * sigma_dot**2, pz * sigma_ddot - uz * sigma_dot**2)
        return sigma_dot, sigma_ddot, l_ddot, u_dot, u_ddot


class MechanismState:
    """Position-level quantities of N samples: tracks, cylinders and their rate coefficients.

    Attributes:
        cos_phi, sin_phi: (N,).
        track: Track -> position (2-tuple of (N,) arrays or constants) [m or -].
        driver: Moving track -> (its generalised speed, its velocity per unit speed d_t) [m/rad].
        unit: Axis unit vectors e_alpha, e_beta, e_axis, u_upper, u_lower (2-tuples).
        cylinder: "upper" (AB), "lower" (CD), "swing" (NK) -> :class:`Cylinder`.
        crank_gain: (N, 3) [m/rad]: l2_dot = k2 beta_dot, l4_dot = k4 alpha_dot, l8_dot = k8 phi_dot.
        transmission: (N, 3) transmission sines k / (l1, l5, l7), zero at a cylinder's dead point.

    Args:
        pose: The analytic pose (from :func:`leg_pin.model.kinematics.inverse_kinematics`).
        params: Leg parameters.
    """

    def __init__(self, pose: LegPose, params: LegParameters):
        g = params.geometry
        self.params, self.constants = params, _constants(params)
        self.n = len(pose)
        self.cos_phi, self.sin_phi = c, s = np.cos(pose.phi), np.sin(pose.phi)
        pts = pose.points

        def in_plane(name):  # hip (x, -z s, z c) -> in-plane (x, z)
            p = pts[name]
            return p[:, 0], c * p[:, 2] - s * p[:, 1]

        a_pt, d_pt, e_pt, f_pt = (in_plane(name) for name in ("A", "D", "E", "F"))
        k_pt = (pts["K"][:, 1], pts["K"][:, 2])  # lateral (y, z) = l7 e(phi + pi/2)
        b_pt, c_pt, n_pt = frame_points_in_plane(params)["B"], (g.l6, 0.0), (g.l10, g.l9)
        self.track = {"B": b_pt, "C": c_pt, "N": n_pt, "A": a_pt, "D": d_pt, "E": e_pt, "F": f_pt, "K": k_pt}
        self.driver = {
            "A": ("beta", _perp(a_pt)),
            "D": ("alpha", _perp(d_pt)),
            "E": ("alpha", _perp(e_pt)),
            "F": ("beta", _perp(f_pt)),
            "K": ("phi", _perp(k_pt)),
        }
        self.cylinder: dict[str, Cylinder] = {}
        for name, end, base in (("upper", "A", b_pt), ("lower", "D", c_pt), ("swing", "K", n_pt)):
            p, (driver, d_end) = self.track[end], self.driver[end]
            cyl = Cylinder(end, driver, (p[0] - base[0], p[1] - base[1]), d_end)
            self.cylinder[name] = cyl
            self.track[f"u_{name}"] = cyl.u
            self.driver[f"u_{name}"] = (driver, (cyl.kappa * cyl.u_perp[0], cyl.kappa * cyl.u_perp[1]))
        cylinders = self.cylinder
        g_len = 2.0 * g.l * np.cos(pose.theta)  # |OG|
        self.unit = {
            "e_alpha": (e_pt[0] / g.l, e_pt[1] / g.l),
            "e_beta": (f_pt[0] / g.l, f_pt[1] / g.l),
            "e_axis": ((e_pt[0] + f_pt[0]) / g_len, (e_pt[1] + f_pt[1]) / g_len),
            "u_upper": cylinders["upper"].u,
            "u_lower": cylinders["lower"].u,
        }
        self.crank_gain = np.stack([cylinders["upper"].k, cylinders["lower"].k, cylinders["swing"].k], axis=-1)
        self.transmission = self.crank_gain / np.array([g.l1, g.l5, g.l7])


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
    rate["axis"], acc["axis"] = 0.5 * (rate["alpha"] + rate["beta"]), 0.5 * (acc["alpha"] + acc["beta"])
    vel, accel = {}, {}
    for name in ("A", "D", "E", "F", "K"):  # rotating points r e(a): P_perp a_dot, P_perp a_ddot - P a_dot^2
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

    f_u = sum_i (d omega_i/d u_dot)^T (I_i omega_dot_i + omega_i x I_i omega_i) + (d v_Ci/d u_dot)^T m_i (a_Ci + g Z),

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
    # Leg-plane tracks: acceleration in leg-frame axes (x_ddot, -2 phi_dot z_dot - phi_ddot z, z_ddot - phi_dot^2 z).
    a3 = {}
    for t in PLANE_TRACKS:
        z = geo.track[t][1]
        if t in tm.vel:
            a3[t] = (tm.accel[t][0], -2.0 * ph_d * tm.vel[t][1] - ph_dd * z, tm.accel[t][1] - ph_d2 * z)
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
    # tau_x = (i_t + mu ux^2) phi_ddot - 2 mu ux uz a_dot phi_dot, tau_y = -i_t a_ddot - mu ux uz phi_dot^2.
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


def gravity_force(geo: MechanismState, gravity: float) -> np.ndarray:
    """Gravity's generalised force on (alpha, beta, phi), dU/du, (3, N) [N m]."""
    k = geo.constants
    c, s = geo.cos_phi, geo.sin_phi
    f = {"alpha": 0.0, "beta": 0.0, "phi": 0.0}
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


def potential_energy(geo: MechanismState, gravity: float) -> np.ndarray:
    """U = g sum_i m_i z_Ci (hip frame), (N,) [J]."""
    k = geo.constants
    c, s = geo.cos_phi, geo.sin_phi
    plane = sum(k.plane_weight[t] * geo.track[t][1] for t in PLANE_TRACKS)
    lateral = sum(k.lateral_weight[t] * geo.track[t][1] for t in LATERAL_TRACKS)
    return gravity * (c * plane + lateral + k.frame_my * s + k.frame_mz * c)


class BodyTable:
    """Body-by-body description of N samples, vectorised over each group of bodies.

    Leg-plane group (rows in :data:`PLANE_BODIES` order, arrays (12, N)): in-plane CoM x, z [m];
    CoM velocity per unit alpha_dot (wax, waz) and beta_dot (wbx, wbz) [m/rad]; in-plane angle rate
    per unit alpha_dot, beta_dot (k_alpha, k_beta); symmetry axis (ux, uz); mass, i_t, i_diff (12, 1).
    Roll group (rows in :data:`ROLL_BODIES` order, (3, N)): CoM roll_y, roll_z (roll_x (3, 1)) [m],
    its velocity per unit phi_dot roll_wy, roll_wz [m/rad], angle rate per unit phi_dot roll_k.

    Args:
        geo: Position-level data.
    """

    def __init__(self, geo: MechanismState):
        k, m = geo.constants, geo.params.inertia
        self.geo, self.n = geo, geo.n
        c, s = geo.cos_phi, geo.sin_phi
        self.x, self.z = _rows(k.com_terms, geo.track, geo.n)
        by_driver = {d: {t: v for t, (dr, v) in geo.driver.items() if dr == d} for d in DRIVERS}
        self.wax, self.waz = _rows(k.com_terms, by_driver["alpha"], geo.n)
        self.wbx, self.wbz = _rows(k.com_terms, by_driver["beta"], geo.n)
        self.ux = np.stack([geo.unit[a][0] for a in k.axes])
        self.uz = np.stack([geo.unit[a][1] for a in k.axes])
        up, lo = geo.cylinder["upper"], geo.cylinder["lower"]
        self.k_alpha = k.k_alpha + k.sel_lower * lo.kappa
        self.k_beta = k.k_beta + k.sel_upper * up.kappa
        self.mass, self.i_t, self.i_diff = k.mass, k.i_t, k.i_diff
        # Roll group: leg frame (CoM R_x(phi) c0), swing barrel (N + cb u8), swing rod (K - cr u8).
        _, y0, z0 = m.leg_frame.com_xyz
        cb, cr = m.barrel.com_from_pivot_m, m.piston_rod.com_from_pivot_m
        ly, lz = c * y0 - s * z0, s * y0 + c * z0
        (ny, nz), (ky, kz), (uy, uz) = geo.track["N"], geo.track["K"], geo.track["u_swing"]
        (dky, dkz), (duy, duz) = geo.driver["K"][1], geo.driver["u_swing"][1]
        self.roll_x = k.roll_x
        self.roll_y = np.stack([ly, ny + cb * uy, ky - cr * uy])
        self.roll_z = np.stack([lz, nz + cb * uz, kz - cr * uz])
        self.roll_wy = np.stack([-lz, cb * duy, dky - cr * duy])
        self.roll_wz = np.stack([ly, cb * duz, dkz - cr * duz])
        kappa8 = geo.cylinder["swing"].kappa
        self.roll_k = np.stack([np.ones(geo.n), kappa8, kappa8])
        self.roll_mass, self.roll_ixx = k.roll_mass, k.roll_ixx

    def _to_hip(self, v):
        """(3, ...) vector in leg-frame axes -> hip axes."""
        c, s = self.geo.cos_phi, self.geo.sin_phi
        return np.stack([v[0], c * v[1] - s * v[2], s * v[1] + c * v[2]])

    def body_jacobians(self, grad: np.ndarray) -> dict:
        """Per body: (G, GC), the angular-velocity and CoM-velocity Jacobians w.r.t. the foot velocity.

        Leg-plane body: omega = phi_dot X + a_dot n with n = R_x(phi) (0, -1, 0), so
        G = X grad(phi)^T + n grad(a)^T, grad(a) = k_alpha grad(alpha) + k_beta grad(beta); its CoM
        velocity R_x(phi) (x_dot, -phi_dot z, z_dot) gives
        GC = R_x(phi) (w_alpha grad(alpha)^T + w_beta grad(beta)^T + (0, -z, 0) grad(phi)^T).
        Roll body: G = k X grad(phi)^T, GC = (0, wy, wz) grad(phi)^T.

        Args:
            grad: Gradients of (alpha, beta, phi) with respect to the foot, (3, N, 3) [rad/m].

        Returns:
            dict body -> (G, GC), each (N, 3, 3).
        """
        g_a, g_b, g_p = grad
        c, s = self.geo.cos_phi, self.geo.sin_phi
        zero = np.zeros_like(self.x)
        x_axis = np.zeros((self.n, 3))
        x_axis[:, 0] = 1.0
        normal = np.stack([np.zeros(self.n), -c, -s], axis=-1)
        g_angle = self.k_alpha[:, :, None] * g_a + self.k_beta[:, :, None] * g_b  # (12, N, 3)
        g = x_axis[:, :, None] * g_p[:, None, :] + normal[:, :, None] * g_angle[:, :, None, :]
        columns = (
            (self._to_hip(np.stack([self.wax, zero, self.waz])), g_a),
            (self._to_hip(np.stack([self.wbx, zero, self.wbz])), g_b),
            (self._to_hip(np.stack([zero, -self.z, zero])), g_p),
        )
        terms = [np.moveaxis(w, 0, -1)[..., :, None] * grad_d[:, None, :] for w, grad_d in columns]
        gc: np.ndarray = terms[0] + terms[1] + terms[2]  # (12, N, 3, 3): the three drivers' contributions
        out = {name: (g[i], gc[i]) for i, name in enumerate(PLANE_BODIES)}
        for i, name in enumerate(ROLL_BODIES):
            rate = self.roll_k[i][:, None] * g_p
            vel = np.stack([np.zeros(self.n), self.roll_wy[i], self.roll_wz[i]], axis=-1)
            out[name] = (x_axis[:, :, None] * rate[:, None, :], vel[:, :, None] * g_p[:, None, :])
        return {name: out[name] for name in BODY_NAMES}

    def body_com(self) -> dict:
        """Per body: centre of mass in the hip frame, (N, 3) [m]."""
        plane = self._to_hip(np.stack([self.x, 0.0 * self.x, self.z]))
        out = {name: plane[:, i].T for i, name in enumerate(PLANE_BODIES)}
        for i, name in enumerate(ROLL_BODIES):
            out[name] = np.stack([self.roll_x[i] + 0.0 * self.roll_y[i], self.roll_y[i], self.roll_z[i]], axis=-1)
        return {name: out[name] for name in BODY_NAMES}

    def body_inertia(self) -> dict:
        """Per body: inertia about its centre of mass in hip axes, (N, 3, 3) [kg m^2]."""
        m, geo = self.geo.params.inertia, self.geo
        axis = self._to_hip(np.stack([self.ux, 0.0 * self.ux, self.uz]))  # (3, 12, N)
        out = {}
        for i, name in enumerate(PLANE_BODIES):
            u = axis[:, i].T
            out[name] = self.i_t[i, 0] * np.eye(3) + self.i_diff[i, 0] * u[:, :, None] * u[:, None, :]
        uy, uz = geo.track["u_swing"]
        u = np.stack([0.0 * uy, uy, uz], axis=-1)  # lateral plane
        for name, body in (("barrel_swing", m.barrel), ("rod_swing", m.piston_rod)):
            out[name] = body.i_t * np.eye(3) + (body.i_axial - body.i_t) * u[:, :, None] * u[:, None, :]
        c, s = geo.cos_phi, geo.sin_phi
        zero, one = 0.0 * c, 1.0 + 0.0 * c
        rot = np.stack([np.stack([one, zero, zero], -1), np.stack([zero, c, s], -1), np.stack([zero, -s, c], -1)], -1)
        out["leg_frame"] = rot @ np.diag(m.leg_frame.inertia_diag) @ np.swapaxes(rot, 1, 2)  # R_x(phi) diag R_x^T
        return {name: out[name] for name in BODY_NAMES}

    def body_mass(self) -> dict:
        """Per body: mass [kg]."""
        out = {name: float(self.mass[i, 0]) for i, name in enumerate(PLANE_BODIES)}
        out.update({name: float(self.roll_mass[i, 0]) for i, name in enumerate(ROLL_BODIES)})
        return {name: out[name] for name in BODY_NAMES}

    def mass_matrix(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Generalised inertia on the crank speeds, D_u = sum_i W_i^T I_i W_i + m_i V_i^T V_i [kg m^2].

        With W_i, V_i the Jacobians of omega_i and v_Ci w.r.t. u_dot (leg-frame axes): leg-plane
        body, omega = (phi_dot, -a_dot, 0) and I = i_t 1 + mu u u^T with u in the plane, so
        omega . I omega = i_t (phi_dot^2 + a_dot^2) + mu ux^2 phi_dot^2; |v_C|^2 = |w_alpha alpha_dot +
        w_beta beta_dot|^2 + z^2 phi_dot^2. Roll body: I_xx k^2 phi_dot^2 + m |w|^2 phi_dot^2. Hence
        D_u is block diagonal: no alpha_dot phi_dot or beta_dot phi_dot terms.

        Returns:
            Its entries (D_alpha_alpha, D_alpha_beta, D_beta_beta, D_phi_phi), each (N,).
        """
        m, i_t = self.mass, self.i_t
        d_aa = (i_t * self.k_alpha**2 + m * (self.wax**2 + self.waz**2)).sum(axis=0)
        d_bb = (i_t * self.k_beta**2 + m * (self.wbx**2 + self.wbz**2)).sum(axis=0)
        d_ab = (i_t * self.k_alpha * self.k_beta + m * (self.wax * self.wbx + self.waz * self.wbz)).sum(axis=0)
        roll = self.roll_ixx * self.roll_k**2 + self.roll_mass * (self.roll_wy**2 + self.roll_wz**2)
        d_pp = (i_t + self.i_diff * self.ux**2 + m * self.z**2).sum(axis=0) + roll.sum(axis=0)
        return d_aa, d_ab, d_bb, d_pp

    def body_motion(self, tm: TrackMotion) -> dict:
        """Per body: (omega, omega_dot, v_com, a_com) in hip axes, each (N, 3), from the track motion."""
        geo = self.geo
        k, m = geo.constants, geo.params.inertia
        ph_d, ph_dd = tm.rate["phi"], tm.acc["phi"]
        a_dot = np.stack([tm.rate[a] + 0.0 * ph_d for a in k.angles])
        a_ddot = np.stack([tm.acc[a] + 0.0 * ph_d for a in k.angles])
        vx, vz = _rows(k.com_terms, tm.vel, self.n)
        ax, az = _rows(k.com_terms, tm.accel, self.n)
        zero = 0.0 * a_dot
        fields = (
            np.stack([ph_d + zero, -a_dot, zero]),
            np.stack([ph_dd + zero, -a_ddot, -a_dot * ph_d]),
            np.stack([vx, -ph_d * self.z, vz]),
            np.stack([ax, -2.0 * ph_d * vz - ph_dd * self.z, az - ph_d**2 * self.z]),
        )
        hip_fields = [self._to_hip(f) for f in fields]
        out = {name: tuple(f[:, i].T for f in hip_fields) for i, name in enumerate(PLANE_BODIES)}
        # Roll bodies: leg frame (circle about X), swing barrel N + cb u8, swing rod K - cr u8.
        cb, cr = m.barrel.com_from_pivot_m, m.piston_rod.com_from_pivot_m
        (uvy, uvz), (uay, uaz) = tm.vel["u_swing"], tm.accel["u_swing"]
        (kvy, kvz), (kay, kaz) = tm.vel["K"], tm.accel["K"]
        ly, lz = self.roll_y[0], self.roll_z[0]
        vel = ((-lz * ph_d, ly * ph_d), (cb * uvy, cb * uvz), (kvy - cr * uvy, kvz - cr * uvz))
        acc = (
            (-lz * ph_dd - ly * ph_d**2, ly * ph_dd - lz * ph_d**2),
            (cb * uay, cb * uaz),
            (kay - cr * uay, kaz - cr * uaz),
        )
        rates = ((ph_d, ph_dd), (tm.rate["swing"], tm.acc["swing"]), (tm.rate["swing"], tm.acc["swing"]))
        z = np.zeros(self.n)
        for name, (vy, vz_), (ay, az_), (w, w_dot) in zip(ROLL_BODIES, vel, acc, rates, strict=True):
            out[name] = (
                np.stack([w, z, z], axis=-1),
                np.stack([w_dot, z, z], axis=-1),
                np.stack([z, vy, vz_], axis=-1),
                np.stack([z, ay, az_], axis=-1),
            )
        return {name: out[name] for name in BODY_NAMES}
