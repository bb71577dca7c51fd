"""The main job: both models compared along the gaits, outputs written, disagreement detected."""

import os
import signal
import struct
from pathlib import Path

import numpy as np
import pytest
from conftest import assert_close

from leg_pin.analysis import crosscheck
from leg_pin.analysis.fig4 import FigureWorker
from leg_pin.cli.crosscheck import main
from leg_pin.dynamics import lagrangian
from leg_pin.errors import WorkspaceError
from leg_pin.motion.gait import GaitSpec
from leg_pin.motion.trajectory_csv import read_csv


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as stat:  # a zombie is not running
        return stat.read().split()[2] != "Z"


def test_every_level_agrees_on_both_gaits():
    for name, spec in crosscheck.DEFAULT_CASES.items():
        result = crosscheck.run_case(name, spec, samples=201)
        assert result.passed, crosscheck.format_table([result])
        quantities = [c.quantity.split()[0] for c in result.checks]
        assert quantities == ["GV", "D", "T", "U", "l_dot", "tau", "foot"]
        for c in result.checks:
            assert c.scale > 0 and c.max_rel <= c.tolerance_rel
    table = crosscheck.format_table([result])
    assert "-17.31 ... +17.74 N" in table and "tau (cylinder forces) [N]" in table


def test_main_job_writes_figure_and_csvs(tmp_path, capsys):
    out = tmp_path / "cc"
    assert main(["--out", str(out), "--samples", "101"]) == 0
    text = capsys.readouterr().out
    assert "models agree" in text
    png = (out / "fig4_cylinder_forces.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", png[16:24])
    assert width > 800 and height > 800
    for case in crosscheck.DEFAULT_CASES:
        hand, pin_table = read_csv(out / f"{case}_hand.csv"), read_csv(out / f"{case}_pinocchio.csv")
        assert len(hand.t) == 101
        assert_close(hand.tau, pin_table.tau, rtol=1e-9, what=f"{case} tau in the CSVs")
    assert oct((out / "straight_hand.csv").stat().st_mode & 0o777) != "0o600"  # not mkstemp's private mode


def test_disagreement_exits_one(tmp_path, monkeypatch, capsys):
    real = lagrangian.inverse_dynamics

    def off_by_a_newton(*args, **kwargs):
        result = real(*args, **kwargs)
        result.tau[:, 0] += 1.0
        return result

    monkeypatch.setattr(lagrangian, "inverse_dynamics", off_by_a_newton)
    assert main(["--out", str(tmp_path), "--samples", "51"]) == 1
    assert "MODELS DISAGREE" in capsys.readouterr().out


def test_gait_outside_the_workspace_is_refused_before_any_output(tmp_path):
    with pytest.raises(WorkspaceError, match=r"t = 0 s .* phi >= phi_min"):
        crosscheck.run_case("wide", GaitSpec(step_m=0.8), samples=51)


def test_figure_worker_never_outlives_its_caller():
    with pytest.raises(RuntimeError, match="boom"):
        with FigureWorker() as worker:
            pid = worker._process.pid
            raise RuntimeError("boom")
    assert not _alive(pid)
    with FigureWorker() as worker:
        pid = worker._process.pid
        os.kill(pid, signal.SIGKILL)
        worker.submit([], Path("/nonexistent/f.png"))
        with pytest.raises(Exception, match="figure worker failed"):
            worker.wait()
    assert not _alive(pid)


def test_figure_worker_reports_its_error(tmp_path):
    case = crosscheck.force_case("x", "y", np.linspace(0, 1, 5), np.zeros(5, bool), np.zeros((5, 3)), np.zeros((5, 3)))
    with FigureWorker() as worker:
        worker.submit([case], tmp_path / "missing" / "f.png")
        with pytest.raises(Exception, match="output folder .*missing does not exist"):
            worker.wait()
