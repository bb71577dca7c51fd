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
        assert_close(
            loop_residuals(leg, leg.create_data(), q),
            np.zeros((6, 3)),
            atol=1e-12,
            what="loop gaps [m]",
        )
    assert str(generated.urdf_path) == "<generated>"
    assert_close(
        pin.computeTotalMass(generated.model),
        pin.computeTotalMass(packaged.model),
        rtol=1e-15,
        what="mass",
    )


def test_quadruped_configuration_closes_every_loop(robot):
    robot_model = load_pinocchio("quadruped")
    feet = random_reachable_feet(4, seed=5)
    q = quadruped_configuration(robot_model, dict(zip(LEG_NAMES, feet, strict=True)))
    gaps = loop_residuals(robot_model, robot_model.create_data(), q)
    assert_close(gaps, np.zeros((24, 3)), atol=1e-12, what="quadruped loop gaps [m]")


def test_bad_robot_and_params_are_named(params, quadruped_params):
    with pytest.raises(
        LegPinValueError, match=r"robot 'hexapod' is not one of \['leg', 'quadruped'\]"
    ):
        load_pinocchio("hexapod")
    with pytest.raises(
        LegPinValueError, match="params for robot 'quadruped' must be QuadrupedParameters"
    ):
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
    assert (
        loaded.urdf_path == copy and loaded.model.nv == 66 and len(loaded.constraint_models) == 24
    )


@pytest.mark.parametrize(
    ("where", "name"),
    [
        (where, name)
        for where, names in (
            ("leg_pin", ("load_leg", "leg_from_parameters", "load_quadruped")),
            ("leg_pin.model", ("load_leg", "leg_from_parameters", "load_quadruped")),
            ("leg_pin.model.loader", ("load_leg", "leg_from_parameters")),
            ("leg_pin.model.quadruped", ("load_quadruped",)),
        )
        for name in names
    ],
)
def test_the_former_loaders_are_gone(where, name):
    """``load_leg``, ``leg_from_parameters`` and ``load_quadruped`` (never released) are removed:
    load_pinocchio."""
    import importlib

    module = importlib.import_module(where)
    assert name not in dir(module) and name not in getattr(module, "__all__", ())
    with pytest.raises(AttributeError, match=name):
        getattr(module, name)


def test_importing_a_former_loader_or_the_deprecation_helper_fails():
    with pytest.raises(ImportError, match="load_leg"):
        from leg_pin.model import load_leg  # noqa: F401
    with pytest.raises(ImportError, match="load_quadruped"):
        from leg_pin import load_quadruped  # noqa: F401
    with pytest.raises(ModuleNotFoundError, match="leg_pin._deprecation"):
        import leg_pin._deprecation  # noqa: F401
