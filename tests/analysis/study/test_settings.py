"""The study's settings: the paper's grids by default, each bad value refused naming its limit."""

from __future__ import annotations

import pytest

from leg_pin.analysis.energy import EnergyError
from leg_pin.analysis.study import StudySettings


def test_defaults_are_the_paper_grids():
    s = StudySettings()
    assert s.fig5_straight_steps_m == (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9)
    assert (
        s.fig5_lateral_steps_m[0] == 0.05
        and s.fig5_lateral_steps_m[-1] == 0.25
        and len(s.fig5_lateral_steps_m) == 9
    )
    assert s.fig6b_lifts_m == (0.05, 0.1, 0.15, 0.2, 0.25, 0.3)
    # touchdown on the grid: (1001 - 1) x 1 s / 2 s = 500 is an integer
    assert (s.peak_samples - 1) * s.swing_s / (s.swing_s + s.stance_s) == 500
    assert s.energy_samples % 8 == 0


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"swing_s": 0.0}, "study setting swing_s = 0.0 breaks the limit swing_s > 0"),
        ({"load_n": float("nan")}, "study setting load_n = nan breaks the limit load_n > 0"),
        ({"period_s": -1.0}, "period_s > 0"),
        ({"peak_samples": 2}, "peak_samples must be an integer >= 3, got 2"),
        ({"peak_samples": True}, "peak_samples must be an integer >= 3"),
        ({"peak_samples": 200}, "touchdown t = 1 s is not on the grid of 200 instants"),
        ({"energy_samples": 60}, "energy_samples must be a positive multiple of 8, got 60"),
        ({"energy_samples": 0}, "energy_samples must be a positive multiple of 8"),
    ],
)
def test_bad_settings_name_the_value_and_the_limit(changes, message):
    with pytest.raises(EnergyError, match=message):
        StudySettings(**changes)


def test_uneven_phases_need_their_own_grid():
    StudySettings(swing_s=0.5, stance_s=1.5, peak_samples=9)  # touchdown at instant 2 of 8
    with pytest.raises(EnergyError, match="not on the grid"):
        StudySettings(swing_s=0.5, stance_s=1.5, peak_samples=11)
