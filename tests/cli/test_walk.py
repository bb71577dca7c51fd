"""``leg-pin walk``: bad input is refused before anything is simulated, with one line and exit 2."""

from __future__ import annotations

import pytest

from leg_pin.cli import main as leg_pin_main


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--step", "20"], "--step: 20.0 breaks the limit 0 < step_m <= 10 m"),
        (["--period", "0"], "--period"),
        (["--lift", "-1"], "--lift"),
        (["--push", "1000,0.1"], "is not N,S,T"),
        (["--push", "1000,x,1"], "is not N,S,T"),
        (["--push", "1000,-0.1,1"], "must be >= 0 s"),
        (["--push", "1000,0.1,20", "--duration", "5"], "push start = 20.0"),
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
