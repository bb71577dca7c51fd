"""The one comparison module: two models of the registry on the same samples
(leg_pin.analysis.validation.compare)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.analysis.validation.compare import (
    compare_models,
    compare_on_gait,
    foot_coordinate_checks,
)
from leg_pin.dynamics import DynamicsResult, get_model
from leg_pin.errors import DynamicsModelError, WorkspaceError
from leg_pin.motion.gait import GaitSpec, gait_trajectory

OFFSET_N = np.array([1.0, -2.0, 0.5])  # [N]


class OffsetModel:
    """The hand model with every cylinder force shifted by OFFSET_N, and no foot-coordinate maps."""

    name = "offset"

    def __init__(self, params=None):
        self.hand = get_model("hand", params)
        self.params = self.hand.params

    def inverse_dynamics(self, p, v, a, f_ground=None, *, t=None) -> DynamicsResult:
        result = self.hand.inverse_dynamics(p, v, a, f_ground)
        return dataclasses.replace(result, model=self.name, tau=result.tau + OFFSET_N)


@pytest.fixture(scope="module")
def gait():
    return gait_trajectory(GaitSpec(), 41)


def test_hand_and_pinocchio_agree_on_forces_maps_and_energies(gait):
    both = compare_models(gait.p, gait.v, gait.a, gait.f_ground, other="pinocchio")
    assert both.reference.model == "hand" and both.other.model == "pinocchio"
    assert both.relative_force_difference < 1e-9
    checks = both.checks(1e-9) + foot_coordinate_checks(
        get_model("hand"), get_model("pinocchio"), gait.p, gait.v, 1e-9
    )
    assert [c.quantity.split()[0] for c in checks] == ["l_dot", "tau", "GV", "D", "T", "U"]
    assert all(c.passed for c in checks), [(c.quantity, c.max_rel) for c in checks]


def test_a_known_force_offset_is_measured(gait):
    both = compare_models(gait.p, gait.v, gait.a, gait.f_ground, other=OffsetModel())
    assert_close(
        both.force_difference_n,
        np.broadcast_to(OFFSET_N, gait.p.shape),
        rtol=1e-9,
        what="tau difference",
    )
    assert_close(
        both.max_force_difference_n(gait.stance), np.abs(OFFSET_N), rtol=1e-9, what="stance maxima"
    )
    expected = np.abs(OFFSET_N).max() / np.abs(both.reference.tau).max()
    assert_close(both.relative_force_difference, expected, rtol=1e-6, what="relative difference")
    tau_check = both.checks(1e-6)[1]
    assert not tau_check.passed and tau_check.max_abs == pytest.approx(2.0, rel=1e-9)


def test_a_model_without_foot_coordinate_maps_is_refused(gait):
    with pytest.raises(DynamicsModelError, match="'offset' has no foot-coordinate maps"):
        foot_coordinate_checks(get_model("hand"), OffsetModel(), gait.p, gait.v, 1e-9)


def test_a_gait_outside_the_workspace_is_refused_before_any_model_runs():
    class Refusing(OffsetModel):
        def inverse_dynamics(self, *args, **kwargs):
            raise AssertionError("the workspace check comes first")

    with pytest.raises(WorkspaceError):
        compare_on_gait(GaitSpec(step_m=0.8), 51, other=Refusing(), reference=Refusing())
