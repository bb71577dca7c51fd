"""The state estimator (leg_pin.control.estimation) on a synthetic trot, no MuJoCo.

The trajectory: the trunk at 0.6 m/s with a vertical bob and small roll and pitch oscillations,
the diagonal pairs swapping every 0.3 s, stance feet fixed in the world, swing feet on arcs; the
exact readings from it (the legs' lengths and rates through LegMaps' model, the specific force as
an averaging IMU gives it: the mean over the sample period).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from leg_pin.control.controller import Measurement
from leg_pin.control.estimation import (
    EstimatorSettings,
    ImuNoise,
    NoisySensors,
    SensorReading,
    StateEstimator,
    measure_estimator_update_us,
    rotation_exp,
)
from leg_pin.control.leg_maps import SIGNS, LegMaps
from leg_pin.errors import LegPinValueError
from leg_pin.model.quadruped_description import (
    LEG_NAMES,
    QuadrupedParameters,
    load_quadruped_parameters,
)

DT = 1e-3
#: The synthetic feet are points (they do not roll).
POINT_FEET = EstimatorSettings(foot_radius_m=0.0)
SPEED = 0.6  # [m/s]
HALF = 0.3  # stance = swing [s]
LIFT = 0.08  # [m]
PAIRS = np.array([[True, False, False, True], [False, True, True, False]])  # lf+rh, rf+lh


@pytest.fixture(scope="module")
def params():
    return load_quadruped_parameters()


@pytest.fixture(scope="module")
def maps(params):
    return LegMaps(params)


@dataclasses.dataclass(frozen=True)
class Trot:
    """The synthetic trot's truth and exact readings, one per DT."""

    t: np.ndarray
    p: np.ndarray  # trunk origin (N, 3)
    v: np.ndarray  # its velocity (N, 3)
    readings: list[SensorReading]


def trunk(t: np.ndarray, height: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Position, velocity, acceleration (world), rotation, body angular velocity at times t."""
    w_bob, w_roll, w_pitch = 2 * np.pi / HALF, 2 * np.pi / (2 * HALF), 2 * np.pi / HALF
    a_z, a_r, a_p = 0.01, 0.02, 0.015
    z = height + a_z * np.sin(w_bob * t)
    p = np.stack([SPEED * t, 0 * t, z], axis=1)
    v = np.stack([SPEED + 0 * t, 0 * t, a_z * w_bob * np.cos(w_bob * t)], axis=1)
    roll, d_roll = a_r * np.sin(w_roll * t + 0.3), a_r * w_roll * np.cos(w_roll * t + 0.3)
    pitch, d_pitch = a_p * np.sin(w_pitch * t + 1.0), a_p * w_pitch * np.cos(w_pitch * t + 1.0)
    cr, sr, cp, sp = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch)
    rx = np.zeros((len(t), 3, 3))
    rx[:, 0, 0], rx[:, 1, 1], rx[:, 1, 2], rx[:, 2, 1], rx[:, 2, 2] = 1, cr, -sr, sr, cr
    ry = np.zeros((len(t), 3, 3))
    ry[:, 0, 0], ry[:, 0, 2], ry[:, 1, 1], ry[:, 2, 0], ry[:, 2, 2] = cp, sp, 1, -sp, cp
    omega = np.stack([d_roll, d_pitch * cr, -d_pitch * sr], axis=1)  # Z-Y-X, yaw 0
    return p, v, ry @ rx, omega


def feet(t: np.ndarray, params: QuadrupedParameters) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """World foot points and velocities (N, 4, 3), contact (N, 4)."""
    hips = np.stack([params.hip_position(leg) for leg in LEG_NAMES])
    n = len(t)
    pos, vel, touch = np.zeros((n, 4, 3)), np.zeros((n, 4, 3)), np.zeros((n, 4), dtype=bool)
    slot = np.floor(t / HALF).astype(int)  # pair slot % 2 stands in [slot HALF, (slot + 1) HALF)
    u = t / HALF - slot
    for k in range(4):
        first = 0 if PAIRS[0, k] else 1  # the parity of the slots this leg stands in
        stands = (slot - first) % 2 == 0
        # the foothold of the stance of slot j: under the hip at mid-stance
        start = np.where(stands, slot, slot - 1)  # the slot of the current / last stance
        hold = np.stack([SPEED * (start + 0.5) * HALF + hips[k, 0], hips[k, 1] + 0 * t, 0 * t], 1)
        nxt = hold + np.array([2 * HALF * SPEED, 0.0, 0.0])
        s = np.where(stands, 0.0, u)
        blend = 0.5 * (1 - np.cos(np.pi * s))
        d_blend = 0.5 * np.pi * np.sin(np.pi * s) / HALF
        pos[:, k] = hold + (nxt - hold) * blend[:, None]
        pos[:, k, 2] = LIFT * np.sin(np.pi * s) ** 2
        vel[:, k] = (nxt - hold) * (d_blend * ~stands)[:, None]
        vel[:, k, 2] = LIFT * np.pi / HALF * np.sin(2 * np.pi * s) * ~stands
        touch[:, k] = stands
    return pos, vel, touch


def synthetic_trot(params: QuadrupedParameters, maps: LegMaps, duration_s: float) -> Trot:
    """The trot's truth and its exact readings (see the module docstring)."""
    t = np.arange(round(duration_s / DT) + 1) * DT
    height = params.leg.nominal_height
    p, v, rot, omega = trunk(t, height)
    _, v_before, _, _ = trunk(t - DT, height)
    _, _, rot_mid, _ = trunk(t - 0.5 * DT, height)
    g = np.array([0.0, 0.0, -params.leg.gravity])
    mean_acc = (v - v_before) / DT
    accel = np.einsum("nji,nj->ni", rot_mid, mean_acc - g)  # R^T (a - g), the period's mean
    pf, vf, touch = feet(t, params)
    hips = np.stack([params.hip_position(leg) for leg in LEG_NAMES])
    rel = np.einsum("nji,nkj->nki", rot, pf - p[:, None])  # R^T (p_f - p): foot, trunk frame
    rel_dot = np.einsum("nji,nkj->nki", rot, vf - v[:, None]) - np.cross(omega[:, None], rel)
    foot_leg = (SIGNS * (rel - hips)).reshape(-1, 3)
    dyn = maps.compiled.affine_inverse_dynamics(
        foot_leg, (SIGNS * rel_dot).reshape(-1, 3), 0 * foot_leg
    )
    lengths, rates = dyn.lengths_m.reshape(-1, 4, 3), dyn.rates_m_s.reshape(-1, 4, 3)
    readings = [
        SensorReading(t[i], rot[i], omega[i], accel[i], lengths[i], rates[i], touch[i])
        for i in range(len(t))
    ]
    return Trot(t, p, v, readings)


def run(
    estimator: StateEstimator, trot: Trot, sensors: NoisySensors | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Estimated positions and velocities (N, 3) each, and the truth at each reading's sample."""
    estimator.reset(trot.p[0], trot.v[0])
    p_est, v_est, index = [], [], []
    for exact in trot.readings:
        reading = exact if sensors is None else sensors(exact, exact.t_s)
        m = estimator.update(reading)
        p_est.append(m.trunk_position_m)
        v_est.append(m.trunk_velocity_m_s)
        index.append(round(reading.sample_time_s / DT))
    index = np.array(index)
    return np.array(p_est), np.array(v_est), trot.p[index], trot.v[index]


@pytest.fixture(scope="module")
def trot(params, maps):
    return synthetic_trot(params, maps, 10.0)


def test_the_synthetic_readings_are_consistent(trot, maps, params):
    # lengths back through the forward kinematics give the trot's feet; the stance feet stay put
    r = trot.readings[1234]
    foot = maps.feet(r.lengths_m, r.rates_m_s, np.zeros((4, 3, 3))).foot_m
    hips = np.stack([params.hip_position(leg) for leg in LEG_NAMES])
    world = trot.p[1234] + (r.rotation @ (hips + foot).T).T
    later = trot.readings[1235]
    foot2 = maps.feet(later.lengths_m, later.rates_m_s, np.zeros((4, 3, 3))).foot_m
    world2 = trot.p[1235] + (later.rotation @ (hips + foot2).T).T
    stance = r.touch & later.touch
    assert stance.sum() == 2
    np.testing.assert_allclose(world[stance], world2[stance], atol=1e-9)
    np.testing.assert_allclose(world[stance][:, 2], 0.0, atol=1e-9)
    # the accelerometer reads +g up on average (the bob averages out over its period)
    up = np.mean([x.rotation @ x.accel_m_s2 for x in trot.readings[1:301]], axis=0)
    np.testing.assert_allclose(up, [0.0, 0.0, params.leg.gravity], atol=2e-3)


def test_exact_readings_give_the_state_to_a_millimetre(params, trot):
    est = StateEstimator(params, DT, ImuNoise.none(), POINT_FEET)
    p_est, v_est, p, v = run(est, trot)
    v_rms = math.sqrt(np.mean(np.sum((v_est - v) ** 2, axis=1)))
    height = np.abs(p_est[:, 2] - p[:, 2]).max()
    assert v_rms <= 1e-3, v_rms
    assert height <= 1e-3, height


#: Bounds of the default noise on the 10 s synthetic trot (6 m walked). Measured over seeds 0-11
#: (docs/estimation.md): velocity RMS error 2.6-8.9 mm/s, drift 1.5-8.4 cm horizontal (the heading
#: bias times the distance), 0.1-1.5 cm vertical (the tilt bias times the distance).
NOISY_V_RMS = 0.015  # [m/s]
NOISY_DRIFT_PER_10_S = (0.10, 0.02)  # horizontal, vertical [m]


@pytest.mark.parametrize("seed", [0, 4, 6])  # 4, 6: the largest drifts of seeds 0-11
def test_default_noise_stays_under_its_bounds(params, trot, seed):
    est = StateEstimator(params, DT, settings=POINT_FEET)
    p_est, v_est, p, v = run(est, trot, NoisySensors(ImuNoise(), seed))
    v_rms = math.sqrt(np.mean(np.sum((v_est - v) ** 2, axis=1)))
    drift = p_est[-1] - p[-1]
    assert v_rms <= NOISY_V_RMS, v_rms
    assert np.hypot(*drift[:2]) <= NOISY_DRIFT_PER_10_S[0], drift
    assert abs(drift[2]) <= NOISY_DRIFT_PER_10_S[1], drift


def test_the_update_returns_the_controllers_measurement(params, trot):
    est = StateEstimator(params, DT)
    m = est.update(trot.readings[0])
    assert isinstance(m, Measurement)
    r = trot.readings[0]
    np.testing.assert_array_equal(m.trunk_rotation, r.rotation)
    np.testing.assert_array_equal(m.trunk_angular_velocity_rad_s, r.gyro_rad_s)
    np.testing.assert_array_equal(m.lengths_m, r.lengths_m)
    np.testing.assert_array_equal(m.contact, r.touch)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("rotation", np.full((3, 3), np.nan)),
        ("gyro_rad_s", np.array([0.0, np.inf, 0.0])),
        ("accel_m_s2", np.array([np.nan, 0.0, 9.81])),
        ("lengths_m", np.full((4, 3), np.nan)),
        ("rates_m_s", np.full((4, 3), -np.inf)),
        ("t_s", math.nan),
    ],
)
def test_a_reading_that_is_not_finite_is_refused_by_name(params, trot, field, value):
    est = StateEstimator(params, DT)
    est.update(trot.readings[0])
    before = est.covariance, est.position_m
    bad = dataclasses.replace(trot.readings[1], **{field: value})
    with pytest.raises(LegPinValueError, match=field):
        est.update(bad)
    np.testing.assert_array_equal(est.covariance, before[0])  # the state is left as it was
    np.testing.assert_array_equal(est.position_m, before[1])


def test_feet_out_of_contact_leave_the_imu_alone(params, trot):
    # no stance foot: the filter integrates the specific force (exact here) and nothing else
    est = StateEstimator(params, DT, ImuNoise.none(), POINT_FEET)
    est.reset(trot.p[0], trot.v[0])
    for r in trot.readings[1:201]:
        m = est.update(r, stance=np.zeros(4, dtype=bool))
    np.testing.assert_allclose(m.trunk_velocity_m_s, trot.v[200], atol=1e-5)  # R_mid: O(dt^2)
    np.testing.assert_allclose(m.trunk_position_m, trot.p[200], atol=1e-4)
    assert np.isnan(est.feet_m).sum() == 0  # the swing feet at their kinematic points


def test_a_reading_of_the_wrong_shape_is_refused_by_name(params, trot):
    est = StateEstimator(params, DT)
    with pytest.raises(LegPinValueError, match="gyro_rad_s"):
        est.update(dataclasses.replace(trot.readings[0], gyro_rad_s=np.zeros(4)))


@pytest.mark.parametrize(
    "change",
    [{"accel_noise_m_s2": -1.0}, {"latency_s": 2.0}, {"gyro_bias_rad_s": math.nan}],
)
def test_bad_noise_figures_are_refused(change):
    name = next(iter(change))
    with pytest.raises(LegPinValueError, match=name):
        ImuNoise(**change)


def test_bad_settings_and_periods_are_refused(params):
    with pytest.raises(LegPinValueError, match="slip_m_s"):
        EstimatorSettings(slip_m_s=-0.1)
    with pytest.raises(LegPinValueError, match="dt_s"):
        StateEstimator(params, 0.0)
    est = StateEstimator(params, DT)
    with pytest.raises(LegPinValueError, match="position_m"):
        est.reset(np.array([0.0, np.nan, 0.8]))


def test_the_noise_has_its_figures_and_the_biases_stay(trot):
    noise = ImuNoise(latency_s=0.0)
    sensors = NoisySensors(noise, seed=3)
    exact = trot.readings[500]
    samples = [sensors.sample(exact) for _ in range(4000)]
    gyro = np.array([s.gyro_rad_s for s in samples]) - exact.gyro_rad_s
    accel = np.array([s.accel_m_s2 for s in samples]) - exact.accel_m_s2
    lengths = np.array([s.lengths_m for s in samples]) - exact.lengths_m
    error = 4.0 / math.sqrt(4000)  # a few standard errors of a standard deviation (~1/sqrt(2n))
    np.testing.assert_allclose(gyro.std(axis=0), noise.gyro_noise_rad_s, rtol=error)
    np.testing.assert_allclose(accel.std(axis=0), noise.accel_noise_m_s2, rtol=error)
    np.testing.assert_allclose(lengths.std(axis=0), noise.length_noise_m, rtol=error)
    np.testing.assert_allclose(gyro.mean(axis=0), sensors.bias.gyro_rad_s, atol=4 * 1.4e-3 / 63)
    np.testing.assert_allclose(accel.mean(axis=0), sensors.bias.accel_m_s2, atol=4 * 0.02 / 63)
    tilt = rotation_exp(sensors.bias.attitude_rad) @ exact.rotation
    mean_rot = np.mean([s.rotation for s in samples], axis=0)
    np.testing.assert_allclose(mean_rot, tilt, atol=1e-5)


def test_no_noise_is_exact_and_the_latency_delays_whole_readings(trot):
    sensors = NoisySensors(ImuNoise.none(latency_s=2e-3))
    out = [sensors(r, r.t_s) for r in trot.readings[:10]]
    assert [round(o.sample_time_s / DT) for o in out] == [0, 0, 0, 1, 2, 3, 4, 5, 6, 7]
    assert [o.t_s for o in out] == [r.t_s for r in trot.readings[:10]]
    np.testing.assert_array_equal(out[5].lengths_m, trot.readings[3].lengths_m)


def test_an_update_takes_under_a_tenth_of_a_millisecond():
    assert measure_estimator_update_us(2000) < 100.0
