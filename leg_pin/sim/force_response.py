"""The force loop's frequency response under the stance load: one cylinder of the standing robot.

The quadruped stands on hydraulic impedance (:func:`leg_pin.sim.stand.simulate_stand`'s law:
leg_pin's static forces fed forward, k (l_stance - l) + b (-l_dot) about them, each cylinder's force
loop tracking that reference). After settling, a sine of each test frequency in turn is added to
one cylinder's reference; its pressure force and its reference (impedance terms included, as
the robot moves) are both fitted with c + s sin + k cos over whole periods, and their ratio is the
loop's closed-loop response while the cylinder carries its share of the robot's weight through the
mechanism (the blocked cylinder of :func:`leg_pin.hydraulics.response.blocked_force_response` is
the fixed-leg case).
"""

from __future__ import annotations

import math

import numpy as np

from .._util.mujoco import import_mujoco
from ..hydraulics.response import FrequencyResponse, sine_amplitude
from ..loaders.mujoco import mujoco_from_parameters
from ..model.quadruped_description import LEG_NAMES, QuadrupedParameters, load_quadruped_parameters
from ._mujoco_quadruped import MujocoQuadruped
from .stand import whole_robot_static_forces

#: Cylinder names in the actuators' order of a leg.
CYLINDERS = ("upper", "lower", "swing")


def stance_force_response(
    frequencies_hz: np.ndarray,
    *,
    leg: str = "lf",
    cylinder: str = "upper",
    amplitude_n: float = 300.0,
    settle_s: float = 1.0,
    periods: int = 4,
    params: QuadrupedParameters | None = None,
) -> FrequencyResponse:
    """Sweep one cylinder's force loop while the quadruped stands on its hydraulic impedance.

    Args:
        frequencies_hz: Test frequencies [Hz], > 0, run one after the other.
        leg: The leg (``lf``, ``rf``, ``lh``, ``rh``).
        cylinder: ``upper``, ``lower`` or ``swing``.
        amplitude_n: Sine amplitude added to its reference [N].
        settle_s: Standing time before the first frequency [s].
        periods: Whole periods fitted per frequency (after one period of transient).
        params: Quadruped parameters (default: the packaged ones).

    Returns:
        Gain and phase of the pressure force against the reference, per frequency.

    Raises:
        LegPinValueError: An unknown leg or cylinder, or frequencies not positive.
    """
    from ..errors import LegPinValueError

    f = np.asarray(frequencies_hz, dtype=float)
    if f.ndim != 1 or f.size < 1 or not (np.isfinite(f) & (f > 0)).all():
        raise LegPinValueError(f"frequencies_hz = {f!r}: need positive, finite frequencies")
    if leg not in LEG_NAMES or cylinder not in CYLINDERS:
        raise LegPinValueError(
            f"leg {leg!r}, cylinder {cylinder!r}: must be one of {LEG_NAMES} and {CYLINDERS}"
        )
    mujoco = import_mujoco()
    params = params or load_quadruped_parameters()
    robot = mujoco_from_parameters(params.leg, params, robot="quadruped", actuation="force")
    m, d = robot.model, robot.data
    mujoco.mj_resetData(m, d)
    q = MujocoQuadruped(robot, params.leg, "hydraulic")
    servo = q.hydraulic
    assert servo is not None
    static_tau = np.ravel(whole_robot_static_forces(params)[0])
    servo.start(static_tau)
    target, still = np.ravel(q.l_stance), np.zeros(12)
    index = 3 * LEG_NAMES.index(leg) + CYLINDERS.index(cylinder)
    dt = m.opt.timestep
    for _ in range(round(settle_s / dt)):
        servo.step(mujoco, target, still, static_tau)
    gain, phase = np.empty(f.size), np.empty(f.size)
    probe = np.zeros(12)
    for j, fj in enumerate(f):
        steps = round((periods + 1) / fj / dt)
        ref, force, t = np.empty(steps), np.empty(steps), np.arange(steps) * dt
        for i in range(steps):
            probe[index] = amplitude_n * math.sin(2.0 * math.pi * fj * t[i])
            servo.step(mujoco, target, still, static_tau, probe)
            ref[i] = servo.reference_n[index]
            force[i] = servo.actuators.pressure_force_n(servo.state)[index]
        fit = t >= t[-1] + dt - periods / fj
        a_ref, a_force = (
            sine_amplitude(t[fit], ref[fit], fj),
            sine_amplitude(t[fit], force[fit], fj),
        )
        gain[j] = abs(a_force) / abs(a_ref)
        phase[j] = math.degrees(np.angle(a_force / a_ref))
    return FrequencyResponse(f, gain, phase)
