"""A missing runtime dependency is one line naming the package and its install command, exit 2."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from leg_pin.cli._dependencies import missing_dependency_message

# Hides one top-level module from the import system (as if it were not installed), then runs the
# CLI.
_HIDDEN = """
import sys
class _Hide:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] == {module!r}:
            raise ModuleNotFoundError(f"No module named {{name!r}}", name=name)
        return None
sys.meta_path.insert(0, _Hide())
from leg_pin.cli import console_main
console_main({argv!r})
"""


@pytest.mark.parametrize(
    ("module", "argv", "install"),
    [
        (
            "pinocchio",
            ["crosscheck", "--out", "X", "--instants", "51"],
            'python -m pip install "pin',
        ),
        ("mujoco", ["simulate", "--instants", "51"], 'python -m pip install "mujoco'),
    ],
    ids=["pinocchio", "mujoco"],
)
def test_a_hidden_dependency_is_one_line_and_exit_2(tmp_path, module, argv, install):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    code = _HIDDEN.format(module=module, argv=argv)
    run = subprocess.run(
        [sys.executable, "-c", code],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 2, run.stderr
    lines = run.stderr.splitlines()
    assert len(lines) == 1, run.stderr
    assert lines[0].startswith(f"leg-pin {argv[0]}: error: missing dependency:")
    assert f"(module {module})" in lines[0] and install in lines[0]
    assert "Traceback" not in run.stderr and list(tmp_path.iterdir()) == []


def test_a_missing_module_that_no_dependency_provides_is_not_disguised():
    assert (
        missing_dependency_message(
            ModuleNotFoundError("No module named 'leg_pin.nope'", name="leg_pin.nope")
        )
        is None
    )
    assert missing_dependency_message(ModuleNotFoundError("No module named 'x'", name=None)) is None


def test_an_extra_names_the_extra():
    message = missing_dependency_message(
        ModuleNotFoundError("No module named 'pybullet'", name="pybullet")
    )
    assert message is not None and 'python -m pip install "leg_pin[pybullet]"' in message
