"""Reliability of the commands, cause by cause (issue: a user's own leg can be viewed, work is
bounded before it starts, limits as documented, one rule for output paths, plausible parameters).

In process through the command line's one error wrapper (``leg_pin.cli.main``) where that is
enough, so the tests stay quick; the signal, disk and process tests are in ``test_unit_outputs.py``.
"""

from __future__ import annotations

import shutil
import time
from pathlib import Path

import pytest
import yaml

from leg_pin.cli import main
from leg_pin.viewer import _scene as scene

DATA = Path(__file__).resolve().parents[2] / "leg_pin" / "data"


def _trunk_boxes(page: Path) -> list[tuple[float, float, float]]:
    boxes = []
    for command in scene.embedded_commands(page.read_text(encoding="utf-8")):
        if command["type"] == "set_object" and command["path"].startswith("/meshcat/quadruped/trunk/"):
            for geometry in command["object"].get("geometries", []):
                if geometry.get("type") == "BoxGeometry":
                    boxes.append((geometry["width"], geometry["height"], geometry["depth"]))
    return boxes


def _error(capsys) -> str:
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    return lines[0]


# ------------------------------------------------------------------------------ 1. a user's own leg is viewed
def test_the_viewers_draw_the_parameter_files_given(tmp_path, capsys):
    leg_copy = tmp_path / "my_leg.yaml"
    shutil.copy(DATA / "hybrid_leg.yaml", leg_copy)
    page = tmp_path / "leg.html"
    assert main(["view-motion", "--params", str(leg_copy), "--html", str(page), "--fps", "5"]) == 0
    assert any(c["path"].startswith("/meshcat/leg/") for c in scene.embedded_commands(page.read_text()))
    quadruped = yaml.safe_load((DATA / "quadruped.yaml").read_text())
    quadruped["trunk"]["size_m"] = [1.5, 0.5, 0.4]
    trunk_file = tmp_path / "my_quadruped.yaml"
    trunk_file.write_text(yaml.safe_dump(quadruped))
    page = tmp_path / "trot.html"
    argv = ["view-quadruped", "--quadruped-params", str(trunk_file), "--html", str(page), "--periods", "1"]
    assert main([*argv, "--fps", "4", "--params", str(leg_copy)]) == 0
    assert _trunk_boxes(page) == [(1.5, 0.5, 0.4)]  # the file's trunk, not the packaged 1.2 x 0.5 x 0.25 m
    page = tmp_path / "mujoco_trot.html"
    argv = ["mujoco-quadruped", "--quadruped-params", str(trunk_file), "--html", str(page)]
    # no settling: the standing test may miss its targets (exit 1); the trot's page is written either way
    assert main([*argv, "--settle", "0", "--hold", "0.05", "--periods", "0.05"]) in (0, 1)
    assert _trunk_boxes(page) == [(1.5, 0.5, 0.4)]
    capsys.readouterr()


# ------------------------------------------------------------------------------ 4. work bounded before it starts
@pytest.mark.parametrize(
    "argv, words",
    [
        (["--period", "2000", "--periods", "20"], ["40000 s simulated", "limit is 60 s"]),
        (["--period", "30", "--periods", "20"], ["600 s simulated", "limit is 60 s"]),
        (["--step", "100"], ["--step", "0 < step_m <= 10 m"]),
        (["--step", "5"], ["lf leg", "leaves the workspace"]),
    ],
)
def test_mujoco_quadruped_refuses_before_simulating(argv, words, capsys):
    start = time.perf_counter()
    assert main(["mujoco-quadruped", *argv]) == 2
    assert time.perf_counter() - start < 2.0  # refused before the 5 s standing test, not after it
    line = _error(capsys)
    assert all(word in line for word in words), line
