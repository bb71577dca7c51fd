"""The hand-derived Lagrangian model behind the one dynamics interface.

Registry name ``"hand"``.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ...model.params import LegParameters, resolve_parameters
from ..base import DynamicsResult
from . import lagrangian, velocity
from ._batch import fast_inverse_dynamics

__all__ = ["HandModel"]


class HandModel:
    """The hand-derived Lagrangian model behind the one dynamics interface.

    Registry name ``"hand"``.

    It implements :class:`~leg_pin.dynamics.base.DynamicsModel` and
    :class:`~leg_pin.dynamics.base.FootCoordinateModel` (the foot-coordinate maps and energies the
    crosscheck compares).

    Args:
        params: Leg parameters (``None``: the packaged ones).
    """

    name = "hand"

    def __init__(self, params: LegParameters | None = None) -> None:
        """Keep the parameters (see the class docstring)."""
        self.params = resolve_parameters(params)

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

        See :func:`~leg_pin.dynamics.hand.lagrangian.inverse_dynamics` (the reference): this runs
        the same equations written out flat, vectorised over the samples, and agrees with it to
        round-off; a call with a sample near a border of the workspace or a singularity, or
        with inputs other than finite (N, 3) arrays, is the reference's (its errors, its answer).
        The result's ``pose`` is computed on first read.

        Args:
            p: Foot positions, (N, 3) [m], hip frame.
            v: Foot velocities, (N, 3) [m/s].
            a: Foot accelerations, (N, 3) [m/s^2].
            f_ground: Force of the ground on the foot, (N, 3) [N] (``None``: zero).
            t: Sample instants [s] (unused: the model is algebraic in p, v, a).

        Returns:
            The :class:`~leg_pin.dynamics.base.DynamicsResult`; ``details`` is the
            :class:`~leg_pin.dynamics.hand.lagrangian.HandDynamics`.
        """
        result = fast_inverse_dynamics(p, v, a, f_ground, self.params)
        return DynamicsResult(
            self.name, result.tau, result.lengths, result.ldot, result.lddot, result
        )

    def velocity_map(self, p: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """GV = d l / d p (eq. 31), l_dot = GV v, (N, 3, 3) [m/m].

        Args:
            p: Foot positions, (N, 3) [m], hip frame.
        """
        return velocity.velocity_model(p, self.params).GV

    def foot_mass_matrix(self, p: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """D, the mass matrix in foot coordinates (T = 1/2 v^T D v, eq. 90), (N, 3, 3) [kg].

        Args:
            p: Foot positions, (N, 3) [m], hip frame.
        """
        return lagrangian.mass_matrix(p, self.params)

    def kinetic_energy(self, p: npt.ArrayLike, v: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Kinetic energy T (eq. 89), (N,) [J].

        Args:
            p: Foot positions, (N, 3) [m], hip frame.
            v: Foot velocities, (N, 3) [m/s].
        """
        return lagrangian.kinetic_energy(p, v, self.params)

    def potential_energy(self, p: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Potential energy U = g sum m_i z_Ci (eq. 91), zero at the hip height, (N,) [J].

        Args:
            p: Foot positions, (N, 3) [m], hip frame.
        """
        return lagrangian.potential_energy(p, self.params)
