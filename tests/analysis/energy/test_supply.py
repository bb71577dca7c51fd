"""The quasi-static supply figures: each against a closed form on a synthetic motion (sinusoidal
rates, constant force), and the packaged trot's against the supply energy of the energy index."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.analysis.energy import (
    LEG_COUNT,
    SupplyFigures,
    leg_cycle,
    supply_figures,
    trot_energy,
    trot_legs,
    trot_supply,
)
from leg_pin.analysis.energy.hydraulics import supply_energy
from leg_pin.errors import HydraulicsError
from leg_pin.hydraulics.spec import L_PER_MIN, CylinderSpec, ValveSpec
from leg_pin.model.params import load_parameters
from leg_pin.motion.gait import GaitSpec
from leg_pin.motion.quadrature import quadrature
from leg_pin.motion.trot import TrotSpec

C = CylinderSpec()
A_CAP, A_ANN = C.cap_area_m2, C.annulus_area_m2
PERIOD = 0.8  # [s]
OMEGA = 2.0 * math.pi / PERIOD
SPEED = 0.05  # rate amplitude V [m/s]


def closed_instants(n: int = 20001) -> np.ndarray:
    """Instants over one period, both ends included (the gait command's samples)."""
    return np.linspace(0.0, PERIOD, n)


def gauss_nodes(n: int = 4096) -> tuple[np.ndarray, np.ndarray]:
    """The energy index's quadrature over one period (swing = stance = period / 2)."""
    return quadrature(GaitSpec(swing_s=0.5 * PERIOD, stance_s=0.5 * PERIOD), n)


def sine(t: np.ndarray, amplitude: float = SPEED) -> np.ndarray:
    """One cylinder's rate V sin(omega t), (N, 1) [m/s]."""
    return (amplitude * np.sin(OMEGA * t))[:, None]


def figures(t, tau, ldot, weights=None, **kw) -> SupplyFigures:
    return supply_figures(t, tau, ldot, C, ValveSpec(), weights=weights, **kw)


# ------------------------------------------------------------------------ flow, power, throttling
@pytest.mark.parametrize("rule", ["closed instants", "quadrature"])
def test_mean_and_peak_flow_and_power_of_a_sine(rule):
    """Q = A_cap v (v > 0), A_ann |v| (v < 0): its mean over a sine is (A_cap + A_ann) V / pi, its
    peak A_cap V; the supply power is p_s Q."""
    if rule == "quadrature":
        t, w = gauss_nodes()
        rtol = 1e-12  # the sign change sits on a segment edge: Gauss is exact to round-off
    else:
        t, w = closed_instants(), None
        rtol = 1e-7  # the piecewise-linear rule, h^2
    v = sine(t)
    out = figures(t, np.full_like(v, 1000.0), v, w)
    mean_flow = (A_CAP + A_ANN) * SPEED / math.pi
    assert_close(out.period_s, PERIOD, rtol=1e-14, what="period")
    assert_close(out.mean_flow_l_min * L_PER_MIN, mean_flow, rtol=rtol, what="mean flow")
    assert_close(out.peak_flow_l_min * L_PER_MIN, A_CAP * SPEED, rtol=1e-6, what="peak flow")
    assert_close(out.peak_cylinder_flow_l_min, out.peak_flow_l_min, rtol=0, what="one cylinder")
    assert_close(out.mean_power_kw * 1e3, C.supply_pa * mean_flow, rtol=rtol, what="mean power")
    assert_close(out.peak_power_kw * 1e3, C.supply_pa * A_CAP * SPEED, rtol=1e-6, what="peak power")


def test_two_cylinders_in_opposition_sum_their_flows():
    """One extends while the other retracts: the leg's flow is (A_cap + A_ann) V |sin|, one
    cylinder's peak A_cap V."""
    t = closed_instants(20001)  # 20000 intervals: t = T/4 is a sample
    v = sine(t)
    out = figures(t, np.zeros((t.size, 2)), np.hstack((v, -v)))
    both = (A_CAP + A_ANN) * SPEED
    assert_close(out.peak_flow_l_min * L_PER_MIN, both, rtol=1e-12, what="peak of the sum")
    assert_close(out.peak_cylinder_flow_l_min * L_PER_MIN, A_CAP * SPEED, rtol=1e-12, what="one")
    assert_close(out.mean_flow_l_min * L_PER_MIN, 2 * both / math.pi, rtol=1e-7, what="mean")


@pytest.mark.parametrize("force", [2500.0, -2500.0])
def test_throttling_is_the_supply_power_the_pistons_do_not_receive(force):
    """Constant force F: the cylinders exchange |F| V 2 / pi with the mechanism on average, the
    pistons' net power is F times the mean rate, 0, so all of p_s Q is throttled whatever F's
    sign (the four-way valve's lands throttle p_s Q - F v exactly)."""
    t, w = gauss_nodes()
    v = sine(t)
    out = figures(t, np.full_like(v, force), v, w)
    mechanical = abs(force) * SPEED * 2.0 / math.pi
    supply = C.supply_pa * (A_CAP + A_ANN) * SPEED / math.pi
    assert_close(out.mechanical_power_kw * 1e3, mechanical, rtol=1e-10, what="piston power")
    assert abs(out.piston_power_kw * 1e3) < 1e-9 * supply
    assert_close(out.throttling_loss_kw * 1e3, supply, rtol=1e-10, what="throttled")


def test_the_instants_rule_integrates_the_kinks_of_the_power_exactly():
    """A power F v with a sign change between samples: the exact integral of |interpolant|, so a
    coarse grid of a piecewise-linear rate gives the exact mean."""
    t = np.array([0.0, 0.25, 0.5, 0.75, 1.0]) * PERIOD
    v = np.array([[0.0], [0.03], [-0.01], [0.0], [0.0]])  # crosses zero at 3/4 of the 2nd interval
    out = figures(t, np.full_like(v, 100.0), v)
    h = 0.25 * PERIOD
    area_pos = 0.5 * h * 0.03 + 0.5 * (0.75 * h) * 0.03
    area_neg = 0.5 * (0.25 * h) * 0.01 + 0.5 * h * 0.01
    assert_close(
        out.mechanical_power_kw * 1e3 * PERIOD,
        100.0 * (area_pos + area_neg),
        rtol=1e-14,
        what="int |F v|",
    )
    assert_close(
        out.mean_flow_l_min * L_PER_MIN * PERIOD,
        A_CAP * area_pos + A_ANN * area_neg,
        rtol=1e-14,
        what="int Q",
    )


# ---------------------------------------------------------------------------------- the pump
def test_accumulator_swing_of_a_rectified_sine_flow():
    """Q = K |sin w t| (two cylinders in opposition, K = (A_cap + A_ann) V), Q_mean = 2 K / pi:
    int (Q - Q_mean) dt is lowest where Q rises through Q_mean (w t = a, a = asin(2 / pi)) and
    highest where it falls through it (w t = pi - a): swing (2 K / w)(cos a - 1 + 2 a / pi)."""
    k = (A_CAP + A_ANN) * SPEED
    a = math.asin(2.0 / math.pi)
    swing = 2.0 * k / OMEGA * (math.cos(a) - 1.0 + 2.0 * a / math.pi)
    for t, w in ((closed_instants(), None), gauss_nodes()):
        v = sine(t)
        out = figures(t, np.zeros((t.size, 2)), np.hstack((v, -v)), w)
        assert_close(out.accumulator_m3, swing, rtol=1e-6, what="accumulator swing")


def test_accumulator_swing_of_one_cylinder_and_a_constant_flow():
    """One cylinder: the swing of Q - Q_mean over a sine (A_cap on the extending half, A_ann on
    the other), by a fine trapezoid of the closed form; a steady flow needs no accumulator."""
    ts = np.linspace(0.0, PERIOD, 400001)
    s = np.sin(OMEGA * ts)
    q = SPEED * np.where(s >= 0, A_CAP * s, -A_ANN * s) - (A_CAP + A_ANN) * SPEED / math.pi
    integral = np.concatenate(([0.0], np.cumsum(0.5 * (q[1:] + q[:-1]) * np.diff(ts))))
    t, w = gauss_nodes()
    out = figures(t, np.zeros((t.size, 1)), sine(t), w)
    assert_close(out.accumulator_m3, np.ptp(integral), rtol=1e-6, what="one cylinder's swing")
    steady = figures(t, np.zeros((t.size, 1)), np.full((t.size, 1), 0.02), w)
    assert_close(steady.accumulator_m3, 0.0, atol=1e-18, what="steady flow")
    assert_close(steady.peak_flow_l_min, steady.mean_flow_l_min, rtol=1e-14, what="steady peak")


# ------------------------------------------------------------------ pressures, valve, cavitation
def steady_pressures(force: float, extending: bool) -> tuple[float, float]:
    """(p_cap, p_ann) solved from the force balance and equal land openings (independently)."""
    r2 = (A_ANN / A_CAP) ** 2
    ps, pr = C.supply_pa, C.return_pa
    if extending:  # p_ann - p_r = r^2 (p_s - p_cap)
        matrix, rhs = [[A_CAP, -A_ANN], [r2, 1.0]], [force, pr + r2 * ps]
    else:  # p_cap - p_r = (p_s - p_ann) / r^2
        matrix, rhs = [[A_CAP, -A_ANN], [1.0, 1.0 / r2]], [force, pr + ps / r2]
    p_cap, p_ann = np.linalg.solve(np.array(matrix), np.array(rhs))
    return float(p_cap), float(p_ann)


def test_chamber_pressure_range_of_a_constant_force():
    t, w = gauss_nodes()
    v = sine(t)
    out = figures(t, np.full_like(v, 3000.0), v, w)
    values = [*steady_pressures(3000.0, True), *steady_pressures(3000.0, False)]
    assert_close(out.pressure_min_pa, min(values), rtol=1e-12, what="lowest chamber pressure")
    assert_close(out.pressure_max_pa, max(values), rtol=1e-12, what="highest chamber pressure")


def full_travel_speed(force: float, extending: bool, valve: ValveSpec) -> float:
    """The valve-controlled cylinder's speed at full travel under a force (both lands metering):
    p_s - p_in = (A_in v / K_v)^2, p_out - p_r = (A_out v / K_v)^2 in the force balance."""
    k2 = valve.flow_gain**2
    cubes = A_CAP**3 + A_ANN**3
    if extending:
        return math.sqrt((C.supply_pa * A_CAP - C.return_pa * A_ANN - force) * k2 / cubes)
    return math.sqrt((C.supply_pa * A_ANN - C.return_pa * A_CAP + force) * k2 / cubes)


@pytest.mark.parametrize("force", [0.0, 4000.0, -3000.0])
def test_valve_saturation_fraction_of_a_sine_beyond_full_travel(force):
    """Saturated while V |sin| exceeds the full-travel speed of its direction: each half period
    loses (pi - 2 asin(v_max / V)) / (2 pi) of the cycle."""
    valve = ValveSpec()
    v_ext, v_ret = full_travel_speed(force, True, valve), full_travel_speed(force, False, valve)
    amplitude = 1.5 * max(v_ext, v_ret)
    expected = sum(
        (math.pi - 2.0 * math.asin(limit / amplitude)) / (2.0 * math.pi) for limit in (v_ext, v_ret)
    )
    for t, w in ((closed_instants(40001), None), gauss_nodes(16384)):
        v = sine(t, amplitude)
        out = supply_figures(t, np.full_like(v, force), v, C, valve, weights=w)
        (fraction,) = out.valve_saturated_fraction
        assert_close(fraction, expected, atol=2e-4, what="saturated fraction")
        assert_close(out.valve_saturated_s, fraction * PERIOD, rtol=1e-14, what="seconds")
    t = closed_instants(2001)
    slow = sine(t, 0.9 * min(v_ext, v_ret))
    assert supply_figures(
        t, np.full_like(slow, force), slow, C, valve
    ).valve_saturated_fraction == (0.0,)


def test_cavitation_counts_the_samples_with_a_starved_chamber():
    """An overrunning pull while extending (beyond what the metering holds) starves the filling
    cap below the cavitation pressure; the resisting direction stays above it."""
    t = closed_instants(2001)
    v = sine(t)
    force = -5000.0
    assert steady_pressures(force, True)[0] < C.cavitation_pa  # the extending half's cap
    assert min(steady_pressures(force, False)) > C.cavitation_pa  # the retracting half's chambers
    out = figures(t, np.full_like(v, force), v)
    assert out.cavitation_instants == int((v >= 0.0).sum())
    assert out.pressure_min_pa < C.cavitation_pa
    legs = figures(t, np.stack([np.full_like(v, force)] * 3, 1), np.stack([v] * 3, 1))
    assert legs.cavitation_instants == 3 * out.cavitation_instants and legs.legs == 3
    assert figures(t, np.full_like(v, 2000.0), v).cavitation_instants == 0


# ---------------------------------------------------------------------------------------- eta
def test_eta_and_eta_hyd_over_weight_and_distance():
    t, w = gauss_nodes()
    v = sine(t)
    out = figures(t, np.full_like(v, 2500.0), v, w, weight_n=2400.0, distance_m=0.6)
    assert out.eta is not None and out.eta_hyd is not None
    work = 2500.0 * SPEED * 2.0 / OMEGA * 2.0  # int |F V sin| over the period
    supplied = C.supply_pa * (A_CAP + A_ANN) * SPEED / math.pi * PERIOD
    assert_close(out.eta, work / (2400.0 * 0.6), rtol=1e-10, what="eta")
    assert_close(out.eta_hyd, supplied / (2400.0 * 0.6), rtol=1e-10, what="eta_hyd")
    for kw in ({}, {"weight_n": 0.0, "distance_m": 0.6}, {"weight_n": 2400.0, "distance_m": 0.0}):
        none = figures(t, np.full_like(v, 2500.0), v, w, **kw)
        assert none.eta is None and none.eta_hyd is None
        assert "not defined" in none.lines()[-1]


def test_summary_and_lines():
    t, w = gauss_nodes()
    tau = np.full((t.size, 3), 1500.0)
    out = figures(t, tau, np.hstack([sine(t)] * 3), w, weight_n=1200.0, distance_m=0.1)
    summary = out.summary()
    assert set(summary["valve_saturated_fraction"]) == {"upper", "lower", "swing"}
    assert summary["valve_saturated_s"] == out.valve_saturated_s
    assert summary["mean_flow_l_min"] == out.mean_flow_l_min
    text = "\n".join(out.lines())
    assert text.startswith("supply, quasi-static (21 MPa, one leg):")
    assert f"flow mean {out.mean_flow_l_min:.2f} L/min" in text and "pump: " in text
    assert all(len(line) <= 100 for line in out.lines())


def test_bad_input_is_refused():
    t = closed_instants(11)
    v = sine(t)
    with pytest.raises(HydraulicsError, match="need t"):
        figures(t, v, v[:-1])
    with pytest.raises(HydraulicsError, match="increasing"):
        figures(t[::-1], v, v)
    with pytest.raises(HydraulicsError, match="non-finite"):
        figures(t, v * np.nan, v)
    with pytest.raises(HydraulicsError, match="weights"):
        figures(t, v, v, np.ones(3))


# ------------------------------------------------------------------------------ the packaged trot
@pytest.fixture(scope="module")
def packaged_trot():
    params = load_parameters()
    trot = TrotSpec("straight", 0.6, 0.10, height_m=params.nominal_height)
    return params, trot_energy(trot, params)


def test_the_trots_mean_flow_is_its_supply_energy_over_the_period(packaged_trot):
    params, result = packaged_trot
    cylinder = params.hydraulics.cylinder
    out = trot_supply(result, cylinder, params.hydraulics.valve)
    cycle, trot = result.cycle, result.trot
    energy = LEG_COUNT * float(supply_energy(cycle.ldot, cycle.weights, cylinder).sum())
    assert out.legs == LEG_COUNT
    assert_close(
        cylinder.supply_pa * out.mean_flow_l_min * L_PER_MIN,
        energy / trot.period_s,
        rtol=1e-9,
        what="p_s Q_mean = supply energy / period",
    )
    assert out.eta is not None and out.eta_hyd is not None
    assert_close(out.eta, result.eta_abs, rtol=1e-12, what="eta = the index's |tau ldot| eta")
    assert_close(out.eta_hyd, energy / (trot.weight * trot.distance_m), rtol=1e-12, what="eta_hyd")
    assert_close(
        out.mechanical_power_kw * 1e3 * trot.period_s,
        result.energy_abs_J,
        rtol=1e-12,
        what="piston power = PE / period",
    )
    assert out.throttling_loss_kw > 0.0
    assert out.peak_flow_l_min >= out.mean_flow_l_min and out.accumulator_m3 > 0.0


def test_the_trots_second_pair_is_the_leg_half_a_period_later(packaged_trot):
    """trot_legs rolls the nodes by half: the leg evaluated at t + T/2 (leg_cycle's phase)."""
    params, result = packaged_trot
    trot, cycle = result.trot, result.cycle
    later = leg_cycle(trot, params, samples=result.samples, phase_s=0.5 * trot.period_s)
    legs = trot_legs(cycle.ldot, cycle.traj.t, trot.period_s)
    assert legs.shape == (cycle.ldot.shape[0], LEG_COUNT, 3)
    assert_close(legs[:, 0], cycle.ldot, rtol=0, what="first pair")
    assert_close(legs[:, 3], later.ldot, rtol=1e-9, atol=1e-12, what="second pair")
    forces = trot_legs(cycle.tau, cycle.traj.t, trot.period_s)
    assert_close(forces[:, 2], later.tau, rtol=1e-9, what="second pair's forces")
    with pytest.raises(HydraulicsError, match="half a period"):
        trot_legs(cycle.ldot, cycle.traj.t**2, trot.period_s)
