"""The Pinocchio constrained model behind the one dynamics interface.

Registry name ``"pinocchio"``.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..._util.samples import sample_array
from ...loaders import load_pinocchio
from ...model.loader import ClosedLoopLeg
from ...model.params import LegParameters, resolve_parameters
from ..base import DynamicsResult
from .leg_dynamics import LegDynamics

__all__ = ["PinocchioModel"]


class PinocchioModel:
    """The Pinocchio constrained model behind the one dynamics interface.

    Registry name ``"pinocchio"``.

    It implements :class:`~leg_pin.dynamics.base.DynamicsModel` and
    :class:`~leg_pin.dynamics.base.FootCoordinateModel`; ``dynamics`` is the
    :class:`~leg_pin.dynamics.pinocchio.LegDynamics` behind it (joint trajectories, loop forces,
    forward dynamics).

    Args:
        params: Leg parameters (``None``: the packaged ones and the packaged URDF; otherwise the
            closed-loop model is built in memory from ``params``).
        leg: An already loaded model to use instead (must match ``params``).
    """

    name = "pinocchio"

    def __init__(
        self, params: LegParameters | None = None, leg: ClosedLoopLeg | None = None
    ) -> None:
        """Build the model (see the class docstring)."""
        self.params = resolve_parameters(params)
        if leg is None:
            leg = load_pinocchio("leg", params)
        self.dynamics = LegDynamics(leg, self.params)
        #: The foot maps (Z, q) of the last foot points asked for or run through
        #: :meth:`inverse_dynamics`, keyed by their bytes: the four foot-coordinate methods on the
        #: same samples (as the crosscheck calls them) share that pass.
        self._last_foot_maps: (
            tuple[bytes, npt.NDArray[np.float64], npt.NDArray[np.float64]] | None
        ) = None

    @property
    def leg(self) -> ClosedLoopLeg:
        """The closed-loop Pinocchio model."""
        return self.dynamics.leg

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

        See :meth:`~leg_pin.dynamics.pinocchio.LegDynamics.inverse_dynamics`.

        Args:
            p: Foot positions, (N, 3) [m], hip frame.
            v: Foot velocities, (N, 3) [m/s].
            a: Foot accelerations, (N, 3) [m/s^2].
            f_ground: Force of the ground on the foot, (N, 3) [N] (``None``: zero).
            t: Sample instants [s] (unused: the model is algebraic in p, v, a).

        Returns:
            The :class:`~leg_pin.dynamics.base.DynamicsResult`; ``details`` is the
            :class:`~leg_pin.dynamics.pinocchio.results.InverseDynamicsResult`.
        """
        p = sample_array(p, 3, "foot position p")
        result = self.dynamics.inverse_dynamics(p, v, a, f_ground)
        # the pass computed the foot maps of these points: the foot-coordinate methods reuse them
        traj = result.trajectory
        self._last_foot_maps = (p.tobytes(), traj.z_map.copy(), traj.q.copy())
        lddot = result.qddot[:, self.dynamics.idx_v]
        return DynamicsResult(self.name, result.tau, result.lengths, result.ldot, lddot, result)

    def _foot_maps(
        self, p: npt.ArrayLike
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Z (N, 15, 3) and q (N, 15) at foot points p (N, 3) [m].

        Never handed out: callers get new arrays.
        """
        p = sample_array(p, 3, "foot position p")
        key = p.tobytes()
        if self._last_foot_maps is None or self._last_foot_maps[0] != key:
            self._last_foot_maps = (key, *self.dynamics.foot_maps(p))
        return self._last_foot_maps[1], self._last_foot_maps[2]

    def velocity_map(self, p: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """GV_pin = S Z, l_dot = GV v, (N, 3, 3) [m/m].

        Args:
            p: Foot positions, (N, 3) [m], hip frame.
        """
        return self._foot_maps(p)[0][:, self.dynamics.idx_v]

    def foot_mass_matrix(self, p: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """D_pin = Z^T M Z, the mass matrix in foot coordinates, (N, 3, 3) [kg].

        Args:
            p: Foot positions, (N, 3) [m], hip frame.
        """
        z, q = self._foot_maps(p)
        return np.swapaxes(z, -1, -2) @ self.dynamics.mass_matrix(q) @ z

    def kinetic_energy(self, p: npt.ArrayLike, v: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """T = 1/2 qdot^T M qdot with qdot = Z v (pin.computeKineticEnergy), (N,) [J].

        Args:
            p: Foot positions, (N, 3) [m], hip frame.
            v: Foot velocities, (N, 3) [m/s].
        """
        z, q = self._foot_maps(p)
        v = sample_array(v, 3, "foot velocity v", q.shape[0])
        return self.dynamics.kinetic_energy(q, (z @ v[:, :, None])[:, :, 0])

    def potential_energy(self, p: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """U = g sum m_i z_Ci (pin.computePotentialEnergy), zero at the hip height, (N,) [J].

        Args:
            p: Foot positions, (N, 3) [m], hip frame.
        """
        return self.dynamics.potential_energy(self._foot_maps(p)[1])
