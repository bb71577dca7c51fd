"""One name per concept: no public top-level function or class name is defined in two modules of
leg_pin.

A name defined (``def`` or ``class`` at module level, not imported) in two modules means two things
to a reader, to a search and to the API reference: ``LegDynamics`` was both the Pinocchio dynamics
class and the controller's affine cylinder forces, ``check_output_path`` both the viewer's weaker
copy of :func:`leg_pin._util.atomic.check_output_writable` and the gait CSV's wrapper of it. The
scan reads the source (nothing is imported): every module of the package, private ones included,
since a private module's public names are what its siblings import. Several definitions of a name in
one module (``typing.overload``) are one definition. A re-export (``from .x import name``) is not a
definition.

Only the exemptions below may repeat, each with its reason: :data:`PROTOCOL` for names a protocol
fixes, :data:`PENDING` for known duplicates that still need their decision carried out.
"""

from __future__ import annotations

import ast
from collections import defaultdict
from collections.abc import Iterator
from pathlib import Path

from helpers import REPO

from leg_pin.cli.commands import COMMANDS

PACKAGE = REPO / "leg_pin"


def module_name(path: Path) -> str:
    """``leg_pin/a/b.py`` -> ``leg_pin.a.b``; a package's ``__init__.py`` -> the package."""
    parts = path.relative_to(REPO).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def top_level_definitions(
    body: list[ast.stmt],
) -> Iterator[ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef]:
    """The def and class statements of a module body, also under a module-level if/try/with (never
    inside a def)."""
    for node in body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            yield node
        elif isinstance(node, (ast.If, ast.Try, ast.With)):
            for field in ("body", "orelse", "finalbody"):
                yield from top_level_definitions(getattr(node, field, []))
            for handler in getattr(node, "handlers", []):
                yield from top_level_definitions(handler.body)


def runs_as_a_program(tree: ast.Module) -> bool:
    """Whether the module has an ``if __name__ == "__main__":`` block."""
    for node in tree.body:
        if isinstance(node, ast.If) and isinstance(node.test, ast.Compare):
            names = [node.test.left, *node.test.comparators]
            if {ast.unparse(n) for n in names} == {"__name__", "'__main__'"}:
                return True
    return False


def scan() -> tuple[dict[str, set[str]], set[str]]:
    """(public name -> modules defining it at top level, modules that run as programs)."""
    defined: dict[str, set[str]] = defaultdict(set)
    programs = set()
    for path in sorted(PACKAGE.rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        module = module_name(path)
        if runs_as_a_program(tree):
            programs.add(module)
        for node in top_level_definitions(tree.body):
            if not node.name.startswith("_"):
                defined[node.name].add(module)
    return dict(defined), programs


DEFINED, PROGRAMS = scan()

#: The subcommand modules of ``leg-pin`` (:data:`leg_pin.cli.commands.COMMANDS`).
COMMAND_MODULES = frozenset(module for module, _ in COMMANDS.values())

#: Names a protocol fixes: name -> the modules that may each define it (any other module counts).
PROTOCOL: dict[str, frozenset[str]] = {
    # The subcommand plugin protocol (leg_pin/cli/commands.py): every subcommand module defines
    # add_arguments(parser) and run(args) -> int, and the command line imports the one module named
    # in COMMANDS and calls both by these names. (leg_pin.bench.run, not a subcommand, still
    # counts.)
    "add_arguments": COMMAND_MODULES,
    "run": COMMAND_MODULES,
    # A program's entry point: main(argv) -> exit code in each module run with `python -m` (its
    # `if __name__ == "__main__":` block calls it), and leg_pin.cli.main behind the `leg-pin`
    # script.
    "main": frozenset(PROGRAMS | {"leg_pin.cli"}),
}

#: Known duplicates whose decision is made but not yet carried out (their modules belong to another
#: change): name -> (the modules defining it, the decision). Remove an entry with its fix; the test
#: fails while an entry is no longer duplicated exactly so, so the list cannot go stale.
PENDING: dict[str, tuple[frozenset[str], str]] = {}


def duplicates() -> dict[str, set[str]]:
    """Name -> its defining modules, for every name defined in two or more modules outside its
    protocol."""
    out = {}
    for name, modules in DEFINED.items():
        counted = modules - PROTOCOL.get(name, frozenset())
        if len(counted) > 1:
            out[name] = counted
    return out


def test_the_scan_reads_the_whole_package():
    assert len({m for modules in DEFINED.values() for m in modules}) > 100
    assert DEFINED["LegDynamics"] == {
        "leg_pin.dynamics.pinocchio.leg_dynamics"
    }  # the Pinocchio class only
    assert DEFINED["AffineCylinderForces"] == {"leg_pin.control.leg_maps"}
    assert DEFINED["load_pinocchio"] == {
        "leg_pin.loaders.pinocchio"
    }  # its typing.overload stubs are one
    assert "leg_pin.viewer._server" in PROGRAMS and "leg_pin.cli.walk" not in PROGRAMS


def test_no_public_name_is_defined_twice():
    found = {name: modules for name, modules in duplicates().items() if name not in PENDING}
    assert found == {}, (
        "public names defined in more than one module of leg_pin (rename, merge or delete one; "
        f"or, for a protocol, add it to PROTOCOL with the reason): {found}"
    )


def test_pending_duplicates_are_still_exactly_those_listed():
    """A fixed entry is removed from PENDING; a third module defining the name is not let
    through."""
    found = duplicates()
    for name, (modules, decision) in PENDING.items():
        assert decision
        assert found.get(name) == modules, (
            f"{name}: PENDING lists {sorted(modules)}, the package has {found.get(name)}"
        )


def test_every_subcommand_module_keeps_the_protocol():
    """The exemption of add_arguments and run is the plugin protocol: every subcommand module has
    both."""
    for name in ("add_arguments", "run"):
        assert COMMAND_MODULES <= DEFINED[name], sorted(COMMAND_MODULES - DEFINED[name])
    assert DEFINED["run"] - COMMAND_MODULES == {
        "leg_pin.bench"
    }  # the benchmark's run is a function, once
