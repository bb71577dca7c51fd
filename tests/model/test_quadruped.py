"""The quadruped model: four legs (right ones mirrored) on a trunk, every loop closed."""

import math
import tempfile
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from helpers import (
    QUADRUPED_TEXT,
    assert_close,
    mutated_parameter_text,
    one_line,
    random_reachable_feet,
)
from hypothesis import HealthCheck, given, settings

from leg_pin.errors import (
    LegPinError,
    ParameterError,
)
from leg_pin.model.kinematics import inverse_kinematics
from leg_pin.model.loader import diagnose, loop_residuals
from leg_pin.model.quadruped import quadruped_configuration
from leg_pin.model.quadruped_description import (
    LEG_NAMES,
    MIRROR_Y,
    is_mirrored,
    load_quadruped_parameters,
)


def test_structure_and_weight(robot):
    assert robot.model.nq == 7 + 60 and robot.model.nv == 6 + 60
    assert len(robot.constraint_models) == 24 and len(robot.actuated_joints) == 12
    assert_close(
        pin.computeTotalMass(robot.model) * 9.81, 2400.0, atol=1e-9, what="robot weight m g"
    )
    for leg in LEG_NAMES:
        hip = robot.params.hip_position(leg)
        assert_close(np.abs(hip), [0.50, 0.25, 0.0], atol=0.0, what=f"{leg} hip")


def test_each_leg_reproduces_the_single_leg_in_its_hip_frame(robot):
    data = robot.create_data()
    rng = np.random.default_rng(3)
    feet = {leg: random_reachable_feet(25, seed=30 + i) for i, leg in enumerate(LEG_NAMES)}
    base = pin.SE3(pin.rpy.rpyToMatrix(*rng.uniform(-0.3, 0.3, 3)), rng.uniform(-1, 1, 3))
    qs = quadruped_configuration(robot, feet, base)
    # a right leg is the mirror image of the single leg that reaches the mirrored foot point
    poses = {
        leg: inverse_kinematics(p @ MIRROR_Y if is_mirrored(leg) else p) for leg, p in feet.items()
    }
    for k, q in enumerate(qs):
        assert np.abs(loop_residuals(robot, data, q)).max() <= 1e-12  # also updates the frames
        for leg in LEG_NAMES:
            hip = data.oMf[robot.hip_frame_ids[leg]]
            assert_close(
                hip.rotation, base.rotation, atol=1e-12, what=f"{leg} hip frame orientation"
            )
            mirror = MIRROR_Y if is_mirrored(leg) else np.eye(3)
            # foot: the requested point in this leg's own hip frame
            assert_close(
                hip.actInv(data.oMf[robot.foot_frame_ids[leg]]).translation,
                feet[leg][k],
                atol=1e-12,
                what=f"{leg} foot",
            )
            # every mechanism point: the single leg's point (mirrored for right legs)
            for point, analytic in poses[leg].points.items():
                frame = data.oMf[robot.point_frame_id(leg, point)]
                assert_close(
                    hip.actInv(frame).translation,
                    mirror @ analytic[k],
                    atol=1e-12,
                    what=f"{leg} point {point}",
                )


def test_mobility_is_six_plus_twelve(robot):
    q = quadruped_configuration(robot, {leg: [0.0, 0.0, -0.8] for leg in LEG_NAMES})
    d = diagnose(robot, q)
    assert (d.rows, d.rank, d.mobility) == (72, 48, 18), str(d)
    assert d.actuated_full_rank


def test_bad_leg_names_and_parameters(robot, tmp_path):
    with pytest.raises(LegPinError, match="unknown leg"):
        quadruped_configuration(
            robot, {"lf": [0, 0, -0.8], "rf": [0, 0, -0.8], "lh": [0, 0, -0.8], "xx": [0, 0, -0.8]}
        )
    with pytest.raises(LegPinError, match="unknown leg name 'front'"):
        robot.params.hip_position("front")
    path = tmp_path / "q.yaml"
    path.write_text(
        "trunk: {size_m: [1.2, 0.5, 0.25], robot_weight_n: 500.0}\n"
        "hips: {x_m: 0.5, y_m: 0.25, z_m: 0.0}\n"
    )
    with pytest.raises(ParameterError, match="robot_weight_n = 500.0 N gives a trunk mass of"):
        load_quadruped_parameters(path)
    path.write_text(
        "trunk: {size_m: [1.2, 0.5], robot_weight_n: 2400.0}\n"
        "hips: {x_m: 0.5, y_m: 0.25, z_m: 0.0}\n"
    )
    with pytest.raises(ParameterError, match="expected a list of 3 numbers"):
        load_quadruped_parameters(path)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=mutated_parameter_text(QUADRUPED_TEXT))
def test_mutated_quadruped_files_load_clear_of_collisions_or_fail_with_one_line(data):
    from leg_pin.errors import LegPinError
    from leg_pin.quadruped.clearance import check_clearance

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "mutated.yaml"
        path.write_bytes(data)
        try:
            params = load_quadruped_parameters(path)
            check_clearance(
                params
            )  # what every command checks after loading (legs clear at the stance)
        except LegPinError as exc:
            text = one_line(exc)
            assert text.strip() and "\n" not in text
        else:
            assert math.isfinite(params.robot_weight) and params.robot_weight > 0
            assert all(math.isfinite(v) and v > 0 for v in params.trunk_size)


@pytest.mark.parametrize(
    "old, new, message",
    [
        (
            "robot_weight_n: ",
            "robot_weight_n: " + "9" * 400 + " #",
            "trunk.robot_weight_n = <integer of about 400 digits>",
        ),
        (
            "size_m: ",
            "size_m: [1.0e+200, 0.4, 0.2] #",
            "the trunk's inertia overflows the float range",
        ),
        ("x_m: ", "x_m: .nan #", "hips.x_m = nan: must be finite"),
    ],
)
def test_quadruped_file_values_at_the_edges_name_the_key(tmp_path, old, new, message):
    lines = QUADRUPED_TEXT.splitlines()
    i = next(k for k, line in enumerate(lines) if line.strip().startswith(old))
    indent = lines[i][: len(lines[i]) - len(lines[i].lstrip())]
    lines[i] = indent + new
    path = tmp_path / "q.yaml"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(ParameterError) as info:
        load_quadruped_parameters(path)
    assert message in one_line(info.value)
    with pytest.raises(ParameterError, match="expected LegParameters, got str"):
        load_quadruped_parameters(None, leg="leg")  # type: ignore[arg-type]
