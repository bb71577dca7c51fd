"""The one interface every dynamics model of the leg implements, and the result they all return.

A dynamics model turns a foot motion (positions, velocities, accelerations and the ground's force
on the foot, in the hip frame) into the three cylinder forces and the cylinder motion. The
hand-derived Lagrangian model, the Pinocchio constrained model and the MuJoCo virtual prototype
(a forward simulation) implement :class:`DynamicsModel`; :mod:`leg_pin.dynamics.registry` finds them
by name. The algebraic models (hand, Pinocchio) also give the leg's foot-coordinate maps and
energies, :class:`FootCoordinateModel`, which the validation analyses compare beyond the forces.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np
import numpy.typing as npt

from ..model.kinematics import CYLINDERS
from ..model.params import LegParameters

__all__ = ["CYLINDERS", "DynamicsModel", "DynamicsResult", "FootCoordinateModel"]


@dataclass(frozen=True)
class DynamicsResult:
    """Cylinder forces and cylinder motion of N samples, the same fields from every model.

    Attributes:
        model: Registry name of the model that produced the result.
        tau: Cylinder forces (upper AB, lower CD, swing KN), (N, 3) [N]; > 0 pushes a cylinder
            apart.
        lengths: Cylinder lengths (l2, l4, l8), (N, 3) [m].
        ldot: Cylinder rates, (N, 3) [m/s].
        lddot: Cylinder accelerations, (N, 3) [m/s^2].
        details: The model's own, richer result (e.g. :class:`~leg_pin.dynamics.hand.HandDynamics`
            or :class:`~leg_pin.dynamics.pinocchio.InverseDynamicsResult`).
    """

    model: str
    tau: npt.NDArray[np.float64]
    lengths: npt.NDArray[np.float64]
    ldot: npt.NDArray[np.float64]
    lddot: npt.NDArray[np.float64]
    details: Any = None

    def __len__(self) -> int:
        """Number of samples N."""
        return int(self.tau.shape[0])


@runtime_checkable
class DynamicsModel(Protocol):
    """A dynamics model of one leg, built for one set of parameters.

    Attributes:
        name: Registry name of the model.
        params: The leg parameters the model was built from.
    """

    name: str
    params: LegParameters

    def inverse_dynamics(
        self,
        p: npt.ArrayLike,
        v: npt.ArrayLike,
        a: npt.ArrayLike,
        f_ground: npt.ArrayLike | None = None,
        *,
        t: npt.ArrayLike | None = None,
    ) -> DynamicsResult:
        """Cylinder forces along a foot motion.

        Args:
            p: Foot positions in the hip frame, (N, 3) or (3,) [m].
            v: Foot velocities, (N, 3) [m/s].
            a: Foot accelerations, (N, 3) [m/s^2].
            f_ground: Force of the ground on the foot, (N, 3) [N]; ``None`` for zero (swing).
            t: Sample instants, (N,) [s]; needed only by models that simulate in time.

        Returns:
            The :class:`DynamicsResult` of the N samples.
        """
        ...


@runtime_checkable
class FootCoordinateModel(Protocol):
    """The optional part of a dynamics model: the leg's maps and energies in foot coordinates.

    The hand-derived and the Pinocchio models implement it
    (``isinstance(model, FootCoordinateModel)`` tells); :mod:`leg_pin.analysis.validation.compare`
    compares two such models beyond the forces. Every method takes N samples in the hip frame, SI
    units.
    """

    def velocity_map(self, p: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """GV = d l / d p, l_dot = GV v, (N, 3, 3) [m/m].

        Args:
            p: Foot positions, (N, 3) [m].
        """
        ...

    def foot_mass_matrix(self, p: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """D, the mass matrix in foot coordinates (T = 1/2 v^T D v), (N, 3, 3) [kg].

        Args:
            p: Foot positions, (N, 3) [m].
        """
        ...

    def kinetic_energy(self, p: npt.ArrayLike, v: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Kinetic energy of the leg, (N,) [J].

        Args:
            p: Foot positions, (N, 3) [m].
            v: Foot velocities, (N, 3) [m/s].
        """
        ...

    def potential_energy(self, p: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Potential energy of the leg, zero at the hip height, (N,) [J].

        Args:
            p: Foot positions, (N, 3) [m].
        """
        ...
