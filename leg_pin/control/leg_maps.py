"""The four legs' closed-loop maps: forward kinematics, foot Jacobian, statics and dynamics.

Every map is leg_pin's hand-derived model of the single leg (:mod:`leg_pin.model.kinematics`,
:mod:`leg_pin.dynamics.hand`), evaluated in the leg's hip frame (parallel to the trunk frame).
A right leg is the single leg mirrored in the trunk's XZ plane, S = diag(1, -1, 1): its foot point,
velocity and forces in its hip frame are S times the single leg's, its cylinder lengths and forces
are the single leg's.

One evaluation (:meth:`LegMaps.evaluate`) makes two vectorised calls whatever the number of legs:
the forward kinematics of the measured lengths, and one inverse-dynamics call of 16 samples (per
leg: its motion with no ground force, and the same motion with a unit ground force along each
hip-frame axis). The model is affine in the ground force, tau = tau_0 - GV^-T f_ground (GV: l_dot =
GV v), so the differences give the exact statics map GV^-T and with it the foot Jacobian GV^-1 (no
finite differences).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..dynamics import get_model
from ..model.description import cylinder_force_range_n
from ..model.kinematics import forward_kinematics
from ..model.quadruped_description import LEG_NAMES, MIRROR_Y, QuadrupedParameters, is_mirrored

#: Unit ground force of the statics samples [N] (the model is affine in it: any size is exact;
#: 1 kN keeps the differences well above the round-off of forces of a few kN).
UNIT_FORCE_N = 1000.0
#: Mirror of each leg (LEG_NAMES order): S for the right legs, identity for the left ones, (4, 3,
#: 3).
MIRRORS = np.stack([MIRROR_Y if is_mirrored(leg) else np.eye(3) for leg in LEG_NAMES])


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
        self.model = get_model(
            "hand", self.params
        )  # built once: evaluate() runs every control step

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
        p_leg = forward_kinematics(lengths_m, self.params, check=False).foot
        foot = np.einsum("kij,kj->ki", MIRRORS, p_leg)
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
        p, v, a = (
            np.einsum("kij,kj->ki", MIRRORS, x) for x in (foot_m, velocity_m_s, acceleration_m_s2)
        )
        f = np.zeros((4, 4, 3))
        f[:, 1:, :] = UNIT_FORCE_N * np.eye(3)
        p, v, a = (np.repeat(x, 4, axis=0) for x in (p, v, a))
        result = self.model.inverse_dynamics(p, v, a, f.reshape(16, 3))
        tau = result.tau.reshape(4, 4, 3)
        tau0 = tau[:, 0, :]
        per_unit = (tau[:, 1:, :] - tau0[:, None, :]).transpose(
            0, 2, 1
        ) / UNIT_FORCE_N  # d tau / d f_leg
        statics = per_unit @ MIRRORS  # f_leg = S f_hip
        return AffineCylinderForces(
            tau0, statics, result.lengths[::4].copy(), result.ldot[::4].copy()
        )
