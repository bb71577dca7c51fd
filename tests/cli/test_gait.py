"""The gait command: bad input stops before any output (these paths need no dynamics model); the
supply figures after the summary and in --json."""

from __future__ import annotations

import json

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


# ------------------------------------------------------------------------------------------
# The supply figures: after the summary, and under "supply" in --json


def test_gait_command_reports_the_supply_figures(tmp_path, capsys):
    argv = ["--instants", "401"]
    assert gait_main(argv) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("lateral gait: step 0.1 m") and lines[1].startswith("cylinder")
    assert lines[5] == "supply, quasi-static (21 MPa, one leg):"
    assert gait_main([*argv, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["samples"] == 401 and set(out["cylinders"]) == {"upper", "lower", "swing"}
    supply = out["supply"]
    assert supply["legs"] == 1 and supply["period_s"] == 2.0
    assert supply["peak_flow_l_min"] >= supply["mean_flow_l_min"] > 0.0
    assert supply["eta_hyd"] > supply["eta"] > 0.0  # over m g = 1200 N, L1 = 0.1 m
    assert "supply, quasi-static" in "\n".join(lines)
    csv = tmp_path / "gait.csv"
    assert gait_main([*argv, "--csv", str(csv)]) == 0  # --csv alone: its one line, as before
    assert capsys.readouterr().out == f"wrote {csv} (401 samples, model hand)\n"
    assert gait_main([*argv, "--csv", str(csv), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["supply"] == supply and csv.exists()
    assert gait_main(["--step", "0", "--instants", "11", "--json"]) == 0
    standing = json.loads(capsys.readouterr().out)["supply"]
    assert standing["eta"] is None and standing["eta_hyd"] is None
