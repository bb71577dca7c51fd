"""The walk's per-step shortcuts give what the public, checked calls give, bit for bit.

``SensorSuite.read`` (the noise applied to the flat sensor values),
``StateEstimator.update(..., shapes_checked=True)`` (the update without its shape check) and
``WalkModel``'s record quantities (contact flags, forces, foot twists read with fewer MuJoCo
calls) against the step-by-step versions, on the fast quadruped standing on its servos (its feet
loaded, the trunk moving a little).
"""

from __future__ import annotations

import dataclasses
from functools import partial

import numpy as np
import pytest

from leg_pin.control.estimation import ImuNoise, SensorReading, StateEstimator
from leg_pin.errors import LegPinValueError
from leg_pin.loaders.mujoco import geom_contact_forces, mujoco_from_parameters
from leg_pin.model.quadruped_description import load_quadruped_parameters
from leg_pin.sim._walk_model import WalkModel
from leg_pin.sim.sensors import SensorSuite

mujoco = pytest.importorskip("mujoco")
DT = 1e-3
FIELDS = ("rotation", "gyro_rad_s", "accel_m_s2", "lengths_m", "rates_m_s", "touch")


def standing(steps: int = 40):
    """The fast quadruped on its servos from the stance keyframe, ``steps`` 1 ms steps on."""
    robot = mujoco_from_parameters(None, None, "quadruped", actuation="servo", model="fast")
    m, d = robot.model, robot.data
    m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
    mujoco.mj_resetDataKeyframe(m, d, m.key("stance").id)
    mujoco.mj_forward(m, d)
    mujoco.mj_step(m, d, nstep=steps)
    return m, d


def assert_same_reading(a: SensorReading, b: SensorReading) -> None:
    assert (a.t_s, a.sample_time_s) == (b.t_s, b.sample_time_s)
    for name in FIELDS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape and x.dtype == y.dtype, name
        np.testing.assert_array_equal(x, y, err_msg=name)


@pytest.mark.parametrize("accelerometer", ["mean", "sample"])
@pytest.mark.parametrize(
    "noise", [ImuNoise(), ImuNoise.none(), ImuNoise(latency_s=3e-3, attitude_noise_rad=0.0)]
)
def test_read_is_the_noise_of_the_exact_reading(accelerometer, noise):
    m, d = standing()
    fast, reference = (SensorSuite(m, noise, seed=4, accelerometer=accelerometer) for _ in "ab")
    readings, kept = [], []
    for i in range(30):
        mujoco.mj_step(m, d)
        fast.prepare(d)
        t = i * DT
        reading = fast.read(d, t, compute=False)
        assert_same_reading(reading, reference.errors(reference.exact(d, t), t))
        readings.append(reading)
        kept.append(dataclasses.replace(reading, **{n: getattr(reading, n).copy() for n in FIELDS}))
    for reading, copy in zip(readings, kept, strict=True):  # no later reading wrote into one
        assert_same_reading(reading, copy)


def test_the_walks_update_is_the_checked_update():
    m, d = standing()
    params = load_quadruped_parameters()
    suite = SensorSuite(m, ImuNoise(), seed=2)
    checked, walks = StateEstimator(params, DT), StateEstimator(params, DT)
    for est in (checked, walks):
        est.reset(d.qpos[:3].copy())
    for i in range(40):
        mujoco.mj_step(m, d)
        reading = suite.read(d, i * DT)
        a, b = checked.update(reading), walks.update(reading, shapes_checked=True)
        for field in dataclasses.fields(a):
            np.testing.assert_array_equal(getattr(a, field.name), getattr(b, field.name))
    np.testing.assert_array_equal(checked.covariance, walks.covariance)
    np.testing.assert_array_equal(checked.feet_m, walks.feet_m)


@pytest.mark.parametrize(
    ("change", "error"),
    [
        ({"t_s": float("nan")}, "t_s"),
        ({"lengths_m": np.full((4, 3), np.nan)}, "lengths_m"),
        ({"rates_m_s": np.full((4, 3), np.inf)}, "rates_m_s"),
    ],
)
def test_the_walks_update_still_refuses_what_is_not_finite(change, error):
    m, d = standing()
    params = load_quadruped_parameters()
    reading = dataclasses.replace(SensorSuite(m, ImuNoise.none()).read(d, 0.0), **change)
    estimators = StateEstimator(params, DT), StateEstimator(params, DT)
    for update in (estimators[0].update, partial(estimators[1].update, shapes_checked=True)):
        with pytest.raises(LegPinValueError, match=error):
            update(reading)


def test_lengths_a_hair_past_the_stroke_are_read_at_its_end_by_both():
    m, d = standing()
    params = load_quadruped_parameters()
    exact = SensorSuite(m, ImuNoise.none()).read(d, 0.0)
    lengths = exact.lengths_m.copy()
    lengths[0, 0] = params.leg.limits.stroke_max + 1e-7
    reading = dataclasses.replace(exact, lengths_m=lengths)
    a, b = (
        StateEstimator(params, DT).update(reading),
        StateEstimator(params, DT).update(reading, shapes_checked=True),
    )
    assert a.lengths_m[0, 0] == b.lengths_m[0, 0] == params.leg.limits.stroke_max
    np.testing.assert_array_equal(a.trunk_velocity_m_s, b.trunk_velocity_m_s)


def test_the_walk_models_record_is_mujocos():
    m, d = standing(60)
    walk = WalkModel(m)
    assert d.ncon >= 4  # the four feet down
    np.testing.assert_array_equal(walk.contact_forces(d), geom_contact_forces(m, d, walk.feet_geom))
    linear, angular = walk.foot_twists(d)
    twist = np.zeros(6)
    for k, body in enumerate(walk.feet_body):
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, int(body), twist, 0)
        np.testing.assert_array_equal(angular[k], twist[:3])
        np.testing.assert_array_equal(linear[k], twist[3:])
    geoms = set(d.contact.geom[: d.ncon].ravel().tolist())
    expected = [int(g) in geoms for g in walk.feet_geom]
    np.testing.assert_array_equal(walk.contact_flags(d), expected)
    assert walk.contact_flags(d).dtype == bool
    np.testing.assert_array_equal(walk.measure(d, 0.0).contact, expected)
