"""The Fig. 4 helper process: never outlives its caller, and reports its error."""

import os
import signal
from pathlib import Path

import numpy as np
import pytest
from helpers import process_running

from leg_pin.analysis.validation import crosscheck
from leg_pin.analysis.validation.fig4 import FigureWorker


def test_figure_worker_never_outlives_its_caller():
    with pytest.raises(RuntimeError, match="boom"):
        with FigureWorker() as worker:
            pid = worker._process.pid
            raise RuntimeError("boom")
    assert not process_running(pid)
    with FigureWorker() as worker:
        pid = worker._process.pid
        os.kill(pid, signal.SIGKILL)
        worker.submit([], Path("/nonexistent/f.png"))
        with pytest.raises(Exception, match="figure worker failed"):
            worker.wait()
    assert not process_running(pid)


def test_figure_worker_reports_its_error(tmp_path):
    case = crosscheck.force_case(
        "x", "y", np.linspace(0, 1, 5), np.zeros(5, bool), np.zeros((5, 3)), np.zeros((5, 3))
    )
    with FigureWorker() as worker:
        worker.submit([case], tmp_path / "missing" / "f.png")
        with pytest.raises(Exception, match="output folder .*missing does not exist"):
            worker.wait()
