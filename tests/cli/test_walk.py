"""``leg-pin walk``: bad input is refused before anything is simulated, with one line and exit 2; a
walk that fails, at whatever instant, is a result (exit 1, the report, the CSV up to the fall).
"""

from __future__ import annotations

import csv
import json
import math

import pytest

from leg_pin.cli import main as leg_pin_main


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--step", "20"], "--step: 20.0 breaks the limit 0 < step_m <= 10 m"),
        (["--period", "0"], "--period"),
        (["--lift", "-1"], "--lift"),
        (["--push", "1000,0.1"], "is not F,S,T"),
        (["--push", "1000,0.1,1,400"], "direction DEG = 400 deg is beyond +-360 deg"),
        (["--push", "1000,0.1,1,90,5"], "is not F,S,T[,DEG]"),
        (["--terrain", "hill:3"], "unknown kind 'hill'"),
        (["--terrain", "ramp:25"], "slope 25 deg beyond the limit of 20 deg"),
        (["--terrain", "ramp:10@0.2"], "[0.6, 50] m"),
        (["--terrain", "cross:nan"], "terrain 'cross:nan'"),
        (["--terrain", "step:0.3"], "beyond the limit"),
        (["--terrain", "tiles:0.2:1"], "outside the limits 0 < H <= 0.08 m"),
        (["--command", "0:2:0:0"], "beyond the limit of 1.2 m/s"),
        (["--command", "0:0.5:0:0;0:0.2:0:0"], "velocity command segment"),
        (["--command", "1:0.5:0:0"], "velocity command segment"),
        (["--command", "0:0:0:0.9"], "beyond the limit of 0.6 rad/s"),
        (["--command", "0:0.5:x:0"], "velocity command"),
        (["--payload", "600"], "payload_kg = 600 kg: must be in [0, 500] kg"),
        (["--payload", "50@1,2"], "is not KG[@X,Y,Z]"),
        (["--com-offset", "1,2"], "is not X,Y,Z"),
        (["--friction", "nan"], "friction = nan"),
        (["--friction", "-1"], "friction"),
        (["--wrench", "1,2"], "not T,S,FX,FY,FZ[,PX,PY,PZ]"),
        (["--wrench", "20,1,0,100,0", "--duration", "5"], "wrench"),
        (["--state", "foo"], "--state: invalid choice: 'foo'"),
        (["--push", "1000,0.1,2", "--command", "0:0.3:0:0"], "a push with a velocity command"),
        (["--push", "1000,x,1"], "is not F,S,T"),
        (["--push", "1000,-0.1,1"], "must be >= 0 s"),
        (
            ["--push", "1000,0.1,20", "--duration", "5"],
            "--push at 20 s for 0.1 s needs --duration >= 22.1 s",
        ),
        (
            ["--push", "100,0.1,0.5", "--duration", "1"],
            "--push at 0.5 s for 0.1 s needs --duration >= 2.6 s "
            "to measure the recovery 2 s after it",
        ),
        (["--push", "100,0,0", "--duration", "1.999"], "needs --duration >= 2 s"),
        (
            ["--push", "100,0.1,0.5", "--period", "5", "--duration", "10"],
            "the push must end >= 3 s into the walk",
        ),
        (["--push", "1e6,0.1,0.5", "--duration", "5"], "push force = 1000000.0"),
        (["--duration", "100"], "--duration: 100.0 breaks the limit 0 < duration_s <= 60 s"),
        (["--duration", "nan"], "--duration"),
        (["--step", "2"], "leaves the workspace"),
        (["--direction", "lateral", "--step", "0.5"], "leaves the workspace"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(argv, message, capsys):
    assert leg_pin_main(["walk", *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("leg-pin walk: error:") and message in err


def test_unwritable_output_is_refused_before_simulating(tmp_path, capsys):
    folder = tmp_path / "a folder"
    folder.mkdir()
    assert leg_pin_main(["walk", "--csv", str(folder)]) == 2
    assert "--csv" in capsys.readouterr().err


def _stop_the_controller_at(monkeypatch, t_s: float) -> None:
    """The controller refuses every measurement from ``t_s`` on, as it does a foot outside the
    workspace."""
    from leg_pin.control.controller import TrotController
    from leg_pin.errors import WorkspaceError

    step = TrotController.step

    def failing(self, measurement):
        if measurement.t_s >= t_s - 1e-12:
            raise WorkspaceError("foot point outside the workspace (the test's)")
        return step(self, measurement)

    monkeypatch.setattr(TrotController, "step", failing)


def _rows(path):
    """The CSV's header and rows, after its leading comment lines (the units line)."""
    with path.open(newline="") as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    assert all(math.isfinite(float(x)) for row in rows[1:] for x in row)  # no NaN is ever written
    return rows


@pytest.mark.parametrize("t_s", [0.0, 0.05])  # before the first sample, and 10 samples in
def test_a_fall_in_the_start_up_is_a_result_not_bad_input(t_s, monkeypatch, tmp_path, capsys):
    _stop_the_controller_at(monkeypatch, t_s)
    table, figure = tmp_path / "w.csv", tmp_path / "w.png"
    argv = ["walk", "--duration", "0.1", "--csv", str(table), "--figure", str(figure)]
    assert leg_pin_main([*argv, "--json"]) == 1
    out, err = capsys.readouterr()
    assert err == ""
    summary = json.loads(out)  # strict JSON: NaN would be refused below
    json.dumps(summary, allow_nan=False)
    assert summary["fell_at_s"] == pytest.approx(t_s) and summary["fell_during_start_up"] is True
    assert "the controller stopped: foot point outside the workspace" in summary["fall_reason"]
    assert summary["measured_s"] == 0.0 and summary["met"] is False
    for key in (
        "mean_speed_m_s",
        "speed_error",
        "max_roll_deg",
        "height_error_m",
        "max_slip_m",
        "peak_tau_n",
        "eta",
    ):
        assert summary[key] is None, key
    assert summary["checks"]["no fall"] is False and summary["checks"]["speed"] is None
    assert summary["not_measured"] == ["speed", "attitude", "height", "slip", "forces"]
    rows = _rows(table)
    assert (
        len(rows) == 1 + round(t_s * 200) and figure.stat().st_size > 0
    )  # every sample up to the fall
    assert leg_pin_main(argv) == 1
    text = capsys.readouterr().out
    assert f"FELL at t = {t_s:.3f} s, during the start-up" in text and "nan" not in text.lower()
    assert "mean speed: not measured" in text and "MISSED" not in text


def test_a_diverged_simulation_is_a_fall_and_no_nan_is_recorded(monkeypatch, tmp_path, capsys):
    import numpy as np

    from leg_pin._util.mujoco import import_mujoco
    from leg_pin.sim import walk as simulate

    mujoco = import_mujoco()

    class Diverging:
        """MuJoCo, whose state turns NaN after 62 ms."""

        def __getattr__(self, name):
            return getattr(mujoco, name)

        @staticmethod
        def mj_step(m, d, nstep=1):
            mujoco.mj_step(m, d, nstep=nstep)
            if d.time > 0.062:
                d.qvel[0] = np.nan

    monkeypatch.setattr(simulate, "import_mujoco", Diverging)
    table = tmp_path / "w.csv"
    assert leg_pin_main(["walk", "--duration", "0.1", "--csv", str(table), "--json"]) == 1
    summary = json.loads(capsys.readouterr().out)
    assert summary["fall_reason"] == "the simulation diverged (non-finite state)"
    assert summary["fell_at_s"] < 0.07 and summary["fell_during_start_up"] is True
    assert float(_rows(table)[-1][0]) <= summary["fell_at_s"]


@pytest.mark.slow
@pytest.mark.parametrize("period", ["50", "0.004"])
def test_a_trot_that_fails_in_the_start_up_reports_it(period, tmp_path, capsys):
    """The audit's runs: --period 50 stops the controller at 1.52 s, --period 0.004 falls at
    0.25 s."""
    table = tmp_path / "w.csv"
    assert leg_pin_main(["walk", "--period", period, "--duration", "0.1", "--csv", str(table)]) == 1
    text = capsys.readouterr().out
    assert "during the start-up" in text and "not measured" in text and "nan" not in text.lower()
    assert text.splitlines()[-2:] == [
        "  targets: missed: no fall; not measured: speed, attitude, height, slip, forces",
        f"wrote {table}",
    ]
    rows = _rows(table)
    assert 1.0 < float(rows[-1][0]) < 2.0 if period == "50" else 0.2 < float(rows[-1][0]) < 0.3


@pytest.mark.slow
def test_a_push_is_measured_two_seconds_after_it_ends(capsys):
    """The shortest walk --push 100,0.1,0.5 allows (2.6 s): the recovery is measured, met or
    missed."""
    code = leg_pin_main(["walk", "--duration", "2.6", "--push", "100,0.1,0.5", "--json"])
    summary = json.loads(capsys.readouterr().out)
    assert summary["fell_at_s"] is None and math.isfinite(summary["recovered_speed_m_s"])
    assert summary["checks"]["push recovery"] in (True, False) and code == (
        0 if summary["met"] else 1
    )


def test_the_gait_check_is_the_library_s_and_runs_before_mujoco(monkeypatch, capsys):
    """The CLI has no workspace check of its own: simulate_walk's refuses the gait, MuJoCo
    untouched."""
    from leg_pin.cli import walk
    from leg_pin.sim import walk as simulate

    def no_mujoco(*args, **kwargs):
        raise AssertionError("MuJoCo was loaded for a gait outside the workspace")

    monkeypatch.setattr(simulate, "mujoco_from_parameters", no_mujoco)
    assert not hasattr(walk, "check_gait")
    assert leg_pin_main(["walk", "--step", "2"]) == 2
    err = capsys.readouterr().err
    assert (
        err.count("\n") == 1
        and err.startswith("leg-pin walk: error: ")
        and "leaves the workspace" in err
    )
