"""The code base type-checks: mypy (configured in pyproject.toml's [tool.mypy]) reports nothing.

Its docstrings are checked with the lint (ruff's D rules, Google convention) in tests/test_lint.py.
"""

import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.mark.slow  # about 30 s without mypy's cache (a fresh checkout), a few seconds with it
def test_mypy_passes():
    run = subprocess.run(
        [sys.executable, "-m", "mypy"], cwd=REPO, capture_output=True, text=True, timeout=600
    )
    assert run.returncode == 0, run.stdout + run.stderr
    assert "Success: no issues found" in run.stdout, run.stdout


def _public_array_api():
    from leg_pin.dynamics import base, hand, mujoco, pinocchio
    from leg_pin.model import kinematics

    functions = [
        getattr(kinematics, name)
        for name in (
            "inverse_kinematics",
            "forward_kinematics",
            "pose_from_angles",
            "reachable",
            "within_limits",
        )
    ]
    functions += [
        getattr(hand, name)
        for name in (
            "velocity_model",
            "body_accelerations",
            "mass_matrix",
            "velocity_product",
            "gravity_force",
            "kinetic_energy",
            "potential_energy",
            "inverse_dynamics",
        )
    ]
    legdyn = pinocchio.LegDynamics
    functions += [
        getattr(legdyn, name)
        for name in dir(legdyn)
        if not name.startswith("_") and callable(getattr(legdyn, name))
    ]
    functions.append(pinocchio.rnea_batch)
    functions.append(pinocchio.actuation_forces)
    for cls in (hand.HandModel, pinocchio.PinocchioModel, mujoco.MujocoModel, base.DynamicsModel):
        functions.append(cls.inverse_dynamics)
    return functions


def test_public_array_api_is_annotated_with_numpy_typing():
    """Every parameter and return of the core array API is annotated, arrays as npt.ArrayLike /
    npt.NDArray[...]."""
    import dataclasses
    import inspect

    from leg_pin.dynamics.base import DynamicsResult
    from leg_pin.model.kinematics import LegPose

    functions = _public_array_api()
    assert len(functions) >= 25  # the LegDynamics methods were found
    for function in functions:
        signature = inspect.signature(function)
        where = f"{function.__module__}.{function.__qualname__}"
        assert signature.return_annotation is not inspect.Signature.empty, (
            f"{where}: return not annotated"
        )
        for name, parameter in signature.parameters.items():
            if name == "self":
                continue
            assert parameter.annotation is not inspect.Parameter.empty, (
                f"{where}: parameter {name} not annotated"
            )
            assert "np.ndarray" not in str(parameter.annotation), (
                f"{where}: {name} is a bare np.ndarray"
            )
        assert "np.ndarray" not in str(signature.return_annotation), (
            f"{where}: returns a bare np.ndarray"
        )
    for cls in (LegPose, DynamicsResult):
        arrays = [f for f in dataclasses.fields(cls) if "NDArray" in str(f.type)]
        assert {f.name for f in arrays} >= {"lengths"}, cls
        assert all(
            str(f.type).startswith(("npt.NDArray[np.float64]", "dict[str, npt.NDArray"))
            for f in arrays
        )
        assert not [f.name for f in dataclasses.fields(cls) if "np.ndarray" in str(f.type)], cls
