"""Pinocchio from the MJCF (Pinocchio's own MJCF parser, loops from the site connects) is the same
multibody system as Pinocchio from the URDF with the loop sidecar: at 10 random closed
configurations, mapped joint by joint by name, the mass matrices, the bias forces (rnea with a
random velocity), the constraint points, residuals and Jacobians agree to 1e-12, leg and
quadruped."""

import numpy as np
import pinocchio as pin
import pytest
from helpers import assert_close, random_reachable_feet

from leg_pin.errors import ModelFileError
from leg_pin.loaders.pinocchio_mjcf import load_pinocchio_mjcf
from leg_pin.model.configuration import configuration_from_foot
from leg_pin.model.description import LOOP_CLOSURES
from leg_pin.model.mjcf import build_leg_mjcf
from leg_pin.model.quadruped import quadruped_configuration
from leg_pin.model.quadruped_description import LEG_NAMES, quadruped_loops

SAMPLES = 10
TOL = 1e-12
#: Relative to each quantity's largest entry: the URDF and the MJCF are two independent roundings of
#: the model to 13 significant digits, so masses and forces computed from them agree to about 1e-13
#: of scale.
FILE_RTOL = 1e-12


def _index_maps(urdf: pin.Model, mjcf: pin.Model) -> tuple[np.ndarray, np.ndarray]:
    """For each MJCF-model q / v index, the URDF-model index of the same coordinate (joints by
    name)."""
    iq, iv = np.zeros(mjcf.nq, dtype=int), np.zeros(mjcf.nv, dtype=int)
    for joint_id in range(1, mjcf.njoints):
        name = mjcf.names[joint_id]
        other = urdf.joints[urdf.getJointId("root_joint" if name == "trunk_free" else name)]
        mine = mjcf.joints[joint_id]
        assert (mine.nq, mine.nv) == (other.nq, other.nv), name
        iq[mine.idx_q : mine.idx_q + mine.nq] = np.arange(other.idx_q, other.idx_q + other.nq)
        iv[mine.idx_v : mine.idx_v + mine.nv] = np.arange(other.idx_v, other.idx_v + other.nv)
    return iq, iv


def _constraints(model, constraint_models, q):
    """World points of both ends of every loop (2, n, 3) [m] and the stacked constraint Jacobian."""
    data = model.createData()
    datas = [cm.createData() for cm in constraint_models]
    pin.initConstraintDynamics(model, data, constraint_models, datas)
    pin.computeJointJacobians(model, data, q)
    points = np.array(
        [
            [
                (data.oMi[cm.joint1_id] * cm.joint1_placement).translation
                for cm in constraint_models
            ],
            [
                (data.oMi[cm.joint2_id] * cm.joint2_placement).translation
                for cm in constraint_models
            ],
        ]
    )
    return points, pin.getConstraintsJacobian(model, data, constraint_models, datas)


def _configurations(robot: str, urdf_robot, rng) -> np.ndarray:
    feet = random_reachable_feet(SAMPLES * (1 if robot == "leg" else 4), seed=16)
    if robot == "leg":
        return configuration_from_foot(urdf_robot, feet)
    qs = []
    for k in range(SAMPLES):
        mirror = np.array([1.0, -1.0, 1.0])
        legs = {
            leg: feet[4 * k + i] * (mirror if leg.startswith("r") else 1.0)
            for i, leg in enumerate(LEG_NAMES)
        }
        base = pin.SE3(pin.Quaternion(rng.normal(size=4)).normalized().matrix(), rng.normal(size=3))
        qs.append(quadruped_configuration(urdf_robot, legs, base))
    return np.array(qs)


@pytest.fixture(scope="module")
def models(leg, robot):
    return {
        "leg": (leg, load_pinocchio_mjcf("leg")),
        "quadruped": (robot, load_pinocchio_mjcf("quadruped")),
    }


@pytest.mark.parametrize(
    ("name", "loops"), [("leg", list(LOOP_CLOSURES)), ("quadruped", quadruped_loops())]
)
def test_pinocchio_from_mjcf_equals_pinocchio_from_urdf(models, name, loops):
    robot = name
    urdf, mjcf = models[robot]
    assert mjcf.loop_frames == loops and mjcf.actuated_joints == urdf.actuated_joints
    assert_close(
        sum(i.mass for i in mjcf.model.inertias),
        sum(i.mass for i in urdf.model.inertias),
        atol=1e-12,
    )
    iq, iv = _index_maps(urdf.model, mjcf.model)
    # the maps are permutations: every URDF coordinate is one of the MJCF model's, none twice
    assert sorted(iq) == list(range(urdf.model.nq)) and sorted(iv) == list(range(urdf.model.nv))
    assert not np.array_equal(iv, np.arange(urdf.model.nv)), (
        "the orders differ: the test exercises the map"
    )
    joints = 7 if robot == "quadruped" else 0  # the free flyer's limits are not the file's
    lower, upper = (
        urdf.model.lowerPositionLimit[iq][joints:],
        urdf.model.upperPositionLimit[iq][joints:],
    )
    assert_close(mjcf.model.lowerPositionLimit[joints:], lower, atol=1e-15, what="lower limits")
    assert_close(mjcf.model.upperPositionLimit[joints:], upper, atol=1e-15, what="upper limits")
    rng = np.random.default_rng(16)
    du, dm = urdf.model.createData(), mjcf.model.createData()
    rank = {"leg": 12, "quadruped": 48}[robot]
    for q_u in _configurations(robot, urdf, rng):
        v_u = rng.normal(size=urdf.model.nv)
        q_m, v_m = q_u[iq], v_u[iv]
        m_u, m_m = pin.crba(urdf.model, du, q_u), pin.crba(mjcf.model, dm, q_m)
        m_u, m_m = np.triu(m_u) + np.triu(m_u, 1).T, np.triu(m_m) + np.triu(m_m, 1).T
        assert_close(
            m_m, m_u[np.ix_(iv, iv)], rtol=FILE_RTOL, what=f"{robot} mass matrix [kg, kg m, kg m^2]"
        )
        b_u = pin.rnea(urdf.model, du, q_u, v_u, np.zeros(urdf.model.nv))
        b_m = pin.rnea(mjcf.model, dm, q_m, v_m, np.zeros(mjcf.model.nv))
        assert_close(b_m, b_u[iv], rtol=FILE_RTOL, what=f"{robot} bias forces [N, N m]")
        points_u, jac_u = _constraints(urdf.model, urdf.constraint_models, q_u)
        points_m, jac_m = _constraints(mjcf.model, mjcf.constraint_models, q_m)
        assert_close(points_m, points_u, atol=TOL, what=f"{robot} loop points [m]")
        assert np.abs(points_m[0] - points_m[1]).max() <= TOL, "loops closed in the MJCF model"
        assert_close(jac_m, jac_u[:, iv], atol=TOL, what=f"{robot} constraint Jacobian")
        sv = np.linalg.svd(jac_m, compute_uv=False)
        assert int(np.sum(sv > 1e-9 * sv[0])) == rank


def test_stance_reference_configuration_closes_the_loops(models):
    for robot in ("leg", "quadruped"):
        mjcf = models[robot][1]
        points, _ = _constraints(
            mjcf.model, mjcf.constraint_models, mjcf.model.referenceConfigurations["qpos0"]
        )
        assert np.abs(points[0] - points[1]).max() <= TOL


def test_a_body_without_inertial_is_a_one_line_pinocchio_error(tmp_path):
    text = build_leg_mjcf().replace('<inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>', "", 1)
    path = tmp_path / "leg.xml"
    path.write_text(text)
    with pytest.raises(
        ModelFileError, match="Pinocchio cannot build a model from .*inertia"
    ) as info:
        load_pinocchio_mjcf("leg", path)
    assert "\n" not in str(info.value)


def test_a_scene_file_names_the_robot_file_to_load():
    from leg_pin.loaders.mujoco import mjcf_dir

    with pytest.raises(
        ModelFileError, match="includes 'quadruped.xml'.*load the robot file it includes"
    ):
        load_pinocchio_mjcf("quadruped", mjcf_dir() / "scene_quadruped.xml")
