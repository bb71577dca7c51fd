"""The figure of ``leg-pin simulate``: the samples the check leaves out are shaded and left out of
the difference panel's limits, so the 1-3 N agreement shows; PNG, PDF or SVG."""

import numpy as np
import pytest
from figure_checks import assert_every_format, capture_figures, labelled_axes_problems

from leg_pin._util.figures import runs
from leg_pin.analysis.validation import fig4
from leg_pin.motion.gait import GaitSpec

pytest.importorskip("mujoco")

from leg_pin.analysis.validation.virtual_prototype import (  # noqa: E402
    excluded_label,
    plot_checks,
    run_check,
)


@pytest.fixture(scope="module")
def check():
    """A fast full cycle (0.6 s) of the validation gait through the MuJoCo prototype."""
    return run_check("fast", GaitSpec(swing_s=0.3, stance_s=0.3), samples=301)


def test_the_simulate_figure_is_written_in_every_format(check, tmp_path):
    assert_every_format(lambda path: plot_checks([check], path), tmp_path)


def test_the_difference_panel_frames_the_compared_samples_not_the_spikes(
    check, monkeypatch, tmp_path
):
    figures = capture_figures(monkeypatch, fig4)
    plot_checks([check], tmp_path / "sim.png")
    (fig,) = figures
    assert labelled_axes_problems(fig) == []
    panel = fig.axes[-1]  # one column: upper, lower, swing, difference
    diff = check.hand.tau - check.mujoco.tau
    compared, left_out = diff[check.away], diff[~check.away]
    lo, hi = panel.get_ylim()
    assert lo <= compared.min() and compared.max() <= hi  # every compared sample inside
    span = max(compared.max(), 0.0) - min(compared.min(), 0.0)
    assert hi - lo <= 1.3 * max(span, 1.0) + 1e-9  # and no more than the band with its margins
    assert hi - lo < 10.0 and np.abs(left_out).max() > 1e3  # the kN spikes lie outside
    assert f"{left_out.min():+,.0f} .. {left_out.max():+,.0f} N" in panel.get_title()
    label = excluded_label()
    assert "20 ms after lift-off, mid-swing, touchdown and mid-stance" in label
    windows = runs(~check.away)
    for ax in fig.axes:  # every panel shades each left-out window once
        assert sum(p.get_label() == label for p in ax.patches) == len(windows)
