"""Dynamics models of the leg behind one interface and one registry.

* :class:`~leg_pin.dynamics.base.DynamicsModel`: the protocol (``inverse_dynamics(p, v, a,
  f_ground, *, t=None) -> DynamicsResult`` with ``tau``, ``lengths``, ``ldot``, ``lddot``);
* :func:`get_model`, :func:`register_model`, :func:`available_models`: the registry;
* :class:`~leg_pin.dynamics.base.FootCoordinateModel`: the optional part of the interface, the
  foot-coordinate maps GV and D and the energies T and U (the hand and Pinocchio models have it);
* one model per subpackage: ``"hand"``, the hand-derived Lagrangian model
  (:mod:`leg_pin.dynamics.hand`, the paper's method); ``"pinocchio"``, the constrained model on the
  URDF (:mod:`leg_pin.dynamics.pinocchio`); ``"mujoco"``, the virtual prototype, a forward
  simulation with servoed cylinders (:mod:`leg_pin.dynamics.mujoco`);
* :func:`actuation_forces`: the leg's actuation solve tau = GV^-T Z^T b on the loop null space
  (numpy only), shared by the Pinocchio model and the whole quadruped.

Nothing here caches models or results at module level: a caller keeps the model it built
(``get_model(name, params)``) as long as it needs it.

Adding a model:
    1. Write a class with a ``name`` (its registry name), a ``params`` attribute
       (:class:`~leg_pin.model.params.LegParameters`), a constructor ``Model(params=None)``
       (``None``: the packaged leg; otherwise build everything for ``params``, in memory) and
       ``inverse_dynamics(p, v, a, f_ground=None, *, t=None)`` returning a
       :class:`~leg_pin.dynamics.base.DynamicsResult` (hip frame, SI units, forces > 0 pushing the
       cylinders apart, in the order of :data:`CYLINDERS`). ``t`` [s] is for models that
       simulate in time; algebraic models ignore it. An algebraic model may also implement
       :class:`~leg_pin.dynamics.base.FootCoordinateModel`, so that the crosscheck can compare it
       beyond the forces. Put the model in its own subpackage of this package (as
       ``leg_pin/dynamics/mujoco/``, with a lazy ``__init__``); it may import only from
       :mod:`leg_pin.model`, :mod:`leg_pin.loaders` and :mod:`leg_pin.dynamics` (the layer
       contract), and no other model's subpackage (the independence contract, also in
       ``pyproject.toml``).
    2. A built-in model adds one line to ``registry._BUILTIN``, as
       ``"mujoco": "leg_pin.dynamics.mujoco:MujocoModel"`` does: the module is imported on the
       first ``get_model("mujoco")``, so looking up another model never imports MuJoCo. A model
       outside the package registers at run time::

            from leg_pin.dynamics import register_model
            register_model("mine", MyModel)           # or "package.module:MyModel"

        Names are lower-case identifiers; registering a taken name raises
        :class:`~leg_pin.errors.DynamicsModelError` unless ``replace=True``.

    3. Test it against ``"hand"`` through the interface, as ``tests/dynamics/test_registry.py`` does
       for ``"pinocchio"`` (same tau, lengths, ldot, lddot on random reachable motions; a varied
       leg); :func:`leg_pin.analysis.validation.compare_on_gait` runs a gait through both.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .base import CYLINDERS, DynamicsModel, DynamicsResult, FootCoordinateModel
    from .hand import HandDynamics, HandModel
    from .mujoco import MujocoModel
    from .pinocchio import LegDynamics, PinocchioModel, actuation_forces
    from .registry import available_models, get_model, register_model

#: Public name -> submodule that defines it.
_EXPORTS = {
    "CYLINDERS": "base",
    "DynamicsModel": "base",
    "DynamicsResult": "base",
    "FootCoordinateModel": "base",
    "HandDynamics": "hand",
    "HandModel": "hand",
    "LegDynamics": "pinocchio",
    "MujocoModel": "mujoco",
    "PinocchioModel": "pinocchio",
    "actuation_forces": "pinocchio",
    "available_models": "registry",
    "get_model": "registry",
    "register_model": "registry",
}

__all__ = [
    "CYLINDERS",
    "DynamicsModel",
    "DynamicsResult",
    "FootCoordinateModel",
    "HandDynamics",
    "HandModel",
    "LegDynamics",
    "MujocoModel",
    "PinocchioModel",
    "actuation_forces",
    "available_models",
    "get_model",
    "register_model",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
