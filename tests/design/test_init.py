"""The design package's short public surface: never shadowed by a submodule, cheap to import.

That its names agree and resolve to their modules is tests/test_exports.py's (every package).
"""

from __future__ import annotations

import subprocess
import sys


def test_a_public_name_is_never_shadowed_by_a_submodule():
    """Importing every submodule first (as the command line does) leaves the public names the
    functions."""
    code = (
        "import importlib, pkgutil, leg_pin.design as d\n"
        "for m in pkgutil.iter_modules(d.__path__): "
        "importlib.import_module('leg_pin.design.' + m.name)\n"
        "from leg_pin.design import optimise, evaluate_design, load_problem\n"
        "print(all(callable(f) and not hasattr(f, '__path__') and f.__module__ != f.__name__ "
        "for f in (optimise, evaluate_design, load_problem)), type(optimise).__name__)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=True
    )
    assert out.stdout.split() == ["True", "function"], out.stdout


def test_importing_the_package_imports_no_optimiser():
    """The package is cheap to import: pymoo and Dask come with the optimiser and the back-ends
    only."""
    code = (
        "import sys, leg_pin.design; "
        "print(sorted(m for m in ('pymoo', 'distributed') if m in sys.modules))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=True
    )
    assert out.stdout.strip() == "[]"
