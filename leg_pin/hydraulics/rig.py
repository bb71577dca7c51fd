"""A test rig: one cylinder, its base on the ground, pushing a free mass along its axis.

The smallest mechanism the actuator model drives, for checking the model against other
hydraulics codes (``tests/hydraulics/test_exudyn.py`` compares it with EXUDYN's
``HydraulicActuatorSimple``). The mass sits on the rod's end and moves along the cylinder's axis
only, so the cylinder length l is the mass's position; no gravity, no end stops. The valve takes a
step from its rest at t = 0 to ``spool_command`` and holds it.

Integration, one step of ``dt_s`` at a time, the way a multibody engine drives
:class:`~leg_pin.hydraulics.actuators.HydraulicActuators`: the force of the current state
F = :meth:`~leg_pin.hydraulics.actuators.HydraulicActuators.force_n` moves the mass by
semi-implicit (symplectic) Euler, v += dt F / m, l += dt v, then
:meth:`~leg_pin.hydraulics.actuators.HydraulicActuators.step` advances the valve and the chambers
with the lengths before and after the step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import HydraulicsError
from .actuators import HydraulicActuators, HydraulicState
from .spec import CylinderSpec, ValveSpec


@dataclass(frozen=True)
class PushTrace:
    """The transient of :func:`push_mass`, sampled at t_k = k dt_s, k = 0 ... n (arrays (n + 1,)).

    Attributes:
        time_s: Times t_k [s].
        position_m: Cylinder lengths l (pivot to rod end, the mass's position) [m].
        velocity_m_s: Rates dl/dt (> 0 extends) [m/s].
        p_cap_pa: Cap chamber pressures [Pa] (gauge).
        p_ann_pa: Annulus chamber pressures [Pa] (gauge).
        cavitation_events: Times a chamber began to cavitate (held at ``cavitation_pa``).
        relief_events: Times a chamber began to vent through its relief valve.
    """

    time_s: np.ndarray
    position_m: np.ndarray
    velocity_m_s: np.ndarray
    p_cap_pa: np.ndarray
    p_ann_pa: np.ndarray
    cavitation_events: int
    relief_events: int


def _checked_rig(
    mass_kg: float,
    spool_command: float,
    duration_s: float,
    dt_s: float,
    start_length_m: float,
    stroke_m: tuple[float, float],
) -> tuple[float, float]:
    """The stroke (lo, hi) [m] once :func:`push_mass`'s numbers are checked (HydraulicsError)."""
    values = {"mass_kg": mass_kg, "duration_s": duration_s, "dt_s": dt_s}
    for name, value in values.items():
        if not (math.isfinite(value) and value > 0.0):
            raise HydraulicsError(f"{name} = {value!r} breaks the limit {name} > 0")
    if not (math.isfinite(spool_command) and abs(spool_command) <= 1.0):
        raise HydraulicsError(f"spool_command = {spool_command!r} breaks the limit |u| <= 1")
    lo, hi = (float(s) for s in stroke_m)
    if not lo < start_length_m < hi:
        raise HydraulicsError(
            f"start_length_m = {start_length_m!r} breaks the limit {lo!r} < l < {hi!r} m"
        )
    return lo, hi


def push_mass(
    cylinder: CylinderSpec,
    valve: ValveSpec,
    *,
    mass_kg: float,
    spool_command: float,
    duration_s: float,
    dt_s: float,
    start_length_m: float,
    stroke_m: tuple[float, float],
    initial_pressures_pa: tuple[float, float] | None = None,
    spool_lag: bool = False,
) -> PushTrace:
    """Simulate one cylinder pushing a free mass after a valve step, starting at rest.

    Args:
        cylinder: The cylinder, its lines, oil and supply.
        valve: The servo valve.
        mass_kg: The mass on the rod's end [kg], > 0.
        spool_command: Spool command u [-] in [-1, 1] from t = 0 on (> 0 extends).
        duration_s: Length of the transient [s], > 0; rounded to a whole number of steps.
        dt_s: Step [s], > 0.
        start_length_m: Cylinder length at t = 0 [m], inside ``stroke_m``.
        stroke_m: Shortest and longest cylinder length (stroke_min, stroke_max) [m]: the chamber
            volumes' ends (:class:`~leg_pin.hydraulics.spec.CylinderSpec`).
        initial_pressures_pa: Chamber pressures (cap, annulus) at t = 0 [Pa]; None: those at
            rest holding no force
            (:meth:`~leg_pin.hydraulics.actuators.HydraulicActuators.rest_state` of 0 N).
        spool_lag: False: the spool stands at the command from t = 0 on (a valve with no lag,
            an ideal step of the flow areas); True: it starts at its rest position and follows its
            second-order law (:class:`~leg_pin.hydraulics.spec.ValveSpec`).

    Returns:
        The transient, n + 1 samples from t = 0.

    Raises:
        HydraulicsError: A number out of its range, or the mass driven out of the stroke (the rig
            has no end stops).
    """
    lo, hi = _checked_rig(mass_kg, spool_command, duration_s, dt_s, start_length_m, stroke_m)
    actuators = HydraulicActuators(cylinder, valve, lo, hi, 1)
    rest = actuators.rest_state(np.zeros(1))
    pressures = (
        rest.pressures_pa
        if initial_pressures_pa is None
        else np.asarray(initial_pressures_pa, dtype=float).reshape(2, 1)
    )
    command = np.full(1, float(spool_command))
    state = HydraulicState(rest.spool if spool_lag else command, np.zeros(1), pressures)
    steps = max(1, round(duration_s / dt_s))
    out = np.empty((4, steps + 1))
    length, rate = np.full(1, float(start_length_m)), np.zeros(1)
    out[:, 0] = length[0], rate[0], pressures[0, 0], pressures[1, 0]
    for k in range(1, steps + 1):
        rate = rate + dt_s * actuators.force_n(state, rate) / mass_kg
        length_next = length + dt_s * rate
        if not lo < length_next[0] < hi:
            raise HydraulicsError(
                f"at t = {k * dt_s!r} s the length {length_next[0]!r} m breaks the limit "
                f"{lo!r} < l < {hi!r} m (the rig has no end stops)"
            )
        actuators.step(state, command, length, length_next, dt_s)
        length = length_next
        out[:, k] = length[0], rate[0], state.pressures_pa[0, 0], state.pressures_pa[1, 0]
    return PushTrace(
        time_s=np.arange(steps + 1) * dt_s,
        position_m=out[0],
        velocity_m_s=out[1],
        p_cap_pa=out[2],
        p_ann_pa=out[3],
        cavitation_events=int(state.cavitation_events.sum()),
        relief_events=int(state.relief_events.sum()),
    )
