"""PyBullet sees the model's masses and closes its loops: static forces hold the leg, none drop
it."""

import shutil
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.dynamics.hand import HandModel
from leg_pin.errors import LegPinValueError
from leg_pin.model.description import ACTUATED_JOINTS, joint_values
from leg_pin.model.kinematics import inverse_kinematics
from leg_pin.model.loader import urdf_dir

pybullet = pytest.importorskip("pybullet")

from leg_pin.loaders.pybullet import load_pybullet  # noqa: E402

FOOT_M = np.array([[0.0, 0.0, -0.8]])


@pytest.mark.parametrize("name", ["hybrid_leg.urdf", "quadruped.urdf"])
def test_every_urdf_link_has_an_explicit_inertial(name):
    root = ET.parse(urdf_dir() / name).getroot()
    links = root.findall("link")
    assert links and all(link.find("inertial") is not None for link in links)


@pytest.mark.parametrize(
    ("robot", "mass_kg", "loops"), [("leg", 16.75, 6), ("quadruped", 244.648318043, 24)]
)
def test_total_mass_and_loop_constraints(robot, mass_kg, loops):
    loaded = load_pybullet(robot)
    try:
        assert_close(loaded.total_mass(), mass_kg, atol=1e-9, what=f"{robot} mass [kg]")
        assert len(loaded.constraint_ids) == loops
        assert len(set(loaded.constraint_ids)) == loops
    finally:
        loaded.disconnect()


def _hold(params, force_scale: float, seconds: float = 1.0, dt_s: float = 1e-3):
    """Foot displacement and largest loop gap after holding the nominal pose with scaled static
    forces."""
    values = {
        k: float(v[0]) for k, v in joint_values(inverse_kinematics(FOOT_M, params), params).items()
    }
    tau = HandModel(params).inverse_dynamics(FOOT_M, np.zeros((1, 3)), np.zeros((1, 3))).tau[0]
    loaded = load_pybullet("leg")
    try:
        loaded.set_joint_positions(values)
        gap0 = float(loaded.loop_gaps().max())
        pybullet.setGravity(0.0, 0.0, -params.gravity, physicsClientId=loaded.client)
        pybullet.setTimeStep(dt_s, physicsClientId=loaded.client)
        start = loaded.link_position("foot")
        forces = dict(zip(ACTUATED_JOINTS, force_scale * tau, strict=True))
        for _ in range(round(seconds / dt_s)):
            loaded.apply_joint_forces(forces)
            pybullet.stepSimulation(physicsClientId=loaded.client)
        return (
            float(np.linalg.norm(loaded.link_position("foot") - start)),
            gap0,
            float(loaded.loop_gaps().max()),
        )
    finally:
        loaded.disconnect()


def test_static_forces_hold_the_foot_and_zero_force_drops_it(params):
    drift, gap0, gap = _hold(params, 1.0)
    assert gap0 <= 1e-12, "the joint values of the analytic pose close the loops"
    assert drift <= 1e-3, f"foot moved {drift:.3e} m in 1 s under the static cylinder forces"
    assert gap <= 1e-3
    drop, _, _ = _hold(params, 0.0)
    assert drop >= 0.05, f"with no cylinder force the foot should fall, moved {drop:.3e} m"


def test_unknown_robot_is_refused():
    with pytest.raises(LegPinValueError, match="robot .hexapod. is not one of"):
        load_pybullet("hexapod")


@pytest.mark.parametrize(
    ("name", "mass_kg"), [("hybrid_leg.urdf", 16.75), ("quadruped.urdf", 244.648318043)]
)
def test_pinocchio_and_mujoco_see_the_same_masses_as_pybullet(name, mass_kg):
    import mujoco
    import pinocchio as pin

    path = str(urdf_dir() / name)
    model = pin.buildModelFromUrdf(path)
    assert_close(
        sum(i.mass for i in model.inertias), mass_kg, atol=1e-9, what="Pinocchio mass [kg]"
    )
    frames = [
        f.name
        for f in model.frames
        if f.name.startswith(("point_", "A_on", "I_on")) or "_on_" in f.name
    ]
    assert frames, "the loop and point frames are frames of Pinocchio's model"
    mj = mujoco.MjModel.from_xml_path(
        path
    )  # MuJoCo welds the URDF root: the trunk's mass is dropped
    trunk_kg = 0.0 if name == "hybrid_leg.urdf" else mass_kg - 4 * 16.75
    assert_close(mj.body_mass.sum(), mass_kg - trunk_kg, atol=1e-9, what="MuJoCo mass [kg]")


@pytest.mark.skipif(
    shutil.which("check_urdf") is None, reason="check_urdf (liburdfdom-tools) is not installed"
)
@pytest.mark.parametrize("name", ["hybrid_leg.urdf", "quadruped.urdf"])
def test_check_urdf_parses_the_massless_inertials(name):
    out = subprocess.run(
        ["check_urdf", str(urdf_dir() / name)], capture_output=True, text=True, check=False
    )
    assert out.returncode == 0 and "Successfully Parsed XML" in out.stdout, out.stderr


def test_quadruped_state_is_readable_and_its_feet_stand_on_the_ground(quadruped_params, capfd):
    """144 links are more than PyBullet reports a state of: the loader merges the frame links
    (quietly); the URDF's foot spheres then stop the falling robot on a ground plane."""
    from leg_pin.model.mjcf import quadruped_stance_height_m, stance_joint_values
    from leg_pin.model.quadruped_description import LEG_NAMES

    robot = load_pybullet(
        "quadruped", base_position_m=(0.0, 0.0, quadruped_stance_height_m(quadruped_params))
    )
    try:
        client = robot.client
        ground = pybullet.createMultiBody(
            0,
            pybullet.createCollisionShape(pybullet.GEOM_PLANE, physicsClientId=client),
            physicsClientId=client,
        )
        stance = stance_joint_values(quadruped_params.leg)
        robot.set_joint_positions(
            {f"{leg}_{name}": v for leg in LEG_NAMES for name, v in stance.items()}
        )
        assert robot.loop_gaps().max() <= 1e-6, (
            "stance loops closed (merged links: ~1e-8 m of PyBullet precision)"
        )
        feet = [f"{leg}_foot" for leg in LEG_NAMES]
        assert_close(
            [robot.link_position(f)[2] for f in feet],
            [0.035] * 4,
            atol=1e-6,
            what="foot centres [m]",
        )
        pybullet.setGravity(0.0, 0.0, -9.81, physicsClientId=client)
        pybullet.setTimeStep(1e-3, physicsClientId=client)
        for _ in range(
            150
        ):  # unactuated, the robot sags; without foot collisions the feet would fall 0.11 m
            pybullet.stepSimulation(physicsClientId=client)
        contacts = pybullet.getContactPoints(robot.body_id, ground, physicsClientId=client)
        assert {c[3] for c in contacts} == {robot.link_index[f] for f in feet}, (
            "the four feet touch the ground"
        )
        assert_close(
            [robot.link_position(f)[2] for f in feet],
            [0.035] * 4,
            atol=1e-3,
            what="feet on the ground [m]",
        )
    finally:
        robot.disconnect()
    assert "merge" not in capfd.readouterr().out, "PyBullet's merge log is silenced"


@pytest.mark.slow
def test_quadruped_stands_on_position_servos(quadruped_params):
    """Servoed at the stance lengths on a plane, at a 5e-4 s step with 100 solver iterations and
    erp 1, the quadruped stands for 1 s. Measured: trunk 3.5 mm below its start, loops within
    2.7e-4 m, cylinders within 0.5 mm of their targets (PyBullet's default 1/240 s and 50
    iterations: it collapses to 0.125 m with its loops 85 mm open; about 6 s)."""
    from leg_pin.model.mjcf import quadruped_stance_height_m, stance_joint_values
    from leg_pin.model.quadruped_description import LEG_NAMES

    height = quadruped_stance_height_m(quadruped_params)
    robot = load_pybullet("quadruped", base_position_m=(0.0, 0.0, height))
    try:
        client = robot.client
        pybullet.createMultiBody(
            0,
            pybullet.createCollisionShape(pybullet.GEOM_PLANE, physicsClientId=client),
            physicsClientId=client,
        )
        stance = stance_joint_values(quadruped_params.leg)
        values = {f"{leg}_{name}": v for leg in LEG_NAMES for name, v in stance.items()}
        robot.set_joint_positions(values)
        robot.hold_joint_positions({name: values[name] for name in robot.actuated_joints})
        pybullet.setGravity(0.0, 0.0, -9.81, physicsClientId=client)
        pybullet.setPhysicsEngineParameter(
            fixedTimeStep=5e-4, numSolverIterations=100, erp=1.0, physicsClientId=client
        )
        worst = 0.0
        for k in range(2000):  # 1 s
            pybullet.stepSimulation(physicsClientId=client)
            if k % 20 == 19:
                worst = max(worst, float(robot.loop_gaps().max()))
        drop = height - robot.link_position("trunk")[2]
        assert 0.0 < drop <= 0.01, f"the trunk sank {drop:.4f} m in 1 s"
        assert worst <= 1e-3, f"loops opened by {worst:.3e} m"
        lengths = [
            pybullet.getJointState(robot.body_id, robot.joint_index[j], physicsClientId=client)[0]
            for j in robot.actuated_joints
        ]
        assert_close(
            lengths,
            [values[j] for j in robot.actuated_joints],
            atol=2e-3,
            what="cylinder lengths [m]",
        )
    finally:
        robot.disconnect()
