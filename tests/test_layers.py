"""The layer contract (import-linter, configured in pyproject.toml) holds, and catches an upward import."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from helpers import REPO

#: Runs import-linter's command on a config file (the console script may not be on PATH).
_LINT = (
    "import sys; from importlinter.cli import lint_imports; "
    "sys.exit(lint_imports(config_filename=sys.argv[1], no_cache=True))"
)


def _lint_imports(root: Path) -> subprocess.CompletedProcess:
    """import-linter with ``root/pyproject.toml``, the package imported from ``root``."""
    env = dict(os.environ, PYTHONPATH=str(root))
    return subprocess.run(
        [sys.executable, "-c", _LINT, str(root / "pyproject.toml")],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_layer_contract_is_kept():
    run = _lint_imports(REPO)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "Layers: every import points down KEPT" in run.stdout


def test_an_upward_import_breaks_the_contract(tmp_path):
    shutil.copytree(REPO / "leg_pin", tmp_path / "leg_pin", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(REPO / "pyproject.toml", tmp_path / "pyproject.toml")
    module = tmp_path / "leg_pin" / "model" / "kinematics.py"
    text = module.read_text()
    anchor = "from __future__ import annotations\n"
    assert anchor in text
    module.write_text(
        text.replace(anchor, anchor + "\nfrom ..analysis import energy  # noqa: F401  (deliberately upward)\n", 1)
    )
    run = _lint_imports(tmp_path)
    assert run.returncode == 1, run.stdout + run.stderr
    assert "Layers: every import points down BROKEN" in run.stdout
    assert "leg_pin.model.kinematics -> leg_pin.analysis.energy" in run.stdout, run.stdout
