"""The code base type-checks: mypy (configured in pyproject.toml's [tool.mypy]) reports nothing.

Its docstrings are checked with the lint (ruff's D rules, Google convention) in tests/test_lint.py.
"""

import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.mark.slow  # about 7 s without mypy's cache (a fresh checkout), well under 1 s with it
def test_mypy_passes():
    run = subprocess.run([sys.executable, "-m", "mypy"], cwd=REPO, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "Success: no issues found" in run.stdout, run.stdout
