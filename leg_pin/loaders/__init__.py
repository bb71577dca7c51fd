"""One loader per consumer of the models: Pinocchio (URDF/MJCF), yourdfpy, MuJoCo, PyBullet, Drake.

Every loader takes ``robot = "leg"`` (the single leg, hip fixed: frame ``hip_mount`` = the
paper's OXYZ, X forward, Z up) or ``"quadruped"`` (the trunk on a free joint / free flyer;
world frame Z up). Joint names are the URDF's in every consumer, and a prismatic cylinder
joint's coordinate is the cylinder's pivot-to-pivot length [m], so a configuration maps joint
by joint by name. Each consumer is imported only when its loader is first used.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._util.lazy import lazy_exports

if TYPE_CHECKING:
    from ._files import ROBOTS, robot_files
    from .drake import DrakeRobot, load_drake
    from .mujoco import MujocoRobot, load_mujoco, load_mujoco_urdf, mujoco_from_parameters
    from .pinocchio import load_pinocchio
    from .pinocchio_mjcf import load_pinocchio_mjcf
    from .pybullet import PyBulletRobot, load_pybullet
    from .yourdfpy import load_yourdfpy

#: Public name -> submodule that defines it.
_EXPORTS = {
    "ROBOTS": "_files",
    "DrakeRobot": "drake",
    "load_drake": "drake",
    "MujocoRobot": "mujoco",
    "PyBulletRobot": "pybullet",
    "load_mujoco": "mujoco",
    "load_mujoco_urdf": "mujoco",
    "load_pybullet": "pybullet",
    "mujoco_from_parameters": "mujoco",
    "load_pinocchio": "pinocchio",
    "load_pinocchio_mjcf": "pinocchio_mjcf",
    "load_yourdfpy": "yourdfpy",
    "robot_files": "_files",
}

__all__ = [
    "ROBOTS",
    "DrakeRobot",
    "MujocoRobot",
    "PyBulletRobot",
    "load_drake",
    "load_mujoco",
    "load_mujoco_urdf",
    "load_pinocchio",
    "load_pinocchio_mjcf",
    "load_pybullet",
    "load_yourdfpy",
    "mujoco_from_parameters",
    "robot_files",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
