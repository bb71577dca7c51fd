"""A missing runtime dependency as one line: which package, and the command that installs it.

The command line catches a ``ModuleNotFoundError`` for a module that one of leg_pin's
dependencies provides and turns it into ``leg-pin SUB: error: ...`` (exit 2) naming the
distribution, the module it provides and ``python -m pip install "<requirement>"``, the
requirement as leg_pin's own metadata states it. Any other missing module is a bug and keeps
its traceback.
"""

from __future__ import annotations

#: Top-level import name -> (distribution on PyPI, extra of leg_pin that brings it, or None).
PROVIDERS: dict[str, tuple[str, str | None]] = {
    "pinocchio": ("pin", None),
    "numpy": ("numpy", None),
    "yourdfpy": ("yourdfpy", None),
    "meshcat": ("meshcat", None),
    "example_robot_data": ("example-robot-data", None),
    "yaml": ("pyyaml", None),
    "matplotlib": ("matplotlib", None),
    "pymoo": ("pymoo", None),
    "dask": ("dask", None),
    "distributed": ("distributed", None),
    "tqdm": ("tqdm", None),
    "mujoco": ("mujoco", None),
    "proxsuite": ("proxsuite", None),
    "pybullet": ("pybullet", "pybullet"),
    "pybullet_data": ("pybullet", "pybullet"),
    "pydrake": ("drake", "drake"),
}


def _requirement(distribution: str) -> str:
    """leg_pin's requirement for ``distribution`` (e.g. ``pin>=4.1,<5``), or its bare name."""
    from importlib import metadata  # here, not at import: it costs every command ~0.1 s of start-up

    try:
        requires = metadata.requires("leg_pin") or []
    except metadata.PackageNotFoundError:
        requires = []
    for line in requires:
        spec = line.split(";")[0].strip()
        name = spec.split("[")[0]
        for stop in "<>=!~ ":
            name = name.split(stop)[0]
        if name.lower().replace("_", "-") == distribution.lower() and "extra ==" not in line:
            return spec.replace(" ", "")
    return distribution


def missing_dependency_message(exc: ModuleNotFoundError) -> str | None:
    """The one-line message for a missing dependency, or ``None`` if ``exc`` is not one.

    Args:
        exc: The import error (its ``name`` is the module that could not be found).

    Returns:
        ``"missing dependency: ..."`` naming the distribution and its install command, or ``None``
        when the missing module is not provided by one of leg_pin's dependencies.
    """
    top = (exc.name or "").split(".")[0]
    if top not in PROVIDERS:
        return None
    distribution, extra = PROVIDERS[top]
    requirement = f"leg_pin[{extra}]" if extra else _requirement(distribution)
    return (
        f"missing dependency: the Python package '{distribution}' (module {top}) is not installed; "
        f'install it with: python -m pip install "{requirement}"'
    )
