"""Whole-robot inverse dynamics of the trotting quadruped: the fixed trunk reproduces the single
leg, the moving trunk acts as changed gravity, power and momentum balances, loops closed.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest
from helpers import assert_close

from leg_pin.analysis.energy import TrotSpec, quadrature
from leg_pin.dynamics.pinocchio import LegDynamics
from leg_pin.errors import LegPinError, TrotError, WorkspaceError
from leg_pin.model.quadruped import quadruped_from_parameters
from leg_pin.model.quadruped_description import (
    LEG_NAMES,
    MIRROR_Y,
    is_mirrored,
    load_quadruped_parameters,
)
from leg_pin.motion.gait import foot_trajectory
from leg_pin.quadruped.clearance import ClearanceError
from leg_pin.quadruped.dynamics import QuadrupedDynamics, QuadrupedMotionError, peak_forces
from leg_pin.quadruped.trot import mirrored_trajectory, peak_instants, trot_motion

STRAIGHT = TrotSpec("straight", 0.6, 0.10)


LATERAL = TrotSpec("lateral", 0.15, 0.05)


_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@pytest.fixture(scope="module")
def dyn():
    return QuadrupedDynamics()


@pytest.fixture(scope="module")
def single():
    """The single leg's analysis model, loaded from its own URDF (independent of the
    quadruped's)."""
    return LegDynamics()


def instants(trot: TrotSpec, count: int = 96) -> tuple[np.ndarray, np.ndarray]:
    """Quadrature nodes (never on a switch) plus the peak instants' switch states, both sides."""
    t, _ = quadrature(trot.gait(), 8 * (count // 8))
    tp, left = peak_instants(trot, 8)
    return np.concatenate([t, tp]), np.concatenate([np.zeros(t.shape, dtype=bool), left])


@pytest.mark.parametrize("trot", [STRAIGHT, LATERAL], ids=["straight", "lateral"])
def test_fixed_trunk_reproduces_the_single_leg(dyn, single, trot):
    t, left = instants(trot)
    motion = trot_motion(trot, t, trunk="fixed", left_limit=left)
    result = dyn.inverse_dynamics(motion)
    for k, leg in enumerate(LEG_NAMES):
        # a right leg is the single leg on the mirrored path S p (S v, S a, S F)
        ref = mirrored_trajectory(leg, motion.feet[leg])
        expected = single.inverse_dynamics(ref.p, ref.v, ref.a, ref.f_ground)
        assert_close(
            result.tau[:, k], expected.tau, rtol=1e-9, what=f"{leg} cylinder forces, trunk fixed"
        )
        assert_close(
            result.ldot[:, k], expected.ldot, rtol=1e-9, what=f"{leg} cylinder rates, trunk fixed"
        )


def test_mirrored_leg_in_lateral_walking_is_the_left_leg_run_backwards(dyn, single):
    """The right leg walks path p with the single leg's forces on S p. For this gait S p is p run
    backwards in time (tau' = T0 - tau in swing, 2 T0 + Ts - tau in stance): same forces, reversed
    rates, hence the same peaks and energies; at the same instant the forces differ."""
    trot = LATERAL
    spec = trot.gait()
    t0, period = spec.swing_s, spec.period_s
    tau = np.concatenate(
        [np.linspace(0.01, t0 - 0.01, 30), np.linspace(t0 + 0.01, period - 0.01, 30)]
    )
    motion = trot_motion(trot, tau, trunk="fixed")  # pair 0 (lf, rh) cycle time = tau
    result = dyn.inverse_dynamics(motion)
    reversed_tau = np.where(tau < t0, t0 - tau, 2 * t0 + spec.stance_s - tau)
    back = foot_trajectory(spec, reversed_tau)
    assert_close(back.p, motion.feet["rh"].p @ MIRROR_Y, atol=1e-12, what="S p(tau) = p(tau')")
    expected = single.inverse_dynamics(back.p, back.v, back.a, back.f_ground)
    rh = result.leg("rh")
    assert_close(
        result.tau[:, rh],
        expected.tau,
        rtol=1e-9,
        what="rh forces = single leg at the reversed instant",
    )
    assert_close(
        result.ldot[:, rh],
        -expected.ldot,
        rtol=1e-9,
        what="rh rates = minus the reversed instant's",
    )
    rh_foot = motion.feet["rh"]
    same_instant = single.inverse_dynamics(rh_foot.p, rh_foot.v, rh_foot.a, rh_foot.f_ground)
    swing_diff = np.abs(result.tau[:, rh, 2] - same_instant.tau[:, 2]).max()
    assert swing_diff > 0.05 * np.abs(same_instant.tau[:, 2]).max(), (
        "the mirror changes the swing force"
    )


def test_trunk_translation_acts_on_the_legs_as_changed_gravity(dyn, single):
    """A trunk translating with acceleration a0 gives each leg the single leg's forces under gravity
    g - a0 (expressed in the single leg's frame: mirrored for the right legs)."""
    trot = STRAIGHT
    t, _ = quadrature(trot.gait(), 48)
    base = trot_motion(trot, t, trunk="fixed")
    n = len(t)
    a0 = np.array([2.0, -1.5, 3.0])
    motion = dataclasses.replace(
        base,
        trunk_velocity_m_s=np.tile([0.7, 0.2, -0.1], (n, 1)),
        trunk_acceleration_m_s2=np.tile(a0, (n, 1)),
    )
    result = dyn.inverse_dynamics(motion)
    g = np.array([0.0, 0.0, -9.81])
    for k, leg in enumerate(LEG_NAMES):
        ref = mirrored_trajectory(leg, motion.feet[leg])
        traj = single.joint_trajectory(ref.p, ref.v, ref.a)
        model = pin.Model(single.model)
        s = MIRROR_Y if is_mirrored(leg) else np.eye(3)
        model.gravity = pin.Motion(s @ (g - a0), np.zeros(3))
        data = model.createData()
        b = np.array(
            [pin.rnea(model, data, traj.q[i], traj.qdot[i], traj.qddot[i]) for i in range(n)]
        )
        b -= (ref.f_ground[:, None, :] @ traj.foot_jacobian)[:, 0]
        gv = traj.z_map[:, single.idx_v]
        zb = (b[:, None, :] @ traj.z_map)[:, 0]
        expected = np.linalg.solve(np.swapaxes(gv, 1, 2), zb[:, :, None])[:, :, 0]
        assert_close(
            result.tau[:, k], expected, rtol=1e-9, what=f"{leg} forces under gravity g - a_trunk"
        )
    fixed = dyn.inverse_dynamics(base)
    assert np.abs(result.tau - fixed.tau).max() > 10.0, (
        "the trunk's acceleration must change the forces"
    )


@pytest.mark.parametrize("trunk", ["moving", "fixed"])
def test_power_balance_of_the_whole_robot(dyn, trunk):
    """sum tau l_dot + W . V_trunk + sum F . v_foot = d(T + U)/dt of the whole robot."""
    trot = TrotSpec("lateral", 0.2, 0.08)
    t, _ = quadrature(trot.gait(), 40)
    h = 1e-5
    model = dyn.model
    data = model.createData()

    def energy(result):
        return np.array(
            [
                pin.computeKineticEnergy(model, data, q, v)
                + pin.computePotentialEnergy(model, data, q)
                for q, v in zip(result.q, result.v, strict=True)
            ]
        )

    res = dyn.inverse_dynamics(trot_motion(trot, t, trunk=trunk))
    e_plus = energy(dyn.inverse_dynamics(trot_motion(trot, t + h, trunk=trunk)))
    e_minus = energy(dyn.inverse_dynamics(trot_motion(trot, t - h, trunk=trunk)))
    de_dt = (e_plus - e_minus) / (2 * h)
    feet = np.empty((len(t), 4, 3))
    for i in range(len(t)):
        pin.forwardKinematics(model, data, res.q[i], res.v[i])
        for k, leg in enumerate(LEG_NAMES):
            feet[i, k] = pin.getFrameVelocity(
                model, data, dyn.robot.foot_frame_ids[leg], _LWA
            ).linear
    power = (
        res.power.sum(axis=(1, 2))
        + np.einsum("ni,ni->n", res.base_wrench[:, :3], res.v[:, :3])
        + np.einsum("nki,nki->n", res.ground_force, feet)
    )
    assert_close(power, de_dt, rtol=1e-6, what=f"power balance ({trunk} trunk)")


def test_base_wrench_is_the_newton_euler_imbalance(dyn):
    trot = STRAIGHT
    t, _ = quadrature(trot.gait(), 32)
    res = dyn.inverse_dynamics(trot_motion(trot, t))
    model, data = dyn.model, dyn.model.createData()
    g = np.array([0.0, 0.0, -9.81])
    for i in range(len(t)):
        q, v, a = res.q[i], res.v[i], res.a[i]
        com = pin.centerOfMass(model, data, q, v, a)
        mass = data.mass[0]
        pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a)
        pin.framesForwardKinematics(model, data, q)
        feet = np.array([data.oMf[dyn.robot.foot_frame_ids[leg]].translation for leg in LEG_NAMES])
        f = res.ground_force[i]
        force = mass * data.acom[0] - mass * g - f.sum(axis=0)
        moment_com = data.dhg.angular - np.cross(feet - com, f).sum(axis=0)
        moment_origin = moment_com + np.cross(com - q[:3], force)
        assert_close(
            res.base_wrench[i, :3],
            force,
            atol=1e-8,
            rtol=1e-10,
            what=f"unbalanced force, sample {i}",
        )
        assert_close(
            res.base_wrench[i, 3:],
            moment_origin,
            atol=1e-8,
            rtol=1e-10,
            what=f"unbalanced moment {i}",
        )
        # the foot-force term uses the single leg's Jacobians; Pinocchio's whole-model ones agree
        pin.computeJointJacobians(model, data, q)
        jt_f = sum(
            f[k] @ pin.getFrameJacobian(model, data, dyn.robot.foot_frame_ids[leg], _LWA)[:3]
            for k, leg in enumerate(LEG_NAMES)
        )
        assert_close(
            res.base_wrench[i], (res.rnea[i] - jt_f)[:6], rtol=1e-12, what="free-flyer rows"
        )


@pytest.mark.parametrize("trot", [STRAIGHT, LATERAL], ids=["straight", "lateral"])
def test_whole_robot_trajectory_closes_every_loop_and_stance_feet_do_not_slip(dyn, trot):
    t, left = instants(trot, 24)
    res = dyn.inverse_dynamics(trot_motion(trot, t, left_limit=left))
    model, data = dyn.model, dyn.model.createData()
    stance = res.motion.stance()
    pairs = [(model.getFrameId(a), model.getFrameId(b)) for a, b in dyn.robot.loop_frames]
    assert len(pairs) == 24
    for i in range(len(t)):
        pin.forwardKinematics(model, data, res.q[i], res.v[i], res.a[i])
        pin.updateFramePlacements(model, data)
        for fa, fb in pairs:
            what = f"loop {model.frames[fa].name}, sample {i}"
            assert_close(
                data.oMf[fa].translation,
                data.oMf[fb].translation,
                atol=1e-12,
                what=what + " position",
            )
            va = pin.getFrameVelocity(model, data, fa, _LWA).linear
            vb = pin.getFrameVelocity(model, data, fb, _LWA).linear
            assert_close(va, vb, atol=1e-11, what=what + " velocity")
            aa = pin.getFrameClassicalAcceleration(model, data, fa, _LWA).linear
            ab = pin.getFrameClassicalAcceleration(model, data, fb, _LWA).linear
            assert_close(aa, ab, atol=1e-9, what=what + " acceleration")
        for k, leg in enumerate(LEG_NAMES):
            fid = dyn.robot.foot_frame_ids[leg]
            if stance[i, k]:
                foot_v = pin.getFrameVelocity(model, data, fid, _LWA).linear
                assert_close(
                    foot_v, np.zeros(3), atol=1e-12, what=f"{leg} stance foot velocity, sample {i}"
                )
                assert_close(
                    data.oMf[fid].translation[2],
                    0.0,
                    atol=1e-12,
                    what=f"{leg} stance foot on the ground",
                )


def test_bad_input(dyn):
    trot = STRAIGHT
    motion = trot_motion(trot, np.linspace(0.1, 0.4, 4))
    velocity = motion.trunk_velocity_m_s.copy()
    velocity[2, 0] = np.nan
    with pytest.raises(
        QuadrupedMotionError, match=r"trunk velocity \[m/s\]: sample 2 is not finite"
    ):
        dyn.inverse_dynamics(dataclasses.replace(motion, trunk_velocity_m_s=velocity))
    accel = motion.trunk_acceleration_m_s2.copy()
    accel[1, 2] = np.inf
    with pytest.raises(QuadrupedMotionError, match=r"trunk acceleration \[m/s\^2\]: sample 1"):
        dyn.inverse_dynamics(dataclasses.replace(motion, trunk_acceleration_m_s2=accel))
    feet = dict(motion.feet)
    feet["xx"] = feet.pop("rh")
    with pytest.raises(
        QuadrupedMotionError, match=r"unknown leg\(s\) \['xx'\], missing leg\(s\) \['rh'\]"
    ):
        dyn.inverse_dynamics(dataclasses.replace(motion, feet=feet))
    with pytest.raises(LegPinError, match="unknown leg name 'xx'"):
        dyn.inverse_dynamics(motion).leg("xx")
    with pytest.raises(TrotError, match=r"step length lambda \(step_m\) must be finite, got nan"):
        TrotSpec("straight", float("nan"), 0.1)
    with pytest.raises(TrotError, match=r"walking period T \(period_s\) must be finite"):
        TrotSpec("straight", 0.3, 0.1, period_s=float("inf"))
    with pytest.raises(WorkspaceError, match=r"^lf leg: gait trajectory leaves the workspace"):
        peak_forces(TrotSpec("straight", 2.0, 0.1), dyn, peak_samples=20)
    params = load_quadruped_parameters()
    crowded = dataclasses.replace(params, hip_x=0.15)
    with pytest.raises(
        ClearanceError, match=r"hips at \(\+-0.15, \+-0.25, 0\) m: lf leg_frame and lh leg_frame"
    ):
        QuadrupedDynamics(quadruped_from_parameters(crowded))
    wide = dataclasses.replace(params, trunk_size=(1.2, 0.6, 0.25))
    with pytest.raises(ClearanceError, match=r"lf leg_frame enters the trunk by 0.0500 m"):
        QuadrupedDynamics(quadruped_from_parameters(wide))
