"""leg_pin.loaders.load_mujoco_urdf: MuJoCo's tree from the URDF with the loops as connect
equalities; at leg_pin's closed-loop configurations (mapped joint by joint by name) every loop is
closed in MuJoCo too and the loop sites sit where Pinocchio puts the loop frames."""

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from helpers import assert_close, random_reachable_feet

from leg_pin.errors import LegPinValueError, MujocoAssemblyError, WorkspaceError
from leg_pin.loaders import load_mujoco, load_mujoco_urdf
from leg_pin.loaders.mujoco import mujoco_from_parameters
from leg_pin.model.configuration import configuration_from_foot
from leg_pin.model.mjcf import stance_joint_values
from leg_pin.model.quadruped import quadruped_configuration
from leg_pin.model.quadruped_description import LEG_NAMES

#: Largest loop gap accepted in MuJoCo at a closed-loop q [m] (leg_pin closes loops to ~1e-15 m).
GAP_TOL_M = 1e-9


def _qpos(mj: mujoco.MjModel, model: pin.Model, q: np.ndarray) -> np.ndarray:
    """MuJoCo qpos of a Pinocchio q, joint by joint by name (free joint: quaternion w first)."""
    qpos = np.zeros(mj.nq)
    for j in range(mj.njnt):
        adr = mj.jnt_qposadr[j]
        if mj.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            qpos[adr : adr + 3] = q[:3]
            qpos[adr + 3] = q[6]  # Pinocchio (x, y, z, w) -> MuJoCo (w, x, y, z)
            qpos[adr + 4 : adr + 7] = q[3:6]
        else:
            qpos[adr] = q[model.joints[model.getJointId(mj.joint(j).name)].idx_q]
    return qpos


def _gaps_and_sites(mj: mujoco.MjModel, qpos: np.ndarray):
    data = mujoco.MjData(mj)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(mj, data)
    gaps = np.array(
        [data.site_xpos[mj.eq_obj1id[e]] - data.site_xpos[mj.eq_obj2id[e]] for e in range(mj.neq)]
    )
    return gaps, {mj.site(s).name: data.site_xpos[s].copy() for s in range(mj.nsite)}


def _check(mj: mujoco.MjModel, pin_model, q: np.ndarray) -> None:
    gaps, sites = _gaps_and_sites(mj, _qpos(mj, pin_model.model, q))
    assert_close(gaps, np.zeros_like(gaps), atol=GAP_TOL_M, what="MuJoCo loop gaps [m]")
    data = pin_model.create_data()
    pin.framesForwardKinematics(pin_model.model, data, q)
    for name, position in sites.items():
        expected = data.oMf[pin_model.model.getFrameId(name)].translation
        assert_close(position, expected, atol=1e-9, what=f"site {name} vs Pinocchio frame [m]")


@pytest.mark.parametrize(
    ("robot", "nq", "nv", "neq", "mass_kg"),
    [("leg", 15, 15, 6, 16.75), ("quadruped", 67, 66, 24, 244.648)],
)
def test_structure_and_mass(robot, nq, nv, neq, mass_kg):
    mj, spec = load_mujoco_urdf(robot)
    assert isinstance(spec, mujoco.MjSpec)
    assert (mj.nq, mj.nv, mj.neq) == (nq, nv, neq)
    assert all(mj.eq_type[e] == mujoco.mjtEq.mjEQ_CONNECT for e in range(mj.neq))
    assert all(mj.eq_objtype[e] == mujoco.mjtObj.mjOBJ_SITE for e in range(mj.neq))
    assert mj.njnt == (15 if robot == "leg" else 61)  # quadruped: the free joint + 60
    assert_close(mj.body_mass.sum(), mass_kg, atol=5e-4, what=f"{robot} MuJoCo mass [kg]")


def test_leg_loops_are_closed_at_leg_pin_configurations(leg):
    mj, _ = load_mujoco_urdf("leg")
    for q in configuration_from_foot(leg, random_reachable_feet(10, seed=31)):
        _check(mj, leg, q)
    # not vacuous: a cylinder 1 mm longer opens its loop by about that much
    q = configuration_from_foot(leg, [0.05, 0.02, -0.8])
    q[leg.model.joints[leg.model.getJointId("cylinder_upper")].idx_q] += 1e-3
    gaps, _ = _gaps_and_sites(mj, _qpos(mj, leg.model, q))
    assert np.linalg.norm(gaps, axis=1).max() > 5e-4


def test_quadruped_loops_are_closed_with_the_trunk_anywhere(robot):
    mj, _ = load_mujoco_urdf("quadruped")
    base = pin.SE3(pin.rpy.rpyToMatrix(-0.2, 0.1, 0.7), np.array([1.0, 0.3, 0.85]))
    for seed in (41, 42):
        feet = random_reachable_feet(4, seed=seed)
        _check(
            mj,
            robot,
            quadruped_configuration(robot, dict(zip(LEG_NAMES, feet, strict=True)), base_pose=base),
        )


def test_unknown_robot():
    with pytest.raises(LegPinValueError, match="robot 'Leg' is not one of"):
        load_mujoco_urdf("Leg")


def _hanging_loop_gap(mj: mujoco.MjModel, params, seconds: float) -> float:
    """Largest loop gap [m] over ``seconds`` of the robot hanging unactuated from the stance pose.

    The leg hangs from its fixed hip; the quadruped's trunk is welded where it is (at the origin).
    """
    stance = stance_joint_values(params)
    data = mujoco.MjData(mj)
    for j in range(mj.njnt):
        if (
            mj.jnt_type[j] != mujoco.mjtJoint.mjJNT_FREE
        ):  # the free joint's qpos0: at the origin, upright
            name = mj.joint(j).name
            data.qpos[mj.jnt_qposadr[j]] = stance[name if name in stance else name.split("_", 1)[1]]
    loops = mj.eq_type == mujoco.mjtEq.mjEQ_CONNECT
    one, two = mj.eq_obj1id[loops], mj.eq_obj2id[loops]
    worst, fastest = 0.0, 0.0
    for _ in range(round(seconds / mj.opt.timestep)):
        mujoco.mj_step(mj, data)
        worst = max(
            worst, float(np.linalg.norm(data.site_xpos[one] - data.site_xpos[two], axis=1).max())
        )
        fastest = max(fastest, float(np.abs(data.qvel).max()))
    assert 0.1 < fastest < 100, (
        f"the robot swings under gravity, and stays finite (fastest joint {fastest:.3g})"
    )
    return worst


def test_the_urdf_model_simulates_with_the_mjcf_settings():
    mj, _ = load_mujoco_urdf("leg")
    generated = load_mujoco("leg").model
    for name in (
        "timestep",
        "integrator",
        "solver",
        "iterations",
        "tolerance",
        "cone",
        "impratio",
        "gravity",
    ):
        assert_close(
            getattr(mj.opt, name), getattr(generated.opt, name), atol=0.0, what=f"opt.{name}"
        )
    assert_close(mj.eq_solref, generated.eq_solref, atol=0.0, what="connect solref")
    assert_close(mj.eq_solimp, generated.eq_solimp, atol=0.0, what="connect solimp")


def test_the_hanging_leg_keeps_its_loops_closed(params):
    mj, _ = load_mujoco_urdf("leg")
    # measured over 1 s: 1.2e-7 m (MuJoCo's defaults: 5.3e-3 m, below)
    assert _hanging_loop_gap(mj, params, 1.0) <= 1e-6
    defaults, _ = load_mujoco_urdf(
        "leg", timestep_s=2e-3, loop_solref=(0.02, 1.0), loop_solimp=(0.9, 0.95, 0.001, 0.5, 2)
    )
    assert _hanging_loop_gap(defaults, params, 1.0) > 1e-3, (
        "MuJoCo's default softness opens the loops by mm"
    )


def test_the_hanging_quadruped_keeps_its_loops_closed(params):
    _, spec = load_mujoco_urdf("quadruped")
    trunk = spec.worldbody.first_body()
    spec.add_equality(
        type=mujoco.mjtEq.mjEQ_WELD,
        objtype=mujoco.mjtObj.mjOBJ_BODY,
        name1=trunk.name,
        name2="world",
    )
    # measured over 0.5 s: 1.3e-7 m (1 s: 1.3e-7 m; MuJoCo's defaults: 5.3e-3 m)
    assert _hanging_loop_gap(spec.compile(), params, 0.5) <= 1e-6


def test_a_timestep_that_is_not_positive_and_a_short_solref_are_refused():
    with pytest.raises(LegPinValueError, match="timestep_s"):
        load_mujoco_urdf("leg", timestep_s=0.0)
    with pytest.raises(LegPinValueError, match="loop_solref"):
        load_mujoco_urdf("leg", loop_solref=(1e-4,))
    with pytest.raises(LegPinValueError, match=r"loop_solimp = .*expected 5 finite numbers"):
        load_mujoco_urdf("leg", loop_solimp=(0.9, "x", 0.001, 0.5, 2))
    with pytest.raises(LegPinValueError, match="loop_solref"):
        load_mujoco_urdf("leg", loop_solref=(float("nan"), 1.0))


def test_a_stance_outside_the_workspace_is_one_assembly_error_with_its_height(params):
    """The stance pose's error passes through as it is (typed, not told by its text), never wrapped
    twice."""
    with pytest.raises(MujocoAssemblyError) as info:
        # stretched far down, the upper cylinder needs 0.301 m; the links' reference pose (knee at
        # mid range) 0.283 m
        mujoco_from_parameters(params.replace(nominal_height=0.95, limits__stroke_max=0.30))
    err = info.value
    assert isinstance(err, WorkspaceError) and err.stance_height_m == 0.95
    text = str(err)
    assert text.startswith(
        "cannot assemble the leg for MuJoCo at its stance pose (foot at (0, 0, -0.95) m): "
    )
    assert "violates l2 (upper cylinder) <= stroke_max = 0.3 m" in text
    assert text.count("cannot assemble") == 1 and text.endswith(err.reason)
    assert err.reason.startswith("foot point outside the workspace: sample 0, ")


def test_another_pose_outside_the_workspace_is_an_assembly_error_without_a_height(params):
    """A pose other than the stance (here the reference pose of the links) is wrapped once,
    typed."""
    with pytest.raises(MujocoAssemblyError) as info:
        mujoco_from_parameters(params.replace(geometry__l1=0.5))
    err = info.value
    assert err.stance_height_m is None
    assert str(err) == f"cannot assemble the leg for MuJoCo: {err.reason}"
    assert err.reason.startswith("leg angles outside the workspace: sample 0, ")
    assert isinstance(err.__cause__, WorkspaceError) and str(err.__cause__) == err.reason
