"""leg_pin.loaders.load_pinocchio: the closed-loop Pinocchio models of the leg and the quadruped."""

import numpy as np
import pinocchio as pin
import pytest
from helpers import assert_close, random_reachable_feet

from leg_pin.errors import LegPinValueError
from leg_pin.loaders import load_pinocchio
from leg_pin.model.configuration import configuration_from_foot
from leg_pin.model.loader import ClosedLoopLeg, loop_residuals
from leg_pin.model.quadruped import ClosedLoopQuadruped, quadruped_configuration
from leg_pin.model.quadruped_description import LEG_NAMES


@pytest.mark.parametrize(
    ("robot", "nq", "nv", "loops", "mass_kg"),
    [("leg", 15, 15, 6, 16.75), ("quadruped", 67, 66, 24, 244.648)],
)
def test_structure_and_mass(robot, nq, nv, loops, mass_kg):
    model = load_pinocchio(robot)
    assert isinstance(model, ClosedLoopLeg if robot == "leg" else ClosedLoopQuadruped)
    assert (model.model.nq, model.model.nv) == (nq, nv)
    assert len(model.constraint_models) == len(model.loop_frames) == loops
    assert len(model.actuated_joints) == loops // 2  # three cylinders per leg, six loops per leg
    # 2 x 1200 N of weight over g = 9.81 m/s^2 is 244.648 kg for the quadruped.
    assert_close(pin.computeTotalMass(model.model), mass_kg, atol=5e-4, what=f"{robot} mass [kg]")


def test_packaged_and_in_memory_leg_are_the_same_model(params):
    packaged, generated = load_pinocchio("leg"), load_pinocchio("leg", params)
    q = configuration_from_foot(packaged, [0.1, 0.05, -0.8])
    for leg in (packaged, generated):
        assert_close(loop_residuals(leg, leg.create_data(), q), np.zeros((6, 3)), atol=1e-12, what="loop gaps [m]")
    assert str(generated.urdf_path) == "<generated>"
    assert_close(pin.computeTotalMass(generated.model), pin.computeTotalMass(packaged.model), rtol=1e-15, what="mass")


def test_quadruped_configuration_closes_every_loop(robot):
    robot_model = load_pinocchio("quadruped")
    feet = random_reachable_feet(4, seed=5)
    q = quadruped_configuration(robot_model, dict(zip(LEG_NAMES, feet, strict=True)))
    gaps = loop_residuals(robot_model, robot_model.create_data(), q)
    assert_close(gaps, np.zeros((24, 3)), atol=1e-12, what="quadruped loop gaps [m]")


def test_bad_robot_and_params_are_named(params, quadruped_params):
    with pytest.raises(LegPinValueError, match=r"robot 'hexapod' is not one of \['leg', 'quadruped'\]"):
        load_pinocchio("hexapod")
    with pytest.raises(LegPinValueError, match="params for robot 'quadruped' must be QuadrupedParameters"):
        load_pinocchio("quadruped", params)
    with pytest.raises(LegPinValueError, match="params for robot 'leg' must be LegParameters"):
        load_pinocchio("leg", quadruped_params)


def test_files_or_parameters_not_both(params, tmp_path):
    with pytest.raises(LegPinValueError, match="give the URDF files or the parameters, not both"):
        load_pinocchio("leg", params, urdf_path=tmp_path / "hybrid_leg.urdf")


def test_own_files_are_read(tmp_path):
    """A copied URDF + sidecar load the same quadruped from their new place (the path is kept)."""
    from leg_pin.loaders import robot_files

    urdf, sidecar = robot_files("quadruped")
    copy, copy_sidecar = tmp_path / "robot.urdf", tmp_path / "robot_loops.yaml"
    copy.write_text(urdf.read_text())
    copy_sidecar.write_text(sidecar.read_text())
    loaded = load_pinocchio("quadruped", urdf_path=copy, sidecar_path=copy_sidecar)
    assert loaded.urdf_path == copy and loaded.model.nv == 66 and len(loaded.constraint_models) == 24


@pytest.mark.parametrize("where", ["leg_pin", "leg_pin.model", "leg_pin.model.loader"])
def test_deprecated_leg_loaders_warn_and_name_the_replacement(where, params):
    """``load_leg`` / ``leg_from_parameters`` still load the same leg, with a warning naming load_pinocchio."""
    import importlib

    module = importlib.import_module(where)
    with pytest.warns(DeprecationWarning, match=r'use leg_pin\.loaders\.load_pinocchio\("leg"\)') as caught:
        old = module.load_leg()
    assert caught[0].filename == __file__  # the warning points at the caller's line
    with pytest.warns(DeprecationWarning, match=r'use leg_pin\.loaders\.load_pinocchio\("leg", params\)'):
        old_varied = module.leg_from_parameters(params)
    new = load_pinocchio("leg")
    assert old.urdf_path == new.urdf_path and old.loop_frames == new.loop_frames
    assert old_varied.urdf_text == load_pinocchio("leg", params).urdf_text
    assert "load_leg" not in getattr(module, "__all__", ())  # resolvable, no longer advertised


@pytest.mark.parametrize("where", ["leg_pin", "leg_pin.model", "leg_pin.model.quadruped"])
def test_the_deprecated_quadruped_loader_warns_and_names_the_replacement(where, robot):
    """``load_quadruped`` still loads the same robot, with a warning naming load_pinocchio."""
    import importlib

    module = importlib.import_module(where)
    with pytest.warns(DeprecationWarning, match=r'use leg_pin\.loaders\.load_pinocchio\("quadruped"\)') as caught:
        old = module.load_quadruped()
    assert caught[0].filename == __file__  # the warning points at the caller's line
    assert old.urdf_path == robot.urdf_path and old.model.nq == robot.model.nq == 67
    assert old.loop_frames == robot.loop_frames
    assert "load_quadruped" not in getattr(module, "__all__", ())  # resolvable, no longer advertised
