"""The import contracts (import-linter, configured in pyproject.toml) hold.

The layers contract catches an upward import, the acyclic one a new import cycle, the private one an
import of another package's private module (on a copy of the package).
"""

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


#: The contracts' names, as pyproject.toml gives them and import-linter reports them.
LAYERS = "Layers: every import points down"
ACYCLIC = "No import cycles: in every package, siblings import one way"
PRIVATE = "Private modules: imported only from within their parent package"


def _copy_package(root: Path) -> None:
    """The package and its import-linter configuration, copied into ``root`` (to edit one
    module)."""
    shutil.copytree(
        REPO / "leg_pin", root / "leg_pin", ignore=shutil.ignore_patterns("__pycache__")
    )
    shutil.copy(REPO / "pyproject.toml", root / "pyproject.toml")


def _lint_with_imports(root: Path, module: str, imports: str) -> subprocess.CompletedProcess:
    """import-linter on a copy of the package whose ``module`` (a path below leg_pin/) gets
    ``imports`` at its top."""
    _copy_package(root)
    path = root / "leg_pin" / module
    text = path.read_text()
    anchor = "from __future__ import annotations\n"
    assert anchor in text
    path.write_text(text.replace(anchor, anchor + "\n" + imports, 1))
    return _lint_imports(root)


def test_the_layer_and_acyclic_contracts_are_kept():
    run = _lint_imports(REPO)
    assert run.returncode == 0, run.stdout + run.stderr
    assert f"{LAYERS} KEPT" in run.stdout
    assert f"{ACYCLIC} KEPT" in run.stdout
    assert f"{PRIVATE} KEPT" in run.stdout


def test_an_upward_import_breaks_the_contract(tmp_path):
    run = _lint_with_imports(
        tmp_path,
        "model/kinematics.py",
        "from ..analysis import energy  # noqa: F401  (deliberately upward)\n",
    )
    assert run.returncode == 1, run.stdout + run.stderr
    assert f"{LAYERS} BROKEN" in run.stdout
    assert "leg_pin.model.kinematics -> leg_pin.analysis.energy" in run.stdout, run.stdout


def test_an_import_cycle_breaks_the_acyclic_contract(tmp_path):
    """workspace imports kinematics; kinematics importing workspace back, even inside a function, is
    a cycle."""
    _copy_package(tmp_path)
    module = tmp_path / "leg_pin" / "model" / "kinematics.py"
    text = module.read_text()
    assert (
        "from .kinematics import" in (tmp_path / "leg_pin" / "model" / "workspace.py").read_text()
    )
    module.write_text(
        text
        + "\n\ndef _cycle():\n    from . import workspace  # noqa: F401  (deliberately cyclic)\n"
    )
    run = _lint_imports(tmp_path)
    assert run.returncode == 1, run.stdout + run.stderr
    assert f"{ACYCLIC} BROKEN" in run.stdout
    assert f"{LAYERS} KEPT" in run.stdout  # one layer: only the cycle is wrong
    assert "No cycles are allowed in leg_pin.model." in run.stdout, run.stdout
    # the contract names one import that would untie the circle: either of the two (its heuristic's
    # choice)
    assert any(
        f"- .{a} -> .{b} (1 import)" in run.stdout
        for a, b in (("kinematics", "workspace"), ("workspace", "kinematics"))
    )


def test_importing_another_packages_private_module_breaks_the_private_contract(tmp_path):
    """motion may import model (downward), but not model's private ``_numbers``; the root's
    ``_util`` is open to all."""
    run = _lint_with_imports(
        tmp_path,
        "motion/trot.py",
        "from .._util import text as _text  # noqa: F401  (shared: allowed)\n"
        "from ..model import _numbers  # noqa: F401  (deliberately private)\n",
    )
    assert run.returncode == 1, run.stdout + run.stderr
    assert f"{PRIVATE} BROKEN" in run.stdout
    assert (
        f"{LAYERS} KEPT" in run.stdout and f"{ACYCLIC} KEPT" in run.stdout
    )  # only the privacy is wrong
    assert "- leg_pin.motion.trot -> leg_pin.model._numbers" in run.stdout, run.stdout
    assert "leg_pin.motion.trot -> leg_pin._util" not in run.stdout, run.stdout
