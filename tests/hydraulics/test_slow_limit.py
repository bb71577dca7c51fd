"""In the slow limit the dynamic actuator gives the quasi-static pressures and supply power.

A cylinder moves at a constant slow rate (the length prescribed, as a stiff mechanism would) while
its force loop holds a constant force; once the transient has died out, the chamber pressures and
the supply flow are compared with
:func:`leg_pin.analysis.energy.hydraulics.moving_chamber_pressures` and
:func:`~leg_pin.analysis.energy.hydraulics.supply_flow`. Leakage and friction are switched off
(the quasi-static module has neither); the lands' laminar region is made small so that every open
land is in its square-root law.
"""

from __future__ import annotations

import numpy as np
import pytest

from leg_pin.analysis.energy.hydraulics import moving_chamber_pressures, supply_flow
from leg_pin.hydraulics import CylinderSpec, ForceLoop, HydraulicActuators, ValveSpec

RATES_M_S = np.array([0.012, 0.006, -0.006, -0.012, 0.009, -0.009])
FORCES_N = np.array([3000.0, -2000.0, 6000.0, 500.0, 12000.0, -7000.0])


def _steady_motion(duration_s: float = 1.5, dt: float = 5e-5):
    cylinder = CylinderSpec(coulomb_friction_n=0.0, viscous_friction_n_s_m=0.0)
    valve = ValveSpec(leakage_m3_s_pa=0.0, laminar_drop_pa=1.0)
    n = RATES_M_S.size
    act = HydraulicActuators(cylinder, valve, 0.255, 0.340, n)
    loop = ForceLoop(act)
    state = act.rest_state(FORCES_N)
    length = 0.2975 - RATES_M_S * duration_s / 2  # the motion stays inside the stroke
    u = state.spool
    supply = None
    for i in range(round(duration_s / dt)):
        if i % 20 == 0:
            u = loop.command(FORCES_N, state, length, RATES_M_S, 20 * dt)
        nxt = length + RATES_M_S * dt
        supply = act.step(state, u, length, nxt, dt).q_supply_m3_s
        length = nxt
    return cylinder, state, supply


def test_slow_motion_pressures_are_the_four_way_steady_state():
    cylinder, state, _ = _steady_motion()
    p_cap, p_ann = moving_chamber_pressures(FORCES_N, RATES_M_S, cylinder)
    scale = cylinder.supply_pa
    # the issue asks for 1e-3; measured 1.1e-6 (what is left of the settling transient)
    assert np.abs(state.p_cap_pa - p_cap).max() < 1e-5 * scale
    assert np.abs(state.p_ann_pa - p_ann).max() < 1e-5 * scale


def test_slow_motion_supply_power_is_the_quasi_static_one():
    cylinder, _, supply = _steady_motion()
    expected = supply_flow(RATES_M_S, cylinder)
    assert supply is not None
    assert np.allclose(
        cylinder.supply_pa * supply, cylinder.supply_pa * expected, rtol=1e-5, atol=0
    )


def test_moving_pressures_give_the_force_and_the_land_ratio():
    c = CylinderSpec(return_pa=5e5)
    tau = np.array([4000.0, -3000.0])
    ldot = np.array([0.1, -0.1])
    p_cap, p_ann = moving_chamber_pressures(tau, ldot, c)
    assert np.allclose(p_cap * c.cap_area_m2 - p_ann * c.annulus_area_m2, tau, rtol=1e-12)
    r2 = (c.annulus_area_m2 / c.cap_area_m2) ** 2
    assert (p_ann[0] - c.return_pa) == pytest.approx(r2 * (c.supply_pa - p_cap[0]), rel=1e-12)
    assert (p_cap[1] - c.return_pa) == pytest.approx((c.supply_pa - p_ann[1]) / r2, rel=1e-12)
