"""Frequency response of the force loop on a blocked cylinder (a fixed leg).

Every frequency of a sweep runs at once, one cylinder each: the force reference is
F_0 + a sin(2 pi f t), the loop runs at its control rate with a zero-order hold, the actuator at
the simulation step, the length held fixed. Gain and phase come from a least-squares fit of
c + s sin + k cos to the pressure force over whole periods after the start-up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import HydraulicsError
from .actuators import HydraulicActuators
from .force_control import ForceLoop, ForceLoopGains
from .spec import CylinderSpec, ValveSpec


@dataclass(frozen=True)
class FrequencyResponse:
    """Measured closed-loop response, force over reference.

    Attributes:
        frequencies_hz: Test frequencies [Hz], (k,).
        gain: |F / F_ref| at each [-], (k,).
        phase_deg: Phase of F against F_ref [deg], (k,) (< 0: lag).
    """

    frequencies_hz: np.ndarray
    gain: np.ndarray
    phase_deg: np.ndarray

    def bandwidth_hz(self) -> float:
        """The -3 dB frequency [Hz]: where the gain first falls below 1 / sqrt(2).

        Interpolated in log-frequency between the two sweep points around the crossing.


        Raises:
            HydraulicsError: The gain never falls below 1 / sqrt(2) in the sweep.
        """
        level = 1.0 / math.sqrt(2.0)
        below = np.flatnonzero(self.gain < level)
        if below.size == 0 or below[0] == 0:
            raise HydraulicsError(
                f"the gain crosses 1/sqrt(2) outside the sweep "
                f"{self.frequencies_hz[0]:.3g}-{self.frequencies_hz[-1]:.3g} Hz"
            )
        i = int(below[0])
        f0, f1 = np.log(self.frequencies_hz[i - 1 : i + 1])
        g0, g1 = self.gain[i - 1], self.gain[i]
        return float(np.exp(f0 + (level - g0) / (g1 - g0) * (f1 - f0)))

    def phase_at_deg(self, frequency_hz: float) -> float:
        """The phase at ``frequency_hz`` [deg], interpolated in log-frequency."""
        return float(np.interp(np.log(frequency_hz), np.log(self.frequencies_hz), self.phase_deg))


def blocked_force_response(
    frequencies_hz: np.ndarray,
    *,
    cylinder: CylinderSpec | None = None,
    valve: ValveSpec | None = None,
    gains: ForceLoopGains | None = None,
    length_m: float = 0.2975,
    stroke_m: tuple[float, float] = (0.255, 0.340),
    mean_force_n: float = 2000.0,
    amplitude_n: float = 500.0,
    control_dt_s: float = 1.0e-3,
    sim_dt_s: float = 5.0e-5,
    settle_s: float = 0.3,
    periods: int = 4,
) -> FrequencyResponse:
    """Sweep the force loop of one cylinder held at a fixed length.

    Args:
        frequencies_hz: Test frequencies [Hz], increasing, > 0.
        cylinder: The cylinder (default :class:`CylinderSpec`).
        valve: The valve (default :class:`ValveSpec`).
        gains: The loop gains (default :class:`ForceLoopGains`).
        length_m: The blocked length [m], inside ``stroke_m``.
        stroke_m: Shortest and longest cylinder length [m].
        mean_force_n: Mean reference force [N].
        amplitude_n: Sine amplitude of the reference [N], > 0.
        control_dt_s: Force-loop period [s] (zero-order hold), a multiple of ``sim_dt_s``.
        sim_dt_s: Actuator integration step [s].
        settle_s: Start-up left out of the fit [s].
        periods: Whole periods of the lowest frequency fitted.

    Returns:
        The measured response.

    Raises:
        HydraulicsError: Frequencies not positive and increasing, or a control period that is
            not a whole number of simulation steps.
    """
    f = np.asarray(frequencies_hz, dtype=float)
    if f.ndim != 1 or f.size < 2 or not (f > 0).all() or not (np.diff(f) > 0).all():
        raise HydraulicsError(f"frequencies_hz = {f!r}: need at least two, positive, increasing")
    hold = round(control_dt_s / sim_dt_s)
    if hold < 1 or abs(hold * sim_dt_s - control_dt_s) > 1e-12:
        raise HydraulicsError(
            f"control_dt_s = {control_dt_s!r} s is not a whole number of sim_dt_s = {sim_dt_s!r} s"
        )
    act = HydraulicActuators(cylinder or CylinderSpec(), valve or ValveSpec(), *stroke_m, f.size)
    loop = ForceLoop(act, gains)
    state = act.rest_state(np.full(f.size, mean_force_n))
    length, rate = np.full(f.size, length_m), np.zeros(f.size)
    fit_s = periods / f[0]
    steps = math.ceil((settle_s + fit_s) / sim_dt_s)
    t = np.arange(steps) * sim_dt_s
    force = np.empty((steps, f.size))
    u = state.spool
    for i in range(steps):
        if i % hold == 0:
            ref = mean_force_n + amplitude_n * np.sin(2.0 * math.pi * f * t[i])
            u = loop.command(ref, state, length, rate, control_dt_s)
        act.step(state, u, length, length, sim_dt_s)
        force[i] = act.pressure_force_n(state)
    return _fit(f, t + sim_dt_s, force, settle_s, periods, amplitude_n)


def _fit(f, t, force, settle_s, periods, amplitude_n) -> FrequencyResponse:
    """Least-squares sine fit of each column over whole periods after ``settle_s``."""
    gain, phase = np.empty(f.size), np.empty(f.size)
    for j, fj in enumerate(f):
        n_periods = max(periods, math.floor(periods * fj / f[0]))
        window = (t >= settle_s) & (t < settle_s + n_periods / fj)
        a = sine_amplitude(t[window], force[window, j], fj)
        gain[j] = abs(a) / amplitude_n
        phase[j] = math.degrees(math.atan2(a.imag, a.real))
    return FrequencyResponse(f, gain, phase)


def sine_amplitude(t_s: np.ndarray, y: np.ndarray, frequency_hz: float) -> complex:
    """The complex amplitude s + i k of the least-squares fit y ~ c + s sin(w t) + k cos(w t).

    Args:
        t_s: Sample instants [s], (N,).
        y: Samples, (N,) (any unit: the amplitude has y's).
        frequency_hz: The sine's frequency w / (2 pi) [Hz].

    Returns:
        s + i k: its modulus is the amplitude, its angle the phase against sin(w t) [rad].
    """
    w = 2.0 * math.pi * frequency_hz * np.asarray(t_s, dtype=float)
    basis = np.stack((np.ones_like(w), np.sin(w), np.cos(w)), axis=1)
    (_, s, k), *_ = np.linalg.lstsq(basis, np.asarray(y, dtype=float), rcond=None)
    return complex(s, k)
