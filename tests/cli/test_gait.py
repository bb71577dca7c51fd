"""The gait command: bad input stops before any output (these paths need no dynamics model)."""

from __future__ import annotations

import pytest

from leg_pin.cli import main as leg_pin_main


def gait_main(argv):
    """``leg-pin gait ARGV``: the subcommand through the command line's one error wrapper."""
    return leg_pin_main(["gait", *argv])


# ------------------------------------------------------------------------------------------
# Command line: bad input stops before any output (these paths need no dynamics model)


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--swing", "0"], ["swing_s", "0.001 <= swing_s"]),
        (["--step", "-0.1"], ["step_m", "0 <= step_m"]),
        (["--lift", "nan"], ["lift_m", "finite"]),
        (["--instants", "1"], ["instants", "2 <= N"]),
        (
            ["--direction", "lateral", "--step", "0.8"],
            ["leaves the workspace", "t = ", "foot point"],
        ),
    ],
)
def test_gait_command_bad_input_exits_2_without_output(tmp_path, capsys, argv, words):
    out = tmp_path / "gait.csv"
    assert gait_main([*argv, "--csv", str(out)]) == 2
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in captured.err
    for word in words:
        assert word in err
    assert not out.exists() and not list(tmp_path.iterdir())


def test_gait_command_refuses_missing_output_folder(tmp_path, capsys):
    assert gait_main(["--csv", str(tmp_path / "nowhere" / "gait.csv")]) == 2
    assert "does not exist" in capsys.readouterr().err
