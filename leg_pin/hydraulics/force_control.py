"""The cylinder force loop: from the force the balance controller asks for to a spool command.

Model-based force control of a valve-controlled cylinder, as in Boaventura et al. (ICRA 2012;
T-RO 2015): the loop measures the force from the two chamber pressures (the robot's pressure
sensors), asks for a force rate proportional to the error (plus an integral term), and inverts
the pressure dynamics of :mod:`leg_pin.hydraulics.actuators` for the spool command:

    dF/dt = A_cap dp_cap/dt - A_ann dp_ann/dt
          = K_v u g(u, p) - v S,
    S = beta_cap A_cap^2 / V_cap + beta_ann A_ann^2 / V_ann,
    g = beta_cap A_cap / V_cap sqrt(dp_cap,land) + beta_ann A_ann / V_ann sqrt(dp_ann,land),

the land drops those of the lands that u's sign opens. So u = (dF/dt_wanted + v S) / (K_v g):
``v S`` is the velocity compensation (the flow a moving piston needs just to keep its force) and
``1 / (K_v g)`` the flow feed-forward of the valve model. Leakage, friction and the spool's lag
are left to the integral term; the loop's bandwidth is meant to stay well below the spool's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import HydraulicsError
from .actuators import HydraulicActuators, HydraulicState
from .valve import signed_root

#: Smallest land root used in the inversion [sqrt(Pa)] (a land with no drop left cannot pass
#: flow: the command saturates instead of dividing by zero).
MIN_LAND_ROOT = 1.0


@dataclass(frozen=True)
class ForceLoopGains:
    """Gains of the force loop.

    Attributes:
        bandwidth_hz: Corner frequency of the proportional loop f_c [Hz]: the wanted force rate
            is 2 pi f_c times the force error.
        integral_hz: Zero of the proportional-integral law f_i [Hz]: the wanted force rate is
            2 pi f_c (e + 2 pi f_i integral of e), 0 for no integral term; below bandwidth_hz.
    """

    bandwidth_hz: float = 40.0
    integral_hz: float = 8.0

    def __post_init__(self) -> None:
        """Check the limits.

        Raises:
            HydraulicsError: A gain that is not finite, bandwidth_hz <= 0 or integral_hz outside
                [0, bandwidth_hz).
        """
        for name in ("bandwidth_hz", "integral_hz"):
            value = getattr(self, name)
            if not math.isfinite(value):
                raise HydraulicsError(f"{name} must be finite, got {value!r}")
        if self.bandwidth_hz <= 0.0:
            raise HydraulicsError(f"bandwidth_hz = {self.bandwidth_hz!r} breaks the limit > 0 Hz")
        if not 0.0 <= self.integral_hz < self.bandwidth_hz:
            raise HydraulicsError(
                f"integral_hz = {self.integral_hz!r} breaks the limit "
                f"0 <= integral_hz < bandwidth_hz = {self.bandwidth_hz!r} Hz"
            )


class ForceLoop:
    """The force loops of n cylinders (one per cylinder, arrays of shape (n,)).

    Args:
        actuators: The cylinders (their areas, valve and volumes are the loop's model).
        gains: The loop gains.
    """

    def __init__(self, actuators: HydraulicActuators, gains: ForceLoopGains | None = None) -> None:
        """Keep the model and zero the integral terms."""
        self.actuators = actuators
        self.gains = gains or ForceLoopGains()
        self.integral_n_s = np.zeros(actuators.count)
        self.saturated = np.zeros(actuators.count, dtype=bool)

    def reset(self) -> None:
        """Zero the integral terms."""
        self.integral_n_s[:] = 0.0

    def command(
        self,
        force_n: np.ndarray,
        state: HydraulicState,
        length_m: np.ndarray,
        rate_m_s: np.ndarray,
        dt_s: float,
    ) -> np.ndarray:
        """The spool commands that drive the pressure forces to ``force_n``.

        Args:
            force_n: Wanted pressure forces [N], (n,).
            state: The measured state (only the chamber pressures are read).
            length_m: Measured cylinder lengths [m], (n,).
            rate_m_s: Measured cylinder rates [m/s], (n,).
            dt_s: The control period [s] (the integral's step), > 0.

        Returns:
            Spool commands u in [-1, 1], (n,); ``self.saturated`` marks the clipped ones.
        """
        act, gains = self.actuators, self.gains
        c = act.cylinder
        error = np.asarray(force_n, dtype=float) - act.pressure_force_n(state)
        w, wi = 2.0 * math.pi * gains.bandwidth_hz, 2.0 * math.pi * gains.integral_hz
        wanted_rate = w * (error + wi * self.integral_n_s)
        g = act.stiffness_per_volume(act.chamber_volumes_m3(length_m))  # beta / V, (2, n)
        h_cap, h_ann = g[0] * act.a_cap, g[1] * act.a_ann
        s = h_cap * act.a_cap + h_ann * act.a_ann
        need = wanted_rate + np.asarray(rate_m_s, dtype=float) * s
        lam = act.valve.laminar_drop_pa
        p_cap, p_ann = state.p_cap_pa, state.p_ann_pa
        extend = need >= 0.0
        root_cap = signed_root(np.where(extend, c.supply_pa - p_cap, p_cap - c.return_pa), lam)
        root_ann = signed_root(np.where(extend, p_ann - c.return_pa, c.supply_pa - p_ann), lam)
        gain = act.k_v * (
            h_cap * np.maximum(root_cap, MIN_LAND_ROOT)
            + h_ann * np.maximum(root_ann, MIN_LAND_ROOT)
        )
        u = need / gain
        self.saturated = np.abs(u) > 1.0
        u = np.clip(u, -1.0, 1.0)
        # Integrate the error unless the command is saturated in the error's direction.
        wind = self.saturated & (np.sign(error) == np.sign(u))
        self.integral_n_s = self.integral_n_s + np.where(wind, 0.0, error * dt_s)
        return u
