"""Dynamics models of the leg behind one interface and one registry.

* :class:`~leg_pin.dynamics.base.DynamicsModel`: the protocol (``inverse_dynamics(p, v, a,
  f_ground, *, t=None) -> DynamicsResult`` with ``tau``, ``lengths``, ``ldot``, ``lddot``);
* :func:`get_model`, :func:`register_model`, :func:`available_models`: the registry;
* ``"hand"``: the hand-derived Lagrangian model (:mod:`leg_pin.dynamics.lagrangian`, the paper's
  method); ``"pinocchio"``: the constrained model on the URDF (:mod:`leg_pin.dynamics.pinocchio_model`);
  ``"mujoco"``: the virtual prototype, a forward simulation with servoed cylinders
  (:mod:`leg_pin.dynamics.mujoco_model`).

Nothing here caches models or results at module level: a caller keeps the model it built
(``get_model(name, params)`` or a :class:`LegDynamics`) as long as it needs it.

Adding a model
    1. Write a class with a ``name`` (its registry name), a ``params`` attribute
       (:class:`~leg_pin.model.params.LegParameters`), a constructor ``Model(params=None)``
       (``None``: the packaged leg; otherwise build everything for ``params``, in memory) and
       ``inverse_dynamics(p, v, a, f_ground=None, *, t=None)`` returning a
       :class:`~leg_pin.dynamics.base.DynamicsResult` (hip frame, SI units, forces > 0 pushing the
       cylinders apart, in the order of :data:`CYLINDERS`). ``t`` [s] is for models that
       simulate in time; algebraic models ignore it. Put the class in its own module of this
       package (as ``leg_pin/dynamics/mujoco_model.py``); it may import only from
       :mod:`leg_pin.model`, :mod:`leg_pin.loaders` and :mod:`leg_pin.dynamics` (the layer contract).
    2. A built-in model adds one line to ``registry._BUILTIN``, as
       ``"mujoco": "leg_pin.dynamics.mujoco_model:MujocoModel"`` does: the module is imported on the
       first ``get_model("mujoco")``, so looking up another model never imports MuJoCo. A model
       outside the package registers at run time::

           from leg_pin.dynamics import register_model
           register_model("mine", MyModel)           # or "package.module:MyModel"

       Names are lower-case identifiers; registering a taken name raises
       :class:`~leg_pin.errors.DynamicsModelError` unless ``replace=True``.
    3. Test it against ``"hand"`` through the interface, as ``tests/dynamics/test_registry.py`` does for
       ``"pinocchio"`` (same tau, lengths, ldot, lddot on random reachable motions; a varied leg).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

if TYPE_CHECKING:
    from .base import CYLINDERS, DynamicsModel, DynamicsResult
    from .lagrangian import HandDynamics, HandModel
    from .pinocchio_model import LegDynamics, PinocchioModel
    from .registry import available_models, get_model, register_model

#: Public name -> submodule that defines it.
_EXPORTS = {
    "CYLINDERS": "base",
    "DynamicsModel": "base",
    "DynamicsResult": "base",
    "HandDynamics": "lagrangian",
    "HandModel": "lagrangian",
    "LegDynamics": "pinocchio_model",
    "PinocchioModel": "pinocchio_model",
    "available_models": "registry",
    "get_model": "registry",
    "register_model": "registry",
}

__all__ = [
    "CYLINDERS",
    "DynamicsModel",
    "DynamicsResult",
    "HandDynamics",
    "HandModel",
    "LegDynamics",
    "PinocchioModel",
    "available_models",
    "get_model",
    "register_model",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
