"""The parameter file's schema, defined once: each file key, its dataclass field, unit and check.

The reader (:func:`leg_pin.model.params.parameters_from_dict`), the writer (:func:`parameters_dict`,
:func:`parameters_yaml`), the per-value checks of :func:`leg_pin.model.params.validate` and the
design variables (:data:`DESIGN_VARIABLES`, read by :mod:`leg_pin.design.problem`) all
walk these tables; a key added here is read, written, checked and (if flagged) designable.

A file key ends in its unit (``_m``, ``_deg``, ``_kg``, ``_kg_m2``, ``_m_s2``, ``_pa``, ``_m3``,
...); the dataclasses hold SI units and radians, so only ``deg`` keys are converted (degrees in the
file). The optional ``hydraulics`` section (:data:`HYDRAULICS`) holds the fields of
:class:`~leg_pin.hydraulics.spec.CylinderSpec` and :class:`~leg_pin.hydraulics.spec.ValveSpec` under
their own names, which already end in their units; those dataclasses check their own limits.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from .._util.text import short_repr, shorten
from ..errors import HydraulicsError, ParameterError
from ..hydraulics.spec import CylinderSpec, ValveSpec
from ._parameter_sections import LegParametersLike

#: The check of a value (beyond a finite number): ``POSITIVE`` = finite and > 0; ``FINITE``: only
#: finite here (its limits are checked elsewhere: ``validate``, or the hydraulic dataclasses).
POSITIVE = "> 0"
FINITE = "finite"


@dataclass(frozen=True)
class Field:
    """One value of the parameter file.

    Attributes:
        key: The file key, its unit as suffix (``"theta3_deg"``).
        name: The dataclass field (``"theta3"``), held in SI units and radians.
        unit: The file's unit (``"m"``, ``"deg"``, ``"kg"``, ``"kg m^2"``, ``"m/s^2"``, ``"Pa"``,
            ``"m^3"``, ...; ``"1"``: a ratio).
        check: :data:`POSITIVE` or :data:`FINITE` (cross-field checks are in ``validate``).
        size: 1 for a number, 3 for a list of three numbers.
        design: Offered as a design variable (geometry, stance height, cylinder sizes the
            optimiser may vary).
    """

    key: str
    name: str
    unit: str
    check: str = POSITIVE
    size: int = 1
    design: bool = False

    @property
    def degrees(self) -> bool:
        """True if the file holds degrees (the dataclass radians)."""
        return self.unit == "deg"

    def to_file(self, value: float) -> float:
        """A held value (SI, rad) in the file's unit (m, deg, ...)."""
        return math.degrees(value) if self.degrees else float(value)

    def from_file(self, value: float) -> float:
        """A file value (m, deg, ...) in the held unit (SI, rad)."""
        return math.radians(value) if self.degrees else float(value)


def _geometry(
    key: str, name: str, unit: str = "m", check: str = POSITIVE, design: bool = True
) -> Field:
    return Field(key, name, unit, check, design=design)


#: ``geometry:`` (the pantograph side l is no design variable: it scales the whole leg).
GEOMETRY = (
    _geometry("l_m", "l", design=False),
    _geometry("l1_m", "l1"),
    _geometry("l5_m", "l5"),
    _geometry("l3_m", "l3"),
    _geometry("l6_m", "l6"),
    _geometry("theta3_deg", "theta3", "deg", FINITE),
    _geometry("gamma_deg", "gamma", "deg", FINITE),
    _geometry("gamma_prime_deg", "gamma_prime", "deg", FINITE),
    _geometry("l7_m", "l7"),
    _geometry("l9_m", "l9"),
    _geometry("l10_m", "l10"),
    _geometry("x_m_m", "x_m", check=FINITE),
)
#: ``limits:`` (their order is checked in ``validate``).
LIMITS = (
    Field("theta_min_deg", "theta_min", "deg", FINITE),
    Field("theta_max_deg", "theta_max", "deg", FINITE),
    Field("phi_min_deg", "phi_min", "deg", FINITE),
    Field("phi_max_deg", "phi_max", "deg", FINITE),
    Field("stroke_min_m", "stroke_min", "m"),
    Field("stroke_max_m", "stroke_max", "m", FINITE),
)
_MASS = Field("mass_kg", "mass", "kg")
_AXIAL_INERTIA = (Field("i_axial_kg_m2", "i_axial", "kg m^2"), Field("i_t_kg_m2", "i_t", "kg m^2"))
#: An axisymmetric body whose centre of mass a parameter places (barrel, piston rod, crank) ...
AXIAL_WITH_COM = (_MASS, Field("com_m", "com", "m"), *_AXIAL_INERTIA)
#: ... and one whose centre of mass the design fixes (at G, a mid-point, I).
AXIAL = (_MASS, *_AXIAL_INERTIA)
#: The leg frame, in hip axes.
FRAME = (
    _MASS,
    Field("com_xyz_m", "com_xyz", "m", FINITE, size=3),
    Field("inertia_diag_kg_m2", "inertia_diag", "kg m^2", size=3),
)
#: ``inertia:`` body -> its fields, in the file's (and the dataclass's) order.
BODIES: dict[str, tuple[Field, ...]] = {
    "barrel": AXIAL_WITH_COM,
    "piston_rod": AXIAL_WITH_COM,
    "crank": AXIAL_WITH_COM,
    "cross_rod": AXIAL,
    "end_rod": AXIAL,
    "foot": AXIAL,
    "collar": AXIAL,
    "leg_frame": FRAME,
}
#: Top-level values.
TOP = (
    Field("gravity_m_s2", "gravity", "m/s^2"),
    Field("nominal_height_m", "nominal_height", "m", design=True),
)


def _spec(key: str, unit: str, design: bool = False) -> Field:
    """A hydraulic number: its file key is its dataclass field; its limits are the spec's own."""
    return Field(key, key, unit, FINITE, design=design)


#: ``hydraulics.cylinder:`` the fields of :class:`~leg_pin.hydraulics.spec.CylinderSpec`, in its
#: order (bore, rod and supply pressure are design variables: the cylinder a design sizes).
CYLINDER = (
    _spec("bore_m", "m", design=True),
    _spec("rod_m", "m", design=True),
    _spec("supply_pa", "Pa", design=True),
    _spec("return_pa", "Pa"),
    _spec("dead_volume_cap_m3", "m^3"),
    _spec("dead_volume_annulus_m3", "m^3"),
    _spec("line_volume_m3", "m^3"),
    _spec("oil_bulk_modulus_pa", "Pa"),
    _spec("line_bulk_modulus_pa", "Pa"),
    _spec("coulomb_friction_n", "N"),
    _spec("viscous_friction_n_s_m", "N s/m"),
    _spec("friction_speed_m_s", "m/s"),
    _spec("piston_leakage_m3_s_pa", "m^3/(s Pa)"),
    _spec("cavitation_pa", "Pa"),
    _spec("relief_pa", "Pa"),
)
#: ``hydraulics.valve:`` the fields of :class:`~leg_pin.hydraulics.spec.ValveSpec`, in its order.
VALVE = (
    _spec("rated_flow_m3_s", "m^3/s"),
    _spec("rated_drop_pa", "Pa"),
    _spec("bandwidth_hz", "Hz"),
    _spec("damping_ratio", "1"),
    _spec("leakage_m3_s_pa", "m^3/(s Pa)"),
    _spec("laminar_drop_pa", "Pa"),
)
#: ``hydraulics:`` subsection -> its fields (the file's and the dataclass's order).
HYDRAULICS: dict[str, tuple[Field, ...]] = {"cylinder": CYLINDER, "valve": VALVE}
#: The dataclass of each ``hydraulics`` subsection (each checks its own limits on creation).
HYDRAULIC_SPECS: dict[str, type[Any]] = {"cylinder": CylinderSpec, "valve": ValveSpec}
_SPEC_TYPES = tuple(HYDRAULIC_SPECS.values())
#: Top-level keys of the file ...
TOP_KEYS = ("geometry", "limits", "inertia", *(f.key for f in TOP), "hydraulics")
#: ... of which these may be left out (the dataclass defaults then: a file written before the
#: section existed still loads).
OPTIONAL_TOP_KEYS = ("hydraulics",)


def replace_key(section: str, field: Field) -> str:
    """The :meth:`~leg_pin.model.params.LegParameters.replace` keyword of a field.

    For example ``geometry__l3``.
    """
    return f"{section.replace('.', '__')}__{field.name}" if section else field.name


def sections() -> list[tuple[str, tuple[Field, ...]]]:
    """Every section of numbers as (dotted path, fields).

    The paths are ``geometry``, ``limits``, ``inertia.<body>``, ``""``, ``hydraulics.cylinder``,
    ``hydraulics.valve``.
    """
    return [
        ("geometry", GEOMETRY),
        ("limits", LIMITS),
        *((f"inertia.{b}", fs) for b, fs in BODIES.items()),
        ("", TOP),
        *((f"hydraulics.{name}", fs) for name, fs in HYDRAULICS.items()),
    ]


@dataclass(frozen=True)
class DesignField:
    """A parameter a design may vary (see :data:`DESIGN_VARIABLES`).

    Attributes:
        name: Its name in a design problem file, ``"<section>.<key>"`` or a top-level key.
        field: The schema field (unit, conversion).
        replace_key: Its :meth:`~leg_pin.model.params.LegParameters.replace` keyword
            (``geometry__l3``).
    """

    name: str
    field: Field
    replace_key: str

    def value_of(self, params: LegParametersLike) -> float:
        """This parameter's value in ``params``, in the file's unit (m, deg)."""
        node: Any = params
        for part in self.replace_key.split("__"):
            node = getattr(node, part)
        return self.field.to_file(node)


#: Design variable name -> its field, in the file's order (the geometry but l, the stance height,
#: and the cylinder's bore, rod and supply pressure: ``hydraulics.cylinder.bore_m``, ...).
DESIGN_VARIABLES: dict[str, DesignField] = {
    (name := f"{section}.{f.key}" if section else f.key): DesignField(
        name, f, replace_key(section, f)
    )
    for section, fields in (("geometry", GEOMETRY), ("", TOP), ("hydraulics.cylinder", CYLINDER))
    for f in fields
    if f.design
}


# --------------------------------------------------------------------------------------------
# Value readers (shared with the quadruped's parameter file)

#: Most unknown or missing keys one message lists (the rest are counted).
MAX_KEYS_LISTED = 5


def _key_list(keys: list[Any]) -> str:
    """At most :data:`MAX_KEYS_LISTED` key names, each shortened, and how many more there are."""
    shown = ", ".join(shorten(str(k), 40) for k in keys[:MAX_KEYS_LISTED])
    return shown + (
        f" and {len(keys) - MAX_KEYS_LISTED} more" if len(keys) > MAX_KEYS_LISTED else ""
    )


def _check_keys(where: str, mapping: Any, expected: set[str], optional: Iterable[str] = ()) -> None:
    """Raise :class:`ParameterError` unless ``mapping`` is a mapping.

    Its keys must be exactly the ``expected`` keys; those also in ``optional`` may be absent.
    """
    if not isinstance(mapping, dict):
        raise ParameterError(f"{where}: expected a mapping, got {type(mapping).__name__}")
    missing = sorted(expected - set(optional) - set(mapping))
    unknown = sorted(set(mapping) - expected, key=str)
    if missing:
        raise ParameterError(f"{where}: missing key(s) {_key_list(missing)}")
    if unknown:
        raise ParameterError(f"{where}: unknown key(s) {_key_list(unknown)}")


def _number(where: str, value: Any) -> float:
    """``value`` as a finite float, or :class:`ParameterError`.

    The error names ``where`` and the (shortened) value.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ParameterError(f"{where} = {short_repr(value)}: expected a number")
    try:
        number = float(value)
    except OverflowError:  # an integer beyond the float range
        raise ParameterError(
            f"{where} = {short_repr(value)}: "
            f"beyond the range of a float (|x| < {1.7976931348623157e308:g})"
        ) from None
    if not math.isfinite(number):
        raise ParameterError(f"{where} = {number!r}: must be finite")
    return number


def _triple(where: str, value: Any) -> tuple[float, float, float]:
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise ParameterError(f"{where} = {short_repr(value)}: expected a list of 3 numbers")
    return (
        _number(f"{where}[0]", value[0]),
        _number(f"{where}[1]", value[1]),
        _number(f"{where}[2]", value[2]),
    )


def _positive(where: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0.0):
        raise ParameterError(f"{where} = {value!r}: must be finite and > 0")


def read_section(source: str, section: str, raw: Any, fields: tuple[Field, ...]) -> dict[str, Any]:
    """The dataclass fields of one file section, converted to SI units and radians.

    Args:
        source: Name used in error messages (e.g. the file path).
        section: The section's dotted path (``"geometry"``, ``"inertia.barrel"``; ``""``: the top
            level, whose sections are read on their own).
        raw: The section as read: a mapping with exactly the fields' keys (the top level: and
            its sections).
        fields: The section's schema.

    Returns:
        Dataclass field -> value (a float, or a tuple of 3 floats).

    Raises:
        ParameterError: A missing or unknown key, or a value that is not a finite number (named).
    """
    where, at = (
        (f"{source}: {section}", f"{source}: {section}.") if section else (source, f"{source}: ")
    )
    if section:
        _check_keys(where, raw, {f.key for f in fields})
    else:
        _check_keys(where, raw, set(TOP_KEYS), OPTIONAL_TOP_KEYS)
    out: dict[str, Any] = {}
    for f in fields:
        value = raw[f.key]
        out[f.name] = (
            _triple(f"{at}{f.key}", value)
            if f.size == 3
            else f.from_file(_number(f"{at}{f.key}", value))
        )
    return out


def build_spec(cls: type[Any], values: Mapping[str, float], where: str) -> Any:
    """A hydraulic dataclass (``CylinderSpec``, ``ValveSpec``) built from ``values``.

    Args:
        cls: The dataclass; it checks its own limits.
        values: Field -> value.
        where: What the messages start with (``"my.yaml: hydraulics.cylinder"``).

    Returns:
        ``cls(**values)``.

    Raises:
        ParameterError: The dataclass refuses a value: its one-line message (the value and the
            limit it breaks) after ``where``; or a bore so large that its square overflows the
            float range.
    """
    try:
        return cls(**values)
    except HydraulicsError as exc:
        raise ParameterError(f"{where}: {exc}") from None
    except OverflowError:  # only the cylinder's squares (bore^2, rod^2 < bore^2) can overflow
        raise ParameterError(
            f"{where}: bore_m = {short_repr(values.get('bore_m'))}: too large, the cylinder's "
            "areas overflow the float range"
        ) from None


def check_values(params: LegParametersLike, source: str) -> None:
    """Per-value checks of the schema (each :data:`POSITIVE` value finite and > 0), in file order.

    Args:
        params: The parameters (structure already checked: every value a finite number).
        source: Name used in error messages (e.g. the file path).

    Raises:
        ParameterError: naming the first value that breaks its check (by dataclass field, e.g.
            ``geometry.l``, ``inertia.leg_frame.inertia_diag[1]``).
    """
    for section, fields in sections():
        node: Any = params
        for part in filter(None, section.split(".")):
            node = getattr(node, part)
        for f in fields:
            value = getattr(node, f.name)
            if f.check != POSITIVE or value is None:
                continue
            where = f"{source}: {section}.{f.name}" if section else f"{source}: {f.name}"
            for i, v in enumerate(value) if f.size == 3 else [(None, value)]:
                _positive(where if i is None else f"{where}[{i}]", v)


def replace_paths(obj: Any, changes: Mapping[str, Any]) -> Any:
    """``dataclasses.replace`` along field paths (parts joined by ``__``), at any depth.

    The result is not validated.

    Args:
        obj: A dataclass tree (e.g. :class:`~leg_pin.model.params.LegParameters`).
        changes: Field path (``"geometry__l7"``, ``"inertia__foot__mass"``) -> new value.

    Returns:
        The changed copy.

    Raises:
        ParameterError: An unknown field (named, with the known ones), or a section given both
            whole and by field.
    """
    tree: dict[str, Any] = {}
    for key, value in changes.items():
        parts = key.split("__")
        node = tree
        for part in parts[:-1]:
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                raise ParameterError(
                    f"parameter {shorten('.'.join(parts))}: {part} is given both whole and by field"
                )
            node = child
        if isinstance(node.get(parts[-1]), dict):
            raise ParameterError(
                f"parameter {shorten('.'.join(parts))}: given both whole and by field"
            )
        node[parts[-1]] = value
    return _replace_fields(obj, tree, "")


def _replace_fields(obj: Any, changes: dict[str, Any], where: str) -> Any:
    """``dataclasses.replace`` applied along a tree of field names; leaves must be known fields."""
    names = [f.name for f in dataclasses.fields(obj)]
    updates: dict[str, Any] = {}
    for name, value in changes.items():
        path = f"{where}.{name}" if where else name
        if name not in names:
            raise ParameterError(
                f"unknown parameter {shorten(path)} (known here: {', '.join(names)})"
            )
        current = getattr(obj, name)
        if isinstance(value, dict):
            if not dataclasses.is_dataclass(current):
                raise ParameterError(
                    f"unknown parameter {shorten(path + '.' + next(iter(value)))}: "
                    f"{path} has no fields"
                )
            updates[name] = _replace_fields(current, value, path)
        else:
            updates[name] = value
    if isinstance(obj, _SPEC_TYPES):  # a hydraulic dataclass checks its own limits on creation
        return build_spec(type(obj), {**dataclasses.asdict(obj), **updates}, f"parameters: {where}")
    return dataclasses.replace(obj, **updates)


# --------------------------------------------------------------------------------------------
# Writer


def parameters_dict(
    params: LegParametersLike, exact: Mapping[str, float] | None = None
) -> dict[str, Any]:
    """The parameter file's structure of ``params`` (lengths in m, angles in deg), every schema key.

    Args:
        params: The leg.
        exact: File key -> value to write as given, for the keys of the geometry and limits
            sections and the top level (unique there), e.g. a design's angles in degrees, so that
            reading the file back gives bit-identical radians (``"theta3_deg"``,
            ``"nominal_height_m"``).

    Returns:
        The mapping :func:`leg_pin.model.params.parameters_from_dict` reads back to ``params``.
    """
    exact = exact or {}
    out: dict[str, Any] = {}
    for section, fields in sections():
        node: Any = params
        for part in filter(None, section.split(".")):
            node = getattr(node, part)
        target = out
        for part in filter(None, section.split(".")):
            target = target.setdefault(part, {})
        for f in fields:
            value = getattr(node, f.name)
            if f.size == 3:
                target[f.key] = [float(v) for v in value]
            elif f.key in exact and section in ("geometry", "limits", ""):
                target[f.key] = float(exact[f.key])
            else:
                target[f.key] = f.to_file(value)
    return out


def parameters_yaml(
    params: LegParametersLike, exact: Mapping[str, float] | None = None, header: str = ""
) -> str:
    """YAML text of :func:`parameters_dict` (a file ``--params`` and ``load_parameters`` read).

    Args:
        params: The leg.
        exact: See :func:`parameters_dict`.
        header: Leading comment lines (one ``#`` line each).

    Returns:
        The file's text.
    """
    import yaml

    lines = "".join(f"# {line}\n" if line else "#\n" for line in header.splitlines())
    return lines + yaml.safe_dump(
        parameters_dict(params, exact), sort_keys=False, default_flow_style=None
    )
