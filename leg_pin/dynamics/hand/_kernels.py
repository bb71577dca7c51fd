"""The flat formulas of :mod:`._formulas` compiled with numba (private helper, imported lazily).

Importing this module imports numba (a few tenths of a second); :mod:`.compiled` imports it on
the first use of a compiled path only, so the rest of the package never pays for it.

Every function of :mod:`._formulas` is compiled from a copy whose globals name the compiled
versions of its siblings (the file's own functions stay plain Python, for numpy). The copies keep
their code object, so numba's cache files (``cache=True``: the package's ``__pycache__``, or
numba's user-wide cache folder when that is read-only) are keyed on ``_formulas.py``'s content,
the only source of the compiled code: every constant from elsewhere reaches it as an argument
(with neither folder writable, the functions compile in each process). ``error_model="numpy"``: a
division by zero gives inf or NaN, as in numpy, instead of raising (the loops flag such samples).
No fast-math: the compiled arithmetic rounds as numpy's does.
"""

from __future__ import annotations

import functools
import types
from typing import Any

from numba import njit

from . import _formulas


@functools.lru_cache(maxsize=1)
def kernels() -> Any:
    """The compiled functions of :mod:`._formulas` (a namespace; ``affine_loop``, ``forward_loop``).

    Each compiles on its first call, or loads from numba's cache.
    """
    names = [
        name
        for name, value in vars(_formulas).items()
        if isinstance(value, types.FunctionType) and value.__module__ == _formulas.__name__
    ]
    namespace = dict(vars(_formulas))
    for name in names:
        plain = getattr(_formulas, name)
        copy = types.FunctionType(plain.__code__, namespace, name, plain.__defaults__)
        copy.__qualname__, copy.__doc__ = plain.__qualname__, plain.__doc__
        namespace[name] = _jit(copy, name.endswith("_loop"))
    return types.SimpleNamespace(**{name: namespace[name] for name in names})


def _jit(function: types.FunctionType, entry: bool) -> Any:
    """``function`` compiled lazily, cached on disk where numba finds a writable folder.

    Only an entry point (``entry``) gets the wrappers that let Python call it: the other
    functions are called from compiled code only, and skipping their wrappers saves compile time.
    """
    jit: Any = njit  # its options below are numba's, beyond its type stubs
    options = {"error_model": "numpy", "no_cpython_wrapper": not entry, "no_cfunc_wrapper": True}
    try:
        return jit(cache=True, **options)(function)
    except RuntimeError:  # numba found no writable cache folder: compile in each process
        return jit(cache=False, **options)(function)
