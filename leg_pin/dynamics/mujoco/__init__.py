"""The MuJoCo virtual prototype of the leg (registry name ``"mujoco"``).

A servoed forward simulation.

* :class:`MujocoModel`: the model behind :class:`~leg_pin.dynamics.base.DynamicsModel` (it
  simulates in time: ``inverse_dynamics`` needs the sample instants ``t``), and its
  :meth:`MujocoModel.simulate`;
* :class:`SimulationResult`, :func:`path_error`, :data:`MAX_LOOP_GAP_M` (the largest loop gap
  a trusted simulation may open).

MuJoCo is imported only when a model is built.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .model import MAX_LOOP_GAP_M, MujocoModel, SimulationResult, path_error

#: Public name -> submodule that defines it.
_EXPORTS = {
    "MAX_LOOP_GAP_M": "model",
    "MujocoModel": "model",
    "SimulationResult": "model",
    "path_error": "model",
}

__all__ = ["MAX_LOOP_GAP_M", "MujocoModel", "SimulationResult", "path_error"]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
