"""The hydraulic view of the cylinder forces: areas, chamber pressures, margins, flow and supply
energy."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.analysis.energy.hydraulics import (
    CylinderSpec,
    HydraulicsError,
    chamber_pressure,
    force_margin,
    summarize,
    supply_energy,
    supply_flow,
)
from leg_pin.motion.gait import GaitSpec
from leg_pin.motion.quadrature import quadrature

# ------------------------------------------------------------------------------------- hydraulics


def test_cylinder_areas_pressures_and_margins():
    c = CylinderSpec()
    assert_close(c.cap_area_m2, math.pi * 0.016**2, rtol=1e-15, what="cap area")
    assert_close(
        c.annulus_area_m2, math.pi * (0.016**2 - 0.010**2), rtol=1e-15, what="annulus area"
    )
    tau = np.array([c.max_extend_force_n, -c.max_retract_force_n, 5000.0, -5000.0, 0.0])
    pressure, cap = chamber_pressure(tau, c)
    assert cap.tolist() == [True, False, True, False, True]
    assert_close(pressure[:2], [21e6, 21e6], rtol=1e-14, what="pressure at the supply's limit")
    assert_close(
        pressure[2:4],
        [5000.0 / c.cap_area_m2, 5000.0 / c.annulus_area_m2],
        rtol=1e-14,
        what="pressure",
    )
    expected = [0.0, 0.0, 1 - 5000 / c.max_extend_force_n, 1 - 5000 / c.max_retract_force_n, 1.0]
    assert_close(force_margin(tau, c), expected, atol=1e-14, what="margin")
    with_return = CylinderSpec(return_pa=1e6)
    p, _ = chamber_pressure(np.array([1000.0]), with_return)
    assert_close(
        p * with_return.cap_area_m2 - 1e6 * with_return.annulus_area_m2,
        [1000.0],
        rtol=1e-12,
        what="balance",
    )
    assert_close(supply_flow(np.array([0.1, -0.1]), c),
                 [0.1 * c.cap_area_m2, 0.1 * c.annulus_area_m2], rtol=1e-15,
                 what="flow")  # fmt: skip


def test_supply_energy_of_a_sine_rate():
    c = CylinderSpec()
    spec = GaitSpec(
        "straight", 0.1, 0.0, 0.5, 0.5
    )  # period 1 s, zero crossings of the sine at segment edges
    t, w = quadrature(spec, 512)
    ldot = np.stack([0.2 * np.sin(2 * np.pi * t)] * 3, axis=-1)
    exact = (
        c.supply_pa * (c.cap_area_m2 + c.annulus_area_m2) * 0.2 / np.pi
    )  # int max(sin, 0) = T / pi
    assert_close(supply_energy(ldot, w, c), [exact] * 3, rtol=1e-9, what="supply energy")
    summary = summarize(t, np.ones_like(ldot) * 1000.0, ldot, c, w)
    assert summary.supply_can_deliver
    assert_close(summary.peak_flow_m3_s, [0.2 * c.cap_area_m2] * 3, rtol=1e-4, what="peak flow")


@pytest.mark.parametrize(
    "kwargs",
    [
        {"rod_m": 0.032},
        {"rod_m": 0.0},
        {"bore_m": -0.01},
        {"supply_pa": 0.0},
        {"return_pa": -1.0},
        {"supply_pa": math.inf},
    ],
)
def test_cylinder_spec_rejects_bad_values(kwargs):
    with pytest.raises(HydraulicsError, match=next(iter(kwargs))):
        CylinderSpec(**kwargs)
