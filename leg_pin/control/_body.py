"""The whole robot as a rigid body at the nominal stance: mass, centre of mass, rotational inertia.

The trunk is a uniform box of the trunk mass (the quadruped parameters); every leg body adds its
mass, centre of mass and inertia from the hand-derived model at the stance foot point (0, 0, -h),
mirrored for the right legs. The trot's balance controller treats the robot as this one body (the
legs' motion moves the centre of mass by a few millimetres).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..dynamics.hand import velocity_model
from ..model.quadruped_description import LEG_NAMES, MIRROR_Y, QuadrupedParameters, is_mirrored


@dataclass(frozen=True)
class RigidBody:
    """The robot lumped into one rigid body (trunk frame).

    Attributes:
        mass_kg: Total mass [kg].
        com_m: Centre of mass in the trunk frame, (3,) [m].
        inertia_kg_m2: Rotational inertia about the centre of mass, trunk axes, (3, 3) [kg m^2].
    """

    mass_kg: float
    com_m: np.ndarray
    inertia_kg_m2: np.ndarray


def _box_inertia(mass_kg: float, size_m) -> np.ndarray:
    x, y, z = size_m
    return mass_kg / 12.0 * np.diag([y * y + z * z, x * x + z * z, x * x + y * y])


def robot_body(params: QuadrupedParameters) -> RigidBody:
    """The robot at its nominal stance as one rigid body.

    Args:
        params: Quadruped parameters.

    Returns:
        The :class:`RigidBody`.
    """
    model = velocity_model(np.array([0.0, 0.0, -params.leg.nominal_height]), params.leg)
    masses, coms, inertias = (
        [params.trunk_mass],
        [np.zeros(3)],
        [_box_inertia(params.trunk_mass, params.trunk_size)],
    )
    for leg in LEG_NAMES:
        s = MIRROR_Y if is_mirrored(leg) else np.eye(3)
        hip = params.hip_position(leg)
        for name, mass in model.mass.items():
            masses.append(mass)
            coms.append(hip + s @ model.com[name][0])
            inertias.append(s @ model.inertia[name][0] @ s)
    m = np.array(masses)
    c = np.array(coms)
    com = (m[:, None] * c).sum(axis=0) / m.sum()
    r = c - com
    steiner = m[:, None, None] * (
        (r * r).sum(axis=1)[:, None, None] * np.eye(3) - r[:, :, None] * r[:, None, :]
    )
    return RigidBody(float(m.sum()), com, np.sum(inertias, axis=0) + steiner.sum(axis=0))
