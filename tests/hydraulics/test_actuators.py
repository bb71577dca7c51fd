"""The hydraulic actuator model: orifice law, spool, chambers, volume balance, rest, bad numbers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from leg_pin.errors import HydraulicsError
from leg_pin.hydraulics import (
    CylinderSpec,
    ForceLoop,
    HydraulicActuators,
    HydraulicState,
    ValveSpec,
)
from leg_pin.hydraulics.valve import signed_root, signed_root_slope, spool_step

STROKE = (0.255, 0.340)


def _actuators(n: int = 6, **cylinder) -> HydraulicActuators:
    return HydraulicActuators(CylinderSpec(**cylinder), ValveSpec(), *STROKE, n)


def test_signed_root_is_the_square_root_above_the_laminar_drop_and_smooth_at_it():
    lam = 1.0e5
    dp = np.array([-4e6, -2.0e5, -1.0e5, 1.0e5, 3.3e5, 2e7])
    assert np.allclose(signed_root(dp, lam), np.sign(dp) * np.sqrt(np.abs(dp)), rtol=1e-15)
    for edge in (lam, -lam):  # value and slope continuous at the transition
        below, above = edge * (1 - 1e-9), edge * (1 + 1e-9)
        assert signed_root(below, lam) == pytest.approx(signed_root(above, lam), rel=1e-8)
        assert signed_root_slope(below, lam) == pytest.approx(
            signed_root_slope(above, lam), rel=1e-6
        )


def test_signed_root_slope_matches_central_differences():
    rng = np.random.default_rng(7)
    lam = 1.0e5
    dp = np.concatenate((rng.uniform(-3 * lam, 3 * lam, 200), rng.uniform(-2e7, 2e7, 50)))
    h = 1e-4 * np.maximum(np.abs(dp), lam)  # Pa: truncation error ~ 1e-8, relative
    dp, h = dp[np.abs(np.abs(dp) - lam) > 2 * h], h[np.abs(np.abs(dp) - lam) > 2 * h]
    numeric = (signed_root(dp + h, lam) - signed_root(dp - h, lam)) / (2 * h)
    assert np.allclose(signed_root_slope(dp, lam), numeric, rtol=1e-6, atol=0)


def test_spool_step_is_the_exact_second_order_step_response():
    valve = ValveSpec(bandwidth_hz=150.0, damping_ratio=0.6)
    w, z = valve.omega_rad_s, valve.damping_ratio
    x, v = np.zeros(1), np.zeros(1)
    dt, u = 5e-5, np.full(1, 0.5)
    for _ in range(100):
        x, v = spool_step(valve, x, v, u, dt)
    t = 100 * dt
    wd = w * math.sqrt(1 - z * z)
    exact = 0.5 * (
        1 - math.exp(-z * w * t) * (math.cos(wd * t) + z / math.sqrt(1 - z * z) * math.sin(wd * t))
    )
    assert x[0] == pytest.approx(exact, abs=1e-12)


def test_spool_stops_at_its_travel():
    valve = ValveSpec(damping_ratio=0.2)  # underdamped: a full step overshoots
    x, v = np.zeros(1), np.zeros(1)
    peak = 0.0
    for _ in range(400):
        x, v = spool_step(valve, x, v, np.ones(1), 5e-5)
        peak = max(peak, float(x[0]))
    assert peak == 1.0


def test_rest_state_holds_its_force_with_no_net_flow():
    act = _actuators()
    force = np.array([-6000.0, -1000.0, 0.0, 1500.0, 8000.0, 15000.0])
    state = act.rest_state(force)
    assert np.allclose(act.pressure_force_n(state), force, atol=1e-6)
    flows = act.valve_flows(state.spool, state.pressures_pa)
    assert np.abs(flows).max() < 1e-15  # m^3/s
    state0 = state.copy()
    length = np.full(6, 0.30)
    for _ in range(200):
        act.step(state, state.spool, length, length, 5e-5)
    assert np.allclose(state.pressures_pa, state0.pressures_pa, rtol=0, atol=1.0)  # Pa


def test_rest_state_refuses_a_force_beyond_stall():
    act = _actuators(2)
    stall = act.cylinder.max_extend_force_n
    with pytest.raises(HydraulicsError, match=r"cylinder 1: force .* breaks the limit"):
        act.rest_state(np.array([0.0, stall * 1.01]))


def _random_motion(act: HydraulicActuators, steps: int, seed: int):
    """Seeded lengths (sines inside the stroke) and a force loop tracking random force sines."""
    rng = np.random.default_rng(seed)
    n, dt = act.count, 5e-5
    t = np.arange(steps + 1) * dt
    amp, freq, phase = rng.uniform(0.005, 0.03, n), rng.uniform(0.5, 3.0, n), rng.uniform(0, 6, n)
    length = 0.2975 + amp * np.sin(2 * np.pi * freq * t[:, None] + phase)
    rate = amp * 2 * np.pi * freq * np.cos(2 * np.pi * freq * t[:, None] + phase)
    ref = rng.uniform(-3000, 6000, n) + rng.uniform(200, 2000, n) * np.sin(7 * t[:, None])
    return dt, length, rate, ref


def test_oil_volume_balance_closes_over_a_motion():
    """Per chamber: integral of the valve flow = volume change + compression (+ vent - vapour)."""
    act = _actuators()
    dt, length, rate, ref = _random_motion(act, 4000, seed=3)
    state = act.rest_state(ref[0])
    loop = ForceLoop(act)
    inflow = np.zeros((2, act.count))
    compression = np.zeros((2, act.count))
    supply_less_return = np.zeros(act.count)
    v0 = act.chamber_volumes_m3(length[0])
    u = state.spool
    for i in range(length.shape[0] - 1):
        if i % 20 == 0:
            u = loop.command(ref[i], state, length[i], rate[i], 20 * dt)
        flows = act.step(state, u, length[i], length[i + 1], dt)
        inflow += np.stack((flows.q_cap_m3_s, flows.q_ann_m3_s)) * dt
        compression += flows.compression_m3 + flows.vented_m3 - flows.cavitated_m3
        supply_less_return += (flows.q_supply_m3_s - flows.q_return_m3_s) * dt
    dv = act.chamber_volumes_m3(length[-1]) - v0
    scale = np.abs(inflow).max()
    assert scale > 1e-6  # m^3: oil did move
    assert np.abs(inflow - (dv + compression)).max() < 1e-9 * scale
    # without piston leakage, what the supply gives less what returns fills the two chambers
    assert np.abs(supply_less_return - inflow.sum(axis=0)).max() < 1e-9 * scale


def test_cavitation_is_held_at_the_vapour_pressure_and_counted():
    act = _actuators(1)
    state = HydraulicState(np.zeros(1), np.zeros(1), np.array([[1e5], [1e5]]))
    length = np.array([0.30])
    # the valve closed, the piston pulled out fast: the cap chamber expands without inflow
    flows = None
    for _ in range(40):
        nxt = length + 2e-5
        flows = act.step(state, np.zeros(1), length, nxt, 5e-5)
        length = nxt
    assert state.p_cap_pa[0] == act.cylinder.cavitation_pa
    assert state.cavitation_events[0, 0] == 1
    assert flows is not None and flows.cavitated_m3[0, 0] > 0


@pytest.mark.parametrize(
    ("field", "value", "limit"),
    [
        ("rod_m", 0.032, "rod_m < bore_m"),
        ("rod_m", 0.040, "rod_m < bore_m"),
        ("supply_pa", 0.0, "supply_pa > return_pa"),
        ("oil_bulk_modulus_pa", 0.0, "oil_bulk_modulus_pa > 0"),
        ("oil_bulk_modulus_pa", -1e9, "oil_bulk_modulus_pa > 0"),
        ("dead_volume_cap_m3", 0.0, "dead_volume_cap_m3 > 0"),
        ("dead_volume_annulus_m3", -1e-6, "dead_volume_annulus_m3 > 0"),
        ("bore_m", float("nan"), "must be finite"),
    ],
)
def test_bad_cylinder_numbers_name_the_value_and_the_limit(field, value, limit):
    with pytest.raises(HydraulicsError) as info:
        CylinderSpec(**{field: value})
    message = str(info.value)
    assert field in message and limit in message and "\n" not in message


@pytest.mark.parametrize(
    ("field", "value"), [("rated_flow_m3_s", 0.0), ("bandwidth_hz", -5.0), ("rated_drop_pa", 0)]
)
def test_bad_valve_numbers_name_the_value_and_the_limit(field, value):
    with pytest.raises(HydraulicsError, match=rf"{field} = .* breaks the limit {field} > 0"):
        ValveSpec(**{field: value})


def test_oil_stiffness_is_the_pressure_force_slope_of_a_sealed_cylinder():
    """A closed, leak-free valve: the force change over a small displacement is -k dl."""
    act = HydraulicActuators(CylinderSpec(), ValveSpec(leakage_m3_s_pa=0.0), *STROKE, 3)
    length = np.array([0.26, 0.30, 0.335])
    state = act.rest_state(np.array([1000.0, 2000.0, 3000.0]))
    state.spool[:] = 0.0
    f0 = act.pressure_force_n(state)
    dl = 1e-7
    act.step(state, np.zeros(3), length, length + dl, 1e-9)
    k = -(act.pressure_force_n(state) - f0) / dl
    assert np.allclose(k, act.oil_stiffness_n_m(length), rtol=1e-6)


def test_a_non_finite_pressure_is_refused_naming_the_cylinder():
    from leg_pin.errors import HydraulicRangeError

    act = _actuators(3)
    state = act.rest_state(np.zeros(3))
    state.pressures_pa[0, 2] = np.inf
    length = np.full(3, 0.3)
    with pytest.raises(HydraulicRangeError, match="cylinder 2: chamber pressure is not finite"):
        act.step(state, state.spool, length, length, 5e-5)


@pytest.mark.parametrize(
    ("spool", "p_cap", "p_ann"),
    [
        (-0.5, -0.5e5, 8e6),  # cap open to return below tank pressure: suction from the tank
        (0.4, 22e6, 3e6),  # cap open to supply above supply pressure: backflow into it
        (0.3, 9e6, 4e6),  # the usual case
    ],
)
def test_supply_and_return_flows_are_those_of_their_own_lands(spool, p_cap, p_ann):
    """Over a vanishing step the booked flows are the four lands' (supply: lands 0 and 2)."""
    act = _actuators(1)
    state = HydraulicState(np.full(1, spool), np.zeros(1), np.array([[p_cap], [p_ann]]))
    land, _ = act.land_flows(state.spool, state.pressures_pa)
    length = np.full(1, 0.3)
    flows = act.step(state, state.spool, length, length, 1e-12)
    scale = np.abs(land).max()
    assert flows.q_supply_m3_s[0] == pytest.approx(land[0, 0] + land[2, 0], abs=1e-9 * scale)
    assert flows.q_return_m3_s[0] == pytest.approx(land[1, 0] + land[3, 0], abs=1e-9 * scale)
