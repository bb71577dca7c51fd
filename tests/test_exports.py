"""Every package's public names agree wherever they are listed, and each resolves to what its table
says.

A lazy package (:func:`leg_pin._util.lazy.lazy_exports`) lists each public name three times: a
``TYPE_CHECKING`` import (for type checkers and IDEs), ``_EXPORTS`` (name -> defining submodule,
for the module ``__getattr__``) and ``__all__``. ``__all__`` stays a literal list: computed from
``_EXPORTS`` it leaves ruff flagging every ``TYPE_CHECKING`` import unused (F401) and mkdocstrings
documenting none of the package's members. So this test keeps the three in step, for every package
found by walking ``leg_pin`` (a new package is covered without being named here): the same names,
each ``TYPE_CHECKING`` import from the submodule ``_EXPORTS`` gives, that submodule existing and
defining (or re-exporting) the name, the package resolving it to the same object and ``dir()``
listing it. A package importing its names eagerly has its top-level ``from .x import`` names as
``__all__``. Either way ``__all__`` is in ruff's isort-style order (RUF022) without repeats.
"""

from __future__ import annotations

import ast
import importlib
import importlib.util
from pathlib import Path
from types import ModuleType

import pytest
from helpers import REPO

#: Packages with no public names to list: the private helper folder, the command line (its entry
#: point is ``leg_pin.cli:console_main``; its subcommands are in ``leg_pin.cli.commands``).
NO_ALL = {"leg_pin._util", "leg_pin.cli"}


def _packages() -> dict[str, Path]:
    root = REPO / "leg_pin"
    return {
        ".".join(init.parent.relative_to(REPO).parts): init
        for init in sorted(root.rglob("__init__.py"))
    }


PACKAGES = _packages()
LISTED = sorted(name for name in PACKAGES if name not in NO_ALL)


def _relative_imports(init: Path, *, type_checking: bool) -> dict[str, str]:
    """Public name -> module (relative to the package) of the ``from .x import`` statements at top
    level.

    With ``type_checking`` those inside ``if TYPE_CHECKING:``, otherwise those outside it.
    """
    tree = ast.parse(init.read_text(encoding="utf-8"))
    statements: list[ast.stmt] = []
    for node in tree.body:
        if (
            isinstance(node, ast.If)
            and isinstance(node.test, ast.Name)
            and node.test.id == "TYPE_CHECKING"
        ):
            if type_checking:
                statements.extend(node.body)
        elif not type_checking:
            statements.append(node)
    return {
        alias.asname or alias.name: "." * (node.level - 1) + (node.module or "")
        for node in statements
        if isinstance(node, ast.ImportFrom) and node.level >= 1
        for alias in node.names
    }


def _ruff_order(name: str) -> tuple[int, str]:
    """RUF022's isort-style key: SCREAMING_SNAKE_CASE constants, then CamelCase, then the rest."""
    return (0 if name.isupper() else 1 if name[:1].isupper() else 2, name)


def test_every_package_is_walked():
    assert {
        "leg_pin",
        "leg_pin.model",
        "leg_pin.loaders",
        "leg_pin.sim",
        "leg_pin.analysis.study",
    } <= set(LISTED)
    assert NO_ALL <= set(PACKAGES)  # an exemption names a package that exists
    for name in NO_ALL:
        assert not hasattr(importlib.import_module(name), "__all__"), (
            f"{name} has an __all__: test it"
        )


@pytest.mark.parametrize("name", LISTED)
def test_the_public_names_agree_and_resolve(name):
    package = importlib.import_module(name)
    init = PACKAGES[name]
    public = getattr(package, "__all__", None)
    assert isinstance(public, list), (
        f"{name} has no __all__ list (exempt it in NO_ALL if it has no public names)"
    )
    assert len(public) == len(set(public)), f"{name}.__all__ repeats a name"
    assert public == sorted(public, key=_ruff_order), f"{name}.__all__ is not in isort-style order"

    exports = getattr(package, "_EXPORTS", None)
    if exports is None:  # eager: the names are imported at top level
        assert set(_relative_imports(init, type_checking=False)) == set(public), name
        for public_name in public:
            value = getattr(package, public_name)
            assert not isinstance(value, ModuleType), (name, public_name)
            assert getattr(value, "__module__", name).startswith(name), (name, public_name)
        return

    type_checking = _relative_imports(init, type_checking=True)
    assert set(type_checking) == set(exports) == set(public), (
        name,
        set(type_checking) ^ set(exports),
        set(exports) ^ set(public),
    )
    assert type_checking == exports, (
        f"{name}: a TYPE_CHECKING import and _EXPORTS name different submodules"
    )
    listed = set(dir(package))
    for public_name, module_name in exports.items():
        assert importlib.util.find_spec(f"{name}.{module_name}") is not None, (name, module_name)
        module = importlib.import_module(f".{module_name}", name)
        assert hasattr(module, public_name), f"{module.__name__} does not define {public_name}"
        value = getattr(package, public_name)
        assert value is getattr(module, public_name), (name, public_name)
        assert not isinstance(value, ModuleType), (name, public_name)  # not shadowed by a submodule
        assert public_name in listed, (name, public_name)
