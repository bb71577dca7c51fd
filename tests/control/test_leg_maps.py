"""The controller's foot Jacobians (leg_pin's closed-loop model) against MuJoCo's, by finite
differences."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.control.leg_maps import MIRRORS, LegMaps
from leg_pin.dynamics.hand import velocity_model
from leg_pin.loaders.mujoco import load_mujoco
from leg_pin.model.description import joint_values
from leg_pin.model.kinematics import forward_kinematics
from leg_pin.model.quadruped_description import LEG_NAMES, load_quadruped_parameters

#: Cylinder lengths of the test configurations (upper, lower, swing) [m]: stance and two others.
LENGTHS = np.array([[0.2976, 0.2911, 0.2975], [0.281, 0.305, 0.31], [0.31, 0.28, 0.285]])
#: Central-difference step of the cylinder lengths [m].
STEP_M = 1e-6


@pytest.fixture(scope="module")
def mj():
    return load_mujoco("quadruped")


def _mujoco_foot_hip(mj, params, leg: str, lengths: np.ndarray) -> np.ndarray:
    """MuJoCo's foot point of ``leg`` in its hip frame, the leg set to leg_pin's closed-loop
    configuration."""
    m, d = mj.model, mj.data
    d.qpos[:] = m.qpos0
    pose = forward_kinematics(lengths, params.leg)
    for name, value in joint_values(pose, params.leg).items():
        d.qpos[m.joint(f"{leg}_{name}").qposadr[0]] = value[0]
    gaps = mj.loop_gaps()  # runs mj_kinematics
    assert gaps.max() < 1e-9, f"loops open by {gaps.max():.3e} m"
    hip_world = d.xpos[m.body("trunk").id] + params.hip_position(leg)  # trunk level at qpos0
    return d.xpos[m.body(f"{leg}_foot").id] - hip_world


@pytest.mark.parametrize("leg", ["lf", "rh"])  # one left leg, one mirrored right leg
def test_foot_jacobian_equals_mujoco_finite_differences(mj, leg):
    params = load_quadruped_parameters()
    maps = LegMaps(params)
    k = LEG_NAMES.index(leg)
    for lengths in LENGTHS:
        foot = MIRRORS[k] @ forward_kinematics(lengths, params.leg).foot[0]
        feet = np.tile(foot, (4, 1))
        jacobian = maps.evaluate(feet, 0 * feet, 0 * feet).jacobian[k]
        columns = []
        for j in range(3):
            e = np.zeros(3)
            e[j] = STEP_M
            plus = _mujoco_foot_hip(mj, params, leg, lengths + e)
            minus = _mujoco_foot_hip(mj, params, leg, lengths - e)
            columns.append((plus - minus) / (2 * STEP_M))
        assert_close(
            jacobian, np.stack(columns, axis=1), rtol=1e-6, what=f"{leg} foot Jacobian at {lengths}"
        )
        # and the forward kinematics of the controller puts the foot where MuJoCo does
        state = maps.feet(np.tile(lengths, (4, 1)), np.zeros((4, 3)), np.tile(jacobian, (4, 1, 1)))
        assert_close(
            state.foot_m[k],
            _mujoco_foot_hip(mj, params, leg, lengths),
            atol=1e-9,
            what="foot point",
        )


def test_statics_map_is_the_virtual_work_of_the_velocity_model():
    params = load_quadruped_parameters()
    maps = LegMaps(params)
    feet = np.array(
        [[0.1, 0.02, -0.8], [0.0, -0.03, -0.78], [-0.1, 0.0, -0.82], [0.05, -0.01, -0.8]]
    )
    dyn = maps.evaluate(feet, 0 * feet, 0 * feet)
    # virtual work: tau . l_dot + f . v = 0 for a static foot, l_dot = GV v, so d tau / d f = -GV^-T
    # (mirrored)
    for k in range(4):
        gv = velocity_model(MIRRORS[k] @ feet[k], params.leg).GV[0]
        assert_close(
            dyn.statics[k], -np.linalg.inv(gv).T @ MIRRORS[k], rtol=1e-10, what="d tau / d f"
        )


def _reference_maps(params, feet, velocity, acceleration):
    """The legs' maps from the general hand model (the controller's former path): per leg its motion
    with no ground force and with a 1 kN ground force along each hip-frame axis (the model is affine
    in the ground force), 16 samples in one vectorised call."""
    from leg_pin.dynamics import get_model

    model = get_model("hand", params.leg)
    p, v, a = (np.einsum("kij,kj->ki", MIRRORS, x) for x in (feet, velocity, acceleration))
    unit = np.zeros((4, 4, 3))
    unit[:, 1:, :] = 1000.0 * np.eye(3)
    result = model.inverse_dynamics(
        *(np.repeat(x, 4, axis=0) for x in (p, v, a)), unit.reshape(16, 3)
    )
    tau = result.tau.reshape(4, 4, 3)
    statics = (tau[:, 1:, :] - tau[:, :1, :]).transpose(0, 2, 1) / 1000.0 @ MIRRORS
    return tau[:, 0, :], statics, result.lengths[::4], result.ldot[::4]


def test_compiled_leg_maps_equal_the_general_hand_model_on_random_states():
    from leg_pin.model.kinematics import reachable

    params = load_quadruped_parameters()
    maps = LegMaps(params)
    rng = np.random.default_rng(27)
    checked = 0
    while checked < 50:
        feet = np.array([0.0, 0.0, -0.8]) + rng.uniform(-1, 1, (4, 3)) * [0.3, 0.1, 0.12]
        if not reachable(np.einsum("kij,kj->ki", MIRRORS, feet), params.leg).all():
            continue
        velocity, acceleration = rng.normal(0, 1.0, (4, 3)), rng.normal(0, 20.0, (4, 3))
        dyn = maps.evaluate(feet, velocity, acceleration)
        tau0, statics, lengths, rates = _reference_maps(params, feet, velocity, acceleration)
        scale = max(1.0, float(np.abs(tau0).max()))
        # tau = tau0 + B f: compared under a ground force of a stance's size
        f = rng.normal(0, 3000.0, (4, 3))
        tau_ref = tau0 + np.einsum("kij,kj->ki", statics, f)
        tau = dyn.tau0_n + np.einsum("kij,kj->ki", dyn.statics, f)
        assert np.abs(dyn.tau0_n - tau0).max() <= 1e-12 * scale
        assert np.abs(tau - tau_ref).max() <= 1e-12 * max(scale, float(np.abs(tau_ref).max()))
        assert np.abs(dyn.lengths_m - lengths).max() <= 1e-12
        assert np.abs(dyn.rates_m_s - rates).max() <= 1e-12 * max(1.0, float(np.abs(rates).max()))
        state = maps.feet(lengths, rates, dyn.jacobian)
        assert np.abs(state.foot_m - feet).max() <= 1e-12  # forward kinematics inverts them
        checked += 1


def test_lengths_past_an_end_of_the_stroke_are_read_at_that_end_and_counted():
    maps = LegMaps(load_quadruped_parameters())
    limits = maps.params.limits
    inside = np.full((4, 3), 0.5 * (limits.stroke_min + limits.stroke_max))
    same, count = maps.within_stroke(inside)
    assert same is inside and count == 0
    past = inside.copy()
    past[0, 0], past[3, 2] = limits.stroke_min - 1e-4, limits.stroke_max + 2e-4
    read, count = maps.within_stroke(past)
    assert count == 2 and read[0, 0] == limits.stroke_min and read[3, 2] == limits.stroke_max
    assert np.array_equal(read[1:3], past[1:3]) and past[0, 0] < limits.stroke_min  # not in place
