"""The four legs' closed-loop maps: forward kinematics, foot Jacobian, statics and dynamics.

Every map is leg_pin's hand-derived model of the single leg (:mod:`leg_pin.model.kinematics`,
:mod:`leg_pin.dynamics.hand`), evaluated in the leg's hip frame (parallel to the trunk frame).
A right leg is the single leg mirrored in the trunk's XZ plane, S = diag(1, -1, 1): its foot point,
velocity and forces in its hip frame are S times the single leg's, its cylinder lengths and forces
are the single leg's.

One evaluation (:meth:`LegMaps.evaluate`) is one call of the compiled model
(:class:`~leg_pin.dynamics.hand.CompiledLegMaps`) for the four legs: each leg's cylinder forces as
an affine function of its ground force, tau = tau_0 + B f_ground, with the exact statics map B =
-GV^-T (GV: l_dot = GV v) in closed form, and with it the foot Jacobian GV^-1. The compiled model
equals the general, vectorised hand model to round-off (tests/control/test_leg_maps.py: 1e-12
relative); at four samples numpy's per-call overhead made that model cost some 0.4 ms per call,
the compiled one costs microseconds (``leg-pin bench``, ``leg_maps_us``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..dynamics.hand import CompiledLegMaps
from ..model.description import cylinder_force_range_n
from ..model.quadruped_description import LEG_NAMES, MIRROR_Y, QuadrupedParameters, is_mirrored

#: Mirror of each leg (LEG_NAMES order): S for the right legs, identity for the left ones, (4, 3,
#: 3).
MIRRORS = np.stack([MIRROR_Y if is_mirrored(leg) else np.eye(3) for leg in LEG_NAMES])
#: The mirrors' diagonals, (4, 3): S x = SIGNS * x for a vector x of each leg.
SIGNS = np.ascontiguousarray(np.diagonal(MIRRORS, axis1=1, axis2=2))


@dataclass(frozen=True)
class LegState:
    """The four feet measured from the cylinders (LEG_NAMES order, hip frames, the mirrors applied).

    Attributes:
        foot_m: Foot point in its hip frame, (4, 3) [m].
        foot_velocity_m_s: Foot velocity relative to its hip, (4, 3) [m/s].
        jacobian: Foot Jacobian d(foot)/d(lengths) in the hip frame, (4, 3, 3) [m/m].
    """

    foot_m: np.ndarray
    foot_velocity_m_s: np.ndarray
    jacobian: np.ndarray


@dataclass(frozen=True)
class AffineCylinderForces:
    """The cylinder forces of the four legs as affine functions of their ground forces.

    tau_k = tau0_n[k] + statics[k] @ f_k, with f_k the force of the ground on foot k in its hip
    frame.

    Attributes:
        tau0_n: Cylinder forces the leg's own motion and gravity need with no ground force, (4, 3)
            [N].
        statics: d(tau)/d(f_ground) in the hip frame, (4, 3, 3) [N/N] (= -GV^-T, mirrored).
        lengths_m: Cylinder lengths of the evaluated foot points, (4, 3) [m].
        rates_m_s: Cylinder rates of the evaluated foot velocities, (4, 3) [m/s].
    """

    tau0_n: np.ndarray
    statics: np.ndarray
    lengths_m: np.ndarray
    rates_m_s: np.ndarray

    @property
    def jacobian(self) -> np.ndarray:
        """Foot Jacobian d(foot)/d(lengths), hip frame, at the evaluated points, (4, 3, 3) [m/m]."""
        return -np.transpose(self.statics, (0, 2, 1))


class LegMaps:
    """The four legs' maps between cylinder space and their feet (hip frames).

    Building one compiles the leg maps (numba, a few seconds once per installation) or loads them
    from numba's cache (some 0.5 s per process), so that no control step pays for it.

    Args:
        params: Quadruped parameters (its legs' parameters are used).

    Attributes:
        params: The legs' parameters.
        tau_min_n: Smallest force of every cylinder, -pull (annulus side) [N].
        tau_max_n: Largest force of every cylinder, push (cap side) [N]: with ``tau_min_n`` the
            hydraulic force range of the legs' cylinders
            (:func:`~leg_pin.model.description.cylinder_force_range_n`), the MJCF's actuator force
            range and the URDF's effort range.
    """

    def __init__(self, params: QuadrupedParameters) -> None:
        """Keep the leg parameters (see the class docstring)."""
        self.params = params.leg
        pull, push = cylinder_force_range_n(self.params)
        self.tau_min_n, self.tau_max_n = -pull, push
        self.compiled = CompiledLegMaps(self.params)  # packed once: evaluate() runs every step
        self.compiled.warm_up()  # compiled, or loaded from numba's cache, before the first step

    def within_stroke(self, lengths_m: np.ndarray) -> tuple[np.ndarray, int]:
        """Cylinder lengths read past an end of the stroke, at that end, and how many were.

        A measured length a hair past its end stop (MuJoCo's limits are soft, a sensor is noisy)
        is read at the stop, where the forward kinematics is defined.

        Args:
            lengths_m: Cylinder lengths, (4, 3) [m].

        Returns:
            The lengths (the same array when none was outside), the count outside.
        """
        limits = self.params.limits
        lo, hi = limits.stroke_min, limits.stroke_max
        # twelve floats: no numpy call in the common case (a NaN fails the test: clipped below)
        if all(lo <= v <= hi for v in lengths_m.ravel().tolist()):
            return lengths_m, 0
        return np.clip(lengths_m, lo, hi), int(((lengths_m < lo) | (lengths_m > hi)).sum())

    @property
    def tau_range_n(self) -> tuple[float, float]:
        """(tau_min_n, tau_max_n): every cylinder's hydraulic force range [N]."""
        return self.tau_min_n, self.tau_max_n

    def feet(self, lengths_m: np.ndarray, rates_m_s: np.ndarray, jacobian: np.ndarray) -> LegState:
        """Foot points from the cylinder lengths (forward kinematics), velocities via a Jacobian.

        Args:
            lengths_m: Cylinder lengths, (4, 3) [m].
            rates_m_s: Cylinder rates, (4, 3) [m/s].
            jacobian: Foot Jacobian to map the rates with (e.g. the last :meth:`evaluate`'s), (4, 3,
                3) [m/m].

        Returns:
            The :class:`LegState`.

        Raises:
            WorkspaceError: Lengths outside the stroke or that cannot assemble the leg.
        """
        foot = SIGNS * self.compiled.forward_kinematics(lengths_m)
        velocity = np.einsum("kij,kj->ki", jacobian, rates_m_s)
        return LegState(foot, velocity, jacobian)

    def evaluate(
        self, foot_m: np.ndarray, velocity_m_s: np.ndarray, acceleration_m_s2: np.ndarray
    ) -> AffineCylinderForces:
        """Cylinder forces of the legs along given foot motions, affine in their ground forces.

        Args:
            foot_m: Foot points in their hip frames, (4, 3) [m].
            velocity_m_s: Foot velocities relative to the hips, (4, 3) [m/s].
            acceleration_m_s2: Foot accelerations relative to the hips, (4, 3) [m/s^2].

        Returns:
            The :class:`AffineCylinderForces` (hand-derived Lagrangian model, hips at rest, gravity
            along -Z).

        Raises:
            WorkspaceError: A foot outside its leg's workspace.
            SingularityError: A singular configuration.
        """
        maps = self.compiled.affine_inverse_dynamics(
            SIGNS * foot_m, SIGNS * velocity_m_s, SIGNS * acceleration_m_s2
        )
        statics = maps.statics * SIGNS[:, None, :]  # d tau / d f_leg, and f_leg = S f_hip
        return AffineCylinderForces(maps.tau0_n, statics, maps.lengths_m, maps.rates_m_s)
