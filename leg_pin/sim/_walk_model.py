"""The MuJoCo side of the walk: the quadruped's indices, the sensors, the record.

The controller's :class:`~leg_pin.control.controller.Measurement` is built from ``qpos`` and
``qvel`` (free joint: trunk position, orientation, velocities; the twelve cylinder joints: lengths
and rates) and one binary flag per foot (whether any active contact involves the foot's sphere: the
geometry ids of ``contact``, never its forces). MuJoCo's contact forces are read only for the record
(:meth:`WalkModel.contact_forces`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._util.mujoco import import_mujoco
from ..control.controller import Measurement
from ..loaders.mujoco import geom_contact_forces
from ..model.description import ACTUATED_JOINTS
from ..model.quadruped_description import LEG_NAMES


def quat_to_matrix(quat_wxyz: np.ndarray) -> np.ndarray:
    """Rotation matrix of a unit quaternion (w, x, y, z)."""
    w, x, y, z = np.asarray(quat_wxyz, dtype=float) / np.linalg.norm(quat_wxyz)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def rpy(rotation: np.ndarray) -> np.ndarray:
    """Roll, pitch, yaw (Z-Y-X) of a rotation matrix [rad]."""
    return np.array(
        [
            np.arctan2(rotation[2, 1], rotation[2, 2]),
            np.arcsin(np.clip(-rotation[2, 0], -1.0, 1.0)),
            np.arctan2(rotation[1, 0], rotation[0, 0]),
        ]
    )


class WalkModel:
    """Index bookkeeping of the MuJoCo quadruped for the walk.

    Args:
        model: The quadruped's ``mujoco.MjModel``.
    """

    def __init__(self, model: Any) -> None:
        """Look every index up by name (see the class docstring)."""
        self.model = model
        names = [[f"{leg}_{c}" for c in ACTUATED_JOINTS] for leg in LEG_NAMES]
        self.qadr = np.array([[model.joint(n).qposadr[0] for n in row] for row in names])
        self.dofadr = np.array([[model.joint(n).dofadr[0] for n in row] for row in names])
        self.force = np.array([[model.actuator(f"{n}_force").id for n in row] for row in names])
        self.feet_geom = np.array([model.geom(f"{leg}_foot_contact").id for leg in LEG_NAMES])
        self.feet_body = np.array([model.body(f"{leg}_foot").id for leg in LEG_NAMES])
        free = model.joint("trunk_free")
        self.free_q, self.free_v = int(free.qposadr[0]), int(free.dofadr[0])

    def measure(self, data: Any, t_s: float) -> Measurement:
        """The controller's measurement.

        It reads ``qpos``, ``qvel``, ``ncon`` and the geometry ids of ``contact``.

        Args:
            data: ``mujoco.MjData``.
            t_s: Time of the measurement [s].
        """
        qpos, qvel = data.qpos, data.qvel
        q, v = self.free_q, self.free_v
        rotation = quat_to_matrix(qpos[q + 3 : q + 7])
        ncon = int(data.ncon)
        geoms = np.asarray(data.contact.geom)[:ncon] if ncon else np.zeros((0, 2), dtype=int)
        contact = np.array([bool(np.any(geoms == g)) for g in self.feet_geom])
        return Measurement(
            t_s=t_s,
            trunk_position_m=np.array(qpos[q : q + 3]),
            trunk_rotation=rotation,
            trunk_velocity_m_s=np.array(qvel[v : v + 3]),  # free joint: world-frame linear velocity
            trunk_angular_velocity_rad_s=np.array(
                qvel[v + 3 : v + 6]
            ),  # and body-frame angular velocity
            lengths_m=np.asarray(qpos)[self.qadr],
            rates_m_s=np.asarray(qvel)[self.dofadr],
            contact=contact,
        )

    def foot_twists(self, data: Any) -> tuple[np.ndarray, np.ndarray]:
        """For the record only: each foot sphere's centre velocity and angular velocity.

        World axes, (4, 3) each.
        """
        mujoco = import_mujoco()

        linear, angular = np.zeros((4, 3)), np.zeros((4, 3))
        twist = np.zeros(6)
        for k, body in enumerate(self.feet_body):
            mujoco.mj_objectVelocity(
                self.model, data, mujoco.mjtObj.mjOBJ_BODY, int(body), twist, 0
            )
            angular[k], linear[k] = twist[:3], twist[3:]
        return linear, angular

    def contact_forces(self, data: Any) -> np.ndarray:
        """For the record only: the world force of the ground on each foot, (4, 3) [N]."""
        return geom_contact_forces(self.model, data, self.feet_geom)
