"""The workspace figure (Fig. 3): PNG, PDF or SVG by the extension, every axis with its quantity and
unit, the legend below the slice."""

from __future__ import annotations

from figure_checks import assert_every_format, capture_figures, labelled_axes_problems

import leg_pin.model.workspace as workspace


def test_the_workspace_figure_in_every_format(tmp_path, monkeypatch):
    sampled = workspace.sample_workspace(grid_size=6)
    assert_every_format(lambda path: workspace.plot_workspace(sampled, path), tmp_path)
    figures = capture_figures(monkeypatch, workspace)
    workspace.plot_workspace(sampled, tmp_path / "ws.png")
    (fig,) = figures
    assert labelled_axes_problems(fig) == []
    fig.canvas.draw()
    slice_axes = fig.axes[1]
    legend = slice_axes.get_legend().get_window_extent()
    assert legend.y1 <= slice_axes.get_window_extent().y0
