"""The cylinder position loop: a valve-controlled cylinder following a planned length.

The classic servo-hydraulic position loop (Merritt, ch. 7): the wanted rate is the planned rate
plus a proportional correction of the length error, l_dot* = l_dot_ref + w_p (l_ref - l), and the
spool command is the one whose metering-in land passes the flow that rate needs at the measured
pressures: u = A_cap l_dot* / (K_v sqrt(p_s - p_cap)) when extending,
u = A_ann l_dot* / (K_v sqrt(p_s - p_ann)) when retracting (the valve model inverted: a flow
feed-forward). Dynamic pressure feedback damps the oil column's resonance: the rate gives up
k_f (F_p - F_slow) per newton of pressure force above its own low-pass F_slow (time constant
tau_f), so the load's steady force is not fought against, only its fast swings. This is what
``simulate`` and ``mujoco-quadruped`` run under hydraulic actuation, where the planned motion is
a length per cylinder rather than a force.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import HydraulicsError
from .actuators import HydraulicActuators, HydraulicState
from .force_control import MIN_LAND_ROOT
from .valve import signed_root


@dataclass(frozen=True)
class PositionLoopGains:
    """Gains of the position loop.

    The defaults were chosen on the leg's virtual prototype (straight gait, step 0.6 m): of
    (f_p, k_f, tau_f) in {15, 20, 30, 40} Hz x {0, 0.5, 1, 1.5, 2, 3} 1e-5 m/(s N) x
    {5, 10, 20, 30, 50} ms, (30 Hz, 1e-5, 50 ms) gave the smallest force deviation from the
    hand-derived model (rms 195 N; the rest oscillates or lags), see docs/simulators.md.

    Attributes:
        bandwidth_hz: Corner of the length loop f_p [Hz]: w_p = 2 pi f_p, > 0.
        force_feedback_m_s_n: Dynamic pressure feedback k_f [m/(s N)], >= 0.
        force_filter_s: Time constant tau_f of the pressure force's low-pass [s], > 0.
    """

    bandwidth_hz: float = 30.0
    force_feedback_m_s_n: float = 1.0e-5
    force_filter_s: float = 0.05

    def __post_init__(self) -> None:
        """Check the limits.

        Raises:
            HydraulicsError: A gain that is not finite or outside its limit.
        """
        if not (math.isfinite(self.bandwidth_hz) and self.bandwidth_hz > 0.0):
            raise HydraulicsError(f"bandwidth_hz = {self.bandwidth_hz!r} breaks the limit > 0 Hz")
        if not (math.isfinite(self.force_feedback_m_s_n) and self.force_feedback_m_s_n >= 0.0):
            raise HydraulicsError(
                f"force_feedback_m_s_n = {self.force_feedback_m_s_n!r} breaks the limit >= 0"
            )
        if not (math.isfinite(self.force_filter_s) and self.force_filter_s > 0.0):
            raise HydraulicsError(
                f"force_filter_s = {self.force_filter_s!r} breaks the limit > 0 s"
            )


class PositionLoop:
    """The position loops of n cylinders.

    Args:
        actuators: The cylinders (their areas and valve are the loop's model).
        gains: The loop gains.
    """

    def __init__(
        self, actuators: HydraulicActuators, gains: PositionLoopGains | None = None
    ) -> None:
        """Keep the model."""
        self.actuators = actuators
        self.gains = gains or PositionLoopGains()
        self.saturated = np.zeros(actuators.count, dtype=bool)
        self.slow_force_n: np.ndarray | None = None

    def command(
        self,
        length_ref_m: np.ndarray,
        rate_ref_m_s: np.ndarray,
        state: HydraulicState,
        length_m: np.ndarray,
        dt_s: float,
    ) -> np.ndarray:
        """The spool commands that drive the lengths to ``length_ref_m``.

        Args:
            length_ref_m: Planned lengths [m], (n,).
            rate_ref_m_s: Planned rates [m/s], (n,).
            state: The measured state (the chamber pressures are read).
            length_m: Measured lengths [m], (n,).
            dt_s: Time since the last command [s] (the low-pass's step), > 0.

        Returns:
            Spool commands in [-1, 1], (n,); ``self.saturated`` marks the clipped ones.
        """
        act, g = self.actuators, self.gains
        c = act.cylinder
        rate = np.asarray(rate_ref_m_s, dtype=float) + 2.0 * math.pi * g.bandwidth_hz * (
            np.asarray(length_ref_m, dtype=float) - length_m
        )
        force = act.pressure_force_n(state)
        if self.slow_force_n is None:
            self.slow_force_n = force.copy()
        self.slow_force_n = self.slow_force_n + (force - self.slow_force_n) * min(
            1.0, dt_s / g.force_filter_s
        )
        rate = rate - g.force_feedback_m_s_n * (force - self.slow_force_n)
        lam = act.valve.laminar_drop_pa
        extend = rate >= 0.0
        drop = np.where(extend, c.supply_pa - state.p_cap_pa, c.supply_pa - state.p_ann_pa)
        area = np.where(extend, act.a_cap, act.a_ann)
        u = area * rate / (act.k_v * np.maximum(signed_root(drop, lam), MIN_LAND_ROOT))
        self.saturated = np.abs(u) > 1.0
        return np.clip(u, -1.0, 1.0)
