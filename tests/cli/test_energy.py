"""The energy command: its JSON figures are the energy index's definition, and bad input exits 2
naming the value."""

from __future__ import annotations

import json

import pytest
from helpers import assert_close

from leg_pin.cli import main as leg_pin_main


def energy_main(argv):
    """``leg-pin energy ARGV``: the subcommand through the command line's one error wrapper."""
    return leg_pin_main(["energy", *argv])


# ------------------------------------------------------------------------------------- CLI


def test_energy_cli_json(capsys):
    assert (
        energy_main(
            [
                "--direction",
                "lateral",
                "--step",
                "0.1",
                "--lift",
                "0.05",
                "--nodes",
                "256",
                "--json",
            ]
        )
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert {"eta", "energy_J", "eta_hydraulic"} <= set(out)
    legs = sum(out["leg_energy_abs_J"].values())
    assert_close(out["energy_J"], 4 * legs, rtol=1e-14, what="energy_J = 4 legs")
    assert_close(
        out["eta"], out["energy_J"] / (2 * 1200.0 * 0.1), rtol=1e-14, what="eta = PE / (m g L1)"
    )
    assert energy_main(["--direction", "lateral", "--step", "0.1", "--lift", "0.05", "--nodes",
                        "256", "--signed", "--json"]) == 0  # fmt: skip
    signed = json.loads(capsys.readouterr().out)
    assert signed["signed"] is True and abs(signed["eta"]) < 1e-9 * out["eta"]


@pytest.mark.parametrize(
    ("flag", "value", "name"), [("--period", "0", "period_s"), ("--load", "-1", "load_n")]
)
def test_energy_cli_bad_input(flag, value, name, capsys):
    code = energy_main(
        ["--direction", "straight", "--step", "0.4", "--lift", "0.1", flag, value, "--json"]
    )
    captured = capsys.readouterr()
    assert code == 2 and captured.out == ""
    assert name in captured.err and "breaks the limit" in captured.err


def test_energy_cli_reports_the_supply_figures(capsys):
    """--json: the quasi-static supply figures under "supply", consistent with the hydraulic index
    printed beside them; the text report adds them after its lines."""
    argv = ["--direction", "lateral", "--step", "0.1", "--lift", "0.05", "--nodes", "256"]
    assert energy_main([*argv, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    supply = out["supply"]
    assert supply["legs"] == 4 and supply["supply_pa"] == out["cylinder"]["supply_pa"]
    assert_close(
        supply["mean_power_kw"] * 1e3 * out["period_s"],
        out["hydraulic_energy_J"],
        rtol=1e-9,
        what="mean supply power x period = hydraulic energy",
    )
    assert_close(supply["eta_hyd"], out["eta_hydraulic"], rtol=1e-9, what="eta_hyd")
    assert_close(supply["eta"], out["eta_abs"], rtol=1e-12, what="eta")
    assert_close(
        supply["mechanical_power_kw"],
        out["energy_abs_J"] / out["period_s"] / 1e3,
        rtol=1e-9,
        what="|tau ldot| power",
    )
    assert_close(
        supply["throttling_loss_kw"],
        supply["mean_power_kw"] - supply["piston_power_kw"],
        rtol=1e-12,
        what="throttling loss",
    )
    # a periodic level trot: the pistons' net work over a period is ~0, all of p_s Q throttled
    assert abs(supply["piston_power_kw"]) < 1e-6 * supply["mean_power_kw"]
    assert set(supply["valve_saturated_fraction"]) == {"upper", "lower", "swing"}
    assert energy_main(argv) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[3].startswith("hydraulic index (supply power) eta_hyd = ")
    assert lines[4] == "supply, quasi-static (21 MPa, 4 legs):"
    assert any(line.startswith("  pump: ") for line in lines[5:])
