"""The MuJoCo commands leave nothing in the current directory but the outputs their --help names.

MuJoCo's own warning handler appends to ``MUJOCO_LOG.TXT`` in the current directory; leg_pin
routes its warnings to Python's ``warnings`` (``leg_pin._util.mujoco``) and the command line prints
them as one line.
"""

from __future__ import annotations

import os
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

from leg_pin.cli import _warning_printer
from leg_pin.errors import MujocoWarning


def _leg_pin(cwd, *argv: str) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    return subprocess.run(
        [sys.executable, "-m", "leg_pin", *argv],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )


@pytest.mark.parametrize(
    ("argv", "outputs", "codes"),
    [
        (
            [
                "simulate",
                "--swing",
                "0.2",
                "--stance",
                "0.2",
                "--instants",
                "101",
                "--csv",
                "cycle.csv",
            ],
            ["cycle.csv"],
            (0, 1),
        ),
        (
            [
                "mujoco-quadruped",
                "--settle",
                "0.05",
                "--hold",
                "0.05",
                "--periods",
                "0.25",
                "--period",
                "0.5",
            ],
            [],
            (0, 1),
        ),
    ],  # fmt: skip
    ids=["simulate", "mujoco-quadruped"],
)
@pytest.mark.slow
def test_mujoco_commands_leave_only_their_outputs(tmp_path, argv, outputs, codes):
    run = _leg_pin(tmp_path, *argv)
    assert run.returncode in codes, run.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(outputs)


def test_an_unstable_mujoco_step_is_a_python_warning_not_a_log_file(tmp_path):
    code = """
import warnings
from pathlib import Path
import numpy as np
from leg_pin.loaders.mujoco import load_mujoco
from leg_pin._util.mujoco import import_mujoco
mujoco = import_mujoco()
robot = load_mujoco("leg")
robot.data.qvel[:] = 1e300  # a state MuJoCo reports as unstable
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    mujoco.mj_step(robot.model, robot.data)
print([type(w.message).__name__ + ": " + str(w.message) for w in caught])
"""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    run = subprocess.run(
        [sys.executable, "-c", code],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    assert "MujocoWarning: MuJoCo: Nan, Inf or huge value" in run.stdout
    assert list(tmp_path.iterdir()) == []


def test_the_command_line_prints_a_mujoco_warning_as_one_line(capsys):
    show = _warning_printer("leg-pin simulate")
    with warnings.catch_warnings():
        warnings.showwarning = show
        warnings.simplefilter("always")
        warnings.warn(
            "MuJoCo: Nan, Inf or huge value in QACC at DOF 1.\nThe simulation is unstable.",
            MujocoWarning,
            stacklevel=1,
        )
    err = capsys.readouterr().err
    assert (
        err == "leg-pin simulate: warning: MuJoCo: Nan, Inf or huge value in QACC at DOF 1. "
        "The simulation is unstable.\n"
    )


def test_every_module_imports_mujoco_through_the_warning_router():
    package = Path(__file__).resolve().parents[2] / "leg_pin"
    direct = [
        f"{path.relative_to(package)}:{n}"
        for path in sorted(package.rglob("*.py"))
        if path.relative_to(package) != Path("_util", "mujoco.py")
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
        if line.strip() in ("import mujoco", "from mujoco import *")
        or line.strip().startswith("import mujoco.")
    ]
    assert direct == [], (
        "import MuJoCo with leg_pin._util.mujoco.import_mujoco() (no MUJOCO_LOG.TXT): "
        + ", ".join(direct)
    )
