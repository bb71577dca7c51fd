"""What the leg costs to run: the paper's energy index and the hydraulic view of cylinder forces.

* :mod:`.index`: the energy index eta = PE / (m g L1) of a trotting quadruped (paper eq. 107-108),
  the ``energy`` command (:func:`trot_energy`, :func:`trot_energies`);
* :mod:`.batch`: many trajectories through one model, failures reported per trajectory
  (:func:`batched_dynamics`, :class:`PointFailure`), for the sweeps;
* :mod:`.hydraulics`: chamber pressures, force margins, flow and the supply-energy index of the
  cylinders (quasi-static; the cylinder's numbers are :class:`leg_pin.hydraulics.CylinderSpec`);
* :mod:`.supply`: what a planned motion asks of its supply, quasi-static: flow, power, throttling,
  chamber pressures, valve saturation, cavitation and the pump (:func:`supply_figures`,
  :func:`trot_supply`, :class:`SupplyFigures`), for the ``energy`` and ``gait`` commands.

The names of :mod:`.index` and :mod:`.supply` are re-exported here
(``from leg_pin.analysis.energy import trot_energy``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .batch import PointFailure, batched_dynamics
    from .index import (
        CYLINDERS,
        DEFAULT_NODES,
        LEG_COUNT,
        PERIOD_S,
        STANCE_LEGS_TROT,
        STANCE_LOAD_N,
        EnergyError,
        EnergyResult,
        LegCycle,
        TrotSpec,
        abs_integral,
        leg_cycle,
        quadrature,
        trot_energies,
        trot_energy,
    )
    from .supply import SupplyFigures, supply_figures, trot_legs, trot_supply

_INDEX = (
    "CYLINDERS",
    "DEFAULT_NODES",
    "LEG_COUNT",
    "PERIOD_S",
    "STANCE_LEGS_TROT",
    "STANCE_LOAD_N",
    "EnergyError",
    "EnergyResult",
    "LegCycle",
    "TrotSpec",
    "abs_integral",
    "leg_cycle",
    "quadrature",
    "trot_energies",
    "trot_energy",
)
#: Public name -> submodule that defines it.
_EXPORTS = {
    "PointFailure": "batch",
    "batched_dynamics": "batch",
    **dict.fromkeys(_INDEX, "index"),
    **dict.fromkeys(("SupplyFigures", "supply_figures", "trot_legs", "trot_supply"), "supply"),
}

__all__ = [
    "CYLINDERS",
    "DEFAULT_NODES",
    "LEG_COUNT",
    "PERIOD_S",
    "STANCE_LEGS_TROT",
    "STANCE_LOAD_N",
    "EnergyError",
    "EnergyResult",
    "LegCycle",
    "PointFailure",
    "SupplyFigures",
    "TrotSpec",
    "abs_integral",
    "batched_dynamics",
    "leg_cycle",
    "quadrature",
    "supply_figures",
    "trot_energies",
    "trot_energy",
    "trot_legs",
    "trot_supply",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
