"""The committed MJCF files: generated from the parameters, loops closed by site connects, loadable
by plain MuJoCo, masses and static forces as leg_pin's."""

import math
import re
from pathlib import Path

import numpy as np
import pytest
from helpers import assert_close, random_reachable_feet

from leg_pin.cli import main as leg_pin_main
from leg_pin.dynamics.hand import HandModel
from leg_pin.model.configuration import configuration_from_foot
from leg_pin.model.description import ACTUATED_JOINTS, LOOP_CLOSURES
from leg_pin.model.mjcf import (
    FOOT_RADIUS_M,
    FORCE_GROUP,
    MJCF_LEG_NAME,
    MJCF_QUADRUPED_NAME,
    SCENE_NAMES,
    SERVO_GROUP,
    TROT_START_STEP_M,
    cylinder_force_range_n,
    mjcf_files,
    quat_from_matrix,
    stale_mjcf_files,
)
from leg_pin.model.params import default_parameters
from leg_pin.model.quadruped_description import quadruped_loops

mujoco = pytest.importorskip("mujoco")


def generate_main(argv):
    """``leg-pin generate-urdf ARGV``: the subcommand through the command line's one error
    wrapper."""
    return leg_pin_main(["generate-urdf", *argv])


REPO = Path(__file__).resolve().parents[2]
MJCF = REPO / "mjcf"
#: The packaged leg's cylinder force range [N], which the committed files carry.
PULL_FORCE_N, PUSH_FORCE_N = cylinder_force_range_n(default_parameters())


def _load(name: str):
    model = mujoco.MjModel.from_xml_path(str(MJCF / name))
    return model, mujoco.MjData(model)


def _loop_gaps(model, data) -> np.ndarray:
    mujoco.mj_kinematics(model, data)
    return np.array(
        [
            np.linalg.norm(data.site_xpos[model.eq_obj1id[k]] - data.site_xpos[model.eq_obj2id[k]])
            for k in range(model.neq)
        ]
    )


def test_committed_mjcf_match_the_generator():
    assert stale_mjcf_files(MJCF) == []
    assert generate_main(["--check", "--out", str(REPO / "urdf"), "--mjcf-out", str(MJCF)]) == 0


def test_check_mode_detects_mjcf_drift(tmp_path, params, capsys):
    urdf, mjcf = tmp_path / "urdf", tmp_path / "mjcf"
    urdf.mkdir()
    assert generate_main(["--out", str(urdf)]) == 0  # default --mjcf-out: mjcf/ beside urdf/
    assert stale_mjcf_files(mjcf) == []
    assert generate_main(["--check", "--out", str(urdf)]) == 0
    leg = mjcf / MJCF_LEG_NAME
    leg.write_text(leg.read_text().replace('mass="4"', 'mass="4.5"', 1))
    assert generate_main(["--check", "--out", str(urdf)]) == 1
    assert MJCF_LEG_NAME in capsys.readouterr().err
    assert (
        mjcf_files(params.replace(geometry__l7=0.12))[MJCF_LEG_NAME]
        != mjcf_files(params)[MJCF_LEG_NAME]
    )
    assert generate_main(["--out", str(urdf), "--mjcf-out", str(tmp_path / "missing")]) == 2
    assert not list(mjcf.glob(".*.tmp"))


@pytest.mark.parametrize(
    ("name", "mass_kg", "loops", "cylinders"),
    [(MJCF_LEG_NAME, 16.75, 6, 3), (MJCF_QUADRUPED_NAME, 244.648318043, 24, 12)],
)
def test_both_load_with_their_masses_loops_and_actuators(name, mass_kg, loops, cylinders):
    model, _ = _load(name)
    assert_close(model.body_mass.sum(), mass_kg, atol=1e-9, what=f"{name} mass [kg]")
    assert model.neq == loops
    assert all(model.eq_type[k] == mujoco.mjtEq.mjEQ_CONNECT for k in range(model.neq))
    assert all(model.eq_objtype[k] == mujoco.mjtObj.mjOBJ_SITE for k in range(model.neq))
    assert model.nu == 2 * cylinders  # a force actuator and a position servo on each cylinder
    for k in range(model.nu):
        range_n = model.actuator_forcerange[k]  # the files' 13 significant digits
        assert_close(range_n, [-PULL_FORCE_N, PUSH_FORCE_N], rtol=1e-12, what="force range [N]")


def test_every_generated_file_is_well_formed_xml():
    """MuJoCo's parser tolerates what XML forbids (a "--" inside a comment); other tools' parsers do
    not."""
    import xml.etree.ElementTree as ET

    for name, text in mjcf_files().items():
        ET.fromstring(text)  # raises ParseError on a malformed file
        assert "--" not in "".join(re.findall(r"<!--(.*?)-->", text, re.S)), name


def test_hydraulic_force_range_is_the_hydraulics_view():
    from leg_pin.hydraulics.spec import BORE_M, ROD_M, SUPPLY_PA

    assert default_parameters().hydraulics.cylinder.bore_m == BORE_M  # the spec's defaults
    assert_close(
        PUSH_FORCE_N, SUPPLY_PA * math.pi * BORE_M**2 / 4, rtol=1e-15, what="push force [N]"
    )
    assert_close(
        PULL_FORCE_N,
        SUPPLY_PA * math.pi * (BORE_M**2 - ROD_M**2) / 4,
        rtol=1e-15,
        what="pull force [N]",
    )


def test_numbers_keep_13_significant_digits():
    text = (MJCF / MJCF_LEG_NAME).read_text()
    numbers = [m.group(1) for m in re.finditer(r"-?(\d+\.\d+)(?:e-?\d+)?", text)]
    digits = [
        len(n.replace(".", "").lstrip("0"))
        for n in numbers
        if abs(float(n) / (math.pi / 2) % 1) > 1e-9
    ]
    assert max(digits) == 13, "MJCF numbers carry 13 significant digits (canonical), not MuJoCo's 6"
    assert "3.141592653589793" in text  # a multiple of pi/2 is written in full


def test_names_are_the_urdfs(leg):
    model, _ = _load(MJCF_LEG_NAME)
    mj_joints = {model.joint(k).name for k in range(model.njnt)}
    assert mj_joints == set(leg.model.names[1:])
    sites = {model.site(k).name for k in range(model.nsite)}
    assert {f for pair in LOOP_CLOSURES for f in pair} <= sites
    for k in range(model.neq):
        a, b = model.site(model.eq_obj1id[k]).name, model.site(model.eq_obj2id[k]).name
        assert (a, b) == LOOP_CLOSURES[k]
    for name in ACTUATED_JOINTS:
        jnt = model.joint(name)
        idx_q = leg.model.joints[leg.model.getJointId(name)].idx_q
        assert jnt.limited[0] and jnt.type[0] == mujoco.mjtJoint.mjJNT_SLIDE
        expected = [leg.model.lowerPositionLimit[idx_q], leg.model.upperPositionLimit[idx_q]]
        assert_close(jnt.range, expected, atol=0.0, what=f"{name} range [m]")


def test_loops_closed_at_stance_and_at_the_projects_configurations(leg, params):
    model, data = _load(MJCF_LEG_NAME)
    assert _loop_gaps(model, data).max() <= 1e-9, "qpos0 is the stance pose with every loop closed"
    mujoco.mj_kinematics(model, data)
    assert_close(
        data.xpos[model.body("foot").id],
        [0.0, 0.0, -params.nominal_height],
        atol=1e-12,
        what="stance foot [m]",
    )
    feet = random_reachable_feet(10, seed=5)
    for foot, q in zip(feet, configuration_from_foot(leg, feet), strict=True):
        for j in range(1, leg.model.njoints):
            data.qpos[model.joint(leg.model.names[j]).qposadr[0]] = q[leg.model.joints[j].idx_q]
        assert _loop_gaps(model, data).max() <= 1e-9
        assert_close(data.xpos[model.body("foot").id], foot, atol=1e-12, what="foot [m]")


def test_quadruped_loops_closed_and_feet_on_the_ground():
    model, data = _load(MJCF_QUADRUPED_NAME)
    assert _loop_gaps(model, data).max() <= 1e-9
    names = [
        (model.site(model.eq_obj1id[k]).name, model.site(model.eq_obj2id[k]).name)
        for k in range(model.neq)
    ]
    assert names == quadruped_loops()
    assert model.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    for leg in ("lf", "rf", "lh", "rh"):
        geom = model.geom(f"{leg}_foot_contact")
        mujoco.mj_kinematics(model, data)
        assert_close(
            data.geom_xpos[geom.id][2] - geom.size[0],
            0.0,
            atol=1e-12,
            what=f"{leg} foot sphere bottom [m]",
        )


def test_no_collision_between_the_legs_own_links():
    model, _ = _load(SCENE_NAMES[MJCF_QUADRUPED_NAME])
    colliding = [
        k for k in range(model.ngeom) if model.geom_contype[k] or model.geom_conaffinity[k]
    ]
    names = sorted(model.geom(k).name for k in colliding)
    assert names == sorted(
        ["ground", "trunk_contact"] + [f"{leg}_foot_contact" for leg in ("lf", "rf", "lh", "rh")]
    )
    for k in (
        colliding
    ):  # bodies collide with the ground only (contype & conaffinity never both on a body geom)
        if model.geom(k).name != "ground":
            assert model.geom_conaffinity[k] == 0


def test_static_forces_hold_the_leg(params):
    """Actuators silenced, leg_pin's static cylinder forces on the cylinder dofs: max |qacc| <= 1e-3
    of the unheld value (MuJoCo's soft loops leave a small residual, see the README)."""
    model, data = _load(MJCF_LEG_NAME)
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_ACTUATION
    foot = np.array([[0.0, 0.0, -params.nominal_height]])
    tau = HandModel().inverse_dynamics(foot, np.zeros((1, 3)), np.zeros((1, 3))).tau[0]

    def qacc(scale: float) -> np.ndarray:
        mujoco.mj_resetData(model, data)
        for j, name in enumerate(ACTUATED_JOINTS):
            data.qfrc_applied[model.joint(name).dofadr[0]] = scale * tau[j]
        mujoco.mj_forward(model, data)
        return data.qacc.copy()

    held, unheld = np.abs(qacc(1.0)).max(), np.abs(qacc(0.0)).max()
    assert unheld > 1.0, "with no cylinder force the leg must fall"
    assert held <= 1e-3 * unheld, f"max |qacc| held {held:.3e} vs unheld {unheld:.3e}"


def test_quaternion_round_trip():
    rng = np.random.default_rng(3)
    for _ in range(50):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        rotation = np.zeros(9)
        mujoco.mju_quat2Mat(rotation, q)
        expected = q if q[0] >= 0 else -q
        assert_close(
            quat_from_matrix(rotation.reshape(3, 3)), expected, atol=1e-15, what="quaternion"
        )


@pytest.mark.parametrize("robot", [MJCF_LEG_NAME, MJCF_QUADRUPED_NAME])
def test_scene_includes_the_robot_with_the_ground_first(robot):
    """What ``python -m mujoco.viewer --mjcf mjcf/scene_*.xml`` loads: the robot file plus ground
    and light."""
    alone, _ = _load(robot)
    model, data = _load(SCENE_NAMES[robot])
    assert (model.nq, model.nv, model.nu, model.neq, model.nkey) == (
        alone.nq,
        alone.nv,
        alone.nu,
        alone.neq,
        alone.nkey,
    )
    assert model.geom(0).name == "ground" and "ground" not in {
        alone.geom(k).name for k in range(alone.ngeom)
    }
    assert model.nlight == 1
    mujoco.mj_kinematics(model, data)
    foot = "foot_contact" if robot == MJCF_LEG_NAME else "lf_foot_contact"
    geom = model.geom(foot)
    ground_z = model.geom_pos[0][2]
    assert_close(
        data.geom_xpos[geom.id][2] - geom.size[0],
        ground_z,
        atol=1e-12,
        what="foot sphere on the ground [m]",
    )


@pytest.mark.parametrize("robot", [MJCF_LEG_NAME, MJCF_QUADRUPED_NAME])
def test_keyframes_close_the_loops_and_hold_with_the_servos(robot):
    model, data = _load(robot)
    names = [model.key(k).name for k in range(model.nkey)]
    assert names == (
        ["home", "stance"] if robot == MJCF_LEG_NAME else ["home", "stance", "trot_start"]
    )
    for name in ("home", "stance"):
        assert_close(model.key(name).qpos, model.qpos0, atol=0.0, what=f"{name} keyframe = qpos0")
    for name in names:
        mujoco.mj_resetDataKeyframe(model, data, model.key(name).id)
        assert _loop_gaps(model, data).max() <= 1e-12, f"{name}: loops open"
        # the keyframe's servo ctrl is its cylinder lengths (a Menagerie position actuator's target)
        servo = [k for k in range(model.nu) if model.actuator(k).name.endswith("_servo")]
        joints = model.actuator_trnid[servo, 0]
        assert_close(
            data.ctrl[servo],
            data.qpos[model.jnt_qposadr[joints]],
            atol=0.0,
            what=f"{name} servo targets [m]",
        )
        low, high = model.actuator_ctrlrange[servo].T
        assert np.all((low <= data.ctrl[servo]) & (data.ctrl[servo] <= high)), (
            f"{name}: ctrl outside the stroke"
        )


def test_trot_start_keyframe_is_the_trots_first_instant():
    from leg_pin.motion.trot import TrotSpec
    from leg_pin.quadruped.trot import trot_motion

    model, data = _load(MJCF_QUADRUPED_NAME)
    motion = trot_motion(TrotSpec("straight", TROT_START_STEP_M, 0.1), np.array([0.0]))
    mujoco.mj_resetDataKeyframe(model, data, model.key("trot_start").id)
    mujoco.mj_kinematics(model, data)
    trunk = data.xpos[model.body("trunk").id]
    for leg in ("lf", "rf", "lh", "rh"):
        foot = data.site_xpos[model.site(f"{leg}_I_on_foot").id] - trunk
        expected = motion.hips_m[leg] + motion.feet[leg].p[0]
        assert_close(foot, expected, atol=1e-12, what=f"{leg} foot at trot start [m]")
        assert_close(
            trunk[2] + expected[2] - FOOT_RADIUS_M,
            0.0,
            atol=1e-12,
            what=f"{leg} foot on the ground [m]",
        )


def test_quadruped_sensors_are_named_after_the_urdf():
    model, _ = _load(MJCF_QUADRUPED_NAME)
    names = {model.sensor(k).name: int(model.sensor_type[k]) for k in range(model.nsensor)}
    t = mujoco.mjtSensor
    expected = {
        "trunk_framequat": t.mjSENS_FRAMEQUAT,
        "trunk_gyro": t.mjSENS_GYRO,
        "trunk_accelerometer": t.mjSENS_ACCELEROMETER,
        "trunk_velocimeter": t.mjSENS_VELOCIMETER,
    }
    for leg in ("lf", "rf", "lh", "rh"):
        expected[f"{leg}_foot_touch"] = t.mjSENS_TOUCH
        for c in ACTUATED_JOINTS:
            expected.update(
                {
                    f"{leg}_{c}_jointpos": t.mjSENS_JOINTPOS,
                    f"{leg}_{c}_jointvel": t.mjSENS_JOINTVEL,
                    f"{leg}_{c}_actuatorfrc": t.mjSENS_JOINTACTFRC,
                }
            )
    assert names == {k: int(v) for k, v in expected.items()}


def test_standing_quadruped_sensors_read_the_state():
    model, data = _load(SCENE_NAMES[MJCF_QUADRUPED_NAME])
    mujoco.mj_resetDataKeyframe(
        model, data, model.key("home").id
    )  # the servos' ctrl: the stance lengths
    for _ in range(200):
        mujoco.mj_step(model, data)
    mujoco.mj_forward(
        model, data
    )  # sensors of the current state (mj_step evaluates them before integrating)

    def read(name):
        return data.sensor(name).data

    site = model.site("trunk_imu").id
    rotation = data.site_xmat[site].reshape(3, 3)
    assert_close(read("trunk_framequat"), data.qpos[3:7], atol=1e-15, what="trunk quaternion")
    assert_close(
        rotation @ read("trunk_velocimeter"), data.qvel[:3], atol=1e-12, what="trunk velocity [m/s]"
    )
    assert_close(
        read("trunk_gyro"), data.qvel[3:6], atol=1e-12, what="trunk angular velocity [rad/s]"
    )
    for leg in ("lf", "rf", "lh", "rh"):  # touch = the normal force of the foot's contacts
        geom, normal, wrench = model.geom(f"{leg}_foot_contact").id, 0.0, np.zeros(6)
        for i in range(data.ncon):
            if geom in (data.contact[i].geom1, data.contact[i].geom2):
                mujoco.mj_contactForce(model, data, i, wrench)
                normal += wrench[0]
        assert normal > 100.0, f"{leg} foot carries load"
        assert_close(read(f"{leg}_foot_touch")[0], normal, rtol=1e-12, what=f"{leg} touch [N]")
    # accelerometer = the site's acceleration minus gravity, in the site frame: against one step's
    # finite difference of the (site = trunk origin) velocity
    accelerometer_world = rotation @ read("trunk_accelerometer")
    v0 = data.qvel[:3].copy()
    mujoco.mj_step(model, data)
    finite_difference = (data.qvel[:3] - v0) / model.opt.timestep
    assert_close(
        accelerometer_world,
        finite_difference - model.opt.gravity,
        atol=1e-6,
        what="accelerometer [m/s^2]",
    )
    mujoco.mj_forward(model, data)
    name = "lf_cylinder_upper"
    assert_close(
        read(f"{name}_jointpos")[0],
        data.qpos[model.joint(name).qposadr[0]],
        atol=0,
        what="jointpos",
    )
    frc = (
        data.actuator_force[model.actuator(f"{name}_servo").id]
        + data.actuator_force[model.actuator(f"{name}_force").id]
    )
    assert_close(read(f"{name}_actuatorfrc")[0], frc, rtol=1e-12, what="actuatorfrc [N]")


def test_servo_ctrlrange_is_the_usable_stroke_and_groups_are_separate(params):
    model, _ = _load(MJCF_LEG_NAME)
    for name in ACTUATED_JOINTS:
        servo, force = model.actuator(f"{name}_servo"), model.actuator(f"{name}_force")
        l_stance = servo.biasprm[0] / servo.gainprm[0]
        lim = params.limits
        assert_close(
            servo.ctrlrange,
            [lim.stroke_min - l_stance, lim.stroke_max - l_stance],
            atol=1e-15,
            what=name,
        )
        assert (int(force.group[0]), int(servo.group[0])) == (FORCE_GROUP, SERVO_GROUP)


def test_mjcf_joint_limits_are_the_urdfs():
    import yourdfpy

    for urdf_name, mjcf_name in (
        ("hybrid_leg.urdf", MJCF_LEG_NAME),
        ("quadruped.urdf", MJCF_QUADRUPED_NAME),
    ):
        urdf = yourdfpy.URDF.load(
            str(REPO / "urdf" / urdf_name), load_meshes=False, build_scene_graph=False
        )
        model, _ = _load(mjcf_name)
        for joint in urdf.robot.joints:
            if joint.type == "fixed":
                continue
            jnt = model.joint(joint.name)
            assert jnt.limited[0], joint.name
            assert_close(
                jnt.range,
                [joint.limit.lower, joint.limit.upper],
                atol=0.0,
                what=f"{joint.name} range",
            )


@pytest.mark.parametrize("robot", [MJCF_LEG_NAME, MJCF_QUADRUPED_NAME])
def test_menagerie_conventions(robot, params):
    """Classes, geom groups, one actuator set on, servo ctrl = target length within the stroke,
    ``home``."""
    from leg_pin.model.mjcf import COLLISION_GROUP, VISUAL_GROUP

    model, data = _load(SCENE_NAMES[robot])  # the scene, as a user opens it
    assert (VISUAL_GROUP, COLLISION_GROUP) == (2, 3)
    text = (MJCF / robot).read_text()
    assert '<default class="visual">' in text and '<default class="collision">' in text
    robot_geoms = [k for k in range(model.ngeom) if model.geom(k).name != "ground"]
    collision = [k for k in robot_geoms if model.geom_contype[k]]
    assert sorted(model.geom(k).name for k in collision) == sorted(
        ["foot_contact"]
        if robot == MJCF_LEG_NAME
        else ["trunk_contact", *(f"{leg}_foot_contact" for leg in LEG)]
    )
    for k in robot_geoms:
        expected = COLLISION_GROUP if k in collision else VISUAL_GROUP
        assert model.geom_group[k] == expected, model.geom(k).name
        assert model.geom_conaffinity[k] == 0 and (model.geom_contype[k] == 0) == (
            k not in collision
        )
    # one actuator set acts by default: the servos; the force group is disabled
    assert model.opt.disableactuator == 1 << FORCE_GROUP
    servo = [k for k in range(model.nu) if model.actuator(k).name.endswith("_servo")]
    assert set(model.actuator_group[servo]) == {SERVO_GROUP}
    assert_close(
        model.actuator_ctrlrange[servo],
        [[params.limits.stroke_min, params.limits.stroke_max]] * len(servo),
        atol=0.0,
        what="servo ctrlrange = the stroke [m]",
    )
    # home holds the stance: a servo's force is kp (ctrl - l) - kv ldot, no offset
    assert np.all(model.actuator_biasprm[servo, 0] == 0.0)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    assert _loop_gaps(model, data).max() <= 1e-12
    for _ in range(2000):  # 0.1 s on the servos
        mujoco.mj_step(model, data)
    assert _loop_gaps(model, data).max() <= 1e-6
    assert np.linalg.norm(data.qvel) < 0.05, "home is a held pose"


LEG = ("lf", "rf", "lh", "rh")
