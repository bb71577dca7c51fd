"""What makes leg parameters physical (the implementation of ``validate``).

The structure, the per-value checks of the schema, the limits' order, inertias within the triangle
inequality, centres of mass inside their bodies, a reachable stance, finite cylinder forces (the
hydraulic numbers' own limits are checked by their dataclasses, on creation). Every reader,
``replace`` and ``with_mass_scale`` call it through :func:`leg_pin.model.params.validate`; each
message names the parameter, its value and the broken limit. The class check is ``validate``'s own:
:class:`~leg_pin.model.params.LegParameters` sits above this module (its methods call it), which
reads it by its shape (:class:`~leg_pin.model._parameter_sections.LegParametersLike`).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from .._util.text import short_repr
from ..errors import ParameterError
from ..hydraulics.spec import CylinderSpec, ValveSpec
from ._parameter_sections import (
    AxialBody,
    FrameBody,
    Geometry,
    Hydraulics,
    Inertia,
    LegParametersLike,
    Limits,
)
from .schema import _number, check_values

#: How far the leg frame's centre of mass may lie outside the box of its pivots O, C, B, M, K [m]
#: (plates and bosses around the pivots).
FRAME_COM_MARGIN_M = 0.05

#: Dataclass of each section field (the rest are numbers, triples or ``com`` = number or None).
_SECTIONS: dict[str, type] = {
    "geometry": Geometry,
    "limits": Limits,
    "inertia": Inertia,
    **{f.name: AxialBody for f in dataclasses.fields(Inertia) if f.name != "leg_frame"},
    "leg_frame": FrameBody,
    "hydraulics": Hydraulics,
    "cylinder": CylinderSpec,
    "valve": ValveSpec,
}
#: The sections made of sections.
_NESTED = (Inertia, Hydraulics)


def _check_structure(params: Any, source: str) -> None:
    """Every section is its dataclass and every value a real number (not a bool), any depth.

    ``params`` is a ``LegParameters`` (:func:`~leg_pin.model.params.validate` checks its class):
    its sections (geometry, limits, inertia, hydraulics) and its numbers (gravity, nominal height).
    """
    for f in dataclasses.fields(params):
        path = f"{source}: {f.name}"
        if f.name in _SECTIONS:
            _check_section(getattr(params, f.name), _SECTIONS[f.name], path)
        else:
            _number(path, getattr(params, f.name))


def _check_section(obj: Any, cls: type, where: str) -> None:
    """A section is its dataclass and every value a real number (not a bool).

    The same holds for the inertia's bodies and the hydraulics' cylinder and valve.
    """
    if not isinstance(obj, cls):
        raise ParameterError(f"{where} = {short_repr(obj)}: expected {cls.__name__}")
    for f in dataclasses.fields(cls):
        value = getattr(obj, f.name)
        path = f"{where}.{f.name}"
        if cls in _NESTED:
            _check_section(value, _SECTIONS[f.name], path)
        elif f.name in ("com_xyz", "inertia_diag"):
            if not isinstance(value, tuple) or len(value) != 3:
                raise ParameterError(f"{path} = {short_repr(value)}: expected a tuple of 3 numbers")
            for i, v in enumerate(value):
                _number(f"{path}[{i}]", v)
        elif not (f.name == "com" and value is None):
            _number(path, value)


def _check_body_extents(params: LegParametersLike, source: str) -> None:
    """Each centre of mass lies within its body.

    A crank's on its arm, the leg frame's near its pivots.
    """
    g = params.geometry
    crank = params.inertia.crank
    if crank.com is not None and crank.com > g.l:
        raise ParameterError(
            f"{source}: inertia.crank.com = {crank.com!r} m: outside the crank, "
            f"whose arm OF (OE) is l = {g.l!r} m long (need 0 < com <= l)"
        )
    b = (g.l6 - g.l3 * math.cos(g.theta3), g.l3 * math.sin(g.theta3))
    xs, zs = (
        (0.0, g.l6, b[0], g.x_m, g.x_m),
        (0.0, 0.0, b[1], 0.0, g.l7),
    )  # O, C, B, M, K at phi = 0
    margin = FRAME_COM_MARGIN_M
    box = (
        (min(xs) - margin, max(xs) + margin),
        (-margin, margin),
        (min(zs) - margin, max(zs) + margin),
    )
    com = params.inertia.leg_frame.com_xyz
    for axis, value, (lo, hi) in zip("xyz", com, box, strict=True):
        if not lo <= value <= hi:
            raise ParameterError(
                f"{source}: inertia.leg_frame.com_xyz_m = {list(com)!r} m: {axis} = {value!r} m "
                f"lies outside the leg frame, whose pivots O, C, B, M, K span {axis} in "
                f"[{lo + margin:.4g}, {hi - margin:.4g}] m "
                f"(limit: within {margin:g} m of that range)"
            )


def _check_cylinder_forces(cylinder: CylinderSpec, source: str) -> None:
    """The cylinder's largest push and pull are finite (huge pressures or bores overflow)."""
    for what, force in (
        ("push", cylinder.max_extend_force_n),
        ("pull", cylinder.max_retract_force_n),
    ):
        if not math.isfinite(force):
            raise ParameterError(
                f"{source}: hydraulics.cylinder: supply_pa = {cylinder.supply_pa!r} Pa on "
                f"bore_m = {cylinder.bore_m!r} m gives a {what} force of {force!r} N: "
                "must be finite"
            )


def check_parameters(params: LegParametersLike, source: str = "parameters") -> None:
    """Check that the parameters describe a physical, assemblable leg.

    Args:
        params: The parameters to check, a ``LegParameters`` (:func:`~leg_pin.model.params.validate`
            checks the class, then calls this).
        source: Name used in error messages (e.g. the file path).

    Raises:
        ParameterError: naming the offending parameter, its value and the violated limit.
    """
    _check_structure(params, source)
    check_values(params, source)
    g, lim = params.geometry, params.limits
    if not 0.0 < lim.theta_min < lim.theta_max < math.pi / 2:
        raise ParameterError(
            f"{source}: limits theta_min = {math.degrees(lim.theta_min):g} deg, theta_max = "
            f"{math.degrees(lim.theta_max):g} deg: need 0 < theta_min < theta_max < 90 deg"
        )
    if not -math.pi / 2 < lim.phi_min < lim.phi_max < math.pi / 2:
        raise ParameterError(
            f"{source}: limits phi_min = {math.degrees(lim.phi_min):g} deg, phi_max = "
            f"{math.degrees(lim.phi_max):g} deg: need -90 < phi_min < phi_max < 90 deg"
        )
    if not lim.stroke_min < lim.stroke_max:
        raise ParameterError(
            f"{source}: limits stroke_min = {lim.stroke_min!r} m, "
            f"stroke_max = {lim.stroke_max!r} m: "
            "need stroke_min < stroke_max"
        )
    for body in dataclasses.fields(Inertia):
        entry = getattr(params.inertia, body.name)
        where = f"{source}: inertia.{body.name}"
        if isinstance(entry, FrameBody):
            a, b, c = entry.inertia_diag
            if a > b + c or b > a + c or c > a + b:
                raise ParameterError(
                    f"{where}.inertia_diag = {entry.inertia_diag!r}: violates the triangle "
                    "inequality of principal moments (each <= sum of the other two)"
                )
        elif entry.i_axial > 2.0 * entry.i_t:
            raise ParameterError(
                f"{where}: i_axial = {entry.i_axial!r} > 2 i_t = {2 * entry.i_t!r}: not a physical "
                "axisymmetric body (triangle inequality)"
            )
    for name in ("barrel", "piston_rod"):
        com = getattr(params.inertia, name).com
        if com >= lim.stroke_max:
            raise ParameterError(
                f"{source}: inertia.{name}.com = {com!r} m: must be shorter than the longest "
                f"cylinder length stroke_max = {lim.stroke_max!r} m"
            )
    _check_body_extents(params, source)
    _check_cylinder_forces(params.hydraulics.cylinder, source)
    reach = 4.0 * g.l
    if (
        not 4 * g.l * math.cos(lim.theta_max)
        < params.nominal_height
        < reach * math.cos(lim.theta_min)
    ):
        raise ParameterError(
            f"{source}: nominal_height = {params.nominal_height!r} m: "
            "outside the leg's length range 4 l cos(theta) = "
            f"[{reach * math.cos(lim.theta_max):.4f}, {reach * math.cos(lim.theta_min):.4f}] m"
        )
