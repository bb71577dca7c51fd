"""Energy index (paper eq. 107-108), its quadrature, the trot bookkeeping and the hydraulic view."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest
from conftest import assert_close

from leg_pin.analysis.energy import (
    LEGS,
    EnergyError,
    TrotSpec,
    abs_integral,
    dynamics_function,
    leg_cycle,
    quadrature,
    trot_energy,
)
from leg_pin.analysis.hydraulics import (
    CylinderSpec,
    HydraulicsError,
    chamber_pressure,
    force_margin,
    summarize,
    supply_energy,
    supply_flow,
)
from leg_pin.cli.energy import main as energy_main
from leg_pin.errors import TrotError
from leg_pin.motion.gait import GaitSpec, foot_trajectory, sample_times

#: One case inside each sweep of Fig. 6a, 6b, 7a, 7b (direction, step [m], lift [m]).
SWEEP_CASES = {
    "6a": ("straight", 0.5, 0.10),
    "6b": ("straight", 0.6, 0.25),
    "7a": ("lateral", 0.15, 0.05),
    "7b": ("lateral", 0.10, 0.20),
}


@pytest.fixture(scope="module")
def hand():
    return dynamics_function("hand")


@pytest.fixture(scope="module")
def pinocchio():
    return dynamics_function("pinocchio")


# ------------------------------------------------------------------------------------- quadrature


def test_quadrature_is_exact_for_cubics_on_each_segment():
    spec = GaitSpec("straight", 0.3, 0.1, 0.4, 0.6)
    t, w = quadrature(spec, 64)
    assert t.shape == w.shape == (64,)
    assert np.all(np.diff(t) > 0) and 0.0 < t[0] and t[-1] < spec.period_s
    # No node on the phase boundaries (mid-swing, touchdown, mid-stance).
    for boundary in (0.2, 0.4, 0.7):
        assert np.min(np.abs(t - boundary)) > 1e-3
    assert_close(w.sum(), spec.period_s, rtol=1e-14, what="sum of weights")
    poly = 3.0 * t**3 - 2.0 * t**2 + t - 5.0
    period = spec.period_s
    exact = 0.75 * period**4 - 2.0 / 3.0 * period**3 + 0.5 * period**2 - 5.0 * period
    assert_close(w @ poly, exact, rtol=1e-13, what="integral of a cubic")


def test_abs_integral_exact_for_a_line_crossing_zero_and_equal_to_gauss_otherwise():
    spec = GaitSpec("straight", 0.3, 0.1, 0.5, 0.5)
    t, w = quadrature(spec, 8 * 3)
    c = 0.38  # between the two nodes of the panel [1/3, 5/12] (nodes 0.351, 0.399)
    exact = 0.5 * c**2 + 0.5 * (1.0 - c) ** 2  # int_0^1 |t - c| dt
    assert_close(abs_integral(t - c, w), exact, rtol=1e-13, what="int |t - c|")
    positive = 2.0 + np.sin(t)
    assert_close(abs_integral(positive, w), w @ positive, rtol=1e-15, what="no sign change: plain Gauss")
    two = np.stack([t - c, -(t - c)], axis=-1)
    assert_close(abs_integral(two, w), [exact, exact], rtol=1e-13, what="column-wise")


def test_bad_sample_counts_are_clear_errors():
    spec = GaitSpec()
    for bad in (0, 4, 12, 100, 8.0, True):
        with pytest.raises(EnergyError, match="multiple of 8"):
            quadrature(spec, bad)


# ------------------------------------------------------------------------------------- trot spec


@pytest.mark.parametrize(
    ("field", "value", "name"),
    [
        ("period_s", 0.0, "period_s"),
        ("period_s", -1.0, "period_s"),
        ("load_n", 0.0, "load_n"),
        ("load_n", -1200.0, "load_n"),
        ("step_m", 0.0, "step_m"),
        ("lift_m", -0.1, "lift_m"),
        ("weight_n", 0.0, "weight_n"),
        ("period_s", math.nan, "period_s"),
    ],
)
def test_trot_spec_rejects_bad_values_naming_them(field, value, name):
    kwargs = {"direction": "straight", "step_m": 0.4, "lift_m": 0.1, field: value}
    with pytest.raises(TrotError, match=name):
        TrotSpec(**kwargs)


def test_trot_bookkeeping():
    trot = TrotSpec("straight", 0.4, 0.1, period_s=1.2, load_n=1000.0)
    gait = trot.gait()
    assert gait.swing_s == gait.stance_s == 0.6
    assert trot.weight == 2000.0  # two stance legs carry the weight
    assert trot.distance_m == 0.4
    assert TrotSpec("straight", 0.4, 0.1, weight_n=3000.0).weight == 3000.0


# ------------------------------------------------------------------------------------- properties


@pytest.mark.parametrize("sweep", sorted(SWEEP_CASES))
def test_eta_hand_and_pinocchio_agree(sweep, hand, pinocchio):
    direction, step, lift = SWEEP_CASES[sweep]
    trot = TrotSpec(direction, step, lift)
    a = trot_energy(trot, samples=128, dynamics=hand)
    b = trot_energy(trot, samples=128, dynamics=pinocchio)
    assert a.eta > 0.0
    assert_close(b.eta, a.eta, rtol=1e-6, what=f"eta {sweep}: pinocchio vs hand")
    assert_close(b.leg_abs_J, a.leg_abs_J, rtol=1e-6, what=f"per-cylinder energy {sweep}")


def _with_ground_force(traj, f_ground):
    return dataclasses.replace(traj, f_ground=f_ground)


@pytest.mark.parametrize("direction", ["straight", "lateral"])
def test_signed_energy_equals_minus_the_ground_work(direction, hand):
    """Power balance over a periodic cycle: int sum tau ldot dt = -int F_ground . v dt (T + U periodic).

    A non-vertical, time-varying ground force makes the ground work non-zero; its value is computed
    independently, in closed form from the foot's stance displacement.
    """
    trot = TrotSpec(direction, 0.2, 0.1)
    spec = trot.gait()
    t, w = quadrature(spec, 1024)
    traj = foot_trajectory(spec, t)
    k = spec.axis
    horizontal_n = 150.0  # constant horizontal ground force along the moving coordinate in stance
    f = traj.f_ground.copy()
    f[:, 2] *= 1.0 + 0.3 * np.sin(7.0 * t)  # a varying vertical force does no work on a level path
    f[:, k] = np.where(traj.stance, horizontal_n, 0.0)
    traj = _with_ground_force(traj, f)
    tau, ldot = hand(traj.p, traj.v, traj.a, traj.f_ground)
    signed = float((w @ (tau * ldot)).sum())
    # In stance the moving coordinate goes from +lambda/2 to -lambda/2: the ground force does -F lambda.
    ground_work = -horizontal_n * trot.step_m
    absolute = float(abs_integral(tau * ldot, w).sum())
    assert absolute > abs(ground_work)  # the cylinders spend more than the net work
    assert_close(signed, -ground_work, atol=1e-9 * absolute, what="signed PE vs minus ground work")
    assert_close(w @ np.einsum("ni,ni->n", traj.f_ground, traj.v), ground_work, rtol=1e-12, what="quadrature of F.v")


def test_signed_energy_of_the_paper_gait_is_zero(hand):
    for direction, step, lift in SWEEP_CASES.values():
        result = trot_energy(TrotSpec(direction, step, lift), samples=512, dynamics=hand)
        assert result.ground_work_J == 0.0
        assert_close(result.energy_signed_J, 0.0, atol=1e-9 * result.energy_abs_J, what="signed PE, vertical load")


def test_every_leg_contributes_the_same_integral(hand):
    """Phase-shifted legs (diagonal pairs half a period apart) give the same integral over a period."""
    trot = TrotSpec("lateral", 0.15, 0.10)
    period = trot.period_s
    base = leg_cycle(trot, samples=512, dynamics=hand)
    shifted = leg_cycle(trot, samples=512, dynamics=hand, phase_s=0.5 * period)
    assert not np.allclose(shifted.traj.p, base.traj.p)  # really a different instant per node
    assert_close(shifted.energy_abs_J(), base.energy_abs_J(), rtol=1e-12, what="leg half a period later")
    # The four legs (phases 0, T/2, T/2, 0) summed explicitly give PE.
    legs = [leg_cycle(trot, samples=512, dynamics=hand, phase_s=s * period) for s in (0.0, 0.5, 0.5, 0.0)]
    total = sum(float(leg.energy_abs_J().sum()) for leg in legs)
    result = trot_energy(trot, samples=512, dynamics=hand)
    assert LEGS == 4
    assert_close(total, result.energy_abs_J, rtol=1e-12, what="sum over four phase-shifted legs")
    # An arbitrary phase, integrated independently (trapezoid on a fine uniform grid over [s, s + T]).
    s = 0.37 * period
    gait = trot.gait()
    tt = s + sample_times(gait, 8001)
    traj = foot_trajectory(gait, tt)
    tau, ldot = hand(traj.p, traj.v, traj.a, traj.f_ground)
    trapezoid = np.trapezoid(np.abs(tau * ldot), tt, axis=0)
    assert_close(trapezoid, base.energy_abs_J(), rtol=1e-5, what="window shifted by 0.37 T")


@pytest.mark.parametrize("sweep", sorted(SWEEP_CASES))
def test_energy_converges_with_the_number_of_samples(sweep, hand):
    direction, step, lift = SWEEP_CASES[sweep]
    trot = TrotSpec(direction, step, lift)
    etas = [trot_energy(trot, samples=n, dynamics=hand).eta for n in (256, 1024, 2048)]
    # Default 1024 nodes: doubling changes eta by < 1e-5 relative; 256 -> 2048 by < 1e-3.
    assert_close(etas[1], etas[2], rtol=1e-5, what=f"eta {sweep}, 1024 vs 2048 nodes")
    assert_close(etas[0], etas[2], rtol=1e-3, what=f"eta {sweep}, 256 vs 2048 nodes")


def test_out_of_workspace_trot_is_reported(hand):
    from leg_pin.errors import WorkspaceError

    with pytest.raises(WorkspaceError, match="leaves the workspace"):
        trot_energy(TrotSpec("straight", 1.5, 0.1), samples=64, dynamics=hand)


# ------------------------------------------------------------------------------------- CLI


def test_energy_cli_json(capsys):
    assert energy_main(["--direction", "lateral", "--step", "0.1", "--lift", "0.05", "--samples", "256", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {"eta", "energy_J", "eta_hydraulic"} <= set(out)
    legs = sum(out["leg_energy_abs_J"].values())
    assert_close(out["energy_J"], 4 * legs, rtol=1e-14, what="energy_J = 4 legs")
    assert_close(out["eta"], out["energy_J"] / (2 * 1200.0 * 0.1), rtol=1e-14, what="eta = PE / (m g L1)")
    assert energy_main(["--direction", "lateral", "--step", "0.1", "--lift", "0.05", "--samples", "256", "--signed",
                        "--json"]) == 0  # fmt: skip
    signed = json.loads(capsys.readouterr().out)
    assert signed["signed"] is True and abs(signed["eta"]) < 1e-9 * out["eta"]


@pytest.mark.parametrize(("flag", "value", "name"), [("--period", "0", "period_s"), ("--load", "-1", "load_n")])
def test_energy_cli_bad_input(flag, value, name, capsys):
    code = energy_main(["--direction", "straight", "--step", "0.4", "--lift", "0.1", flag, value, "--json"])
    captured = capsys.readouterr()
    assert code == 2 and captured.out == ""
    assert name in captured.err and "breaks the limit" in captured.err


# ------------------------------------------------------------------------------------- hydraulics


def test_cylinder_areas_pressures_and_margins():
    c = CylinderSpec()
    assert_close(c.cap_area_m2, math.pi * 0.016**2, rtol=1e-15, what="cap area")
    assert_close(c.annulus_area_m2, math.pi * (0.016**2 - 0.010**2), rtol=1e-15, what="annulus area")
    tau = np.array([c.max_extend_force_n, -c.max_retract_force_n, 5000.0, -5000.0, 0.0])
    pressure, cap = chamber_pressure(tau, c)
    assert cap.tolist() == [True, False, True, False, True]
    assert_close(pressure[:2], [21e6, 21e6], rtol=1e-14, what="pressure at the supply's limit")
    assert_close(pressure[2:4], [5000.0 / c.cap_area_m2, 5000.0 / c.annulus_area_m2], rtol=1e-14, what="pressure")
    expected = [0.0, 0.0, 1 - 5000 / c.max_extend_force_n, 1 - 5000 / c.max_retract_force_n, 1.0]
    assert_close(force_margin(tau, c), expected, atol=1e-14, what="margin")
    with_return = CylinderSpec(return_pa=1e6)
    p, _ = chamber_pressure(np.array([1000.0]), with_return)
    assert_close(p * with_return.cap_area_m2 - 1e6 * with_return.annulus_area_m2, [1000.0], rtol=1e-12, what="balance")
    assert_close(supply_flow(np.array([0.1, -0.1]), c), [0.1 * c.cap_area_m2, 0.1 * c.annulus_area_m2], rtol=1e-15,
                 what="flow")  # fmt: skip


def test_supply_energy_of_a_sine_rate():
    c = CylinderSpec()
    spec = GaitSpec("straight", 0.1, 0.0, 0.5, 0.5)  # period 1 s, zero crossings of the sine at segment edges
    t, w = quadrature(spec, 512)
    ldot = np.stack([0.2 * np.sin(2 * np.pi * t)] * 3, axis=-1)
    exact = c.supply_pa * (c.cap_area_m2 + c.annulus_area_m2) * 0.2 / np.pi  # int max(sin, 0) = T / pi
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


def test_trot_energies_batches_a_sweep_and_reports_bad_points(hand):
    from leg_pin.analysis.energy import PointFailure, trot_energies

    trots = [TrotSpec("straight", 0.3, 0.1), TrotSpec("straight", 1.6, 0.1), TrotSpec("lateral", 0.1, 0.05)]
    results = trot_energies(trots, samples=128, dynamics=hand)
    assert isinstance(results[1], PointFailure) and results[1].index == 1 and "4 l" in results[1].message
    for k in (0, 2):
        single = trot_energy(trots[k], samples=128, dynamics=hand)
        assert_close(results[k].eta, single.eta, rtol=1e-13, what=f"batched eta {k}")
