"""``leg-pin walk --model``: the MuJoCo quadruped walked on; a value not offered, or hydraulic
actuation on a model whose step is too long for it, is one line and exit 2, before anything is
simulated."""

from __future__ import annotations

import json

import pytest

from leg_pin.cli import main as leg_pin_main


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--model", "bogus"], "argument --model: invalid choice: 'bogus'"),
        (["--model", ""], "argument --model: invalid choice: ''"),
        (
            ["--model", "fast", "--actuation", "hydraulic"],
            "actuation = 'hydraulic' on model = 'fast': its step 0.001 s is longer than the "
            "hydraulic drive's 0.0005 s",
        ),
        (["--model", "learning", "--actuation", "hydraulic"], "its step 0.002 s is longer"),
    ],
)
def test_a_bad_model_is_one_line_and_exit_2(argv, message, monkeypatch, capsys):
    from leg_pin.sim import walk as simulate

    def no_mujoco(*args, **kwargs):
        raise AssertionError("MuJoCo was loaded")

    monkeypatch.setattr(simulate, "mujoco_from_parameters", no_mujoco)
    assert leg_pin_main(["walk", *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("leg-pin walk: error:") and message in err


def test_the_summary_names_the_model_and_its_largest_loop_gap(capsys):
    """The start-up and 0.05 s of walk on the fast model (too short for every target: exit 1)."""
    assert leg_pin_main(["walk", "--model", "fast", "--duration", "0.05", "--json"]) == 1
    summary = json.loads(capsys.readouterr().out)
    assert summary["model"] == "fast" and summary["fell_at_s"] is None
    assert 0.0 < summary["loop_gap_max_m"] <= 0.5e-3
    assert 0.0 < summary["simulation_s"] <= summary["wall_s"]
