"""The ``browser`` marker's rule, in a separate pytest session of one browser test (in this process,
pytest's ``pytester``): without chromium it skips with one line naming
``bash .ci/install_browser.sh``;
under ``CI=true`` it fails instead."""

from __future__ import annotations

from types import SimpleNamespace

import pytest
from helpers import CHROMIUM_ENV, REPO

pytest_plugins = ["pytester"]

BROWSER_TEST = (
    REPO
    / "tests/viewer/test_recording.py::test_page_plays_in_a_headless_browser_with_network_blocked"
)


def _run_browser_test(pytester, monkeypatch, tmp_path, ci: str | None) -> SimpleNamespace:
    monkeypatch.delenv("PYTEST_ADDOPTS", raising=False)
    monkeypatch.setenv(CHROMIUM_ENV, str(tmp_path / "no-chromium-here"))
    if ci is None:
        monkeypatch.delenv("CI", raising=False)
    else:
        monkeypatch.setenv("CI", ci)
    result = pytester.runpytest_inprocess(
        "-q", "-p", "no:cacheprovider", "-rs", f"--rootdir={REPO}", str(BROWSER_TEST)
    )
    return SimpleNamespace(
        returncode=int(result.ret), stdout=result.stdout.str(), stderr=result.stderr.str()
    )


@pytest.mark.slow
def test_missing_browser_skips_naming_the_install_script(pytester, monkeypatch, tmp_path):
    run = _run_browser_test(
        pytester, monkeypatch, tmp_path, "false"
    )  # only CI=true turns the skip into a failure
    assert run.returncode == 0, run.stdout + run.stderr
    assert "1 skipped" in run.stdout, run.stdout
    lines = [line for line in run.stdout.splitlines() if "install_browser.sh" in line]
    assert len(lines) == 1, run.stdout
    assert lines[0].startswith("SKIPPED") and "bash .ci/install_browser.sh" in lines[0]
    assert "no-chromium-here" in lines[0]


@pytest.mark.slow
def test_missing_browser_fails_under_ci(pytester, monkeypatch, tmp_path):
    run = _run_browser_test(pytester, monkeypatch, tmp_path, "true")
    assert run.returncode == 1, run.stdout + run.stderr
    assert "1 error" in run.stdout and "skipped" not in run.stdout, run.stdout  # fails in setup
    assert (
        "CI=true: chromium not found at" in run.stdout
        and "bash .ci/install_browser.sh" in run.stdout
    )
