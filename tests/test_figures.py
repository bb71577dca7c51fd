"""Figure files and the shared figure style: PNG, PDF or SVG by the extension (the same figure, the
same bytes), any other extension refused in one line; distinct line styles beyond 10 colours; the
agreement band; round-off panels."""

from __future__ import annotations

import numpy as np
import pytest
from figure_checks import MAGIC, REFUSAL, assert_every_format
from matplotlib.figure import Figure

from leg_pin._util.atomic import save_figure
from leg_pin._util.figures import (
    agreement_band,
    figure_format,
    legend_outside,
    line_styles,
    negligible,
    roundoff_text,
    runs,
)
from leg_pin.errors import OutputPathError


def _figure() -> Figure:
    fig = Figure(figsize=(4, 3))
    ax = fig.subplots()
    t = np.linspace(0.0, 1.0, 50)  # [s]
    ax.plot(t, np.sin(6 * t), label="a curve")
    ax.set(xlabel="time t [s]", ylabel="force F [N]")
    legend_outside(ax)
    return fig


def test_save_figure_writes_each_format_by_its_extension(tmp_path):
    assert_every_format(lambda path: save_figure(_figure(), path), tmp_path)
    save_figure(_figure(), tmp_path / "upper.PDF")  # the extension's case does not matter
    assert (tmp_path / "upper.PDF").read_bytes().startswith(MAGIC[".pdf"])


@pytest.mark.parametrize("suffix", [".png", ".pdf", ".svg"])
def test_the_same_figure_gives_the_same_bytes(tmp_path, suffix):
    """No date in a PDF or an SVG, fixed SVG ids: two saves of one figure are identical."""
    fig = _figure()
    save_figure(fig, tmp_path / f"a{suffix}")
    save_figure(fig, tmp_path / f"b{suffix}")
    a, b = ((tmp_path / f"{name}{suffix}").read_bytes() for name in "ab")
    assert a == b and len(a) > 1000


@pytest.mark.parametrize("name", ["f.jpg", "f", "f.png.txt", "f.eps"])
def test_other_extensions_are_refused_before_rendering(tmp_path, name):
    with pytest.raises(OutputPathError, match=r"end the path in \.png, \.pdf or \.svg") as refused:
        save_figure(_figure(), tmp_path / name)
    assert str(tmp_path / name) in str(refused.value) and "\n" not in str(refused.value)
    assert list(tmp_path.iterdir()) == []
    assert figure_format("x.svg") == "svg"
    with pytest.raises(OutputPathError, match=REFUSAL):
        figure_format("x.jpg")


def test_line_styles_stay_distinct_beyond_ten_colours():
    styles = line_styles(40)
    assert len(set(styles)) == 40
    assert len({colour for colour, _ in styles[:10]}) == 10  # the ten colours first, solid
    assert {style for _, style in styles[:10]} == {"-"} and styles[10][1] == "--"
    with pytest.raises(ValueError, match="0..40"):
        line_styles(41)


def test_legend_outside_sits_off_the_axes():
    fig = _figure()
    fig.canvas.draw()  # the Agg canvas: positions known
    ax = fig.axes[0]
    legend = ax.get_legend().get_window_extent()
    frame = ax.get_window_extent()
    assert legend.x0 >= frame.x1  # right of the axes
    below = legend_outside(ax, "below")
    fig.canvas.draw()
    assert below.get_window_extent().y1 <= frame.y0
    with pytest.raises(ValueError, match="'right' or 'below'"):
        legend_outside(ax, "inside")


def test_agreement_band_frames_the_included_samples_and_zero():
    values = np.array([[0.5, -0.2], [1.5, 0.1], [9000.0, -8000.0], [1.9, 0.0]])  # [N]
    included = np.array([True, True, False, True])
    lo, hi = agreement_band(values, included, margin=0.1)
    assert lo == pytest.approx(-0.2 - 0.21) and hi == pytest.approx(1.9 + 0.21)
    lo, hi = agreement_band(np.zeros((4, 2)), included, floor=1.0, margin=0.0)
    assert (lo, hi) == (pytest.approx(-0.5), pytest.approx(0.5))  # exact agreement stays visible


def test_negligible_and_runs():
    assert negligible([5e-9, -6.5e-9], 1.2e4) and not negligible([0.5], 1.2e4)
    assert negligible([], 1.0)
    assert runs([0, 1, 1, 0, 0, 1]) == [(1, 2), (5, 5)] and runs([0, 0]) == []


def test_a_roundoff_panel_is_a_sentence_not_a_curve():
    fig = Figure()
    ax = fig.subplots()
    ax.plot([0, 1], [1e-14, -1e-14])
    roundoff_text(ax, "agree to 1e-14 N (round-off)", "hand - other\n(round-off)")
    assert len(ax.lines) == 0 and len(ax.get_yticks()) == 0
    assert [t.get_text() for t in ax.texts] == ["agree to 1e-14 N (round-off)"]
