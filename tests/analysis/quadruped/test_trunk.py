"""The trot with the trunk carried or at rest (leg_pin.analysis.quadruped.trunk) on the whole-robot
dynamics."""

from __future__ import annotations

import pytest
from helpers import assert_close

from leg_pin.analysis.energy import TrotSpec, trot_energy
from leg_pin.analysis.quadruped.trunk import relative_change, trot_dynamics
from leg_pin.errors import WorkspaceError
from leg_pin.model.quadruped_description import LEG_NAMES
from leg_pin.quadruped.dynamics import QuadrupedDynamics, peak_forces

STRAIGHT = TrotSpec("straight", 0.6, 0.10)
#: Lateral walking: the right legs run the mirrored path.
LATERAL = TrotSpec("lateral", 0.15, 0.05)


@pytest.fixture(scope="module")
def dyn():
    return QuadrupedDynamics()


@pytest.mark.parametrize("trot", [STRAIGHT, LATERAL], ids=["straight", "lateral"])
def test_fixed_trunk_energy_index_equals_the_single_leg_analysis(dyn, trot):
    quad = trot_dynamics(trot, dyn, "fixed", energy_samples=512, peak_samples=200)
    ref = trot_energy(trot, model="pinocchio", samples=512)
    assert_close(quad.eta, ref.eta, rtol=1e-6, what="eta, trunk fixed vs leg_pin.analysis.energy")
    assert_close(quad.energy_abs_J, ref.energy_abs_J, rtol=1e-6, what="PE")
    for k, leg in enumerate(LEG_NAMES):  # mirrored legs too (see the lateral test below for why)
        assert_close(quad.leg_abs_J[k], ref.leg_abs_J, rtol=1e-6, what=f"{leg} energy per cylinder")


def test_peak_forces_are_the_trot_analysis_peaks(dyn):
    """The robot-level peak search (for the MuJoCo trot) finds the analysis' peaks on the same
    instants."""
    quad = trot_dynamics(STRAIGHT, dyn, "moving", energy_samples=64, peak_samples=40)
    assert_close(
        peak_forces(STRAIGHT, dyn, "moving", 40),
        quad.peak_tau_n,
        rtol=1e-12,
        what="peak |tau| per leg",
    )


def test_relative_change_leaves_round_off_references_out():
    change = relative_change([2.0, 1.0, 5.0], [1.0, 1e-14, 4.0])
    assert change[0] == pytest.approx(1.0) and change[2] == pytest.approx(0.25)
    assert (
        change[1] != change[1]
    )  # nan: a reference below NEGLIGIBLE_FORCE_RTOL x the largest is round-off


def test_a_trot_outside_the_workspace_names_the_leg(dyn):
    with pytest.raises(WorkspaceError, match=r"^lf leg: gait trajectory leaves the workspace"):
        trot_dynamics(TrotSpec("straight", 2.0, 0.1), dyn, energy_samples=64, peak_samples=20)
