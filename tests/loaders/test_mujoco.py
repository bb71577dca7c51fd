"""leg_pin.loaders.load_mujoco_urdf: MuJoCo's tree from the URDF with the loops as connect
equalities; at leg_pin's closed-loop configurations (mapped joint by joint by name) every loop is
closed in MuJoCo too and the loop sites sit where Pinocchio puts the loop frames."""

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from helpers import assert_close, random_reachable_feet

from leg_pin.errors import LegPinValueError
from leg_pin.loaders import load_mujoco_urdf
from leg_pin.model.configuration import configuration_from_foot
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
    gaps = np.array([data.site_xpos[mj.eq_obj1id[e]] - data.site_xpos[mj.eq_obj2id[e]] for e in range(mj.neq)])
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
        _check(mj, robot, quadruped_configuration(robot, dict(zip(LEG_NAMES, feet, strict=True)), base_pose=base))


def test_unknown_robot():
    with pytest.raises(LegPinValueError, match="robot 'Leg' is not one of"):
        load_mujoco_urdf("Leg")
