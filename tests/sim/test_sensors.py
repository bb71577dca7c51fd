"""The simulated sensors (leg_pin.sim.sensors) on the compiled quadruped, and the estimator on them.

The robot stands on the fast model with no force (it sinks slowly: a few steps are enough); the
readings are checked against the free joint's and the cylinder joints' state.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from leg_pin.control.controller import TrotController
from leg_pin.control.estimation import ImuNoise, StateEstimator, rotation_exp
from leg_pin.errors import LegPinValueError
from leg_pin.loaders.mujoco import mujoco_from_parameters
from leg_pin.model.quadruped_description import load_quadruped_parameters
from leg_pin.motion.trot import TrotSpec
from leg_pin.sim._walk_model import WalkModel, quat_to_matrix
from leg_pin.sim.sensors import SensorSuite, measure_sensor_costs_us

mujoco = pytest.importorskip("mujoco")
DT = 1e-3
FLAG = int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
#: The walk beside which the estimators run [s], and their bounds (velocity RMS error [m/s],
#: height drift [m] from 1 s on): perfect sensors, the default noise.
WALK_S = 4
WALK_BOUNDS = ((2e-3, 3e-3), (0.015, 0.01))


def standing(steps: int = 30, actuation: str = "force"):
    """The fast quadruped after ``steps`` 1 ms steps, sensors off (as the walk runs).

    ``"force"``: no force, it sinks; ``"servo"``: from the stance keyframe, on its servos.
    """
    robot = mujoco_from_parameters(None, None, "quadruped", actuation=actuation, model="fast")
    robot.model.opt.disableflags |= FLAG
    if actuation == "servo":
        mujoco.mj_resetDataKeyframe(robot.model, robot.data, robot.model.key("stance").id)
    mujoco.mj_forward(robot.model, robot.data)
    mujoco.mj_step(robot.model, robot.data, nstep=steps)
    return robot.model, robot.data


@pytest.fixture(scope="module")
def robot():
    return standing()


@pytest.mark.parametrize("accelerometer", ["sample", "mean"])
def test_a_perfect_reading_is_the_free_joints_state(accelerometer):
    m, d = standing(29)
    walk = WalkModel(m)
    suite = SensorSuite(m, ImuNoise.none(), accelerometer=accelerometer)
    suite.read(d, 0.029)
    v_before, rot_before = d.qvel[:3].copy(), quat_to_matrix(d.qpos[3:7])
    mujoco.mj_step(m, d)
    rot_step = d.xmat[m.body("trunk").id].reshape(3, 3).copy()  # where the last step began
    reading = suite.read(d, 0.030)
    rot = quat_to_matrix(d.qpos[3:7])
    np.testing.assert_allclose(reading.rotation, rot, atol=1e-12)
    np.testing.assert_allclose(reading.gyro_rad_s, d.qvel[3:6], atol=1e-12)
    np.testing.assert_allclose(reading.lengths_m, d.qpos[walk.qadr], atol=1e-15)
    np.testing.assert_allclose(reading.rates_m_s, d.qvel[walk.dofadr], atol=1e-15)
    g = np.array([0.0, 0.0, -9.81])
    if accelerometer == "sample":  # MuJoCo's accelerometer: the last step's acceleration
        expected = rot_step.T @ (d.qacc[:3] - g)
        tol = 1e-4  # cacc from the new velocity (mj_rnePostConstraint after the step)
    else:  # the period's mean from the velocity change
        expected = (0.5 * (rot + rot_before)).T @ ((d.qvel[:3] - v_before) / DT - g)
        tol = 1e-9
    np.testing.assert_allclose(reading.accel_m_s2, expected, atol=tol)


def test_touch_is_the_normal_force_above_the_threshold(robot):
    m, d = robot
    suite = SensorSuite(m, ImuNoise.none())
    reading = suite.read(d, 0.0)
    forces = suite.touch_forces_n(d)
    np.testing.assert_allclose(forces, WalkModel(m).contact_forces(d)[:, 2], rtol=1e-9, atol=1e-9)
    assert reading.touch.all() and (forces > suite.noise.touch_threshold_n).all()
    high = SensorSuite(m, dataclasses.replace(ImuNoise.none(), touch_threshold_n=1e6))
    assert not high.read(d, 0.0).touch.any()


def test_reading_the_sensors_leaves_the_dynamics_as_they_are():
    (m1, d1), (m2, d2) = standing(5), standing(5)
    suite = SensorSuite(m2)
    for i in range(40):
        mujoco.mj_step(m1, d1)
        mujoco.mj_step(m2, d2)
        suite.read(d2, i * DT)
    np.testing.assert_array_equal(d1.qpos, d2.qpos)
    np.testing.assert_array_equal(d1.qvel, d2.qvel)
    assert m2.opt.disableflags & FLAG  # left as the walk set it


@pytest.mark.parametrize("latency_s", [0.0, 1e-3, 3e-3])
def test_the_latency_delays_by_whole_control_steps(latency_s):
    m, d = standing(5)
    suite = SensorSuite(m, ImuNoise.none(latency_s=latency_s))
    exact, delivered = [], []
    for i in range(12):
        mujoco.mj_step(m, d)
        delivered.append(suite.read(d, i * DT))
        exact.append(d.qpos[WalkModel(m).qadr].copy())
    shift = round(latency_s / DT)
    for i in range(shift, 12):
        np.testing.assert_array_equal(delivered[i].lengths_m, exact[i - shift])
        assert delivered[i].sample_time_s == pytest.approx((i - shift) * DT)
        assert delivered[i].t_s == pytest.approx(i * DT)
    for i in range(shift):  # before: the oldest reading
        np.testing.assert_array_equal(delivered[i].lengths_m, exact[0])


def test_the_noise_statistics_match_the_figures(robot):
    m, d = robot
    noise = ImuNoise(latency_s=0.0)
    suite = SensorSuite(m, noise, seed=7, accelerometer="sample")
    exact = SensorSuite(m, ImuNoise.none()).read(d, 0.0)
    n = 3000
    reads = [suite.read(d, i * DT, compute=False) for i in range(n)]
    se = 4.0 / math.sqrt(n)  # four standard errors (of a mean, in sigmas; of a std, relative)
    bias = suite.errors.bias
    for field, sigma, offset in (
        ("gyro_rad_s", noise.gyro_noise_rad_s, bias.gyro_rad_s),
        ("accel_m_s2", noise.accel_noise_m_s2, bias.accel_m_s2),
        ("lengths_m", noise.length_noise_m, 0.0),
        ("rates_m_s", noise.rate_noise_m_s, 0.0),
    ):
        error = np.array([getattr(r, field) for r in reads]) - getattr(exact, field)
        np.testing.assert_allclose(error.std(axis=0), sigma, rtol=se, err_msg=field)
        np.testing.assert_allclose(error.mean(axis=0), offset, atol=se * sigma, err_msg=field)
    rot = np.mean([r.rotation for r in reads], axis=0)
    np.testing.assert_allclose(rot, rotation_exp(bias.attitude_rad) @ exact.rotation, atol=1e-5)
    assert np.abs(bias.attitude_rad[:2]).max() < 5 * noise.tilt_bias_rad


def test_missing_sensors_and_unknown_settings_are_refused(robot):
    leg = mujoco_from_parameters(None, None, "leg", actuation="force")
    with pytest.raises(LegPinValueError, match="trunk_imu"):
        SensorSuite(leg.model)
    with pytest.raises(LegPinValueError, match="accelerometer"):
        SensorSuite(robot[0], accelerometer="exact")


def test_the_sensor_costs_are_measured():
    costs = measure_sensor_costs_us("fast", 50)
    assert set(costs) == {"steps", "steps_sensors_on", "prepare", "read"}
    assert all(0 < v < 1e4 for v in costs.values()), costs


def test_the_estimator_tracks_the_standing_robot():
    m, d = standing(200, "servo")
    params = load_quadruped_parameters()
    suite = SensorSuite(m, ImuNoise(), seed=1)
    est = StateEstimator(params, DT)
    est.reset(d.qpos[:3].copy(), d.qvel[:3].copy())
    for i in range(300):
        mujoco.mj_step(m, d)
        meas = est.update(suite.read(d, i * DT))
    np.testing.assert_allclose(meas.trunk_velocity_m_s, d.qvel[:3], atol=0.02)
    np.testing.assert_allclose(meas.trunk_position_m, d.qpos[:3], atol=0.01)


@pytest.mark.slow
def test_the_estimator_beside_a_walk_on_the_fast_model():
    # the walk under today's controller (the exact state), two estimators reading the sensors
    params = load_quadruped_parameters()
    robot = mujoco_from_parameters(params.leg, params, "quadruped", actuation="force", model="fast")
    m, d = robot.model, robot.data
    m.opt.disableflags |= FLAG
    walk = WalkModel(m)
    ctl = TrotController(params, TrotSpec("straight", 0.3, 0.15, 1.0), start_s=0.3, ramp_s=1.5)
    suites = [SensorSuite(m, ImuNoise.none()), SensorSuite(m, ImuNoise(), seed=2)]
    estimators = [StateEstimator(params, DT, ImuNoise.none()), StateEstimator(params, DT)]
    mujoco.mj_forward(m, d)
    for est in estimators:
        est.reset(d.qpos[:3].copy())
    errors: list[list[np.ndarray]] = [[], []]
    truths = []
    for i in range(WALK_S * 1000):
        t = i * DT
        suites[0].prepare(d)
        truths.append(walk.measure(d, t))
        for suite, est, error in zip(suites, estimators, errors, strict=True):
            reading = suite.read(d, t, compute=False)
            meas, truth = est.update(reading), truths[round(reading.sample_time_s / DT)]
            error.append(
                np.concatenate(
                    [
                        meas.trunk_position_m - truth.trunk_position_m,
                        meas.trunk_velocity_m_s - truth.trunk_velocity_m_s,
                    ]
                )
            )
        d.ctrl[walk.force.ravel()] = ctl.step(truths[-1]).tau_n.ravel()
        mujoco.mj_step(m, d)
    for error, (v_bound, z_bound) in zip(errors, WALK_BOUNDS, strict=True):
        e = np.array(error)[1000:]
        v_rms = math.sqrt(np.mean(np.sum(e[:, 3:] ** 2, axis=1)))
        drift = e[-1, :3] - e[0, :3]
        assert v_rms <= v_bound
        assert abs(drift[2]) <= z_bound
