"""HyQ serial-leg baseline: file lookup, kinematics, inverse dynamics, power balance, comparison."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest
from helpers import assert_close

from leg_pin.baselines import hyq
from leg_pin.errors import LegPinError, ModelFileError, ParameterError, WorkspaceError
from leg_pin.motion.gait import foot_trajectory, gait_trajectory
from leg_pin.motion.trot import TrotSpec


@pytest.fixture(scope="module")
def lf():
    return hyq.load_hyq_leg("lf")


def random_configurations(leg, n, seed, margin=1e-3):
    rng = np.random.default_rng(seed)
    return rng.uniform(leg.lower_rad + margin, leg.upper_rad - margin, size=(n, 3))


def dense_mass_matrix(model, data, q):
    M = pin.crba(model, data, q)
    return np.triu(M) + np.triu(M, 1).T


def ground_force_as_fext(leg, q, f_world):
    """The force of the ground on the foot as the joint-frame spatial forces ``pin.rnea`` takes."""
    model, data = leg.model, leg.data
    pin.framesForwardKinematics(model, data, q)
    fext = pin.StdVec_Force()
    for _ in range(model.njoints):
        fext.append(pin.Force.Zero())
    parent = model.frames[leg.foot_frame_id].parentJoint
    at_foot = pin.SE3(np.eye(3), data.oMf[leg.foot_frame_id].translation)
    fext[parent] = (data.oMi[parent].inverse() * at_foot).act(pin.Force(f_world, np.zeros(3)))
    return fext


# ---------------------------------------------------------------------------------------------
# Finding and loading the file


def test_urdf_found_in_installed_package():
    path = hyq.find_hyq_urdf()
    assert path.name == hyq.HYQ_URDF_NAME and path.is_file()
    assert "hyq_description" in path.parts
    # package_dirs for the meshes: the folder holding
    # example-robot-data/robots/hyq_description/meshes
    assert (
        hyq.hyq_package_dir(path) / "example-robot-data" / "robots" / "hyq_description" / "meshes"
    ).is_dir()


def test_folder_override_is_accepted():
    path = hyq.find_hyq_urdf()
    assert hyq.find_hyq_urdf(path.parent) == path


def test_missing_override_names_where_it_looked(tmp_path):
    missing = tmp_path / "nowhere" / "hyq_no_sensors.urdf"
    with pytest.raises(ModelFileError) as info:
        hyq.load_hyq_leg("lf", urdf_path=missing)
    assert str(missing) in str(info.value) and "not a file" in str(info.value)


def test_missing_env_override_names_variable_and_path(tmp_path, monkeypatch):
    monkeypatch.setenv(hyq.HYQ_URDF_ENV, str(tmp_path))  # a folder without the file
    with pytest.raises(ModelFileError) as info:
        hyq.find_hyq_urdf()
    assert hyq.HYQ_URDF_ENV in str(info.value) and str(tmp_path / hyq.HYQ_URDF_NAME) in str(
        info.value
    )


def test_search_lists_every_place(tmp_path, monkeypatch):
    monkeypatch.delenv(hyq.HYQ_URDF_ENV, raising=False)
    roots = [tmp_path / "a", tmp_path / "b"]
    with pytest.raises(ModelFileError) as info:
        hyq.find_hyq_urdf(search_roots=roots)
    for root in roots:
        assert str(root / "cmeel.prefix" / "share" / "example-robot-data") in str(info.value)


def test_model_structure(lf):
    assert lf.model.nq == lf.model.nv == 3
    assert lf.joint_names == ("lf_haa_joint", "lf_hfe_joint", "lf_kfe_joint")
    assert [lf.model.names[j] for j in range(1, 4)] == list(lf.joint_names)
    assert lf.foot_frame == "lf_foot"
    assert_close(lf.mass_kg, 2.93 + 2.638 + 0.881 + 1e-6, rtol=1e-12, what="leg mass [kg]")
    # Hip frame at the HAA joint of the URDF (trunk fixed at the world origin).
    assert_close(
        lf.hip_placement.translation, [0.3735, 0.207, 0.0], atol=1e-15, what="HAA origin [m]"
    )
    # Nominal depth: knee at mid KFE range, foot right below the hip: 0.08 + |thigh + shank|.
    flex = 0.5 * (0.349065850399 + 2.44346095279)
    assert_close(lf.knee_flexion_rad, flex, atol=1e-11, what="nominal knee flexion [rad]")
    expected = 0.08 + np.sqrt(0.35**2 + 0.346**2 + 2 * 0.35 * 0.346 * np.cos(flex))
    assert_close(lf.nominal_height_m, expected, atol=1e-10, what="nominal depth [m]")
    q = hyq.hyq_inverse_kinematics(lf, lf.nominal_foot_m)[0]
    assert_close(abs(q[2]), flex, atol=1e-9, what="knee at the nominal point [rad]")


def test_bad_leg_and_knee_flexion():
    with pytest.raises(LegPinError, match="unknown HyQ leg 'xx'"):
        hyq.load_hyq_leg("xx")
    with pytest.raises(ParameterError, match="outside HyQ's KFE range"):
        hyq.load_hyq_leg("lf", knee_flexion_rad=0.1)


# ---------------------------------------------------------------------------------------------
# Kinematics


@pytest.mark.parametrize("name", hyq.LEG_NAMES)
def test_ik_round_trip_every_leg(name):
    leg = hyq.load_hyq_leg(name)
    q = random_configurations(leg, 200, seed=11)
    foot = hyq.foot_position(leg, q)  # Pinocchio's forward kinematics
    q_ik = hyq.hyq_inverse_kinematics(leg, foot)
    assert_close(hyq.foot_position(leg, q_ik), foot, atol=1e-10, what=f"{name} foot after IK [m]")
    # Inside the joint limits the solution is unique: the IK recovers the configuration.
    assert_close(q_ik, q, atol=1e-8, what=f"{name} joint angles [rad]")
    assert ((q_ik >= leg.lower_rad) & (q_ik <= leg.upper_rad)).all()


def test_closed_form_forward_matches_pinocchio(lf):
    from leg_pin.baselines.hyq._kinematics import forward

    q = random_configurations(lf, 100, seed=3)
    assert_close(
        forward(lf.geometry, q), hyq.foot_position(lf, q), atol=1e-10, what="closed-form FK [m]"
    )


def test_out_of_reach_names_the_limit(lf):
    with pytest.raises(
        WorkspaceError, match=r"KFE limits .* allow \[0.238\d*, 0.685\d*\] m"
    ) as info:
        hyq.hyq_inverse_kinematics(lf, [[0.0, 0.0, -0.6], [0.0, 0.0, -0.77], [0.0, 0.0, -0.9]])
    assert (
        info.value.sample == 1
        and info.value.limit == "KFE limit"
        and "2 of 3 samples" in str(info.value)
    )
    with pytest.raises(WorkspaceError, match=r"outside the links' reach \[0.004, 0.696\] m"):
        hyq.hyq_inverse_kinematics(lf, [0.0, 0.0, -0.9])
    spec = hyq.hyq_spec(lf, TrotSpec("straight", 0.9, 0.10).gait())
    with pytest.raises(
        WorkspaceError,
        match=r"straight gait, step 0.9 m.* at t = 0 s \(swing phase, sample 0 of 401\)",
    ):
        hyq.gait_dynamics(lf, spec, 401)
    spec = hyq.hyq_spec(lf, TrotSpec("straight", 0.85, 0.10).gait())
    with pytest.raises(
        WorkspaceError, match=r"t = .* s \(swing phase.*HFE = .* outside \[-0.872665, 1.22173\] rad"
    ) as info:
        hyq.gait_dynamics(lf, spec, 401)
    assert (
        info.value.limit == "HFE limit" and 0.0 < info.value.time_s < 0.25
    )  # lifting behind the hip
    step, limit = hyq.max_step(lf, spec)
    assert 0.8 < step < 0.9 and limit == "HFE limit"
    hyq.gait_dynamics(lf, dataclasses.replace(spec, step_m=step - 1e-3), 401)  # just inside: walks
    with pytest.raises(WorkspaceError):
        hyq.gait_dynamics(lf, dataclasses.replace(spec, step_m=step + 1e-3), 401)


def test_non_finite_input_is_rejected(lf):
    with pytest.raises(LegPinError, match="not finite"):
        hyq.hyq_inverse_kinematics(lf, [0.0, np.nan, -0.6])


GAITS = [("straight", 0.6, 0.10), ("lateral", 0.2, 0.05)]


def interior_instants(spec, n, seed, gap=2e-3):
    """Seeded instants of one period at least ``gap`` s away from the gait's phase joins
    (acceleration jumps)."""
    rng = np.random.default_rng(seed)
    joins = np.array([0.0, 0.5, 1.0, 1.5, 2.0]) * spec.swing_s  # T0 = Ts here
    t = rng.uniform(0.0, spec.period_s, 4 * n)
    t = t[np.abs(t[:, None] - joins[None, :]).min(axis=1) > gap]
    return np.sort(t[:n])


@pytest.mark.parametrize("direction,step,lift", GAITS)
def test_joint_motion_reproduces_foot_motion(lf, direction, step, lift):
    spec = hyq.hyq_spec(lf, TrotSpec(direction, step, lift).gait())
    traj = gait_trajectory(spec, 201)
    motion = hyq.joint_motion(lf, traj.p, traj.v, traj.a)
    assert_close(hyq.foot_position(lf, motion.q), traj.p, atol=1e-10, what="foot position [m]")
    v, a = np.empty_like(traj.v), np.empty_like(traj.a)
    for i in range(len(traj)):
        pin.forwardKinematics(lf.model, lf.data, motion.q[i], motion.qd[i], motion.qdd[i])
        v[i] = pin.getFrameVelocity(
            lf.model, lf.data, lf.foot_frame_id, pin.LOCAL_WORLD_ALIGNED
        ).linear
        a[i] = pin.getFrameClassicalAcceleration(
            lf.model, lf.data, lf.foot_frame_id, pin.LOCAL_WORLD_ALIGNED
        ).linear
    assert_close(v, traj.v, rtol=1e-10, what="J q_dot vs foot velocity [m/s]")
    assert_close(a, traj.a, rtol=1e-9, what="classical foot acceleration vs a [m/s^2]")

    # Time derivatives of q(t) itself (central differences, h = 1e-5 s, away from the gait's
    # acceleration jumps).
    t = interior_instants(spec, 20, seed=5)
    h = 1e-5
    q = [hyq.hyq_inverse_kinematics(lf, foot_trajectory(spec, t + s * h).p) for s in (-1, 0, 1)]
    here = foot_trajectory(spec, t)
    motion = hyq.joint_motion(lf, here.p, here.v, here.a)
    assert_close((q[2] - q[0]) / (2 * h), motion.qd, rtol=1e-7, what="q_dot vs dq/dt [rad/s]")
    assert_close(
        (q[2] - 2 * q[1] + q[0]) / h**2, motion.qdd, rtol=1e-3, what="q_ddot vs d2q/dt2 [rad/s^2]"
    )


def test_foot_jacobian_matches_finite_differences(lf):
    from leg_pin.baselines.hyq.leg import _foot_jacobians

    q = random_configurations(lf, 10, seed=9)
    J, _ = _foot_jacobians(lf, q)
    h = 1e-6
    fd = np.stack(
        [
            (hyq.foot_position(lf, q + h * e) - hyq.foot_position(lf, q - h * e)) / (2 * h)
            for e in np.eye(3)
        ],
        axis=-1,
    )
    assert_close(J, fd, rtol=1e-8, what="foot Jacobian [m/rad]")


# ---------------------------------------------------------------------------------------------
# Dynamics


def test_rnea_torques_equal_independent_inverse_dynamics(lf):
    rng = np.random.default_rng(21)
    q = random_configurations(lf, 30, seed=21)
    qd = rng.normal(0.0, 3.0, q.shape)
    qdd = rng.normal(0.0, 30.0, q.shape)
    f = rng.normal(0.0, 600.0, q.shape) + [0.0, 0.0, 1200.0]
    model, data = lf.model, lf.data
    free = np.empty_like(q)
    contact = np.empty_like(q)
    for i in range(len(q)):
        M = dense_mass_matrix(model, data, q[i])
        C = pin.computeCoriolisMatrix(model, data, q[i], qd[i])
        g = pin.computeGeneralizedGravity(model, data, q[i])
        free[i] = M @ qdd[i] + C @ qd[i] + g
        # -J^T F through the external-force input of the RNEA (another code path than the Jacobian).
        contact[i] = (
            pin.rnea(
                model, data, q[i], np.zeros(3), np.zeros(3), ground_force_as_fext(lf, q[i], f[i])
            )
            - g
        )
    tau_free = hyq.hyq_inverse_dynamics(lf, q, qd, qdd)
    tau = hyq.hyq_inverse_dynamics(lf, q, qd, qdd, f)
    assert_close(tau_free, free, rtol=1e-9, what="rnea vs M q_ddot + C q_dot + g [N m]")
    assert_close(tau, free + contact, rtol=1e-9, what="rnea - J^T F vs independent [N m]")


def test_gait_torques_match_independent_dynamics(lf):
    spec = hyq.hyq_spec(lf, TrotSpec("straight", 0.6, 0.10).gait())
    run = hyq.gait_dynamics(lf, spec, 101)
    m = run.motion
    ref = np.empty_like(run.tau)
    for i in range(len(ref)):
        M = dense_mass_matrix(lf.model, lf.data, m.q[i])
        C = pin.computeCoriolisMatrix(lf.model, lf.data, m.q[i], m.qd[i])
        fext = ground_force_as_fext(lf, m.q[i], run.trajectory.f_ground[i])
        # rnea at rest with the ground force as an external force: g(q) - J^T F (no Jacobian
        # involved).
        ref[i] = (
            M @ m.qdd[i]
            + C @ m.qd[i]
            + pin.rnea(lf.model, lf.data, m.q[i], np.zeros(3), np.zeros(3), fext)
        )
    assert_close(run.tau, ref, rtol=1e-9, what="gait torques [N m]")
    assert_close(run.power_w, run.tau * m.qd, rtol=1e-15, what="joint power [W]")


def mechanical_energy(leg, q, qd):
    return np.array(
        [
            pin.computeKineticEnergy(leg.model, leg.data, q[i], qd[i])
            + pin.computePotentialEnergy(leg.model, leg.data, q[i])
            for i in range(len(q))
        ]
    )


@pytest.mark.parametrize("direction,step,lift", GAITS)
def test_power_balance_along_gait(lf, direction, step, lift):
    """sum_j tau_j q_dot_j + F . v = d(T + U)/dt (T, U from Pinocchio's energy functions, not the
    RNEA)."""
    spec = hyq.hyq_spec(lf, TrotSpec(direction, step, lift).gait())
    t = interior_instants(spec, 40, seed=8)
    here = hyq.gait_dynamics(lf, foot_trajectory(spec, t))
    h = 1e-5
    energy = []
    for s in (-1, 1):
        traj = foot_trajectory(spec, t + s * h)
        m = hyq.joint_motion(lf, traj.p, traj.v, traj.a)
        energy.append(mechanical_energy(lf, m.q, m.qd))
    de_dt = (energy[1] - energy[0]) / (2 * h)
    power = here.power_w.sum(axis=1) + np.einsum(
        "ni,ni->n", here.trajectory.f_ground, here.trajectory.v
    )
    # Central difference, h = 1e-5 s: truncation h^2/6 E''' plus rounding 1e-16 E/h; measured <=
    # 3e-7 W here, against joint powers of 60-850 W.
    assert_close(power, de_dt, atol=1e-5, what="power balance [W]")
    assert np.abs(here.power_w).max() > 10.0  # a real test: the joints do work along this gait


def test_signed_energy_of_a_cycle_vanishes(lf):
    """Over a period the actuators' net work equals the ground's (0 for a vertical force on a level
    stance path); the trapezoidal rule sees the acceleration jumps at mid-swing/mid-stance, so the
    residual is O(dt)."""
    spec = hyq.hyq_spec(lf, TrotSpec("straight", 0.6, 0.10).gait())
    net, gross = [], []
    for samples in (1001, 2001):
        run = hyq.gait_dynamics(lf, spec, samples)
        args = dict(distance_m=0.6, names=lf.joint_names, effort_unit="N m", rate_unit="rad/s")
        net.append(
            hyq.actuator_summary(
                run.trajectory.t, run.tau, run.motion.qd, signed=True, **args
            ).energy_j
        )
        gross.append(
            hyq.actuator_summary(run.trajectory.t, run.tau, run.motion.qd, **args).energy_j
        )
    assert abs(net[1]) < 1e-4 * gross[1]
    assert_close(net[1] / net[0], 0.5, atol=0.01, what="O(dt) convergence of the net work")


# ---------------------------------------------------------------------------------------------
# Summary and comparison


def test_actuator_summary_by_hand():
    t = np.linspace(0.0, 1.0, 11)
    effort = np.tile([2.0, -3.0, 0.0], (11, 1))
    rate = np.tile([1.0, 1.0, 5.0], (11, 1))
    s = hyq.actuator_summary(
        t, effort, rate, distance_m=0.5, names=("a", "b", "c"), effort_unit="N", rate_unit="m/s"
    )
    assert_close(s.peak_power_w, [2.0, 3.0, 0.0], atol=1e-15, what="peak power [W]")
    assert_close(s.energy_j, 4 * 5.0, rtol=1e-15, what="PE [J]")  # 4 legs x (2 + 3) W x 1 s
    assert_close(s.eta, 20.0 / (2400.0 * 0.5), rtol=1e-15, what="eta")
    signed = hyq.actuator_summary(
        t,
        effort,
        rate,
        distance_m=0.5,
        names=("a", "b", "c"),
        effort_unit="N",
        rate_unit="m/s",
        signed=True,
    )
    assert_close(signed.energy_j, 4 * -1.0, rtol=1e-15, what="signed PE [J]")
    with pytest.raises(LegPinError, match="distance L1"):
        hyq.actuator_summary(
            t, effort, rate, distance_m=0.0, names="abc", effort_unit="N", rate_unit="m/s"
        )


def test_compare_with_hybrid(lf):
    from leg_pin.dynamics.hand import inverse_dynamics as hybrid_id

    specs = [
        TrotSpec("straight", 0.3, 0.10).gait(),
        TrotSpec("straight", 0.9, 0.10).gait(),
        TrotSpec("lateral", 0.1, 0.05).gait(),
    ]
    rows = hyq.compare_with_hybrid(specs, samples=401, hyq=lf)
    assert [r.spec for r in rows] == specs
    ok, far, lateral = rows
    # Every figure recomputed here from the two models' own outputs.
    run = hyq.gait_dynamics(lf, hyq.hyq_spec(lf, specs[0]), 401)
    pe = 4 * np.trapezoid(np.abs(run.tau * run.motion.qd).sum(axis=1), run.trajectory.t)
    assert_close(ok.hyq.energy_j, pe, rtol=1e-12, what="HyQ PE [J]")
    assert_close(ok.hyq.eta, pe / (2400.0 * 0.3), rtol=1e-12, what="HyQ eta")
    assert_close(
        ok.hyq.peak_effort, np.abs(run.tau).max(axis=0), rtol=1e-15, what="HyQ peak torque [N m]"
    )
    traj = gait_trajectory(specs[0], 401)
    hd = hybrid_id(traj.p, traj.v, traj.a, traj.f_ground)
    pe_hybrid = 4 * np.trapezoid(np.abs(hd.tau * hd.ldot).sum(axis=1), traj.t)
    assert_close(ok.hybrid.eta, pe_hybrid / (2400.0 * 0.3), rtol=1e-12, what="hybrid eta")
    assert ok.hyq.effort_unit == "N m" and ok.hybrid.effort_unit == "N"
    # HyQ cannot walk a 0.9 m step: reported with the limit, the hybrid leg's figures still there.
    assert far.hyq is None and "HFE" in far.hyq_error and 0.8 < far.hyq_max_step_m < 0.9
    assert far.hybrid is not None and far.hybrid_error is None
    assert (
        lateral.hyq.peak_power_w[0] > 0 and lateral.hybrid.peak_power_w[2] > 0
    )  # the roll actuators work
    # Precomputed hybrid arrays give the same rows.
    again = hyq.compare_with_hybrid(specs[:1], samples=401, hyq=lf, hybrid=[(hd.tau, hd.ldot)])
    assert_close(again[0].hybrid.eta, ok.hybrid.eta, rtol=1e-15, what="eta from given arrays")
    text = hyq.comparison_markdown(rows)
    assert text.count("\n| straight") == 2 and "out of reach" in text and "not compared" in text


def test_mirrored_leg_gives_the_same_figures(lf):
    rf = hyq.load_hyq_leg("rf")
    spec = TrotSpec("lateral", 0.2, 0.05).gait()
    left = hyq.compare_with_hybrid([spec], samples=201, hyq=lf)[0].hyq
    # Mirror the left leg's gait in the trunk's XZ plane for the right leg.
    traj = foot_trajectory(hyq.hyq_spec(rf, spec), np.linspace(0.0, 1.0, 201))
    flip = np.array([1.0, -1.0, 1.0])
    traj = dataclasses.replace(traj, p=traj.p * flip, v=traj.v * flip, a=traj.a * flip)
    mirrored = hyq.gait_dynamics(rf, traj)
    right = hyq.actuator_summary(
        traj.t,
        mirrored.tau,
        mirrored.motion.qd,
        distance_m=0.2,
        names=rf.joint_names,
        effort_unit="N m",
        rate_unit="rad/s",
    )
    # The URDF's right legs are mirror images of the left ones except for tiny inertial details (the
    # 1e-6 kg foot links carry the same products of inertia on both sides, a few 1e-5 m
    # centre-of-mass offsets keep their sign): the measured difference is ~3e-8 relative.
    assert_close(right.peak_effort, left.peak_effort, rtol=1e-6, what="mirrored peak torques [N m]")
    assert_close(right.eta, left.eta, rtol=1e-6, what="mirrored eta")
    assert_close(
        right.peak_rate, left.peak_rate, rtol=1e-9, what="mirrored peak joint rates [rad/s]"
    )
