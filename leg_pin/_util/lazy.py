"""Lazy re-exports for package ``__init__`` modules.

A package lists its public names and the submodule defining each; a name is imported on first
use, so importing a light submodule (e.g. the figure renderer) does not load Pinocchio. Type
checkers see the same names through the ``TYPE_CHECKING`` imports next to each table.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any


def lazy_exports(
    package: str, exports: dict[str, str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """Module-level ``__getattr__`` and ``__dir__`` resolving ``exports`` on first use.

    Args:
        package: The package's ``__name__``.
        exports: Public name -> submodule (relative to the package) that defines it.

    Returns:
        The ``(__getattr__, __dir__)`` pair to assign in the package's namespace.
    """
    module = importlib.import_module(package)

    def __getattr__(name: str) -> Any:
        if name in exports:
            value = getattr(importlib.import_module(f".{exports[name]}", package), name)
            setattr(module, name, value)
            return value
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__() -> list[str]:
        return sorted(set(vars(module)) | set(exports))

    return __getattr__, __dir__
