"""leg_pin.loaders.load_mujoco / mujoco_from_parameters: the scene by default for the quadruped, the
actuation switch (the files' servos by default, the force actuators in "force" mode), bad values
refused."""

import mujoco
import numpy as np
import pytest
from helpers import assert_close

from leg_pin.errors import LegPinValueError
from leg_pin.loaders.mujoco import load_mujoco, mujoco_from_parameters
from leg_pin.model.description import ACTUATED_JOINTS
from leg_pin.model.mjcf import FORCE_GROUP, SERVO_GROUP


def test_quadruped_comes_with_its_ground_the_leg_alone():
    assert load_mujoco("quadruped").model.geom(0).name == "ground"
    assert mujoco_from_parameters(robot="quadruped").model.geom(0).name == "ground"
    leg = load_mujoco("leg")
    assert "ground" not in {leg.model.geom(k).name for k in range(leg.model.ngeom)}
    assert load_mujoco("leg", scene=True).model.geom(0).name == "ground"
    assert mujoco_from_parameters(scene=True).model.geom(0).name == "ground"


def _cylinder_forces(robot, servo_offset_m: float, ctrl_force: float) -> np.ndarray:
    """Each cylinder's actuator force with its servo's target ``servo_offset_m`` beyond its length
    [N]."""
    m, d = robot.model, robot.data
    for name in ACTUATED_JOINTS:
        d.ctrl[m.actuator(f"{name}_servo").id] = d.qpos[m.joint(name).qposadr[0]] + servo_offset_m
        d.ctrl[m.actuator(f"{name}_force").id] = ctrl_force
    mujoco.mj_forward(m, d)
    return np.array([d.qfrc_actuator[m.joint(name).dofadr[0]] for name in ACTUATED_JOINTS])


def test_force_mode_switches_the_servos_off():
    servo, force = load_mujoco("leg"), load_mujoco("leg", actuation="force")
    assert (
        servo.model.opt.disableactuator == 1 << FORCE_GROUP
        and force.model.opt.disableactuator == 1 << SERVO_GROUP
    )
    # servo mode: a target 1 um beyond the length gives kp * 1e-6 = 1000 N; the force actuators
    # apply nothing
    assert_close(
        _cylinder_forces(servo, 1e-6, 100.0), [1000.0] * 3, rtol=1e-6, what="servo mode [N]"
    )
    # force mode: only the force actuators act, whatever the servos' ctrl
    assert_close(
        _cylinder_forces(force, 1e-6, 100.0), [100.0] * 3, atol=1e-9, what="force mode [N]"
    )
    quadruped = mujoco_from_parameters(robot="quadruped", actuation="force")
    assert quadruped.model.opt.disableactuator == 1 << SERVO_GROUP


@pytest.mark.parametrize(
    ("kwargs", "word"), [({"actuation": "torque"}, "actuation"), ({"scene": "yes"}, "scene")]
)
def test_bad_switch_values_are_one_line_errors(kwargs, word):
    with pytest.raises(LegPinValueError, match=word):
        load_mujoco("leg", **kwargs)
    with pytest.raises(LegPinValueError, match=word):
        mujoco_from_parameters(**kwargs)
