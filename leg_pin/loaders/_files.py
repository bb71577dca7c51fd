"""The packaged model files of each robot name."""

from __future__ import annotations

from pathlib import Path

from ..errors import LegPinValueError
from ..model.loader import urdf_dir
from ..model.quadruped_description import QUADRUPED_SIDECAR_NAME, QUADRUPED_URDF_NAME
from ..model.urdf import SIDECAR_NAME, URDF_NAME

#: Robot name -> (URDF file name, loop sidecar file name) in :func:`~leg_pin.model.loader.urdf_dir`.
ROBOTS: dict[str, tuple[str, str]] = {
    "leg": (URDF_NAME, SIDECAR_NAME),
    "quadruped": (QUADRUPED_URDF_NAME, QUADRUPED_SIDECAR_NAME),
}


def check_robot(robot: object) -> str:
    """Check a robot name.

    Args:
        robot: ``"leg"`` or ``"quadruped"``.

    Returns:
        The name.

    Raises:
        LegPinValueError: The name is not one of :data:`ROBOTS`.
    """
    if not isinstance(robot, str) or robot not in ROBOTS:
        raise LegPinValueError(f"robot {robot!r} is not one of {sorted(ROBOTS)}")
    return robot


def robot_files(robot: str) -> tuple[Path, Path]:
    """The packaged URDF (spanning tree) and loop sidecar of a robot.

    Args:
        robot: ``"leg"`` or ``"quadruped"``.

    Returns:
        ``(urdf_path, sidecar_path)``.

    Raises:
        LegPinValueError: Unknown robot name.
        ModelFileError: The packaged files cannot be found.
    """
    urdf_name, sidecar_name = ROBOTS[check_robot(robot)]
    folder = urdf_dir()
    return folder / urdf_name, folder / sidecar_name
