"""Closed-form kinematics and inertial forces of the leg's 15 bodies: the position level.

Private helper of :mod:`leg_pin.dynamics.hand.lagrangian`: the position level (constants, cylinders,
the mechanism state); :mod:`._forces` and :mod:`._bodies` build the motion and forces on it.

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
    v_C   = (x_dot, -phi_dot z, z_dot),    a_C = (x_ddot, -2 phi_dot z_dot - phi_ddot z,
                                                  z_ddot - phi_dot^2 z),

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

from ...model.kinematics import LegPose, frame_points_in_plane
from ...model.params import LegParameters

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
    """Per leg-plane body: (CoM as ((track, coefficient), ...), axis, rotation angle, inertia data).

    Axes are unit vectors: e_alpha (OE), e_beta (OF), e_axis (OI), u_upper, u_lower. Rotation
    angles: alpha, beta, axis (of OI, (alpha + beta)/2), upper and lower (the cylinder angles).
    """
    m, l = params.inertia, params.geometry.l
    cb, cr, cc = m.barrel.com_from_pivot_m, m.piston_rod.com_from_pivot_m, m.crank.com_from_pivot_m
    return {
        "crank_aof": (
            (("F", cc / l),),
            "e_beta",
            "beta",
            m.crank,
        ),  # CoM on OF, axis OF, turns with theta1
        "crank_ode": (
            (("E", cc / l),),
            "e_alpha",
            "alpha",
            m.crank,
        ),  # CoM on OE, axis OE, turns with theta5
        "barrel_upper": ((("B", 1.0), ("u_upper", cb)), "u_upper", "upper", m.barrel),
        "rod_upper": ((("A", 1.0), ("u_upper", -cr)), "u_upper", "upper", m.piston_rod),
        "barrel_lower": ((("C", 1.0), ("u_lower", cb)), "u_lower", "lower", m.barrel),
        "rod_lower": ((("D", 1.0), ("u_lower", -cr)), "u_lower", "lower", m.piston_rod),
        "rod_fgj": (
            (("E", 1.0), ("F", 1.0)),
            "e_alpha",
            "alpha",
            m.cross_rod,
        ),  # CoM at G, parallel to OE
        "rod_egh": (
            (("E", 1.0), ("F", 1.0)),
            "e_beta",
            "beta",
            m.cross_rod,
        ),  # CoM at G, parallel to OF
        "rod_hi": (
            (("E", 1.5), ("F", 2.0)),
            "e_alpha",
            "alpha",
            m.end_rod,
        ),  # mid-point of H = E + 2F and I
        "rod_ji": (
            (("E", 2.0), ("F", 1.5)),
            "e_beta",
            "beta",
            m.end_rod,
        ),  # mid-point of J = 2E + F and I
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
        (
            (m.barrel.mass, (("N", 1.0), ("u_swing", cb))),
            (m.piston_rod.mass, (("K", 1.0), ("u_swing", -cr))),
        )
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


def com_rows(com_terms: tuple, vectors: dict, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Per leg-plane body, sum of coefficient * vectors[track] over its CoM terms -> (x, z).

    Each of x and z is (12, N).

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
        """The rates (sigma_dot, sigma_ddot, L_ddot, u_dot, u_ddot).

        From the rod end's velocity and acceleration.
        """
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
        crank_gain: (N, 3) [m/rad]: l2_dot = k2 beta_dot, l4_dot = k4 alpha_dot, l8_dot = k8
            phi_dot.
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
        self.track = {
            "B": b_pt,
            "C": c_pt,
            "N": n_pt,
            "A": a_pt,
            "D": d_pt,
            "E": e_pt,
            "F": f_pt,
            "K": k_pt,
        }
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
            self.driver[f"u_{name}"] = (
                driver,
                (cyl.kappa * cyl.u_perp[0], cyl.kappa * cyl.u_perp[1]),
            )
        cylinders = self.cylinder
        g_len = 2.0 * g.l * np.cos(pose.theta)  # |OG|
        self.unit = {
            "e_alpha": (e_pt[0] / g.l, e_pt[1] / g.l),
            "e_beta": (f_pt[0] / g.l, f_pt[1] / g.l),
            "e_axis": ((e_pt[0] + f_pt[0]) / g_len, (e_pt[1] + f_pt[1]) / g_len),
            "u_upper": cylinders["upper"].u,
            "u_lower": cylinders["lower"].u,
        }
        self.crank_gain = np.stack(
            [cylinders["upper"].k, cylinders["lower"].k, cylinders["swing"].k], axis=-1
        )
        self.transmission = self.crank_gain / np.array([g.l1, g.l5, g.l7])
