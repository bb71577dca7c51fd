"""The Pinocchio model with its loop closures against the analytic kinematics."""

import dataclasses

import numpy as np
import pinocchio as pin
import pytest
from helpers import (
    assert_close,
    random_reachable_feet,
)

from leg_pin.errors import (
    ModelFileError,
    ParameterError,
    SingularityError,
    WorkspaceError,
)
from leg_pin.loaders import load_pinocchio
from leg_pin.model.builders import leg_from_parameters
from leg_pin.model.configuration import (
    close_loops,
    configuration_from_foot,
    configuration_from_lengths,
)
from leg_pin.model.kinematics import inverse_kinematics
from leg_pin.model.loader import diagnose, loop_residuals, urdf_dir
from leg_pin.model.params import default_parameters

FEET = random_reachable_feet(100, seed=11)


def test_structure(leg):
    assert leg.model.nq == leg.model.nv == 15
    assert len(leg.constraint_models) == 6 and leg.constraint_size == 18
    assert leg.actuated_joints == ["cylinder_upper", "cylinder_lower", "cylinder_swing"]
    for name in leg.actuated_joints:
        assert leg.model.joints[leg.model.getJointId(name)].shortname() == "JointModelPX"
    hip = leg.model.joints[leg.model.getJointId("hip_roll")]
    assert hip.shortname() == "JointModelRX"


def test_frames_match_analytic_points(leg, params):
    data = leg.create_data()
    pose = inverse_kinematics(FEET)
    qs = configuration_from_foot(leg, FEET)
    worst_point, worst_loop = 0.0, 0.0
    for k, q in enumerate(qs):
        residual = loop_residuals(leg, data, q)  # also runs the frame kinematics
        worst_loop = max(worst_loop, float(np.abs(residual).max()))
        for name, fid in leg.point_frame_ids.items():
            worst_point = max(
                worst_point, float(np.abs(data.oMf[fid].translation - pose.points[name][k]).max())
            )
        assert_close(
            data.oMf[leg.foot_frame_id].translation, FEET[k], atol=1e-12, what="foot frame"
        )
        # joint coordinates of the cylinders are the pivot-to-pivot lengths
        assert_close(q[leg.actuated_idx_q], pose.lengths[k], atol=0.0, what="actuated q = lengths")
    assert worst_point <= 1e-12, f"largest point error {worst_point:.3e} m"
    assert worst_loop <= 1e-12, f"largest loop residual {worst_loop:.3e} m"


def test_mobility_is_three_everywhere(leg):
    data = leg.create_data()
    for q in configuration_from_foot(leg, FEET[:40]):
        d = diagnose(leg, q, data)
        assert (d.rows, d.rank, d.mobility, d.redundant_rows) == (18, 12, 3, 6), str(d)
        assert d.actuated_full_rank, str(d)
        # the gap between kept and dropped singular values is wide: the rank is not a close call
        assert d.singular_values[11] > 1e-3 and d.singular_values[12] < 1e-12, d.singular_values


def _expected_mass_and_com(params, pose, k):
    """Centre of mass from the parameter table and the analytic points (independent of the URDF)."""
    m, g = params.inertia, params.geometry
    p = {n: v[k] for n, v in pose.points.items()}

    def along(a, b, dist):
        u = (p[b] - p[a]) / np.linalg.norm(p[b] - p[a])
        return p[a] + dist * u

    phi = pose.phi[k]
    rot = np.array([[1, 0, 0], [0, np.cos(phi), -np.sin(phi)], [0, np.sin(phi), np.cos(phi)]])
    bodies = [
        (m.barrel.mass, along("B", "A", m.barrel.com)),
        (m.barrel.mass, along("C", "D", m.barrel.com)),
        (m.barrel.mass, along("N", "K", m.barrel.com)),
        (m.piston_rod.mass, along("A", "B", m.piston_rod.com)),
        (m.piston_rod.mass, along("D", "C", m.piston_rod.com)),
        (m.piston_rod.mass, along("K", "N", m.piston_rod.com)),
        (m.crank.mass, along("O", "F", m.crank.com)),
        (m.crank.mass, along("O", "E", m.crank.com)),
        (m.cross_rod.mass, p["G"]),
        (m.cross_rod.mass, p["G"]),
        (m.end_rod.mass, 0.5 * (p["H"] + p["I"])),
        (m.end_rod.mass, 0.5 * (p["J"] + p["I"])),
        (m.foot.mass, p["I"]),
        (m.collar.mass, p["G"]),
        (m.leg_frame.mass, rot @ np.array(m.leg_frame.com_xyz)),
    ]
    assert len(bodies) == 15 and g.l > 0
    total = sum(b[0] for b in bodies)
    return total, sum(b[0] * b[1] for b in bodies) / total


def test_total_mass_and_centre_of_mass(leg, params):
    data = leg.create_data()
    pose = inverse_kinematics(FEET[:30])
    for k, q in enumerate(configuration_from_foot(leg, FEET[:30])):
        mass, com = _expected_mass_and_com(params, pose, k)
        assert_close(pin.computeTotalMass(leg.model), 16.75, atol=1e-12, what="total mass")
        assert_close(mass, 16.75, atol=1e-12, what="table mass")
        assert_close(pin.centerOfMass(leg.model, data, q), com, atol=1e-12, what="centre of mass")


def test_configuration_from_lengths(leg):
    pose = inverse_kinematics(FEET[:10])
    assert_close(
        configuration_from_lengths(leg, pose.lengths),
        configuration_from_foot(leg, FEET[:10]),
        atol=1e-12,
        what="q from lengths vs q from foot",
    )
    q = configuration_from_foot(leg, FEET[0])
    assert q.shape == (15,)


def test_newton_projection_closes_loops(leg):
    data = leg.create_data()
    rng = np.random.default_rng(5)
    for q in configuration_from_foot(leg, FEET[:10]):
        q0 = q + 0.02 * rng.standard_normal(q.shape)
        closed = close_loops(leg, q0)
        assert np.abs(loop_residuals(leg, data, closed)).max() <= 1e-12
        q0[leg.actuated_idx_q] = q[leg.actuated_idx_q] + 0.002 * rng.standard_normal(
            3
        )  # stay assemblable
        held = close_loops(leg, q0, hold_actuated=True)
        assert np.abs(loop_residuals(leg, data, held)).max() <= 1e-12
        assert_close(
            held[leg.actuated_idx_q], q0[leg.actuated_idx_q], atol=0.0, what="held cylinder lengths"
        )
    with pytest.raises(WorkspaceError, match="finite vector of size nq = 15"):
        close_loops(leg, np.full(15, np.nan))
    with pytest.raises(SingularityError, match="did not converge"):
        close_loops(leg, np.full(15, 3.0), max_iterations=3)
    q_bad = configuration_from_foot(leg, FEET[0])
    q_bad[leg.actuated_idx_q[1]] = (
        0.20  # shorter than l6 - l5: the lower cylinder cannot reach its crank
    )
    with pytest.raises(SingularityError, match=r"cylinder lengths held at \[.*0.2"):
        close_loops(leg, q_bad, hold_actuated=True)


def test_sidecar_errors(tmp_path):
    urdf = urdf_dir() / "hybrid_leg.urdf"
    sidecar = urdf_dir() / "hybrid_leg.loops.yaml"
    bad = tmp_path / "hybrid_leg.urdf"
    bad.write_text(urdf.read_text())
    (tmp_path / "hybrid_leg.loops.yaml").write_text(
        sidecar.read_text().replace("G_on_rod_fgj", "G_on_nowhere")
    )
    with pytest.raises(ModelFileError, match="frame 'G_on_nowhere' is not in the URDF"):
        load_pinocchio("leg", urdf_path=bad)
    (tmp_path / "hybrid_leg.loops.yaml").write_text(
        sidecar.read_text().replace("cylinder_swing", "cylinder_x")
    )
    with pytest.raises(ModelFileError, match="actuated joint 'cylinder_x' is not in the URDF"):
        load_pinocchio("leg", urdf_path=bad)
    (tmp_path / "hybrid_leg.loops.yaml").write_text("closed_loop: []\ntype: []\n")
    with pytest.raises(ModelFileError, match="missing key 'name_mot'"):
        load_pinocchio("leg", urdf_path=bad)
    (tmp_path / "hybrid_leg.loops.yaml").write_text(sidecar.read_text().replace("- 3d", "- 4d", 1))
    with pytest.raises(ModelFileError, match="unknown loop type '4d'"):
        load_pinocchio("leg", urdf_path=bad)
    with pytest.raises(ModelFileError, match="does not exist"):
        load_pinocchio("leg", urdf_path=tmp_path / "nothing.urdf")


def test_leg_from_varied_parameters_matches_its_kinematics(params):
    """The in-memory model of varied parameters follows the analytic model of the same
    parameters."""
    varied = params.replace(
        geometry__l7=0.12, geometry__l10=0.28, nominal_height=0.75
    ).with_mass_scale(2.0)
    leg = load_pinocchio("leg", varied)
    data = leg.create_data()
    feet = random_reachable_feet(10, seed=4, params=varied)
    pose = inverse_kinematics(feet, varied)
    for k, q in enumerate(configuration_from_foot(leg, feet, varied)):
        assert np.abs(loop_residuals(leg, data, q)).max() <= 1e-12
        for name, fid in leg.point_frame_ids.items():
            assert_close(
                data.oMf[fid].translation, pose.points[name][k], atol=1e-12, what=f"point {name}"
            )
    assert_close(pin.computeTotalMass(leg.model), 2 * 16.75, atol=1e-12, what="scaled mass")


def test_leg_from_parameters_validates():
    with pytest.raises(ParameterError, match="expected LegParameters, got dict"):
        leg_from_parameters({})  # type: ignore[arg-type]
    p = default_parameters()
    broken = dataclasses.replace(
        p,
        inertia=dataclasses.replace(p.inertia, foot=dataclasses.replace(p.inertia.foot, mass=-1.0)),
    )
    with pytest.raises(ParameterError, match=r"leg_from_parameters: inertia\.foot\.mass = -1.0"):
        leg_from_parameters(broken)
    assert isinstance(leg_from_parameters(p).model, pin.Model)
