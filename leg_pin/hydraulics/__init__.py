"""Hydraulic actuators: servo valve, compressible oil, seal friction, and their force loop.

The numbers (:class:`CylinderSpec`, :class:`ValveSpec`), the actuator model
(:class:`HydraulicActuators`, vectorised over any number of cylinders, numpy only) and the force
loop that turns wanted cylinder forces into spool commands (:class:`ForceLoop`), the position loop
of a cylinder that follows a planned length (:class:`PositionLoop`), and a one-cylinder
rig that pushes a mass (:func:`push_mass`, the case checked against EXUDYN). A multibody
simulation advances the actuators once per step with the lengths it produced; see
:mod:`leg_pin.hydraulics.actuators` for the equations and the integration.
"""

from .actuators import HydraulicActuators, HydraulicState, StepFlows
from .force_control import ForceLoop, ForceLoopGains
from .position_control import PositionLoop, PositionLoopGains
from .rig import PushTrace, push_mass
from .spec import CylinderSpec, ValveSpec
from .steady import moving_chamber_pressures

__all__ = [
    "CylinderSpec",
    "ForceLoop",
    "ForceLoopGains",
    "HydraulicActuators",
    "HydraulicState",
    "PositionLoop",
    "PositionLoopGains",
    "PushTrace",
    "StepFlows",
    "ValveSpec",
    "moving_chamber_pressures",
    "push_mass",
]
