"""The Fig. 4 helper process, forked or a fresh interpreter: it draws the in-process figure byte for
byte, never outlives its caller, and reports its error."""

import os
import signal
from pathlib import Path

import numpy as np
import pytest
from figure_checks import assert_every_format, capture_figures, labelled_axes_problems
from helpers import process_running

from leg_pin.analysis.validation import crosscheck, fig4
from leg_pin.analysis.validation.fig4 import FigureWorker, force_case, plot_cylinder_forces

START = pytest.mark.parametrize("fork", [True, False], ids=["forked", "interpreter"])


def _cases() -> list[dict]:
    """Two small columns: one with a stance phase and a round-off difference, one without, with
    another model's label, a 0.3..0.5 N difference and a left-out window with a 5 kN spike."""
    t = np.linspace(0.0, 0.8, 41)  # [s]
    tau = np.stack([3e3 * np.sin(6 * t), -2e3 * np.cos(5 * t), 500.0 * t], axis=1)  # [N]
    stance = (t > 0.2) & (t < 0.5)
    excluded = (t >= 0.4) & (t < 0.45)
    other = -tau + 0.3 + 0.2 * t[:, None]
    other[excluded, 0] += 5e3
    return [
        force_case("a", "first\n(shaded: stance)", t, stance, tau, tau + 1e-9 * t[:, None]),
        force_case(
            "b",
            "second",
            t,
            np.zeros_like(stance),
            -tau,
            other,
            label="MuJoCo (servoed)",
            excluded=excluded,
            excluded_label="left out",
        ),
    ]


@START
@pytest.mark.parametrize("columns", [0, 2, 3], ids=["unknown", "as-laid-out", "laid-out-wrong"])
def test_the_helper_draws_the_in_process_figure_byte_for_byte(tmp_path, fork, columns):
    """Whether the helper laid the axes out before the data came (for the right or a wrong number of
    columns) or after, the PNG is the one plot_cylinder_forces writes."""
    cases = _cases()
    plot_cylinder_forces(cases, tmp_path / "in_process.png")
    with FigureWorker(columns=columns, fork=fork) as worker:
        worker.submit(cases, tmp_path / "helper.png")
        worker.wait()
    assert (tmp_path / "helper.png").read_bytes() == (tmp_path / "in_process.png").read_bytes()


@START
def test_figure_worker_never_outlives_its_caller(fork):
    with pytest.raises(RuntimeError, match="boom"):
        with FigureWorker(fork=fork) as worker:
            pid = worker._process.pid
            raise RuntimeError("boom")
    assert not process_running(pid)
    with FigureWorker(fork=fork) as worker:
        pid = worker._process.pid
        os.kill(pid, signal.SIGKILL)
        worker.submit([], Path("/nonexistent/f.png"))
        with pytest.raises(Exception, match="figure worker failed"):
            worker.wait()
    assert not process_running(pid)


@START
def test_figure_worker_reports_its_error(tmp_path, fork):
    case = crosscheck.force_case(
        "x", "y", np.linspace(0, 1, 5), np.zeros(5, bool), np.zeros((5, 3)), np.zeros((5, 3))
    )
    with FigureWorker(fork=fork) as worker:
        worker.submit([case], tmp_path / "missing" / "f.png")
        with pytest.raises(Exception, match="output folder .*missing does not exist"):
            worker.wait()


def test_fig4_is_written_in_every_figure_format(tmp_path):
    assert_every_format(lambda path: plot_cylinder_forces(_cases(), path), tmp_path)


def test_fig4_says_round_off_in_words_and_frames_a_real_difference(monkeypatch, tmp_path):
    """Column a (1e-9 N apart): the difference panel is a sentence, no curve. Column b: the
    difference panel's y-limits frame the compared samples (0.3..0.46 N) and zero, not the 5 kN
    spike of the left-out window, which is shaded, not drawn, and said in the panel's title."""
    figures = capture_figures(monkeypatch, fig4)
    cases = _cases()
    plot_cylinder_forces(cases, tmp_path / "f.png")
    (fig,) = figures
    axes = np.array(fig.axes).reshape(4, 2)  # rows: upper, lower, swing, difference
    assert labelled_axes_problems(fig) == []
    words = axes[-1, 0]
    assert len(words.lines) == 0 and len(words.get_yticks()) == 0
    (sentence,) = (text.get_text() for text in words.texts)
    assert "agree to 8.0e-10 N" in sentence and "round-off" in sentence
    assert "round-off" in words.get_ylabel()
    b = cases[1]
    diff = b["tau_hand"] - b["tau_pinocchio"]
    kept = diff[~b["excluded"]]
    lo, hi = axes[-1, 1].get_ylim()
    assert lo <= min(0.0, kept.min()) and kept.max() <= hi
    assert hi - lo <= 1.3 + 1e-9  # the band: at least 1 N tall, 15 % margins either side
    assert diff[b["excluded"]].max() > 10 * hi  # the spike lies far outside the limits
    assert "+5,000 N" in axes[-1, 1].get_title()
    drawn = np.concatenate([line.get_ydata() for line in axes[-1, 1].lines])
    assert np.nanmax(drawn) <= hi  # the left-out samples are not drawn (NaN)
    shaded = [p for p in axes[-1, 1].patches if p.get_label() == "left out"]
    assert len(shaded) == 1
    legend = fig.legends[0]
    labels = [text.get_text() for text in legend.get_texts()]
    assert len(labels) == len(set(labels)) and "left out" in labels and "stance" in labels
    assert all(ax.get_legend() is None for ax in fig.axes)  # one legend, below the axes


def test_a_cylinder_without_force_keeps_a_flat_zero_and_says_so(monkeypatch, tmp_path):
    figures = capture_figures(monkeypatch, fig4)
    t = np.linspace(0.0, 1.0, 21)  # [s]
    tau = np.stack([4e3 * np.sin(3 * t), 2e3 * t, 1e-9 * np.cos(t)], axis=1)  # [N]
    plot_cylinder_forces([force_case("s", "straight", t, t > 0.5, tau, tau)], tmp_path / "f.png")
    swing = figures[0].axes[2]
    lo, hi = swing.get_ylim()
    scale = np.abs(tau).max()  # the column's largest force [N]
    assert (lo, hi) == (pytest.approx(-0.05 * scale), pytest.approx(0.05 * scale))
    assert any("no swing cylinder force" in text.get_text() for text in swing.texts)
