"""The cylinder force loop: tracking, bandwidth on a blocked cylinder, gains' limits."""

from __future__ import annotations

import numpy as np
import pytest

from leg_pin.errors import HydraulicsError
from leg_pin.hydraulics import (
    CylinderSpec,
    ForceLoop,
    ForceLoopGains,
    HydraulicActuators,
    ValveSpec,
)
from leg_pin.hydraulics.response import blocked_force_response


def test_force_steps_settle_on_a_blocked_cylinder():
    act = HydraulicActuators(CylinderSpec(), ValveSpec(), 0.255, 0.340, 3)
    loop = ForceLoop(act)
    state = act.rest_state(np.full(3, 1000.0))
    length, rate = np.full(3, 0.29), np.zeros(3)
    target = np.array([-4000.0, 3000.0, 9000.0])
    u = state.spool
    for i in range(2000):  # 0.1 s at 5e-5 s, the loop at 1 kHz
        if i % 20 == 0:
            u = loop.command(target, state, length, rate, 1e-3)
        act.step(state, u, length, length, 5e-5)
    assert np.allclose(act.pressure_force_n(state), target, rtol=2e-3)


@pytest.mark.parametrize("mean_force_n", [0.0, 11000.0])
def test_blocked_cylinder_bandwidth_and_phase(mean_force_n):
    """A sine sweep of the force reference on one cylinder held at its stance length.

    Measured: -3 dB at 77.9 Hz (0 N) and 76.5 Hz (11 kN), -11.1 and -11.3 deg at 10 Hz: the
    feedback linearisation takes the load pressure out of the loop gain.
    """
    freqs = np.array([2.0, 5.0, 10.0, 20.0, 40.0, 60.0, 80.0, 100.0, 150.0])
    response = blocked_force_response(freqs, mean_force_n=mean_force_n)
    assert response.gain[0] == pytest.approx(1.0, abs=0.02)  # the integral term: no offset
    assert 72.0 < response.bandwidth_hz() < 84.0  # Hz
    assert -13.0 < response.phase_at_deg(10.0) < -9.5  # deg


def test_gains_outside_their_limits_are_refused():
    with pytest.raises(HydraulicsError, match="bandwidth_hz = 0.0 breaks the limit"):
        ForceLoopGains(bandwidth_hz=0.0)
    with pytest.raises(HydraulicsError, match="integral_hz = 50.0 breaks the limit"):
        ForceLoopGains(bandwidth_hz=40.0, integral_hz=50.0)
