"""The study's figures: every axis labelled with its unit, one file per figure, a failed point
marked, every figure in PNG, PDF and SVG with its legends below the panels."""

from __future__ import annotations

import re
from dataclasses import replace

import pytest
from figure_checks import assert_every_format, labelled_axes_problems

import leg_pin.analysis.study.figures as figures
from leg_pin.analysis.energy import PointFailure
from leg_pin.analysis.study import FIGURES, write_figures


def test_every_figure_is_written_with_labelled_axes(baseline, tmp_path, monkeypatch):
    """The figures are recorded, not rendered (the PNG files themselves:
    tests/cli/test_study.py)."""
    labels, marks = [], {}

    def recording_save(fig, path):
        for ax in fig.axes:
            labels.append((path.name, ax.get_xlabel(), ax.get_ylabel(), len(ax.lines)))
            red = [
                line.get_xdata()[0]
                for line in ax.lines
                if line.get_color() == "red" and line.get_linewidth() == 6
            ]
            marks.setdefault(path.name, []).extend(red)
        path.write_bytes(b"recorded")

    monkeypatch.setattr(figures, "save_figure", recording_save)
    # a failed point in a sweep is marked, and the rest of the figure still drawn
    sweep = baseline.energy_sweeps["6a"]
    failure = PointFailure(2, "workspace", "outside")
    broken = replace(baseline, energy_sweeps={**baseline.energy_sweeps, "6a": replace(
        sweep, points=(*sweep.points[:2], failure, *sweep.points[3:]))})  # fmt: skip
    assert write_figures(broken, tmp_path) == FIGURES
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(FIGURES.values())
    assert {name for name, *_ in labels} == set(FIGURES.values())
    assert all(re.search(r"\[.+\]", x) and re.search(r"\[.+\]", y) for _, x, y, _ in labels), labels
    assert all(n > 0 for *_, n in labels)  # no empty panel
    # the failed point, and only it, is marked where it lies (mm)
    assert marks[FIGURES["fig6"]] == [1e3 * sweep.values[2]]
    assert marks[FIGURES["fig5"]] == [] and marks[FIGURES["fig7"]] == []


@pytest.mark.parametrize(
    "draw", [figures.figure5, figures.figure6, figures.figure7, figures.figure_hydraulics]
)
def test_every_study_figure_in_every_format_legends_off_the_data(baseline, tmp_path, draw):
    assert_every_format(lambda path: draw(baseline, path), tmp_path, draw.__name__)
    recorded = []
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(figures, "save_figure", lambda fig, path: recorded.append(fig))
        draw(baseline, tmp_path / "recorded.png")
    (fig,) = recorded
    assert labelled_axes_problems(fig) == []
    fig.canvas.draw()
    for ax in fig.axes:
        legend, frame = ax.get_legend().get_window_extent(), ax.get_window_extent()
        assert legend.y1 <= frame.y0  # below its panel (under the x label), never on the data
    lines = [(line.get_color(), line.get_linestyle()) for line in fig.axes[0].lines]
    cylinders = [style for style in lines if style[0] in figures._COLOURS.values()]
    assert len(set(cylinders)) == len(cylinders)  # no two cylinders' curves alike
