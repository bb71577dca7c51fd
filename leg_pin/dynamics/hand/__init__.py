"""The hand-derived Lagrangian model of the leg, registry name ``"hand"``.

The paper's method, eq. 11-104.

* :class:`HandModel`: the model behind :class:`~leg_pin.dynamics.base.DynamicsModel` (and the
  foot-coordinate maps and energies of :class:`~leg_pin.dynamics.base.FootCoordinateModel`);
* :mod:`.velocity`: the explicit velocity model GV, G_i, GC_i (eq. 31-86) and the body
  accelerations;
* :mod:`.lagrangian`: D, H v, Wg, T, U and the inverse dynamics tau = GV^-T (f - f_ground);
* :mod:`.compiled`: :class:`CompiledLegMaps`, the forward kinematics and the inverse dynamics
  (affine in the ground force) of a few samples per call, compiled with numba (imported on first
  use only), for a controller.

Private helpers: ``_mechanism`` (position level), ``_forces`` (Kane's lumped fast path),
``_bodies`` (body by body), ``_coordinates`` (the foot's spherical coordinates, input checks),
``_formulas`` (the inverse dynamics written out flat, for numpy and numba), ``_batch`` (the
vectorised path of :class:`HandModel`), ``_kernels`` (the numba compilation).
Nothing here imports Pinocchio or MuJoCo.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .compiled import AffineLegForces, CompiledLegMaps
    from .lagrangian import (
        BODY_NAMES,
        SINGULARITY_TOLERANCE,
        HandDynamics,
        gravity_force,
        inverse_dynamics,
        kinetic_energy,
        mass_matrix,
        potential_energy,
        velocity_product,
    )
    from .model import HandModel
    from .velocity import AccelerationModel, VelocityModel, body_accelerations, velocity_model

#: Public name -> submodule that defines it.
_EXPORTS = {
    "AffineLegForces": "compiled",
    "CompiledLegMaps": "compiled",
    "BODY_NAMES": "lagrangian",
    "SINGULARITY_TOLERANCE": "lagrangian",
    "HandDynamics": "lagrangian",
    "gravity_force": "lagrangian",
    "inverse_dynamics": "lagrangian",
    "kinetic_energy": "lagrangian",
    "mass_matrix": "lagrangian",
    "potential_energy": "lagrangian",
    "velocity_product": "lagrangian",
    "HandModel": "model",
    "AccelerationModel": "velocity",
    "VelocityModel": "velocity",
    "body_accelerations": "velocity",
    "velocity_model": "velocity",
}

__all__ = [
    "BODY_NAMES",
    "SINGULARITY_TOLERANCE",
    "AccelerationModel",
    "AffineLegForces",
    "CompiledLegMaps",
    "HandDynamics",
    "HandModel",
    "VelocityModel",
    "body_accelerations",
    "gravity_force",
    "inverse_dynamics",
    "kinetic_energy",
    "mass_matrix",
    "potential_energy",
    "velocity_model",
    "velocity_product",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
