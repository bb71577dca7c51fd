"""The design package's short public surface: every name of ``__all__`` resolves lazily to its defining module."""

from __future__ import annotations

import subprocess
import sys

import leg_pin.design as design


def test_every_public_name_resolves_to_its_module():
    for name in design.__all__:
        obj = getattr(design, name)
        assert obj.__module__ == f"leg_pin.design.{design._EXPORTS[name]}", name
    assert set(design.__all__) == set(design._EXPORTS) and set(design.__all__) <= set(dir(design))


def test_a_public_name_is_never_shadowed_by_a_submodule():
    """Importing every submodule first (as the command line does) leaves the public names the functions."""
    code = (
        "import importlib, pkgutil, leg_pin.design as d\n"
        "for m in pkgutil.iter_modules(d.__path__): importlib.import_module('leg_pin.design.' + m.name)\n"
        "from leg_pin.design import optimise, evaluate_design, load_problem\n"
        "print(all(callable(f) and not hasattr(f, '__path__') and f.__module__ != f.__name__ for f in "
        "(optimise, evaluate_design, load_problem)), type(optimise).__name__)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=True)
    assert out.stdout.split() == ["True", "function"], out.stdout


def test_importing_the_package_imports_no_optimiser():
    """The package is cheap to import: pymoo and Dask come with the optimiser and the back-ends only."""
    code = "import sys, leg_pin.design; print(sorted(m for m in ('pymoo', 'distributed') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=True)
    assert out.stdout.strip() == "[]"
