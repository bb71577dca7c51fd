"""A leading underscore means private: no package imports another package's ``_module`` or
``_name``.

A private module or name belongs to the top-level subpackage of leg_pin that defines it
(``leg_pin.cli._options`` to ``leg_pin.cli``, ``leg_pin.motion.gait._helper`` to
``leg_pin.motion``); modules anywhere inside that subpackage may import it, no other may. A helper
another package needs is public where it lives (``leg_pin.motion.bounds``). The one exception is
the root's helper folder ``leg_pin._util``, private to leg_pin and shared by all its subpackages
(its own private names stay its own). import-linter's ``private_modules`` contract (pyproject.toml)
checks modules only; this scan checks names too, every import statement, also inside functions and
under ``TYPE_CHECKING``.
"""

from __future__ import annotations

import ast
from pathlib import Path

from helpers import REPO

#: The root's helper folder, private to leg_pin and open to every subpackage.
SHARED = "_util"

#: (importer module, imported dotted name) pairs allowed to break the rule. Keep it empty.
EXEMPT: set[tuple[str, str]] = set()


def _is_private(component: str) -> bool:
    return component.startswith("_") and not (
        component.startswith("__") and component.endswith("__")
    )


def _module_name(path: Path, base: Path) -> tuple[str, str]:
    """(the module's dotted name, the package its relative imports start from), ``path`` inside
    ``base``."""
    parts = path.relative_to(base).with_suffix("").parts
    if parts[-1] == "__init__":
        name = ".".join(parts[:-1])
        return name, name
    return ".".join(parts), ".".join(parts[:-1])


def _owner(module: str) -> str:
    """The top-level part a module belongs to: its subpackage of leg_pin, or the root's own
    module."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def _imported(tree: ast.AST, package: str) -> list[tuple[str, int]]:
    """Every dotted name inside leg_pin that a module imports (``from X import y`` gives
    ``X.y``)."""
    names = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names += [(alias.name, node.lineno) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            names += [(f"{target}.{alias.name}", node.lineno) for alias in node.names]
    return [
        (name, line) for name, line in names if name == "leg_pin" or name.startswith("leg_pin.")
    ]


def _violation(importer: str, name: str) -> bool:
    """Whether ``importer`` may not import ``name``: it has a private part owned by another
    package."""
    parts = name.split(".")
    for i in range(1, len(parts)):
        if not _is_private(parts[i]):
            continue
        if i == 1 and parts[1] == SHARED:
            continue  # the shared helper folder itself; names private inside it are checked below
        owner = parts[1] if i >= 2 else ""  # leg_pin._x belongs to the root's own modules
        if _owner(importer) != owner:
            return True
    return False


def private_imports(base: Path = REPO) -> list[str]:
    """``importer:line -> name`` for every import of another package's private module or name.

    Scans ``base/leg_pin`` (the repository's package, or a test's copy of a few modules).
    """
    found = []
    for path in sorted((base / "leg_pin").rglob("*.py")):
        importer, package = _module_name(path, base)
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        for name, line in sorted(_imported(tree, package), key=lambda item: item[1]):
            if _violation(importer, name) and (importer, name) not in EXEMPT:
                found.append(f"{importer}:{line} -> {name}")
    return found


def test_no_package_imports_another_packages_private_module_or_name():
    found = private_imports()
    assert found == [], (
        "make it public where it lives, or keep it inside its package:\n" + "\n".join(found)
    )


def test_the_exemption_list_is_empty():
    assert EXEMPT == set()


def test_the_rule_tells_private_from_shared():
    # another package's private module, and another package's private name
    assert _violation("leg_pin.cli.walk", "leg_pin.motion._bounds.Bound")
    assert _violation("leg_pin.control.swing", "leg_pin.motion.gait._cycloid_lift")
    assert _violation(
        "leg_pin.analysis.walk", "leg_pin._deprecated.helper"
    )  # a root helper outside _util
    assert _violation(
        "leg_pin.cli.walk", "leg_pin._util.atomic._fsync_folder"
    )  # private inside _util
    # within one top-level subpackage, however deep; the shared helper folder; public names
    assert not _violation("leg_pin.baselines.hyq.gait", "leg_pin.baselines.hyq.leg._foot")
    assert not _violation("leg_pin.design.outputs", "leg_pin.design._files.FRONT_PNG")
    assert not _violation("leg_pin.cli.design", "leg_pin._util.folder.folder_unit")
    assert not _violation("leg_pin._util.folder", "leg_pin._util.atomic._fsync_folder")
    assert not _violation("leg_pin.cli.walk", "leg_pin.motion.bounds.Bound")
    assert not _violation("leg_pin", "leg_pin.__main__")


def test_the_scan_finds_a_private_import_from_another_package(tmp_path):
    package = tmp_path / "leg_pin"
    (package / "cli").mkdir(parents=True)
    (package / "motion").mkdir()
    (package / "cli" / "walk.py").write_text(
        "def f():\n    from ..motion.gait import _lift\n\n\nfrom leg_pin.motion import _bounds\n",
        encoding="utf-8",
    )
    (package / "motion" / "gait.py").write_text(
        "from ._bounds import Bound\nfrom . import _bounds\n", encoding="utf-8"
    )

    found = private_imports(tmp_path)
    assert found == [
        "leg_pin.cli.walk:2 -> leg_pin.motion.gait._lift",
        "leg_pin.cli.walk:5 -> leg_pin.motion._bounds",
    ]
