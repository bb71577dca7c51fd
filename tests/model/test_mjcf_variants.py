"""The quadruped's fast MJCF variants: the same robot as ``quadruped.xml`` (bodies, inertias,
joints, loops, contacts, actuators, sensors, keyframes, hence the same kinematic and dynamic maps),
only the step, the Jacobian, the loops' time constant and the servo gains changed; generated,
checked for drift, and standing on their servos with the loops closed."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.cli import main as leg_pin_main
from leg_pin.errors import LegPinValueError
from leg_pin.loaders.mujoco import load_mujoco, mujoco_from_parameters
from leg_pin.model.mjcf import (
    MJCF_QUADRUPED_NAME,
    MODELS,
    QUADRUPED_FILES,
    SCENE_NAMES,
    mjcf_files,
    model_settings,
    stale_mjcf_files,
)
from leg_pin.model.mjcf_settings import FAST, LEARNING, PRECISE

mujoco = pytest.importorskip("mujoco")

VARIANTS = [name for name in MODELS if name != PRECISE.name]
#: MjModel arrays that carry the robot (geometry, masses, joints, loops, contacts, actuators'
#: transmissions and ranges, sensors, keyframes): identical in every variant.
SAME = (
    "body_parentid body_pos body_quat body_ipos body_iquat body_mass body_inertia "
    "jnt_type jnt_bodyid jnt_pos jnt_axis jnt_range jnt_limited qpos0 qpos_spring "
    "dof_armature dof_damping dof_frictionloss "
    "geom_type geom_size geom_pos geom_quat geom_friction geom_solref geom_solimp geom_contype "
    "geom_conaffinity site_pos site_quat site_bodyid "
    "eq_type eq_obj1id eq_obj2id eq_data eq_solimp "
    "actuator_trntype actuator_trnid actuator_gear actuator_ctrlrange actuator_forcerange "
    "actuator_group sensor_type sensor_objid sensor_dim key_qpos key_ctrl"
).split()


@pytest.fixture(scope="module")
def models():
    return {name: load_mujoco("quadruped", model=name).model for name in MODELS}


def test_every_variant_is_written_and_checked_for_drift(tmp_path, capsys):
    files = mjcf_files()
    for name in MODELS:
        robot = QUADRUPED_FILES[name]
        assert robot in files and SCENE_NAMES[robot] in files
        assert f'<include file="{robot}"/>' in files[SCENE_NAMES[robot]]
    assert QUADRUPED_FILES[PRECISE.name] == MJCF_QUADRUPED_NAME
    urdf, mjcf = tmp_path / "urdf", tmp_path / "mjcf"
    urdf.mkdir()
    assert leg_pin_main(["generate-urdf", "--out", str(urdf)]) == 0
    assert stale_mjcf_files(mjcf) == []
    fast = mjcf / QUADRUPED_FILES["fast"]
    fast.write_text(fast.read_text().replace('timestep="0.001"', 'timestep="0.0005"', 1))
    capsys.readouterr()
    assert leg_pin_main(["generate-urdf", "--check", "--out", str(urdf)]) == 1
    assert QUADRUPED_FILES["fast"] in capsys.readouterr().err


@pytest.mark.parametrize("name", VARIANTS)
def test_a_variant_is_the_same_robot(models, name):
    precise, variant = models[PRECISE.name], models[name]
    for field in ("nq", "nv", "nbody", "njnt", "ngeom", "nsite", "neq", "nu", "nsensor", "nkey"):
        assert getattr(variant, field) == getattr(precise, field), field
    for field in SAME:
        assert_close(getattr(variant, field), getattr(precise, field), atol=1e-12, what=field)
    for k in range(precise.nbody):
        assert variant.body(k).name == precise.body(k).name


@pytest.mark.parametrize("name", VARIANTS)
def test_only_the_step_its_consequences_and_the_servo_gains_differ(models, name):
    settings, model = model_settings(name), models[name]
    assert settings.name == name and settings.timestep_s >= 2.5e-4
    assert model.opt.timestep == settings.timestep_s
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_EULER
    assert model.opt.jacobian == mujoco.mjtJacobian.mjJAC_DENSE
    assert_close(model.eq_solref, np.tile([2.0 * settings.timestep_s, 1.0], (24, 1)), atol=1e-15)
    servo = [k for k in range(model.nu) if model.actuator(k).name.endswith("_servo")]
    kp, kv = np.full(len(servo), settings.servo_kp_n_per_m), settings.servo_kv_n_s_per_m
    assert_close(model.actuator_gainprm[servo, 0], kp, rtol=1e-12, what="kp [N/m]")
    assert_close(model.actuator_biasprm[servo, 1], -kp, rtol=1e-12, what="-kp [N/m]")
    assert_close(model.actuator_biasprm[servo, 2], -kv + 0 * kp, rtol=1e-12, what="-kv [N s/m]")
    # the same stability margins as the precise file's servos: kv dt and kp dt^2 [kg]
    dt, p = settings.timestep_s, PRECISE
    assert_close(settings.servo_kv_n_s_per_m * dt, p.servo_kv_n_s_per_m * p.timestep_s, rtol=1e-12)
    assert_close(settings.servo_kp_n_per_m * dt**2, 50.0, rtol=1e-12)


@pytest.mark.parametrize("name", VARIANTS)
def test_a_variant_has_the_same_kinematic_and_dynamic_maps(models, name):
    """At random configurations: every body's pose, every site, the foot Jacobians, the mass matrix
    and the bias forces equal the precise model's to 1e-12."""
    precise, variant = models[PRECISE.name], models[name]
    data = {k: mujoco.MjData(m) for k, m in (("p", precise), ("v", variant))}
    rng = np.random.default_rng(7)
    feet = [precise.site(f"{leg}_foot_touch").id for leg in ("lf", "rf", "lh", "rh")]
    for _ in range(5):
        qpos = precise.qpos0 + rng.normal(0.0, 0.05, precise.nq)
        qvel = rng.normal(0.0, 0.5, precise.nv)
        out = {}
        for key, model in (("p", precise), ("v", variant)):
            d = data[key]
            d.qpos[:], d.qvel[:] = qpos, qvel
            mujoco.mj_normalizeQuat(model, d.qpos)
            mujoco.mj_fwdPosition(model, d)
            mujoco.mj_fwdVelocity(model, d)
            mass = np.zeros((model.nv, model.nv))
            mujoco.mj_fullM(model, d, mass)
            jac = np.zeros((len(feet), 3, model.nv))
            for j, site in enumerate(feet):
                mujoco.mj_jacSite(model, d, jac[j], None, site)
            out[key] = (d.xpos.copy(), d.xquat.copy(), d.site_xpos.copy(), jac, mass)
            out[key] += (d.qfrc_bias.copy(),)
        for what, a, b in zip(
            ("xpos", "xquat", "site", "jac", "M", "bias"), *out.values(), strict=True
        ):
            assert_close(b, a, atol=1e-12, rtol=1e-12, what=f"{name} {what}")


@pytest.mark.parametrize("name", VARIANTS)
def test_a_variant_stands_on_its_servos_with_its_loops_closed(name):
    """Half a second from ``home``, servos on: loops within 0.1 mm (measured 2.4 um at 1 ms, 10 um
    at 2 ms), trunk within 10 mm of where it started (the softer servos yield under the weight)."""
    robot = load_mujoco("quadruped", model=name)
    m, d = robot.model, robot.data
    mujoco.mj_resetDataKeyframe(m, d, m.key("home").id)
    mujoco.mj_forward(m, d)
    z0, worst = float(d.qpos[2]), 0.0
    for _ in range(10):
        mujoco.mj_step(m, d, nstep=round(0.05 / m.opt.timestep))
        worst = max(worst, float(robot.loop_gaps().max()))
    assert worst <= 1e-4, worst
    assert abs(float(d.qpos[2]) - z0) <= 0.010


def test_the_in_memory_variant_is_the_file():
    for name in VARIANTS:
        built = mujoco_from_parameters(robot="quadruped", model=name).model
        loaded = load_mujoco("quadruped", model=name).model
        assert built.opt.timestep == loaded.opt.timestep
        assert_close(built.body_inertia, loaded.body_inertia, atol=0.0, what="inertia")
        assert_close(built.actuator_gainprm, loaded.actuator_gainprm, atol=0.0, what="gains")


@pytest.mark.parametrize("bad", ["fats", "", None, 1])
def test_an_unknown_model_is_refused_in_one_line(bad):
    with pytest.raises(LegPinValueError, match="must be one of precise, fast, learning"):
        model_settings(bad)
    with pytest.raises(LegPinValueError, match="model = "):
        mujoco_from_parameters(robot="quadruped", model=bad)


def test_the_leg_has_the_precise_model_only():
    with pytest.raises(LegPinValueError, match="the leg has the 'precise' model only"):
        load_mujoco("leg", model="fast")
    assert FAST.timestep_s == 1e-3 and LEARNING.timestep_s == 2e-3
