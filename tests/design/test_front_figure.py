"""The design run's front figure: PNG, PDF or SVG by the extension, labelled axes, the legend
below the axes; the report's objectives with the digits that tell its designs apart."""

from __future__ import annotations

from figure_checks import assert_every_format, capture_figures, labelled_axes_problems

import leg_pin.design.outputs as outputs
from leg_pin.design.report import _decimals


def test_the_front_figure_in_every_format_legend_below(small_run, paper, tmp_path, monkeypatch):
    assert_every_format(lambda path: outputs._front_figure(small_run, paper, path), tmp_path)
    figures = capture_figures(monkeypatch, outputs)
    outputs._front_figure(small_run, paper, tmp_path / "front.png")
    (fig,) = figures
    assert labelled_axes_problems(fig) == []
    fig.canvas.draw()
    (ax,) = fig.axes
    assert ax.get_legend().get_window_extent().y1 <= ax.get_window_extent().y0


def test_values_get_the_digits_that_tell_them_apart():
    assert _decimals([0.6413857, 0.6413856, 0.6250], 4) == 7
    assert _decimals([0.6414, 0.6250], 4) == 4  # at least the given decimals
    assert _decimals([7967.2, 7973.1, 7967.2], 0) == 0  # equal values need no more digits
    assert _decimals([1.0, 1.0 + 1e-12], 4, most=8) == 8  # never more than ``most``
