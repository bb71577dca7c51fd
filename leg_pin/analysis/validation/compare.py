"""Run one foot motion through the hand-derived model and another registry model, and compare.

The one place for "the hand model and model X on the same samples", used by

* the crosscheck (:mod:`.crosscheck`, X = Pinocchio): cylinder rates and forces, and, for models
  with the foot-coordinate maps (:class:`~leg_pin.dynamics.base.FootCoordinateModel`), GV, D, T
  and U (:func:`foot_coordinate_checks`);
* the virtual prototype (:mod:`.virtual_prototype`, X = MuJoCo): the force difference per cylinder
  away from the gait's jumps (:meth:`ModelComparison.max_force_difference_n` with a mask);
* the design report (:func:`leg_pin.design.outputs.crosscheck`, X = any algebraic model):
  the largest force difference relative to the hand model's largest force
  (:attr:`ModelComparison.relative_force_difference`).

Both models come from the registry (:func:`leg_pin.dynamics.get_model`) unless built ones are
passed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ...dynamics.base import DynamicsModel, DynamicsResult, FootCoordinateModel
from ...dynamics.registry import get_model
from ...errors import DynamicsModelError
from ...model.params import LegParameters, resolve_parameters
from ...motion.gait import FootTrajectory, GaitSpec, check_workspace, gait_trajectory

__all__ = [
    "GaitComparison",
    "ModelComparison",
    "QuantityCheck",
    "check_quantity",
    "compare_models",
    "compare_on_gait",
    "foot_coordinate_checks",
]


@dataclass(frozen=True)
class QuantityCheck:
    """Agreement of one quantity between two models over one set of samples.

    Attributes:
        quantity: Name (with its symbol).
        unit: SI unit of the quantity.
        max_abs: Largest |reference - other| over the samples.
        scale: Largest |other| over the samples (the scale of the relative error).
        tolerance_rel: Allowed max_abs / scale.
    """

    quantity: str
    unit: str
    max_abs: float
    scale: float
    tolerance_rel: float

    @property
    def max_rel(self) -> float:
        """Largest difference relative to the scale."""
        return self.max_abs / self.scale if self.scale > 0 else self.max_abs

    @property
    def passed(self) -> bool:
        """Whether the difference is within tolerance."""
        return bool(np.isfinite(self.max_abs) and self.max_rel <= self.tolerance_rel)


def check_quantity(
    quantity: str, unit: str, reference: npt.ArrayLike, other: npt.ArrayLike, tolerance_rel: float
) -> QuantityCheck:
    """Compare one quantity of two models; a non-finite difference fails (max_abs = inf).

    Args:
        quantity: Name (with its symbol).
        unit: SI unit of the values.
        reference: The reference model's values, any shape [unit].
        other: The other model's values, same shape [unit]; they set the scale.
        tolerance_rel: Allowed largest difference relative to the scale [-].
    """
    ref, oth = np.asarray(reference, dtype=float), np.asarray(other, dtype=float)
    diff = np.abs(ref - oth)
    max_abs = float(diff.max()) if np.isfinite(diff).all() else float("inf")
    return QuantityCheck(quantity, unit, max_abs, float(np.abs(oth).max()), tolerance_rel)


@dataclass(frozen=True)
class ModelComparison:
    """Two models' results on the same N samples.

    Attributes:
        reference: The reference model's result (the hand-derived model by default).
        other: The compared model's result.
    """

    reference: DynamicsResult
    other: DynamicsResult

    @property
    def force_difference_n(self) -> npt.NDArray[np.float64]:
        """tau_other - tau_reference, (N, 3) [N]."""
        return self.other.tau - self.reference.tau

    def max_force_difference_n(self, mask: npt.ArrayLike | None = None) -> npt.NDArray[np.float64]:
        """Per cylinder, the largest |tau_other - tau_reference| over the samples, (3,) [N].

        Args:
            mask: Samples to include, (N,) bool (``None``: all).
        """
        diff = np.abs(self.force_difference_n)
        return (diff if mask is None else diff[np.asarray(mask, dtype=bool)]).max(axis=0)

    @property
    def relative_force_difference(self) -> float:
        """Max |tau_other - tau_reference| / max |tau_reference| over samples and cylinders [-]."""
        return float(
            np.abs(self.other.tau - self.reference.tau).max() / np.abs(self.reference.tau).max()
        )

    def checks(self, tolerance_rel: float) -> list[QuantityCheck]:
        """Cylinder rates and forces as :class:`QuantityCheck` (scale: the other model's values).

        Args:
            tolerance_rel: Allowed largest difference relative to the scale [-].
        """
        return [
            check_quantity(
                "l_dot (cylinder rates)", "m/s", self.reference.ldot, self.other.ldot, tolerance_rel
            ),
            check_quantity(
                "tau (cylinder forces)", "N", self.reference.tau, self.other.tau, tolerance_rel
            ),
        ]


@dataclass(frozen=True)
class GaitComparison(ModelComparison):
    """Two models' results along one gait.

    Attributes:
        trajectory: The foot trajectory both models were evaluated on.
    """

    trajectory: FootTrajectory


def _model(model: str | DynamicsModel, params: LegParameters | None) -> DynamicsModel:
    return get_model(model, params) if isinstance(model, str) else model


def compare_models(
    p: npt.ArrayLike,
    v: npt.ArrayLike,
    a: npt.ArrayLike,
    f_ground: npt.ArrayLike | None = None,
    *,
    params: LegParameters | None = None,
    other: str | DynamicsModel = "pinocchio",
    reference: str | DynamicsModel = "hand",
    t: npt.ArrayLike | None = None,
) -> ModelComparison:
    """Cylinder forces of the same foot samples from two models.

    Args:
        p: Foot positions, hip frame, (N, 3) [m].
        v: Foot velocities, (N, 3) [m/s].
        a: Foot accelerations, (N, 3) [m/s^2].
        f_ground: Force of the ground on the foot, (N, 3) [N] (``None``: zero).
        params: Leg parameters of models built here (``None``: the packaged leg).
        other: The compared model: a registry name or a built model.
        reference: The reference model: a registry name or a built model.
        t: Sample instants, (N,) [s]; needed by a model that simulates in time.

    Raises:
        DynamicsModelError: An unknown model name.
    """
    ref = _model(reference, params).inverse_dynamics(p, v, a, f_ground, t=t)
    oth = _model(other, params).inverse_dynamics(p, v, a, f_ground, t=t)
    return ModelComparison(ref, oth)


def compare_on_gait(
    spec: GaitSpec,
    samples: int,
    params: LegParameters | None = None,
    other: str | DynamicsModel = "pinocchio",
    reference: str | DynamicsModel = "hand",
) -> GaitComparison:
    """Run one gait through two models (the gait's workspace checked first).

    Args:
        spec: The gait.
        samples: Instants over one period, both ends included.
        params: Leg parameters (``None``: the packaged leg).
        other: The compared model: a registry name or a built model.
        reference: The reference model: a registry name or a built model.

    Raises:
        WorkspaceError: The gait leaves the workspace (when and where), before any computation.
        DynamicsModelError: An unknown model name.
    """
    traj = gait_trajectory(spec, samples)
    check_workspace(traj, resolve_parameters(params))
    both = compare_models(
        traj.p,
        traj.v,
        traj.a,
        traj.f_ground,
        params=params,
        other=other,
        reference=reference,
        t=traj.t,
    )
    return GaitComparison(both.reference, both.other, traj)


def _foot_coordinates(model: DynamicsModel) -> FootCoordinateModel:
    if not isinstance(model, FootCoordinateModel):
        raise DynamicsModelError(
            f"dynamics model {model.name!r} has no foot-coordinate maps (velocity_map, "
            "foot_mass_matrix, kinetic_energy, potential_energy): only its forces can be compared"
        )
    return model


def foot_coordinate_checks(
    reference: DynamicsModel,
    other: DynamicsModel,
    p: npt.ArrayLike,
    v: npt.ArrayLike,
    tolerance_rel: float,
) -> list[QuantityCheck]:
    """GV, D, T and U of two models with foot-coordinate maps, compared on the same samples.

    Args:
        reference: The reference model (a :class:`~leg_pin.dynamics.base.FootCoordinateModel`).
        other: The compared model (a :class:`~leg_pin.dynamics.base.FootCoordinateModel`).
        p: Foot positions, hip frame, (N, 3) [m].
        v: Foot velocities, (N, 3) [m/s].
        tolerance_rel: Allowed largest difference relative to the other model's values [-].

    Raises:
        DynamicsModelError: A model without the foot-coordinate maps (e.g. a simulation).
    """
    ref, oth = _foot_coordinates(reference), _foot_coordinates(other)
    return [
        check_quantity(
            "GV (l_dot = GV v)", "m/m", ref.velocity_map(p), oth.velocity_map(p), tolerance_rel
        ),
        check_quantity(
            "D (foot-coordinate inertia)",
            "kg",
            ref.foot_mass_matrix(p),
            oth.foot_mass_matrix(p),
            tolerance_rel,
        ),
        check_quantity(
            "T (kinetic energy)",
            "J",
            ref.kinetic_energy(p, v),
            oth.kinetic_energy(p, v),
            tolerance_rel,
        ),
        check_quantity(
            "U (potential energy)",
            "J",
            ref.potential_energy(p),
            oth.potential_energy(p),
            tolerance_rel,
        ),
    ]
