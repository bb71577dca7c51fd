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
