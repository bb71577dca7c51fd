"""Hand-derived velocity model and Lagrangian dynamics (leg_pin.dynamics.hand).

The references here are built from the mechanism points of the position kinematics only (body
axes, plane normal and centres of mass from point differences), then differentiated by central
finite differences; none of the model's rate expressions is reused.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import assert_close, random_reachable_feet, random_reachable_lengths

from leg_pin.dynamics.hand import (
    BODY_NAMES,
    SINGULARITY_TOLERANCE,
    body_accelerations,
    gravity_force,
    inverse_dynamics,
    kinetic_energy,
    mass_matrix,
    potential_energy,
    velocity_model,
    velocity_product,
)
from leg_pin.errors import LegPinError, SingularityError, WorkspaceError
from leg_pin.model.kinematics import (
    forward_kinematics,
    inverse_kinematics,
    pose_from_angles,
    within_limits,
)

H_POS = 1e-6  # finite-difference step in the foot position [m]
NOMINAL = np.array([0.0, 0.0, -0.80])


# --------------------------------------------------------------------------------------------
# Independent reference: body frames, centres of mass and inertias from the mechanism points


def _unit(x):
    return x / np.linalg.norm(x, axis=-1, keepdims=True)


def reference_bodies(foot, params):
    """Per body: rotation (N, 3, 3) whose columns are body-fixed unit vectors (first = body axis),
    centre of mass (N, 3) and hip-frame inertia about it (N, 3, 3)."""
    pt = inverse_kinematics(foot, params, check=False).points
    n = len(foot)
    x_hip = np.broadcast_to([1.0, 0.0, 0.0], (n, 3))
    normal = _unit(
        np.cross(pt["C"] - pt["O"], pt["B"] - pt["O"])
    )  # leg-plane normal, fixed in the leg frame
    m = params.inertia
    axes = {
        "leg_frame": (x_hip, normal),
        "crank_aof": (_unit(pt["F"] - pt["O"]), normal),
        "crank_ode": (_unit(pt["E"] - pt["O"]), normal),
        "barrel_upper": (_unit(pt["A"] - pt["B"]), normal),
        "rod_upper": (_unit(pt["A"] - pt["B"]), normal),
        "barrel_lower": (_unit(pt["D"] - pt["C"]), normal),
        "rod_lower": (_unit(pt["D"] - pt["C"]), normal),
        "barrel_swing": (_unit(pt["K"] - pt["N"]), x_hip),
        "rod_swing": (_unit(pt["K"] - pt["N"]), x_hip),
        "rod_fgj": (_unit(pt["J"] - pt["F"]), normal),
        "rod_egh": (_unit(pt["H"] - pt["E"]), normal),
        "rod_hi": (_unit(pt["I"] - pt["H"]), normal),
        "rod_ji": (_unit(pt["I"] - pt["J"]), normal),
        "guide_collar": (_unit(pt["I"] - pt["G"]), normal),
        "foot": (_unit(pt["I"] - pt["G"]), normal),
    }
    rot = {name: np.stack([x, y, np.cross(x, y)], axis=-1) for name, (x, y) in axes.items()}
    lf = m.leg_frame
    # The leg frame's rotation is diag(1, -1, -1) at phi = 0 (normal = -Y there).
    com = {
        "leg_frame": rot["leg_frame"] @ (np.array([1.0, -1.0, -1.0]) * np.asarray(lf.com_xyz)),
        "crank_aof": pt["O"] + m.crank.com * axes["crank_aof"][0],
        "crank_ode": pt["O"] + m.crank.com * axes["crank_ode"][0],
        "barrel_upper": pt["B"] + m.barrel.com * axes["barrel_upper"][0],
        "rod_upper": pt["A"] - m.piston_rod.com * axes["rod_upper"][0],
        "barrel_lower": pt["C"] + m.barrel.com * axes["barrel_lower"][0],
        "rod_lower": pt["D"] - m.piston_rod.com * axes["rod_lower"][0],
        "barrel_swing": pt["N"] + m.barrel.com * axes["barrel_swing"][0],
        "rod_swing": pt["K"] - m.piston_rod.com * axes["rod_swing"][0],
        "rod_fgj": 0.5 * (pt["F"] + pt["J"]),
        "rod_egh": 0.5 * (pt["E"] + pt["H"]),
        "rod_hi": 0.5 * (pt["H"] + pt["I"]),
        "rod_ji": 0.5 * (pt["J"] + pt["I"]),
        "guide_collar": pt["G"],
        "foot": pt["I"],
    }
    kind = {
        "crank_aof": m.crank,
        "crank_ode": m.crank,
        "barrel_upper": m.barrel,
        "barrel_lower": m.barrel,
        "barrel_swing": m.barrel,
        "rod_upper": m.piston_rod,
        "rod_lower": m.piston_rod,
        "rod_swing": m.piston_rod,
        "rod_fgj": m.cross_rod,
        "rod_egh": m.cross_rod,
        "rod_hi": m.end_rod,
        "rod_ji": m.end_rod,
        "guide_collar": m.collar,
        "foot": m.foot,
    }
    inertia, mass = {}, {}
    for name, body in kind.items():
        u = axes[name][0]
        inertia[name] = (
            body.i_t * np.eye(3) + (body.i_axial - body.i_t) * u[:, :, None] * u[:, None, :]
        )
        mass[name] = body.mass
    r = rot["leg_frame"]
    inertia["leg_frame"] = r @ np.diag(lf.inertia_diag) @ np.swapaxes(r, 1, 2)
    mass["leg_frame"] = lf.mass
    return rot, com, inertia, mass


def fd_jacobian(fun, foot, h=H_POS):
    """Central differences of fun(foot) -> (N, k) with respect to the foot, (N, k, 3)."""
    cols = [(fun(foot + h * e) - fun(foot - h * e)) / (2 * h) for e in np.eye(3)]
    return np.stack(cols, axis=-1)


def omega_from_rotations(r_plus, r_minus, r_mid, h):
    """Angular velocity (N, 3) from the skew part of R_dot R^T, R_dot by central differences."""
    w = (r_plus - r_minus) / (2 * h) @ np.swapaxes(r_mid, 1, 2)
    w = 0.5 * (w - np.swapaxes(w, 1, 2))
    return np.stack([w[:, 2, 1], w[:, 0, 2], w[:, 1, 0]], axis=-1)


def fd_angular_jacobian(foot, params, name, h=H_POS):
    r_mid = reference_bodies(foot, params)[0][name]
    cols = []
    for e in np.eye(3):
        r_plus = reference_bodies(foot + h * e, params)[0][name]
        r_minus = reference_bodies(foot - h * e, params)[0][name]
        cols.append(omega_from_rotations(r_plus, r_minus, r_mid, h))
    return np.stack(cols, axis=-1)


# --------------------------------------------------------------------------------------------
# Test configurations


def psi_zero_feet(params):
    """Feet straight below the hip in the leg plane (psi = 0), including the nominal point."""
    feet = np.array([NOMINAL, [0.0, 0.1, -0.75], [0.0, -0.15, -0.70], [0.0, 0.0, -0.55]])
    assert within_limits(inverse_kinematics(feet, params), params).all()
    assert_close(inverse_kinematics(feet, params).psi, np.zeros(len(feet)), atol=1e-15, what="psi")
    return feet


def border_feet(params, margin=1e-4, seed=11):
    """Reachable feet within `margin` of a stroke end, of theta_min, of theta_max or of a phi
    limit."""
    rng = np.random.default_rng(seed)
    lim = params.limits
    feet = []
    for j in range(2):  # the swing cylinder's stroke ends lie outside the phi limits
        for end in (lim.stroke_min + margin, lim.stroke_max - margin):
            lengths = random_reachable_lengths(200, int(rng.integers(1 << 30)), params)
            lengths[:, j] = end
            pose = forward_kinematics(lengths, params, check=False)
            feet.append(pose.foot[within_limits(pose, params)][:2])
    for theta, psi, phi in (
        (lim.theta_min + margin, 0.1, 0.05),
        (lim.theta_max - margin, -0.3, 0.0),
        (0.6, 0.1, lim.phi_max - margin),
        (0.6, -0.1, lim.phi_min + margin),
    ):
        pose = pose_from_angles(theta, psi, phi, params, check=False)
        feet.append(pose.foot[within_limits(pose, params)])
    feet = np.concatenate(feet)
    assert len(feet) >= 10, "not enough border configurations"
    return feet


@pytest.fixture(scope="module")
def configurations(params):
    return {
        "random": random_reachable_feet(12, seed=3, params=params),
        "psi_zero": psi_zero_feet(params),
        "border": border_feet(params),
    }


CASES = ("random", "psi_zero", "border")


# --------------------------------------------------------------------------------------------
# First order: GV, G_theta, G_psi, G_phi, G_i, GC_i


@pytest.mark.parametrize("case", CASES)
def test_angle_and_cylinder_jacobians_match_finite_differences(configurations, params, case):
    feet = configurations[case]
    vm = velocity_model(feet, params)

    def angles(p):
        pose = inverse_kinematics(p, params, check=False)
        return np.stack([pose.theta, pose.psi, pose.phi], axis=-1)

    fd = fd_jacobian(angles, feet)
    for k, (name, g) in enumerate(
        (("G_theta", vm.G_theta), ("G_psi", vm.G_psi), ("G_phi", vm.G_phi))
    ):
        assert_close(g, fd[:, k], atol=1e-8, rtol=1e-8, what=f"{name} ({case})")
    fd_gv = fd_jacobian(lambda p: inverse_kinematics(p, params, check=False).lengths, feet)
    assert_close(vm.GV, fd_gv, atol=1e-9, rtol=1e-8, what=f"GV ({case})")


@pytest.mark.parametrize("case", CASES)
def test_body_jacobians_match_finite_differences(configurations, params, case):
    feet = configurations[case]
    vm = velocity_model(feet, params)
    _, com, inertia, mass = reference_bodies(feet, params)
    assert tuple(vm.G) == BODY_NAMES and tuple(vm.GC) == BODY_NAMES
    for name in BODY_NAMES:
        assert_close(vm.com[name], com[name], atol=1e-14, what=f"centre of mass of {name}")
        assert_close(
            vm.inertia[name], inertia[name], atol=1e-17, rtol=1e-13, what=f"inertia of {name}"
        )
        assert vm.mass[name] == mass[name]
        fd_gc = fd_jacobian(lambda p, name=name: reference_bodies(p, params)[1][name], feet)
        assert_close(vm.GC[name], fd_gc, atol=1e-9, rtol=1e-8, what=f"GC[{name}] ({case})")
        fd_g = fd_angular_jacobian(feet, params, name)
        assert_close(vm.G[name], fd_g, atol=1e-8, rtol=1e-8, what=f"G[{name}] ({case})")
    assert_close(
        vm.GC["foot"], np.broadcast_to(np.eye(3), (len(feet), 3, 3)), atol=1e-14, what="GC[foot]"
    )


# --------------------------------------------------------------------------------------------
# Second order: G_dot v, GC_dot v, l_ddot, q_ddot and the velocity-product force


def _random_motion(n, seed):
    rng = np.random.default_rng(seed)
    return rng.normal(scale=1.0, size=(n, 3)), rng.normal(scale=5.0, size=(n, 3))


@pytest.mark.parametrize("case", CASES)
def test_second_order_kinematics_match_finite_differences(configurations, params, case):
    feet = configurations[case]
    v, a = _random_motion(len(feet), seed=5)
    h = 1e-6  # time step along the velocity [s]
    acc = body_accelerations(feet, v, a, params)
    vm, plus, minus = (velocity_model(p, params) for p in (feet, feet + h * v, feet - h * v))

    def along(get):  # d/dt of a Jacobian along v, applied to v, plus Jacobian times a
        return ((get(plus) - get(minus)) / (2 * h)) @ v[:, :, None] + get(vm) @ a[:, :, None]

    expected_q = along(lambda m: np.stack([m.G_theta, m.G_psi, m.G_phi], axis=1))[..., 0]
    assert_close(acc.q_ddot, expected_q, atol=1e-7, rtol=1e-8, what=f"q_ddot ({case})")
    assert_close(
        acc.lddot, along(lambda m: m.GV)[..., 0], atol=1e-8, rtol=1e-8, what=f"l_ddot ({case})"
    )
    assert_close(
        acc.ldot, (vm.GV @ v[:, :, None])[..., 0], atol=1e-14, rtol=1e-13, what="ldot = GV v"
    )
    for name in BODY_NAMES:
        exp_w = along(lambda m, name=name: m.G[name])[..., 0]
        exp_a = along(lambda m, name=name: m.GC[name])[..., 0]
        assert_close(
            acc.omega_dot[name], exp_w, atol=1e-7, rtol=1e-8, what=f"omega_dot[{name}] ({case})"
        )
        assert_close(acc.a_com[name], exp_a, atol=1e-7, rtol=1e-8, what=f"a_com[{name}] ({case})")
        assert_close(
            acc.omega[name],
            (vm.G[name] @ v[:, :, None])[..., 0],
            atol=1e-14,
            rtol=1e-13,
            what="omega",
        )


@pytest.mark.parametrize("case", CASES)
def test_velocity_product_is_lagrangian(configurations, params, case):
    """H v = D_dot v - dT/dp, both differentiated numerically from D and T."""
    feet = configurations[case]
    v, _ = _random_motion(len(feet), seed=7)
    h = 1e-6
    d_dot = (mass_matrix(feet + h * v, params) - mass_matrix(feet - h * v, params)) / (2 * h)
    dt_dp = fd_jacobian(lambda p: kinetic_energy(p, v, params)[:, None], feet)[:, 0]
    expected = (d_dot @ v[:, :, None])[..., 0] - dt_dp
    assert_close(
        velocity_product(feet, v, params), expected, atol=1e-7, rtol=1e-7, what=f"H v ({case})"
    )


# --------------------------------------------------------------------------------------------
# Mass matrix, energies, gravity


@pytest.mark.parametrize("case", CASES)
def test_mass_matrix_symmetric_positive_definite(configurations, params, case):
    d = mass_matrix(configurations[case], params)
    assert_close(d, np.swapaxes(d, 1, 2), rtol=1e-14, what="D - D^T")
    assert (np.linalg.eigvalsh(d)[:, 0] > 0.0).all()


@pytest.mark.parametrize("case", CASES)
def test_kinetic_energy_body_by_body(configurations, params, case):
    """T = 1/2 v^T D v = 1/2 sum (omega . I omega + m |v_C|^2) with omega, v_C from finite
    differences."""
    feet = configurations[case]
    v, _ = _random_motion(len(feet), seed=9)
    h = 1e-6
    rot_p, com_p, _, _ = reference_bodies(feet + h * v, params)
    rot_m, com_m, _, _ = reference_bodies(feet - h * v, params)
    rot_0, _, inertia, mass = reference_bodies(feet, params)
    expected = np.zeros(len(feet))
    for name in BODY_NAMES:
        w = omega_from_rotations(rot_p[name], rot_m[name], rot_0[name], h)
        vc = (com_p[name] - com_m[name]) / (2 * h)
        expected += 0.5 * (
            np.einsum("ni,nij,nj->n", w, inertia[name], w) + mass[name] * (vc * vc).sum(axis=1)
        )
    t = kinetic_energy(feet, v, params)
    assert_close(t, expected, rtol=1e-9, what=f"kinetic energy vs bodies ({case})")
    d = mass_matrix(feet, params)
    assert_close(t, 0.5 * np.einsum("ni,nij,nj->n", v, d, v), rtol=1e-13, what="T = 1/2 v^T D v")


@pytest.mark.parametrize("case", CASES)
def test_gravity_is_gradient_of_potential(configurations, params, case):
    feet = configurations[case]
    _, com, _, mass = reference_bodies(feet, params)
    u_ref = params.gravity * sum(mass[name] * com[name][:, 2] for name in BODY_NAMES)
    assert_close(potential_energy(feet, params), u_ref, rtol=1e-14, what="potential energy")
    fd = fd_jacobian(lambda p: potential_energy(p, params)[:, None], feet)[:, 0]
    assert_close(gravity_force(feet, params), fd, atol=1e-7, rtol=1e-8, what=f"Wg = dU/dp ({case})")


# --------------------------------------------------------------------------------------------
# Inverse dynamics


@pytest.mark.parametrize("case", CASES)
def test_inverse_dynamics_is_consistent(configurations, params, case):
    """f = D a + H v + Wg and the virtual-work balance GV^T tau + f_ground = f."""
    feet = configurations[case]
    v, a = _random_motion(len(feet), seed=13)
    f_ground = np.array([80.0, -40.0, 1200.0])
    dyn = inverse_dynamics(feet, v, a, f_ground, params)
    d = mass_matrix(feet, params)
    expected_f = (
        (d @ a[:, :, None])[..., 0]
        + velocity_product(feet, v, params)
        + gravity_force(feet, params)
    )
    assert_close(dyn.f, expected_f, rtol=1e-12, what=f"f = D a + H v + Wg ({case})")
    assert_close(dyn.Wg, gravity_force(feet, params), rtol=1e-15, what="Wg")
    gv = velocity_model(feet, params).GV
    balance = (np.swapaxes(gv, 1, 2) @ dyn.tau[:, :, None])[..., 0] + f_ground
    assert_close(balance, dyn.f, rtol=1e-11, what=f"GV^T tau + f_ground = f ({case})")
    assert_close(dyn.lengths, inverse_kinematics(feet, params).lengths, atol=0.0, what="lengths")
    assert_close(dyn.ldot, (gv @ v[:, :, None])[..., 0], rtol=1e-13, what="ldot")


def test_power_balance_along_a_trajectory(params):
    """sum_j tau_j l_dot_j + f_ground . v = d(T + U)/dt along a smooth analytic foot path."""
    amp = np.array([0.12, 0.08, 0.10])  # [m]
    freq = np.array([1.1, 1.7, 2.3]) * 2 * np.pi  # [rad/s]
    phase = np.array([0.3, 1.1, -0.4])

    def path(t):
        t = np.asarray(t)[:, None]
        arg = freq * t + phase
        return NOMINAL + amp * np.sin(arg), amp * freq * np.cos(arg), -amp * freq**2 * np.sin(arg)

    t = np.linspace(0.0, 2.0, 401)
    p, v, a = path(t)
    f_ground = np.array([150.0, -90.0, 1200.0])  # constant: its potential is -f_ground . p
    dyn = inverse_dynamics(p, v, a, f_ground, params)
    power = (dyn.tau * dyn.ldot).sum(axis=1) + v @ f_ground
    dt = 1e-4  # fourth-order central difference in time

    def energy(t):
        p, v, _ = path(t)
        return kinetic_energy(p, v, params) + potential_energy(p, params)

    d_energy = (
        8 * (energy(t + dt) - energy(t - dt)) - (energy(t + 2 * dt) - energy(t - 2 * dt))
    ) / (12 * dt)
    assert np.abs(dyn.tau * dyn.ldot).sum(axis=1).max() > 500.0  # the cylinders do real work
    assert_close(power, d_energy, rtol=1e-10, what="power balance")


def test_single_sample_and_broadcast_inputs(params):
    dyn = inverse_dynamics(NOMINAL, [0.1, 0.0, 0.2], [0.0, 1.0, 0.0], [0.0, 0.0, 1200.0], params)
    assert dyn.tau.shape == (1, 3)
    many = inverse_dynamics(
        np.tile(NOMINAL, (4, 1)), [0.1, 0.0, 0.2], [0.0, 1.0, 0.0], None, params
    )
    static = inverse_dynamics(np.tile(NOMINAL, (4, 1)), np.zeros(3), np.zeros(3), None, params)
    assert many.tau.shape == (4, 3)
    assert_close(
        static.f, np.tile(gravity_force(NOMINAL, params), (4, 1)), rtol=1e-15, what="static f = Wg"
    )


# --------------------------------------------------------------------------------------------
# Bad input and singularities


def test_bad_input_raises(params):
    feet = random_reachable_feet(3, seed=2, params=params)
    with pytest.raises(WorkspaceError, match="not finite"):
        velocity_model(np.array([[0.0, np.nan, -0.8]]), params)
    with pytest.raises(WorkspaceError, match="expected shape"):
        mass_matrix(np.zeros((3, 2)), params)
    with pytest.raises(WorkspaceError, match="outside the workspace"):
        inverse_dynamics([0.0, 0.0, -1.2], np.zeros(3), np.zeros(3), None, params)
    with pytest.raises(WorkspaceError, match="theta"):
        gravity_force([0.0, 0.0, -0.2], params)  # leg folded beyond theta_max
    with pytest.raises(LegPinError, match=r"foot velocity v: expected shape \(3,\) or \(3, 3\)"):
        inverse_dynamics(feet, np.zeros((2, 3)), np.zeros(3), None, params)
    bad_a = np.zeros((3, 3))
    bad_a[1, 2] = np.inf
    with pytest.raises(LegPinError, match="foot acceleration a: sample 1 is not finite"):
        inverse_dynamics(feet, np.zeros(3), bad_a, None, params)
    with pytest.raises(LegPinError, match="ground force"):
        inverse_dynamics(feet, np.zeros(3), np.zeros(3), [0.0, 0.0], params)
    with pytest.raises(LegPinError, match="foot velocity v: sample 0"):
        kinetic_energy(feet, [np.nan, 0.0, 0.0], params)


def test_stretched_pantograph_is_singular(params):
    """theta -> 0 is a true singularity (the foot cannot move radially outward)."""
    wide = params.replace(limits__theta_min=1e-9)
    foot = pose_from_angles(1e-7, 0.0, 0.0, wide).foot
    for call in (
        lambda: velocity_model(foot, wide),
        lambda: mass_matrix(foot, wide),
        lambda: inverse_dynamics(foot, np.zeros(3), np.zeros(3), None, wide),
    ):
        with pytest.raises(SingularityError, match=r"sample 0.*sin\(theta\)"):
            call()
    # Just above the threshold the model still answers, with Jacobians ~ 1/sin(theta).
    ok = pose_from_angles(100 * SINGULARITY_TOLERANCE, 0.0, 0.0, wide).foot
    assert np.isfinite(velocity_model(ok, wide).G_theta).all()


def test_cylinder_dead_point_is_singular_for_forces_only(params):
    """Lower cylinder at its dead point (O, D, C aligned): GV loses rank, tau is singular."""
    wide = params.replace(limits__stroke_min=0.2)
    g = wide.geometry
    theta, eps = np.radians(50.0), 1e-9
    psi = theta - g.gamma - 0.5 * np.pi + eps  # theta5 = -eps
    feet = np.concatenate(
        [
            random_reachable_feet(2, seed=4, params=params),
            pose_from_angles(theta, psi, 0.0, wide).foot,
        ]
    )
    vm = velocity_model(feet, wide)  # the velocity model itself is regular there
    assert abs(vm.transmission[2, 1]) < SINGULARITY_TOLERANCE
    assert np.abs(vm.GV[2, 1]).max() < 1e-8  # l4_dot = 0 whatever the foot velocity
    with pytest.raises(
        SingularityError, match=r"sample 2.*lower \(CD\) cylinder at its dead point"
    ):
        inverse_dynamics(feet, np.zeros(3), np.zeros(3), None, wide)


def test_leg_axis_on_hip_axis_is_singular(params):
    """cos(psi) -> 0 (leg axis along X): the roll no longer moves the foot."""
    wide = params.replace(limits__stroke_min=0.01, limits__stroke_max=2.0)
    foot = pose_from_angles(np.radians(15.2), 0.5 * np.pi - 1e-8, 0.0, wide).foot
    with pytest.raises(SingularityError, match=r"cos\(psi\)"):
        velocity_model(foot, wide)
