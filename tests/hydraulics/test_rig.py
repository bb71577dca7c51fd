"""The one-cylinder rig: the steady speed of the flow balance, the spool's lag, refused inputs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from leg_pin.errors import HydraulicsError
from leg_pin.hydraulics import CylinderSpec, ValveSpec
from leg_pin.hydraulics.rig import push_mass

STROKE = (0.255, 0.340)
CYLINDER = CylinderSpec(coulomb_friction_n=0.0)
VALVE = ValveSpec(leakage_m3_s_pa=0.0)


def _push(command: float, start: float, **kwargs):
    values = dict(mass_kg=100.0, duration_s=0.2, dt_s=2e-5, stroke_m=STROKE) | kwargs
    return push_mass(CYLINDER, VALVE, spool_command=command, start_length_m=start, **values)


def _steady_speed(command: float) -> float:
    """|v| where both open lands pass A v and the pressure force meets the viscous friction b v.

    p_in = p_s - (A_in v / (K_v u))^2, p_out = p_r + (A_out v / (K_v u))^2, so
    (A_in^3 + A_out^3) v^2 / (K_v u)^2 + b v = A_in p_s - A_out p_r.
    """
    c = CYLINDER
    a_in, a_out = (c.cap_area_m2, c.annulus_area_m2)[:: 1 if command > 0 else -1]
    quad = (a_in**3 + a_out**3) / (VALVE.flow_gain * command) ** 2
    b, rhs = c.viscous_friction_n_s_m, a_in * c.supply_pa - a_out * c.return_pa
    return (-b + math.sqrt(b * b + 4.0 * quad * rhs)) / (2.0 * quad)


@pytest.mark.parametrize(("command", "start"), [(0.2, 0.265), (-0.2, 0.330)])
def test_the_mass_settles_at_the_speed_of_the_flow_balance(command, start):
    trace = _push(command, start)
    assert trace.time_s[-1] == pytest.approx(0.2) and trace.time_s.size == 10001
    assert trace.position_m[0] == start and trace.velocity_m_s[0] == 0.0
    assert trace.cavitation_events == 0 and trace.relief_events == 0
    speed = math.copysign(_steady_speed(command), command)
    assert np.allclose(trace.velocity_m_s[-500:], speed, rtol=1e-3)
    assert np.allclose(np.diff(trace.position_m) / 2e-5, trace.velocity_m_s[1:], rtol=1e-12)


def test_the_spool_lag_delays_the_start():
    instant = _push(0.2, 0.265, duration_s=0.005)
    lagging = _push(0.2, 0.265, duration_s=0.005, spool_lag=True)
    assert lagging.p_cap_pa[1] - lagging.p_cap_pa[0] < 0.1 * (
        instant.p_cap_pa[1] - instant.p_cap_pa[0]
    )
    assert 0.0 < lagging.position_m[-1] - 0.265 < instant.position_m[-1] - 0.265


def test_given_start_pressures_are_the_first_sample():
    trace = _push(0.0, 0.3, duration_s=1e-3, initial_pressures_pa=(5e6, 6e6))
    assert (trace.p_cap_pa[0], trace.p_ann_pa[0]) == (5e6, 6e6)


@pytest.mark.parametrize(
    ("command", "start", "kwargs", "limit"),
    [
        (0.2, 0.265, {"mass_kg": 0.0}, "mass_kg > 0"),
        (0.2, 0.265, {"dt_s": float("nan")}, "dt_s > 0"),
        (1.5, 0.265, {}, "|u| <= 1"),
        (0.2, 0.250, {}, "< l <"),
        (1.0, 0.330, {"duration_s": 1.0}, "no end stops"),
    ],
)
def test_bad_inputs_and_leaving_the_stroke_are_refused(command, start, kwargs, limit):
    with pytest.raises(HydraulicsError, match="breaks the limit") as info:
        _push(command, start, **kwargs)
    assert limit in str(info.value)
