"""``leg-pin joint-states``: the library's joint positions printed one per line or as JSON; bad
lengths exit 2 with one line naming the value and the limit."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from helpers import REPO

from leg_pin.cli import main
from leg_pin.model import (
    joint_positions_from_cylinders,
    quadruped_joint_positions_from_cylinders,
    stance_cylinder_lengths,
)


def _printed(out: str) -> dict[str, float]:
    pairs = [line.split(" ") for line in out.splitlines()]
    assert all(len(pair) == 2 for pair in pairs), out
    return {name: float(value) for name, value in pairs}


def test_the_lines_are_the_librarys_positions(capsys):
    assert main(["joint-states", "--lengths", "0.3,0.29,0.31"]) == 0
    assert _printed(capsys.readouterr().out) == joint_positions_from_cylinders([0.3, 0.29, 0.31])


def test_the_default_is_the_stance(capsys):
    assert main(["joint-states", "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == joint_positions_from_cylinders(list(stance_cylinder_lengths().values()))
    assert printed["foot_slide"] == pytest.approx(
        0.4, abs=1e-12
    )  # |GI| = 2 l cos(theta) = h / 2 at psi = 0


def test_the_quadruped_takes_three_lengths_for_every_leg_or_twelve(capsys):
    assert (
        main(["joint-states", "--robot", "quadruped", "--lengths", "0.3,0.29,0.31", "--json"]) == 0
    )
    same = json.loads(capsys.readouterr().out)
    assert (
        same == quadruped_joint_positions_from_cylinders([0.3, 0.29, 0.31] * 4) and len(same) == 60
    )
    twelve = [0.3, 0.29, 0.31, 0.28, 0.3, 0.3, 0.31, 0.3, 0.29, 0.3, 0.3, 0.3]
    assert (
        main(["joint-states", "--robot", "quadruped", "--lengths", ",".join(map(str, twelve))]) == 0
    )
    assert _printed(capsys.readouterr().out) == quadruped_joint_positions_from_cylinders(twelve)


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--lengths", "0.3,0.25,0.3"], ["l4 (lower cylinder) = 0.25 m", "stroke_min = 0.255 m"]),
        (["--lengths", "0.3,0.3"], ["the leg takes 3 cylinder lengths, got 2"]),
        (["--robot", "quadruped", "--lengths", "0.3,0.3,0.3,0.3"], ["takes 3 or 12", "got 4"]),
        (["--lengths", "0.3,nan,0.3"], ["--lengths", "not L1,L2"]),
        (
            ["--robot", "quadruped", "--lengths", ",".join(["0.3"] * 11 + ["0.35"])],
            ["rh leg", "stroke_max = 0.34 m"],
        ),
    ],
    ids=["below-stroke", "two", "four", "nan", "rh-above-stroke"],
)
def test_bad_lengths_exit_2_with_one_line(capsys, argv, words):
    assert main(["joint-states", *argv]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("leg-pin joint-states: error: "), captured.err
    for word in words:
        assert word in lines[0], lines[0]


def test_the_script_is_the_subcommand(tmp_path):
    run = subprocess.run(
        [sys.executable, str(REPO / "scripts" / "joint_states.py"), "--lengths", "0.3,0.29,0.31"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    assert _printed(run.stdout) == joint_positions_from_cylinders([0.3, 0.29, 0.31])
