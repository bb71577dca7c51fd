"""CI runs the README's Quick start as written (``.ci/quickstart.py``); dev-tool pins move only by
command."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import pytest

REPO = Path(__file__).resolve().parents[1]


def _ci_module(name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(name, REPO / ".ci" / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def test_the_quick_start_is_set_up_main_job_tests():
    quickstart = _ci_module("quickstart")
    commands = quickstart.quickstart_commands((REPO / "README.md").read_text(encoding="utf-8"))
    assert commands[0] == 'python -m pip install -e ".[test]"'
    assert commands[1] == "python scripts/crosscheck.py"
    assert commands[2].startswith("python -m pytest")


def test_ci_runs_the_quick_start_in_a_fresh_venv_with_the_browser_before_the_tests():
    ci = [line.strip() for line in (REPO / ".ci" / "run").read_text(encoding="utf-8").splitlines()]
    assert "export CI=true" in ci
    assert 'python3 -m venv "$workdir/venv"' in ci and '. "$workdir/venv/bin/activate"' in ci
    order = ['mapfile -t steps < <(python .ci/quickstart.py)', 'eval "${steps[0]}"',
             'eval "${steps[1]}"', "bash .ci/install_browser.sh", 'eval "${steps[2]}"']  # fmt: skip
    assert [ci.index(line) for line in order] == sorted(ci.index(line) for line in order)
    assert not [
        line for line in ci if "pip install" in line or "pytest" in line
    ]  # only the README's commands


@pytest.mark.parametrize(
    "text",
    [
        "# leg_pin\n",
        "## Quick start\n\n```bash\npython -m pytest -q\n```\n",
        "## Quick start\n\nno block\n",
    ],
    ids=["no section", "one command", "no block"],
)
def test_a_readme_of_another_shape_is_refused(text):
    quickstart = _ci_module("quickstart")
    with pytest.raises(SystemExit, match="quickstart.py"):
        quickstart.quickstart_commands("\n" + text)


def test_the_upgrade_command_moves_only_the_exact_pins_of_the_test_extra():
    upgrade = _ci_module("upgrade_dev_tools")
    text = (
        'dependencies = ["numpy==1.0"]\n\n[project.optional-dependencies]\n'
        'test = [\n    "pytest>=8",\n    "ruff==0.1.0",\n    "mypy==2.5.0",\n]\n'
    )
    new, moved = upgrade.upgrade(text, {"ruff": "0.2.0", "mypy": "2.5.0"}.__getitem__)
    assert moved == [("ruff", "0.1.0", "0.2.0")]
    assert (
        '"ruff==0.2.0"' in new
        and '"mypy==2.5.0"' in new
        and '"numpy==1.0"' in new
        and '"pytest>=8"' in new
    )


def test_every_checker_of_the_suite_is_pinned_exactly():
    pyproject = (REPO / "pyproject.toml").read_text(encoding="utf-8")
    for tool in ("ruff", "mypy", "import-linter", "types-PyYAML", "types-tqdm"):
        assert f'"{tool}==' in pyproject, tool
