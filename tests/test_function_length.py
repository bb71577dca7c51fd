"""No function or method of leg_pin is longer than 80 lines (a rule taken from kevinzakka/mink).

A function's length runs from its ``def`` line to the last line of its body, docstring included
(decorators not counted); nested functions are counted on their own and inside their parent.
"""

from __future__ import annotations

import ast
from pathlib import Path

from helpers import REPO

#: Longest function allowed [lines].
MAX_LINES = 80


def function_lengths(path: Path) -> list[tuple[str, int, int]]:
    """(qualified name, ``def`` line, length in lines) of every function and method in ``path``."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found: list[tuple[str, int, int]] = []

    def visit(node: ast.AST, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                name = f"{prefix}{child.name}"
                assert child.end_lineno is not None
                found.append((name, child.lineno, child.end_lineno - child.lineno + 1))
                visit(child, f"{name}.")
            elif isinstance(child, ast.ClassDef):
                visit(child, f"{prefix}{child.name}.")
            else:
                visit(child, prefix)

    visit(tree, "")
    return found


def long_functions(base: Path = REPO, limit: int = MAX_LINES) -> list[str]:
    """``file:line name (N lines)`` for every function of ``base/leg_pin`` over ``limit`` lines."""
    offenders = []
    for path in sorted((base / "leg_pin").rglob("*.py")):
        for name, line, length in function_lengths(path):
            if length > limit:
                offenders.append(f"{path.relative_to(base)}:{line} {name} ({length} lines)")
    return offenders


def test_no_function_is_longer_than_80_lines():
    offenders = long_functions()
    assert offenders == [], (
        f"functions longer than {MAX_LINES} lines (def line to last line, docstring included); "
        "extract helpers for coherent steps:\n" + "\n".join(offenders)
    )


def test_the_scan_reads_the_whole_package():
    paths = sorted((REPO / "leg_pin").rglob("*.py"))
    assert len(paths) > 50
    names = {name for path in paths for name, _, _ in function_lengths(path)}
    assert {"leg_clearance", "trot_motion", "Recording.write_html"} <= names


def test_the_length_counts_def_to_last_line_with_methods_and_nested_functions(tmp_path):
    module = tmp_path / "leg_pin" / "m.py"
    module.parent.mkdir()
    lines = ["@decorator", "def fits():", '    """Doc."""']  # def to last line: 80 lines
    lines += [f"    x{k} = {k}" for k in range(78)] + ["", ""]
    lines += ["class C:", "    def method(self):", '        """Doc."""']  # 81 lines, line 85
    lines += [f"        x{k} = {k}" for k in range(78)] + ["        return x0", "", ""]
    lines += ["async def outer():", "    def inner():", "        pass"]  # 82 lines, line 168
    lines += ["    pass"] * 79
    module.write_text("\n".join(lines) + "\n", encoding="utf-8")
    lengths = {name: length for name, _, length in function_lengths(module)}
    assert lengths == {"fits": 80, "C.method": 81, "outer": 82, "outer.inner": 2}
    assert long_functions(tmp_path) == [
        "leg_pin/m.py:85 C.method (81 lines)",
        "leg_pin/m.py:168 outer (82 lines)",
    ]
