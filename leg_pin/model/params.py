"""The leg's parameters: one validated source of truth, loaded from a YAML file.

The packaged file ``leg_pin/data/hybrid_leg.yaml`` holds the paper's values and the assumed
ones, each with its meaning. Everything else (the URDF, the analytic model) is derived from a
:class:`LegParameters` instance, so a study that varies a parameter varies it everywhere.

Lengths are in metres, masses in kilograms, inertias in kg m^2, pressures in Pa (every key ends in
its unit). The file gives angles in degrees (keys ending in ``_deg``); the dataclasses hold radians.
The file's keys, units and per-value checks are defined once, in :mod:`leg_pin.model.schema`: the
reader here (:func:`load_parameters`, :func:`parameters_from_dict`), the writer
(:func:`parameters_yaml`, re-exported from there) and the design variables follow it. The sections'
dataclasses (:class:`Geometry`, :class:`Limits`, :class:`Inertia`, ...) are defined below the
schema, in the private ``_parameter_sections``, and re-exported here. The optional ``hydraulics``
section holds the actuator's numbers (:class:`Hydraulics`: a
:class:`~leg_pin.hydraulics.spec.CylinderSpec` and a :class:`~leg_pin.hydraulics.spec.ValveSpec`); a
file without it gets their defaults.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from .._util.text import short_repr
from .._util.yaml import load_strict_yaml, parse_strict_yaml
from ..errors import ParameterError, ParameterFileError
from ._parameter_sections import (  # re-exported too
    AxialBody,
    FrameBody,
    Geometry,
    Hydraulics,
    Inertia,
    Limits,
)
from ._validate import FRAME_COM_MARGIN_M as FRAME_COM_MARGIN_M  # re-exported
from ._validate import check_parameters
from .schema import (
    BODIES,
    GEOMETRY,
    HYDRAULIC_SPECS,
    HYDRAULICS,
    LIMITS,
    OPTIONAL_TOP_KEYS,
    TOP,
    TOP_KEYS,
    _check_keys,
    build_spec,
    read_section,
    replace_key,
    replace_paths,
    sections,
)
from .schema import parameters_dict as parameters_dict  # the writer, re-exported
from .schema import parameters_yaml as parameters_yaml

DEFAULT_PARAMETERS_FILE = "hybrid_leg.yaml"


@dataclass(frozen=True)
class LegParameters:
    """All parameters of one hybrid leg.

    Attributes:
        geometry: Link lengths and fixed angles.
        limits: Joint-space limits.
        inertia: Inertial data per body type.
        gravity: Magnitude of gravity, acting along -Z [m/s^2].
        nominal_height: Stance foot point is (0, 0, -nominal_height) in the hip frame [m].
        hydraulics: The hydraulic actuator of each cylinder (cylinder and servo valve; default:
            the project's, :class:`Hydraulics`'s defaults).
    """

    geometry: Geometry
    limits: Limits
    inertia: Inertia
    gravity: float
    nominal_height: float
    hydraulics: Hydraulics = field(default_factory=Hydraulics)

    def replace(self, **changes: Any) -> LegParameters:
        """Copy with fields changed at any depth (``section__field``), then re-validated.

        Example:
            ``params.replace(geometry__l7=0.12, nominal_height=0.75, inertia__foot__mass=0.9)``,
            ``params.replace(hydraulics__cylinder__bore_m=0.036)``.

        Args:
            **changes: Field path (parts joined by ``__``) -> new value (numbers in SI units and
                radians, as the dataclasses hold them).

        Returns:
            The new, validated parameters.

        Raises:
            ParameterError: An unknown field (named, with the known ones), a value of the wrong
                type, or parameters that fail :func:`validate`.
        """
        new = replace_paths(self, changes)
        validate(new)
        return new

    def with_mass_scale(self, factor: float) -> LegParameters:
        """Copy with every mass and inertia multiplied by ``factor``.

        The geometry, limits and hydraulics (no value in kg or kg m^2) are unchanged.

        Args:
            factor: Scale of every mass and inertia [-], finite and > 0.

        Returns:
            The scaled, validated parameters.

        Raises:
            ParameterError: ``factor`` is not a finite positive number, or a scaled mass or inertia
                is no longer a finite positive float (e.g. ``1e308`` overflows).
        """
        if (
            isinstance(factor, bool)
            or not isinstance(factor, numbers.Real)
            or not (math.isfinite(factor) and factor > 0.0)
        ):
            raise ParameterError(
                f"mass scale factor must be finite and > 0, got {short_repr(factor)}"
            )

        changes: dict[str, Any] = {}
        for section, fields in sections():
            node: Any = self
            for part in filter(None, section.split(".")):
                node = getattr(node, part)
            for f in fields:
                if f.unit in ("kg", "kg m^2"):
                    value = getattr(node, f.name)
                    scaled = tuple(v * factor for v in value) if f.size == 3 else value * factor
                    changes[replace_key(section, f)] = scaled
        new = replace_paths(self, changes)
        validate(new, f"mass scale factor {factor!r}")
        return new


# --------------------------------------------------------------------------------------------
# Reading (the keys, units and per-value checks are the schema's: :mod:`leg_pin.model.schema`)


def parameters_from_dict(raw: Any, source: str = "parameters") -> LegParameters:
    """Build and validate :class:`LegParameters` from the YAML file's structure.

    Args:
        raw: Mapping as read from the YAML file (keys with units: lengths in m, angles in deg,
            masses in kg, inertias in kg m^2, gravity in m/s^2, the hydraulics' in SI units). The
            ``hydraulics`` section may be left out (its defaults then).
        source: Name used in error messages (e.g. the file path).

    Returns:
        The validated parameters (SI units, radians).

    Raises:
        ParameterError: Missing or unknown key, non-numeric, non-finite or non-physical value
            (a hydraulic one: ``<source>: hydraulics.<cylinder|valve>: <key> = <value> breaks the
            limit <limit>``).
    """
    _check_keys(source, raw, set(TOP_KEYS), OPTIONAL_TOP_KEYS)
    geometry = Geometry(**read_section(source, "geometry", raw["geometry"], GEOMETRY))
    limits = Limits(**read_section(source, "limits", raw["limits"], LIMITS))
    _check_keys(f"{source}: inertia", raw["inertia"], set(BODIES))
    bodies: dict[str, Any] = {
        body: (FrameBody if body == "leg_frame" else AxialBody)(
            **read_section(source, f"inertia.{body}", raw["inertia"][body], fields)
        )
        for body, fields in BODIES.items()
    }
    top = read_section(source, "", raw, TOP)
    params = LegParameters(
        geometry=geometry,
        limits=limits,
        inertia=Inertia(**bodies),
        hydraulics=_read_hydraulics(source, raw),
        **top,
    )
    validate(params, source)
    return params


def _read_hydraulics(source: str, raw: dict[str, Any]) -> Hydraulics:
    """The file's ``hydraulics`` section: the defaults when absent, else exactly its keys.

    Args:
        source: Name used in error messages (e.g. the file path).
        raw: The whole file's mapping.

    Raises:
        ParameterError: A missing or unknown key, a non-number, or a value the cylinder or the
            valve refuses (named with the limit it breaks).
    """
    if "hydraulics" not in raw:
        return Hydraulics()
    section = raw["hydraulics"]
    _check_keys(f"{source}: hydraulics", section, set(HYDRAULICS))
    specs = {
        name: build_spec(
            HYDRAULIC_SPECS[name],
            read_section(source, f"hydraulics.{name}", section[name], fields),
            f"{source}: hydraulics.{name}",
        )
        for name, fields in HYDRAULICS.items()
    }
    return Hydraulics(**specs)


def validate(params: LegParameters, source: str = "parameters") -> None:
    """Check that the parameters describe a physical, assemblable leg.

    Args:
        params: The parameters to check.
        source: Name used in error messages (e.g. the file path).

    Raises:
        ParameterError: naming the offending parameter, its value and the violated limit.
    """
    if not isinstance(params, LegParameters):
        raise ParameterError(f"{source} = {short_repr(params)}: expected LegParameters")
    check_parameters(params, source)


def load_parameters(path: str | Path | None = None) -> LegParameters:
    """Load and validate the leg's parameters.

    Args:
        path: YAML file; ``None`` loads the packaged defaults (the paper's values plus the
            project's assumed ones).

    Raises:
        ParameterFileError: The file is missing, unreadable, larger than 256 KiB, binary or not
            UTF-8, or not valid strict YAML (anchors, aliases, merge keys, duplicate keys and
            nesting deeper than 16 levels are refused); one line naming the file and the problem.
        ParameterError: A missing or unknown key, or a value that fails validation (named).
    """
    if path is None:
        text = (
            resources.files("leg_pin")
            .joinpath("data")
            .joinpath(DEFAULT_PARAMETERS_FILE)
            .read_text()
        )
        raw = parse_strict_yaml(text, DEFAULT_PARAMETERS_FILE, ParameterFileError)
        return parameters_from_dict(raw, DEFAULT_PARAMETERS_FILE)
    raw = load_strict_yaml(path, "parameter file", ParameterFileError)
    return parameters_from_dict(raw, str(path))


def default_parameters() -> LegParameters:
    """The packaged defaults (cached: the dataclasses are immutable).

    Returns:
        The paper's leg (its values plus the project's assumed ones), SI units and radians.
    """
    global _DEFAULT
    if _DEFAULT is None:
        _DEFAULT = load_parameters()
    return _DEFAULT


def resolve_parameters(params: LegParameters | None) -> LegParameters:
    """``params``, or the packaged defaults when ``None``.

    The one home of every function's default.

    Args:
        params: The leg's parameters, or ``None`` for :func:`default_parameters`.

    Returns:
        The parameters to use.
    """
    return default_parameters() if params is None else params


_DEFAULT: LegParameters | None = None
