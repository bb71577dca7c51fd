"""Every generated model loads in each tool before ``generate-urdf`` writes it.

Used by that command.

``leg-pin generate-urdf --params PATH`` writes what other people's stacks read: a parameter file
that passes its own checks can still give a model one tool refuses (MuJoCo refuses a body mass
below its minimum, for one). :func:`check_generated_models` builds the leg and the quadruped in
memory in MuJoCo (the MJCF scenes), Pinocchio (the URDF with its loops closed) and yourdfpy (the
URDF tree), and raises one error naming the tool, the robot and the tool's own words.
"""

from __future__ import annotations

import io
from collections.abc import Callable

from ..errors import LegPinError, ModelFileError
from ..model.params import LegParameters
from ..model.quadruped_description import QUADRUPED_URDF_NAME, QuadrupedParameters
from ..model.urdf import URDF_NAME, generated_files
from ._files import ROBOTS


def _refused(tool: str, robot: str, exc: Exception) -> ModelFileError:
    cause = " ".join(str(exc).split()) or type(exc).__name__
    return ModelFileError(f"{tool} cannot load the generated {robot}: {cause}")


def _mujoco(params: LegParameters, quadruped: QuadrupedParameters, robot: str) -> None:
    """MuJoCo: the robot's scene (its errors name MuJoCo: "MuJoCo cannot compile ...")."""
    from .mujoco import mujoco_from_parameters

    mujoco_from_parameters(params, quadruped, robot, scene=True)


def _pinocchio(params: LegParameters, quadruped: QuadrupedParameters, robot: str) -> None:
    """Pinocchio: the URDF tree with its loop constraints, the loops checked closed."""
    from .pinocchio import load_pinocchio

    try:
        load_pinocchio(robot, params if robot == "leg" else quadruped)
    except (LegPinError, RuntimeError, ValueError) as exc:
        raise _refused("Pinocchio", robot, exc) from exc


def _yourdfpy(params: LegParameters, quadruped: QuadrupedParameters, robot: str) -> None:
    """yourdfpy: the URDF tree and its scene graph."""
    import yourdfpy

    text = generated_files(params, quadruped)[URDF_NAME if robot == "leg" else QUADRUPED_URDF_NAME]
    try:
        urdf = yourdfpy.URDF.load(io.StringIO(text), build_scene_graph=True, load_meshes=False)
    except Exception as exc:  # yourdfpy raises lxml's, ValueError, KeyError, ...
        raise _refused("yourdfpy", robot, exc) from exc
    if not urdf.actuated_joint_names:
        raise _refused("yourdfpy", robot, ValueError("no moving joint read"))


#: Tool name -> a function that builds one robot in it, raising a leg_pin error that names the tool.
TOOLS: dict[str, Callable[[LegParameters, QuadrupedParameters, str], None]] = {
    "MuJoCo": _mujoco,
    "Pinocchio": _pinocchio,
    "yourdfpy": _yourdfpy,
}


def check_generated_models(params: LegParameters, quadruped: QuadrupedParameters) -> None:
    """Build the generated leg and quadruped in every tool of :data:`TOOLS`.

    Raise at the first refusal.

    Args:
        params: Leg parameters (SI units, radians).
        quadruped: Quadruped parameters (its legs are ``params``' for ``generate-urdf``).

    Raises:
        ModelFileError: A tool refuses a generated model: the message names the tool, the robot and
            the tool's own words.
        WorkspaceError: MuJoCo cannot assemble a leg at its stance pose.
    """
    for build in TOOLS.values():
        for robot in ROBOTS:
            build(params, quadruped, robot)
