"""Body-by-body description of the leg's 15 bodies (Jacobians, inertias, body motion).

Private helper of :mod:`leg_pin.dynamics.hand.lagrangian`: the second evaluation of the mechanics
of :mod:`._mechanism` (the first is the lumped fast path of :mod:`._forces`); the tests check one
against the other (f = D a + H v + Wg).
"""

from __future__ import annotations

import numpy as np

from ._forces import TrackMotion
from ._mechanism import BODY_NAMES, DRIVERS, PLANE_BODIES, ROLL_BODIES, MechanismState, com_rows


class BodyTable:
    """Body-by-body description of N samples, vectorised over each group of bodies.

    Leg-plane group (rows in :data:`PLANE_BODIES` order, arrays (12, N)): in-plane CoM x, z [m];
    CoM velocity per unit alpha_dot (wax, waz) and beta_dot (wbx, wbz) [m/rad]; in-plane angle rate
    per unit alpha_dot, beta_dot (k_alpha, k_beta); symmetry axis (ux, uz); mass, i_t, i_diff (12,
    1). Roll group (rows in :data:`ROLL_BODIES` order, (3, N)): CoM roll_y, roll_z (roll_x (3, 1))
    [m], its velocity per unit phi_dot roll_wy, roll_wz [m/rad], angle rate per unit phi_dot roll_k.

    Args:
        geo: Position-level data.
    """

    def __init__(self, geo: MechanismState):
        k, m = geo.constants, geo.params.inertia
        self.geo, self.n = geo, geo.n
        c, s = geo.cos_phi, geo.sin_phi
        self.x, self.z = com_rows(k.com_terms, geo.track, geo.n)
        by_driver = {d: {t: v for t, (dr, v) in geo.driver.items() if dr == d} for d in DRIVERS}
        self.wax, self.waz = com_rows(k.com_terms, by_driver["alpha"], geo.n)
        self.wbx, self.wbz = com_rows(k.com_terms, by_driver["beta"], geo.n)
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
        """Per body: (G, GC), the angular- and CoM-velocity Jacobians w.r.t. the foot velocity.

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
        gc: np.ndarray = (
            terms[0] + terms[1] + terms[2]
        )  # (12, N, 3, 3): the three drivers' contributions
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
            out[name] = np.stack(
                [self.roll_x[i] + 0.0 * self.roll_y[i], self.roll_y[i], self.roll_z[i]], axis=-1
            )
        return {name: out[name] for name in BODY_NAMES}

    def body_inertia(self) -> dict:
        """Per body: inertia about its centre of mass in hip axes, (N, 3, 3) [kg m^2]."""
        m, geo = self.geo.params.inertia, self.geo
        axis = self._to_hip(np.stack([self.ux, 0.0 * self.ux, self.uz]))  # (3, 12, N)
        out = {}
        for i, name in enumerate(PLANE_BODIES):
            u = axis[:, i].T
            out[name] = (
                self.i_t[i, 0] * np.eye(3) + self.i_diff[i, 0] * u[:, :, None] * u[:, None, :]
            )
        uy, uz = geo.track["u_swing"]
        u = np.stack([0.0 * uy, uy, uz], axis=-1)  # lateral plane
        for name, body in (("barrel_swing", m.barrel), ("rod_swing", m.piston_rod)):
            out[name] = (
                body.i_t * np.eye(3) + (body.i_axial - body.i_t) * u[:, :, None] * u[:, None, :]
            )
        c, s = geo.cos_phi, geo.sin_phi
        zero, one = 0.0 * c, 1.0 + 0.0 * c
        rot = np.stack(
            [
                np.stack([one, zero, zero], -1),
                np.stack([zero, c, s], -1),
                np.stack([zero, -s, c], -1),
            ],
            -1,
        )
        out["leg_frame"] = (
            rot @ np.diag(m.leg_frame.inertia_diag) @ np.swapaxes(rot, 1, 2)
        )  # R_x(phi) diag R_x^T
        return {name: out[name] for name in BODY_NAMES}

    def body_mass(self) -> dict:
        """Per body: mass [kg]."""
        out = {name: float(self.mass[i, 0]) for i, name in enumerate(PLANE_BODIES)}
        out.update({name: float(self.roll_mass[i, 0]) for i, name in enumerate(ROLL_BODIES)})
        return {name: out[name] for name in BODY_NAMES}

    def mass_matrix(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Generalised inertia on the crank speeds.

        D_u = sum_i W_i^T I_i W_i + m_i V_i^T V_i [kg m^2].

        With W_i, V_i the Jacobians of omega_i and v_Ci w.r.t. u_dot (leg-frame axes): leg-plane
        body, omega = (phi_dot, -a_dot, 0) and I = i_t 1 + mu u u^T with u in the plane, so
        omega . I omega = i_t (phi_dot^2 + a_dot^2) + mu ux^2 phi_dot^2; |v_C|^2 = |w_alpha
        alpha_dot + w_beta beta_dot|^2 + z^2 phi_dot^2. Roll body: I_xx k^2 phi_dot^2 + m |w|^2
        phi_dot^2. Hence
        D_u is block diagonal: no alpha_dot phi_dot or beta_dot phi_dot terms.

        Returns:
            Its entries (D_alpha_alpha, D_alpha_beta, D_beta_beta, D_phi_phi), each (N,).
        """
        m, i_t = self.mass, self.i_t
        d_aa = (i_t * self.k_alpha**2 + m * (self.wax**2 + self.waz**2)).sum(axis=0)
        d_bb = (i_t * self.k_beta**2 + m * (self.wbx**2 + self.wbz**2)).sum(axis=0)
        d_ab = (
            i_t * self.k_alpha * self.k_beta + m * (self.wax * self.wbx + self.waz * self.wbz)
        ).sum(axis=0)
        roll = self.roll_ixx * self.roll_k**2 + self.roll_mass * (self.roll_wy**2 + self.roll_wz**2)
        d_pp = (i_t + self.i_diff * self.ux**2 + m * self.z**2).sum(axis=0) + roll.sum(axis=0)
        return d_aa, d_ab, d_bb, d_pp

    def body_motion(self, tm: TrackMotion) -> dict:
        """Per body: (omega, omega_dot, v_com, a_com) in hip axes, each (N, 3).

        From the track motion.
        """
        geo = self.geo
        k, m = geo.constants, geo.params.inertia
        ph_d, ph_dd = tm.rate["phi"], tm.acc["phi"]
        a_dot = np.stack([tm.rate[a] + 0.0 * ph_d for a in k.angles])
        a_ddot = np.stack([tm.acc[a] + 0.0 * ph_d for a in k.angles])
        vx, vz = com_rows(k.com_terms, tm.vel, self.n)
        ax, az = com_rows(k.com_terms, tm.accel, self.n)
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
        rates = (
            (ph_d, ph_dd),
            (tm.rate["swing"], tm.acc["swing"]),
            (tm.rate["swing"], tm.acc["swing"]),
        )
        z = np.zeros(self.n)
        for name, (vy, vz_), (ay, az_), (w, w_dot) in zip(
            ROLL_BODIES, vel, acc, rates, strict=True
        ):
            out[name] = (
                np.stack([w, z, z], axis=-1),
                np.stack([w_dot, z, z], axis=-1),
                np.stack([z, vy, vz_], axis=-1),
                np.stack([z, ay, az_], axis=-1),
            )
        return {name: out[name] for name in BODY_NAMES}
