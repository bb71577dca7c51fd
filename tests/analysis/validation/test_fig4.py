"""The Fig. 4 helper process, forked or a fresh interpreter: it draws the in-process figure byte for
byte, never outlives its caller, and reports its error."""

import os
import signal
from pathlib import Path

import numpy as np
import pytest
from helpers import process_running

from leg_pin.analysis.validation import crosscheck
from leg_pin.analysis.validation.fig4 import FigureWorker, force_case, plot_cylinder_forces

START = pytest.mark.parametrize("fork", [True, False], ids=["forked", "interpreter"])


def _cases() -> list[dict]:
    """Two small columns: one with a stance phase, one without, and another model's label."""
    t = np.linspace(0.0, 0.8, 41)  # [s]
    tau = np.stack([3e3 * np.sin(6 * t), -2e3 * np.cos(5 * t), 500.0 * t], axis=1)  # [N]
    stance = (t > 0.2) & (t < 0.5)
    return [
        force_case("a", "first\n(shaded: stance)", t, stance, tau, tau + 1e-9 * t[:, None]),
        force_case(
            "b", "second", t, np.zeros_like(stance), -tau, -tau + 0.3, label="MuJoCo (servoed)"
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
