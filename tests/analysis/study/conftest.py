"""Fixtures shared by the study tests: a small version of the study (coarse sweeps, few samples),
run once."""

from __future__ import annotations

import pytest

from leg_pin.analysis.study import StudySettings, run_study

#: A small version of the study (coarse sweeps, few samples) to keep the tests fast.
SMALL = StudySettings(
    peak_samples=201,
    energy_samples=128,
    fig5_straight_steps_m=(0.1, 0.3, 0.5, 0.7, 0.9),
    fig5_lateral_steps_m=(0.05, 0.15, 0.25),
    lift_test_lifts_m=(0.05, 0.20),
    lift_test_straight_steps_m=(0.5,),
    lift_test_lateral_steps_m=(0.15,),
    fig6a_steps_m=(0.1, 0.3, 0.5, 0.7, 0.9),
    fig6b_lifts_m=(0.05, 0.15, 0.30),
    fig7a_steps_m=(0.05, 0.075, 0.10, 0.15, 0.25),
    fig7b_lifts_m=(0.05, 0.15, 0.25),
    convergence=False,
)


@pytest.fixture(scope="session")
def small():
    """The small settings."""
    return SMALL


@pytest.fixture(scope="session")
def baseline(params):
    """The small study of the packaged leg (hand model)."""
    return run_study(params, SMALL, stream=None)


@pytest.fixture(scope="session")
def sensitivity_rows(params):
    """Two rows of the sensitivity study at the small resolution: the baseline and masses x2."""
    from leg_pin.analysis.study import sensitivity_study

    variants = [("baseline", params), ("masses x2", params.with_mass_scale(2.0))]
    return sensitivity_study(params, SMALL, "hand", jobs=1, stream=None, variants=variants)
