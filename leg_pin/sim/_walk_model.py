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
import pinocchio as pin

from .._util.mujoco import import_mujoco
from ..control.controller import Measurement
from ..loaders.mujoco import geom_contact_forces
from ..model.description import ACTUATED_JOINTS
from ..model.quadruped_description import LEG_NAMES


def quat_to_matrix(quat_wxyz: np.ndarray) -> np.ndarray:
    """Rotation matrix of a quaternion (w, x, y, z), normalised first: MuJoCo's ``mju_quat2Mat``."""
    mujoco = import_mujoco()

    quat, out = np.array(quat_wxyz, dtype=float), np.empty(9)
    mujoco.mju_normalize4(quat)
    mujoco.mju_quat2Mat(out, quat)
    return out.reshape(3, 3)


def rpy(rotation: np.ndarray) -> np.ndarray:
    """Roll, pitch, yaw (Z-Y-X) of a rotation matrix [rad]: Pinocchio's ``rpy.matrixToRpy``."""
    return np.asarray(pin.rpy.matrixToRpy(np.asarray(rotation, dtype=float)), dtype=float)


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
        #: Foot geometry id -> foot index, as Python ints (what the per-step loops compare).
        self._foot_index = {int(g): k for k, g in enumerate(self.feet_geom)}
        self._feet = [int(g) for g in self.feet_geom]
        self._bodies = [int(b) for b in self.feet_body]
        mujoco = import_mujoco()
        self._mj = mujoco
        self._body_type = mujoco.mjtObj.mjOBJ_BODY

    def contact_flags(self, data: Any) -> np.ndarray:
        """Whether any contact involves each foot's sphere, (4,) bool (the geometry ids alone)."""
        contact = [False] * len(LEG_NAMES)
        ncon = data.ncon
        if ncon:
            foot = self._foot_index.get
            for geom in data.contact.geom[:ncon].ravel().tolist():
                k = foot(geom)
                if k is not None:
                    contact[k] = True
        return np.array(contact)

    def measure(self, data: Any, t_s: float) -> Measurement:
        """The controller's measurement.

        It reads ``qpos``, ``qvel``, ``ncon`` and the geometry ids of ``contact``.

        Args:
            data: ``mujoco.MjData``.
            t_s: Time of the measurement [s].
        """
        qpos, qvel = data.qpos, data.qvel
        q, v = self.free_q, self.free_v
        quat, rotation = qpos[q + 3 : q + 7].copy(), np.empty(9)  # quat_to_matrix's steps
        self._mj.mju_normalize4(quat)
        self._mj.mju_quat2Mat(rotation, quat)
        return Measurement(
            t_s=t_s,
            trunk_position_m=qpos[q : q + 3].copy(),
            trunk_rotation=rotation.reshape(3, 3),
            trunk_velocity_m_s=qvel[v : v + 3].copy(),  # free joint: world-frame linear velocity
            trunk_angular_velocity_rad_s=qvel[v + 3 : v + 6].copy(),  # and body-frame angular
            lengths_m=qpos[self.qadr],
            rates_m_s=qvel[self.dofadr],
            contact=self.contact_flags(data),
        )

    def foot_twists(self, data: Any) -> tuple[np.ndarray, np.ndarray]:
        """For the record only: each foot sphere's centre velocity and angular velocity.

        World axes, (4, 3) each (views of one (4, 6) array of their own).
        """
        twists = np.empty((len(self._bodies), 6))
        velocity, model, body_type = self._mj.mj_objectVelocity, self.model, self._body_type
        for k, body in enumerate(self._bodies):
            velocity(model, data, body_type, body, twists[k], 0)
        return twists[:, 3:], twists[:, :3]

    def contact_forces(self, data: Any) -> np.ndarray:
        """For the record only: the world force of the ground on each foot, (4, 3) [N].

        :func:`~leg_pin.loaders.mujoco.geom_contact_forces` of the feet.
        """
        return geom_contact_forces(self.model, data, self._feet)
