"""The leg's parameters: one validated source of truth, loaded from a YAML file.

The packaged file ``leg_pin/data/hybrid_leg.yaml`` holds the paper's values and the assumed
ones, each with its meaning. Everything else (the URDF, the analytic model) is derived from a
:class:`LegParameters` instance, so a study that varies a parameter varies it everywhere.

Lengths are in metres, masses in kilograms, inertias in kg m^2. The file gives angles in
degrees (keys ending in ``_deg``); the dataclasses hold radians. The file's keys, units and
per-value checks are defined once, in :mod:`leg_pin.model.schema`: the reader here
(:func:`load_parameters`, :func:`parameters_from_dict`), the writer (:func:`parameters_yaml`,
re-exported from there) and the design variables follow it.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from .._text import short_repr
from .._yaml import load_strict_yaml, parse_strict_yaml
from ..errors import ParameterError, ParameterFileError
from .schema import (
    BODIES,
    GEOMETRY,
    LIMITS,
    TOP,
    TOP_KEYS,
    _check_keys,
    read_section,
    replace_key,
    replace_paths,
    sections,
)
from .schema import parameters_dict as parameters_dict  # the writer, re-exported
from .schema import parameters_yaml as parameters_yaml

DEFAULT_PARAMETERS_FILE = "hybrid_leg.yaml"


@dataclass(frozen=True)
class Geometry:
    """Link lengths and fixed angles (paper symbols kept as names).

    Attributes:
        l: Pantograph side |OF| = |OE| = |FG| = |GJ| = |EG| = |GH| = |HI| = |JI| [m].
        l1: Crank arm |OA| [m].
        l5: Crank arm |OD| [m].
        l3: Frame segment |BC| [m].
        l6: Frame segment |OC| along +X [m].
        theta3: Angle of BC [rad]; B = C + l3 (-cos theta3, 0, sin theta3) in the leg plane.
        gamma: Angle DOE of crank ODE [rad].
        gamma_prime: Angle AOF of crank AOF [rad].
        l7: Lateral crank |MK| [m] (assumed).
        l9: Height of the swing-cylinder base N above the hip axis [m] (assumed).
        l10: Lateral offset of N from the hip axis [m] (assumed).
        x_m: X coordinate of M, the lateral four-bar's plane [m] (assumed).
    """

    l: float
    l1: float
    l5: float
    l3: float
    l6: float
    theta3: float
    gamma: float
    gamma_prime: float
    l7: float
    l9: float
    l10: float
    x_m: float


@dataclass(frozen=True)
class Limits:
    """Joint-space limits of the leg.

    Attributes:
        theta_min: Smallest pantograph half-angle [rad] (leg stretched).
        theta_max: Largest pantograph half-angle [rad] (leg folded).
        phi_min: Smallest hip roll [rad].
        phi_max: Largest hip roll [rad].
        stroke_min: Shortest cylinder length, pivot to pivot [m].
        stroke_max: Longest cylinder length, pivot to pivot [m].
    """

    theta_min: float
    theta_max: float
    phi_min: float
    phi_max: float
    stroke_min: float
    stroke_max: float


@dataclass(frozen=True)
class AxialBody:
    """Inertial data of an axisymmetric body.

    Attributes:
        mass: Mass [kg].
        i_axial: Moment of inertia about the body's axis, at its centre of mass [kg m^2].
        i_t: Moment of inertia about a transverse axis, at its centre of mass [kg m^2].
        com: Distance of the centre of mass along the axis from the body's reference pivot
            [m] (barrel: from its base pivot; piston rod: from its rod-end pivot; crank: from
            O). ``None`` where the centre of mass is fixed by the design (G, mid-point, I).
    """

    mass: float
    i_axial: float
    i_t: float
    com: float | None = None

    @property
    def com_from_pivot_m(self) -> float:
        """The ``com`` of a body that has one (barrel, piston rod, crank) [m].

        Returns:
            Distance of the centre of mass along the axis from the body's reference pivot [m].

        Raises:
            ParameterError: The body has no ``com`` (its centre of mass is fixed by the design).
        """
        if self.com is None:
            raise ParameterError("this body has no com: its centre of mass is fixed by the design")
        return self.com


@dataclass(frozen=True)
class FrameBody:
    """Inertial data of the leg frame, given in hip axes.

    Attributes:
        mass: Mass [kg].
        com_xyz: Centre of mass in the hip frame at phi = 0 [m].
        inertia_diag: Principal moments about the centre of mass, hip axes [kg m^2].
    """

    mass: float
    com_xyz: tuple[float, float, float]
    inertia_diag: tuple[float, float, float]


@dataclass(frozen=True)
class Inertia:
    """Inertial data of every body type of the leg (see the YAML file for each meaning)."""

    barrel: AxialBody
    piston_rod: AxialBody
    crank: AxialBody
    cross_rod: AxialBody
    end_rod: AxialBody
    foot: AxialBody
    collar: AxialBody
    leg_frame: FrameBody

    def total_mass(self) -> float:
        """Mass of the whole leg [kg].

        Returns:
            3 barrels, 3 rods, 2 cranks, 2 + 2 rods, foot, collar and leg frame together [kg].
        """
        return (
            3 * (self.barrel.mass + self.piston_rod.mass)
            + 2 * (self.crank.mass + self.cross_rod.mass + self.end_rod.mass)
            + self.foot.mass
            + self.collar.mass
            + self.leg_frame.mass
        )


@dataclass(frozen=True)
class LegParameters:
    """All parameters of one hybrid leg.

    Attributes:
        geometry: Link lengths and fixed angles.
        limits: Joint-space limits.
        inertia: Inertial data per body type.
        gravity: Magnitude of gravity, acting along -Z [m/s^2].
        nominal_height: Stance foot point is (0, 0, -nominal_height) in the hip frame [m].
    """

    geometry: Geometry
    limits: Limits
    inertia: Inertia
    gravity: float
    nominal_height: float

    def replace(self, **changes: Any) -> LegParameters:
        """Copy with fields changed at any depth (``section__field``), then re-validated.

        Example: ``params.replace(geometry__l7=0.12, nominal_height=0.75, inertia__foot__mass=0.9)``.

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
        """Copy with every mass and inertia multiplied by ``factor`` (geometry unchanged).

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
            raise ParameterError(f"mass scale factor must be finite and > 0, got {short_repr(factor)}")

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
            masses in kg, inertias in kg m^2, gravity in m/s^2).
        source: Name used in error messages (e.g. the file path).

    Returns:
        The validated parameters (SI units, radians).

    Raises:
        ParameterError: Missing or unknown key, non-numeric, non-finite or non-physical value.
    """
    _check_keys(source, raw, set(TOP_KEYS))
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
    params = LegParameters(geometry=geometry, limits=limits, inertia=Inertia(**bodies), **top)
    validate(params, source)
    return params


#: How far the leg frame's centre of mass may lie outside the box of its pivots O, C, B, M, K [m]
#: (plates and bosses around the pivots).
FRAME_COM_MARGIN_M = 0.05


def validate(params: LegParameters, source: str = "parameters") -> None:
    """Check that the parameters describe a physical, assemblable leg.

    Args:
        params: The parameters to check.
        source: Name used in error messages (e.g. the file path).

    Raises:
        ParameterError: naming the offending parameter, its value and the violated limit.
    """
    from ._validate import check_parameters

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
        text = resources.files("leg_pin").joinpath("data").joinpath(DEFAULT_PARAMETERS_FILE).read_text()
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
    """``params``, or the packaged defaults when ``None`` (the one home of every function's default).

    Args:
        params: The leg's parameters, or ``None`` for :func:`default_parameters`.

    Returns:
        The parameters to use.
    """
    return default_parameters() if params is None else params


_DEFAULT: LegParameters | None = None
