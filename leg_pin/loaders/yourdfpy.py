"""yourdfpy: the spanning tree only (the loops are not represented)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ._files import robot_files

if TYPE_CHECKING:
    import yourdfpy


def load_yourdfpy(robot: str = "leg") -> yourdfpy.URDF:
    """Load a robot's URDF spanning tree with yourdfpy (no meshes: the model draws primitives).

    The tree's root link is ``hip_mount`` (leg, the paper's OXYZ) or ``trunk`` (quadruped, fixed:
    yourdfpy has no floating base). Actuated joints: 15 (leg) resp. 60 (quadruped), named as in
    Pinocchio; transforms in metres. The loop closures are absent, so a configuration only
    respects them if it comes from leg_pin (e.g.
    :func:`~leg_pin.model.configuration.configuration_from_foot`).

    Args:
        robot: ``"leg"`` or ``"quadruped"``.

    Returns:
        The ``yourdfpy.URDF`` with its scene graph built (``get_transform`` works).

    Raises:
        LegPinValueError: Unknown robot name.
    """
    import yourdfpy

    urdf_path, _ = robot_files(robot)
    return yourdfpy.URDF.load(
        str(urdf_path), build_scene_graph=True, load_meshes=False, build_collision_scene_graph=False
    )
