"""What a walk under hydraulic actuation asks of its supply: flow, power, pressures, the pump.

From the drive's totals over the measured walk (:class:`~leg_pin.sim.hydraulic_drive.
HydraulicTotals`, every MuJoCo step) and its record (pressures and supply flows at the record
rate):

* supply flow, mean and peak [L/min] (the robot's twelve valves together; the peak of one);
* supply power p_s Q_s, mean and peak [kW], and the throttling loss: the mean supply power the
  pistons do not receive (it heats the oil across the valves' lands);
* chamber pressure range, time at full valve travel, cavitation and relief events;
* the pump that carries the gait: the mean flow at the supply pressure, with an accumulator that
  swings the volume the flow's excess over the mean draws (the range of int (Q - Q_mean) dt over
  the record, Q and its mean both the record's);
* eta_hyd = p_s int Q_s dt / (m g L1) of the simulated valves beside the quasi-static
  eta_hyd of the same recorded rates (each cylinder's growing chamber filled from the supply,
  :func:`leg_pin.analysis.energy.hydraulics.supply_flow`) and the mechanical eta.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ...hydraulics.spec import L_PER_MIN
from ...motion.gait import DIRECTIONS
from ...sim.walk import START_S, WalkResult
from ..energy.hydraulics import supply_flow
from ..energy.supply import accumulator_swing_m3


@dataclass(frozen=True)
class HydraulicFigures:
    """The supply side of a walk (SI units; flows also in L/min where named so).

    Attributes:
        supply_pa: Supply pressure p_s [Pa].
        mean_flow_l_min: Mean supply flow of the robot [L/min].
        peak_flow_l_min: Peak supply flow of the robot [L/min].
        peak_cylinder_flow_l_min: Peak supply flow of one valve [L/min].
        mean_power_kw: Mean supply power [kW].
        peak_power_kw: Peak supply power [kW].
        throttling_loss_kw: Mean supply power not delivered to the pistons [kW].
        pressure_min_pa: Lowest chamber pressure [Pa].
        pressure_max_pa: Highest chamber pressure [Pa].
        valve_saturated_s: Longest time one valve spent at full travel [s].
        cavitation_events: Chambers that began to cavitate (all cylinders).
        relief_events: Chambers that vented through their relief valves (all cylinders).
        accumulator_m3: Oil an accumulator swings so that a pump of the mean flow carries the
            gait [m^3].
        eta_hyd: p_s int Q_s dt / (m g L1), the valves simulated (None: not measured).
        eta_hyd_quasi_static: The same from the quasi-static supply flow of the recorded rates.
    """

    supply_pa: float
    mean_flow_l_min: float
    peak_flow_l_min: float
    peak_cylinder_flow_l_min: float
    mean_power_kw: float
    peak_power_kw: float
    throttling_loss_kw: float
    pressure_min_pa: float
    pressure_max_pa: float
    valve_saturated_s: float
    cavitation_events: int
    relief_events: int
    accumulator_m3: float
    eta_hyd: float | None
    eta_hyd_quasi_static: float | None

    def summary(self) -> dict[str, Any]:
        """The figures as a JSON-ready dictionary."""
        return dict(self.__dict__)

    def lines(self) -> list[str]:
        """The figures as report lines."""
        eta = "not measured" if self.eta_hyd is None else f"{self.eta_hyd:.3f}"
        eta_qs = "" if self.eta_hyd_quasi_static is None else f"{self.eta_hyd_quasi_static:.3f}"
        return [
            f"  hydraulics (supply {self.supply_pa / 1e6:g} MPa): flow mean "
            f"{self.mean_flow_l_min:.1f} L/min, peak {self.peak_flow_l_min:.1f} L/min "
            f"(one valve {self.peak_cylinder_flow_l_min:.2f} L/min); power mean "
            f"{self.mean_power_kw:.2f} kW, peak {self.peak_power_kw:.2f} kW, throttled "
            f"{self.throttling_loss_kw:.2f} kW",
            f"    chambers {self.pressure_min_pa / 1e6:.2f} to {self.pressure_max_pa / 1e6:.2f} "
            f"MPa; valves at full travel up to {self.valve_saturated_s:.3f} s; cavitation "
            f"{self.cavitation_events}, relief {self.relief_events}",
            f"    pump: {self.mean_flow_l_min:.1f} L/min at {self.supply_pa / 1e6:g} MPa with a "
            f"{self.accumulator_m3 * 1e6:.0f} cm^3 accumulator swing, or "
            f"{self.peak_flow_l_min:.1f} L/min without",
            f"    eta_hyd {eta} (valves simulated) vs {eta_qs} (quasi-static supply flow of the "
            "same rates)",
        ]


def hydraulic_figures(result: WalkResult, weight_n: float) -> HydraulicFigures | None:
    """The supply side of a walk under hydraulic actuation (None: ideal, or nothing measured).

    Args:
        result: The simulated walk.
        weight_n: The robot's weight m g [N].
    """
    h = result.hydraulics
    if h is None or h.totals is None:
        return None
    tot, cylinder = h.totals, result.params.leg.hydraulics.cylinder
    w = result.t >= START_S - 1e-9
    t = result.t[w]
    robot_flow = h.supply_flow_m3_s[w].sum(axis=(1, 2))
    accumulator = 0.0
    if t.size >= 2:  # the record's own mean, not the drive's per-step one (a growing trend)
        widths = np.diff(t)
        accumulator = accumulator_swing_m3(
            0.5 * (robot_flow[1:] + robot_flow[:-1]) * widths, widths
        )
    eta = eta_qs = None
    axis = DIRECTIONS[result.spec.trot.direction]
    if t.size >= 2:
        distance = abs(
            float(result.trunk_position_m[w][-1, axis] - result.trunk_position_m[w][0, axis])
        )
        if distance > 0:
            eta = float(tot.supply_energy_j.sum()) / (weight_n * distance)
            q_qs = supply_flow(result.rates_m_s[w], cylinder).sum(axis=(1, 2))
            volume = float(np.sum(0.5 * (q_qs[1:] + q_qs[:-1]) * np.diff(t)))
            eta_qs = cylinder.supply_pa * volume / (weight_n * distance)
    ranges = tot.pressure_range_pa
    return HydraulicFigures(
        supply_pa=cylinder.supply_pa,
        mean_flow_l_min=tot.mean_robot_flow_m3_s / L_PER_MIN,
        peak_flow_l_min=tot.peak_robot_flow_m3_s / L_PER_MIN,
        peak_cylinder_flow_l_min=float(tot.peak_supply_flow_m3_s.max()) / L_PER_MIN,
        mean_power_kw=tot.mean_robot_power_w / 1e3,
        peak_power_kw=tot.peak_robot_power_w / 1e3,
        throttling_loss_kw=tot.throttling_loss_w / 1e3,
        pressure_min_pa=float(ranges[..., 0].min()),
        pressure_max_pa=float(ranges[..., 1].max()),
        valve_saturated_s=float(tot.valve_saturated_s.max()),
        cavitation_events=int(tot.cavitation_events.sum()),
        relief_events=int(tot.relief_events.sum()),
        accumulator_m3=accumulator,
        eta_hyd=eta,
        eta_hyd_quasi_static=eta_qs,
    )
