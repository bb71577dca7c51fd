"""The ``browser`` marker's rule, in a separate pytest run of one browser test: without chromium it
skips with one line naming ``bash .ci/install_browser.sh``; under ``CI=true`` it fails instead."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from helpers import CHROMIUM_ENV, REPO

BROWSER_TEST = "tests/viewer/test_recording.py::test_page_plays_in_a_headless_browser_with_network_blocked"


def _run_browser_test(tmp_path, ci: str | None) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("CI", "PYTEST_ADDOPTS")}
    env[CHROMIUM_ENV] = str(tmp_path / "no-chromium-here")
    if ci is not None:
        env["CI"] = ci
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", BROWSER_TEST],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )


@pytest.mark.slow
def test_missing_browser_skips_naming_the_install_script(tmp_path):
    run = _run_browser_test(tmp_path, "false")  # only CI=true turns the skip into a failure
    assert run.returncode == 0, run.stdout + run.stderr
    assert "1 skipped" in run.stdout, run.stdout
    lines = [line for line in run.stdout.splitlines() if "install_browser.sh" in line]
    assert len(lines) == 1, run.stdout
    assert lines[0].startswith("SKIPPED") and "bash .ci/install_browser.sh" in lines[0]
    assert "no-chromium-here" in lines[0]


@pytest.mark.slow
def test_missing_browser_fails_under_ci(tmp_path):
    run = _run_browser_test(tmp_path, "true")
    assert run.returncode == 1, run.stdout + run.stderr
    assert "1 error" in run.stdout and "skipped" not in run.stdout, run.stdout  # fails in setup
    assert "CI=true: chromium not found at" in run.stdout and "bash .ci/install_browser.sh" in run.stdout
