"""Drake (leg_pin.loaders.drake): the URDF's masses, the sidecar's loops as ball constraints, the
cylinders as actuators; the project's static forces hold the leg, none drop it; the quadruped stands
on the ground."""

import sys

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.dynamics.hand import HandModel
from leg_pin.errors import LegPinError, LegPinValueError
from leg_pin.model._numbers import num
from leg_pin.model.description import ACTUATED_JOINTS, cylinder_force_range_n
from leg_pin.model.mjcf import (
    SERVO_KP_N_PER_M,
    SERVO_KV_N_S_PER_M,
    quadruped_stance_height_m,
    stance_joint_values,
)
from leg_pin.model.params import default_parameters
from leg_pin.model.quadruped_description import LEG_NAMES

pytest.importorskip("pydrake")

from leg_pin.loaders.drake import DrakeMissingError, load_drake  # noqa: E402

FOOT_M = np.array([[0.0, 0.0, -0.8]])
#: The packaged leg's largest cylinder force [N], the URDF's effort.
PUSH_N = cylinder_force_range_n(default_parameters())[1]


@pytest.mark.parametrize(
    ("robot", "mass_kg", "nq", "nv", "loops", "cylinders"),
    [("leg", 16.75, 15, 15, 6, 3), ("quadruped", 244.648318043, 67, 66, 24, 12)],
)
def test_masses_loops_and_actuators(robot, mass_kg, nq, nv, loops, cylinders):
    loaded = load_drake(robot)
    plant = loaded.plant
    assert_close(loaded.total_mass(), mass_kg, atol=1e-9, what=f"{robot} mass [kg]")
    assert (plant.num_positions(), plant.num_velocities(), plant.num_constraints()) == (
        nq,
        nv,
        loops,
    )
    assert len(loaded.actuated_joints) == plant.num_actuators() == cylinders
    assert all(name.endswith(ACTUATED_JOINTS) for name in loaded.actuated_joints)
    limits = [plant.get_joint_actuator(i).effort_limit() for i in plant.GetJointActuatorIndices()]
    assert_close(
        limits, [float(num(PUSH_N))] * cylinders, atol=0.0, what="effort limits [N]"
    )  # as written


def _hold(params, scale: float) -> tuple[float, float]:
    leg = load_drake("leg")
    leg.set_joint_positions(stance_joint_values(params))
    assert leg.loop_gaps().max() <= 1e-12, "the stance's joint values close the loops in Drake"
    tau = HandModel(params).inverse_dynamics(FOOT_M, np.zeros((1, 3)), np.zeros((1, 3))).tau[0]
    order = {name: k for k, name in enumerate(ACTUATED_JOINTS)}
    leg.set_cylinder_forces([scale * tau[order[name]] for name in leg.actuated_joints])
    start = leg.body_position("foot")
    leg.simulate(1.0)
    return float(np.linalg.norm(leg.body_position("foot") - start)), float(leg.loop_gaps().max())


def test_static_forces_hold_the_foot_and_zero_force_drops_it(params):
    drift, gap = _hold(params, 1.0)
    assert drift <= 1e-3, f"foot moved {drift:.3e} m in 1 s under the static cylinder forces"
    assert gap <= 1e-6, f"loops open by {gap:.3e} m"
    drop, _ = _hold(params, 0.0)
    assert drop >= 0.05, f"with no cylinder force the foot should fall, moved {drop:.3e} m"


def test_quadruped_stands_on_the_ground(quadruped_params):
    """Servos (the MJCF's gains) at the stance lengths plus leg_pin's whole-robot static forces as
    feed-forward."""
    from leg_pin.sim.stand import whole_robot_static_forces

    robot = load_drake("quadruped", servo_gains=(SERVO_KP_N_PER_M, SERVO_KV_N_S_PER_M))
    stance = stance_joint_values(quadruped_params.leg)
    robot.set_joint_positions(
        {f"{leg}_{name}": v for leg in LEG_NAMES for name, v in stance.items()}
    )
    robot.set_base_pose([0.0, 0.0, quadruped_stance_height_m(quadruped_params)])
    feet = [robot.body_position(f"{leg}_foot")[2] for leg in LEG_NAMES]
    assert_close(
        feet, [0.035] * 4, atol=1e-12, what="foot sphere centres at the radius above the ground [m]"
    )
    tau, _ = whole_robot_static_forces(quadruped_params)
    forces = {
        f"{leg}_{c}": tau[i, j]
        for i, leg in enumerate(LEG_NAMES)
        for j, c in enumerate(ACTUATED_JOINTS)
    }
    robot.set_cylinder_forces([forces[name] for name in robot.actuated_joints])
    robot.set_servo_targets([stance[name.split("_", 1)[1]] for name in robot.actuated_joints])
    robot.simulate(0.5)  # settle into the compliant ground
    height = robot.body_position("trunk")[2]
    robot.simulate(0.5)
    plant = robot.plant
    instance = plant.GetModelInstanceByName("hybrid_quadruped")
    contact = plant.get_generalized_contact_forces_output_port(instance).Eval(robot.plant_context)
    weight = robot.total_mass() * 9.81
    assert abs(robot.body_position("trunk")[2] - height) <= 1e-3, (
        "trunk height held within 1 mm over 0.5 s"
    )
    assert_close(contact[5], weight, rtol=5e-3, what="vertical ground force on the trunk's dof [N]")
    assert robot.loop_gaps().max() <= 1e-5


def test_bad_values_and_missing_drake_are_one_line_errors(monkeypatch):
    with pytest.raises(LegPinValueError, match="robot .hexapod."):
        load_drake("hexapod")
    with pytest.raises(LegPinValueError, match="time_step_s"):
        load_drake("leg", time_step_s=0.0)
    with pytest.raises(LegPinValueError, match="no servos"):
        load_drake("leg").set_servo_targets([0.3, 0.3, 0.3])
    # Drake ends the process (SystemExit) on a negative or NaN gain: refused before it sees them
    for gains in [(-1.0, 0.0), (1e9, float("nan")), (1e9,)]:
        with pytest.raises(LegPinValueError, match="servo_gains"):
            load_drake("leg", servo_gains=gains)
    leg = load_drake("leg")
    with pytest.raises(LegPinValueError, match="2 values given, the plant needs 3"):
        leg.set_cylinder_forces([1.0, 2.0])
    with pytest.raises(LegPinValueError, match="must be finite"):
        leg.set_cylinder_forces([0.0, float("nan"), 0.0])
    with pytest.raises(LegPinValueError, match="'hip_roll_typo' is not a one-coordinate joint"):
        leg.set_joint_positions({"hip_roll_typo": 0.0})
    monkeypatch.setitem(sys.modules, "pydrake", None)  # Drake hidden from the import system
    monkeypatch.setitem(sys.modules, "pydrake.all", None)
    with pytest.raises(DrakeMissingError) as info:
        load_drake("leg")
    assert isinstance(info.value, LegPinError)
    assert (
        str(info.value)
        == 'Drake is not installed (no module pydrake): pip install "leg_pin[drake]"'
    )
