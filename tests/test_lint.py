"""The code base stays ruff-clean (lint with docstrings, format), so CI enforces it with the
tests."""

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PATHS = ["leg_pin", "scripts", "tests", "examples", ".ci"]


def _ruff(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "ruff", *args, *PATHS],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_ruff_check_passes():
    run = _ruff("check")
    assert run.returncode == 0, run.stdout + run.stderr


def test_ruff_format_is_applied():
    run = _ruff("format", "--check")
    assert run.returncode == 0, run.stdout + run.stderr
