"""Energy index (paper eq. 107-108) of a trot: the trot bookkeeping, agreement of the two models,
power balance over a cycle, convergence, and bad input.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.analysis.energy import (
    LEG_COUNT,
    TrotSpec,
    abs_integral,
    leg_cycle,
    quadrature,
    trot_energy,
)
from leg_pin.dynamics import get_model
from leg_pin.errors import TrotError
from leg_pin.model.quadruped_description import LEG_NAMES
from leg_pin.motion.gait import foot_trajectory, sample_times
from leg_pin.quadruped.trot import PAIRS as TROT_PAIRS

#: One case inside each sweep of Fig. 6a, 6b, 7a, 7b (direction, step [m], lift [m]).
SWEEP_CASES = {
    "6a": ("straight", 0.5, 0.10),
    "6b": ("straight", 0.6, 0.25),
    "7a": ("lateral", 0.15, 0.05),
    "7b": ("lateral", 0.10, 0.20),
}


@pytest.fixture(scope="module")
def hand():
    return get_model("hand")


@pytest.fixture(scope="module")
def pinocchio():
    return get_model("pinocchio")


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
    """Power balance over a periodic cycle: int sum tau ldot dt = -int F_ground . v dt (T + U
    periodic).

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
    forces = hand.inverse_dynamics(traj.p, traj.v, traj.a, traj.f_ground)
    tau, ldot = forces.tau, forces.ldot
    signed = float((w @ (tau * ldot)).sum())
    # In stance the moving coordinate goes from +lambda/2 to -lambda/2: the ground force does -F
    # lambda.
    ground_work = -horizontal_n * trot.step_m
    absolute = float(abs_integral(tau * ldot, w).sum())
    assert absolute > abs(ground_work)  # the cylinders spend more than the net work
    assert_close(signed, -ground_work, atol=1e-9 * absolute, what="signed PE vs minus ground work")
    assert_close(
        w @ np.einsum("ni,ni->n", traj.f_ground, traj.v),
        ground_work,
        rtol=1e-12,
        what="quadrature of F.v",
    )


def test_signed_energy_of_the_paper_gait_is_zero(hand):
    for direction, step, lift in SWEEP_CASES.values():
        result = trot_energy(TrotSpec(direction, step, lift), samples=512, dynamics=hand)
        assert result.ground_work_J == 0.0
        assert_close(
            result.energy_signed_J,
            0.0,
            atol=1e-9 * result.energy_abs_J,
            what="signed PE, vertical load",
        )


def test_every_leg_contributes_the_same_integral(hand):
    """Phase-shifted legs (diagonal pairs half a period apart) give the same integral over a
    period."""
    trot = TrotSpec("lateral", 0.15, 0.10)
    period = trot.period_s
    base = leg_cycle(trot, samples=512, dynamics=hand)
    shifted = leg_cycle(trot, samples=512, dynamics=hand, phase_s=0.5 * period)
    assert not np.allclose(shifted.traj.p, base.traj.p)  # really a different instant per node
    assert_close(
        shifted.energy_abs_J(), base.energy_abs_J(), rtol=1e-12, what="leg half a period later"
    )
    # The robot's legs, each at its phase in the quadruped's trot (diagonal pair k runs k T/2
    # later), summed
    # explicitly give PE: the energy counts every leg of the robot once (eq. 108).
    phases = {leg: 0.5 * k for k, pair in enumerate(TROT_PAIRS) for leg in pair}
    assert sorted(phases) == sorted(LEG_NAMES) and LEG_COUNT == len(phases)
    legs = [
        leg_cycle(trot, samples=512, dynamics=hand, phase_s=phases[leg] * period)
        for leg in LEG_NAMES
    ]
    total = sum(float(leg.energy_abs_J().sum()) for leg in legs)
    result = trot_energy(trot, samples=512, dynamics=hand)
    assert_close(
        total, result.energy_abs_J, rtol=1e-12, what="sum over the robot's phase-shifted legs"
    )
    # An arbitrary phase, integrated independently (trapezoid on a fine uniform grid over [s, s +
    # T]).
    s = 0.37 * period
    gait = trot.gait()
    tt = s + sample_times(gait, 8001)
    traj = foot_trajectory(gait, tt)
    forces = hand.inverse_dynamics(traj.p, traj.v, traj.a, traj.f_ground)
    tau, ldot = forces.tau, forces.ldot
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


def test_trot_energies_batches_a_sweep_and_reports_bad_points(hand):
    from leg_pin.analysis.energy import PointFailure, trot_energies

    trots = [
        TrotSpec("straight", 0.3, 0.1),
        TrotSpec("straight", 1.6, 0.1),
        TrotSpec("lateral", 0.1, 0.05),
    ]
    results = trot_energies(trots, samples=128, dynamics=hand)
    assert (
        isinstance(results[1], PointFailure)
        and results[1].index == 1
        and "4 l" in results[1].message
    )
    for k in (0, 2):
        single = trot_energy(trots[k], samples=128, dynamics=hand)
        assert_close(results[k].eta, single.eta, rtol=1e-13, what=f"batched eta {k}")
