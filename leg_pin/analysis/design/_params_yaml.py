"""A leg's parameters as the YAML text that :func:`leg_pin.model.params.load_parameters` reads back."""

from __future__ import annotations

import math
from collections.abc import Mapping

import yaml

from ...model.params import LegParameters

_GEOMETRY = (
    ("l_m", "l"),
    ("l1_m", "l1"),
    ("l5_m", "l5"),
    ("l3_m", "l3"),
    ("l6_m", "l6"),
    ("theta3_deg", "theta3"),
    ("gamma_deg", "gamma"),
    ("gamma_prime_deg", "gamma_prime"),
    ("l7_m", "l7"),
    ("l9_m", "l9"),
    ("l10_m", "l10"),
    ("x_m_m", "x_m"),
)
_LIMITS = (
    ("theta_min_deg", "theta_min"),
    ("theta_max_deg", "theta_max"),
    ("phi_min_deg", "phi_min"),
    ("phi_max_deg", "phi_max"),
    ("stroke_min_m", "stroke_min"),
    ("stroke_max_m", "stroke_max"),
)
_WITH_COM = ("barrel", "piston_rod", "crank")
_AXIAL = ("barrel", "piston_rod", "crank", "cross_rod", "end_rod", "foot", "collar")


def _value(key: str, value: float, exact: Mapping[str, float]) -> float:
    if key in exact:
        return float(exact[key])
    return math.degrees(value) if key.endswith("_deg") else float(value)


def parameters_dict(params: LegParameters, exact: Mapping[str, float] | None = None) -> dict:
    """The parameter file's structure of ``params`` (lengths in m, angles in deg).

    Args:
        params: The leg.
        exact: File key -> value to write as given (e.g. a design's angles in degrees, so that
            reading the file back gives bit-identical radians); keys as in the file
            (``"theta3_deg"``, ``"nominal_height_m"``).
    """
    exact = exact or {}
    g, lim, inertia = params.geometry, params.limits, params.inertia
    bodies: dict = {}
    for name in _AXIAL:
        body = getattr(inertia, name)
        entry = {"mass_kg": body.mass}
        if name in _WITH_COM:
            entry["com_m"] = body.com
        entry.update(i_axial_kg_m2=body.i_axial, i_t_kg_m2=body.i_t)
        bodies[name] = entry
    frame = inertia.leg_frame
    bodies["leg_frame"] = {
        "mass_kg": frame.mass,
        "com_xyz_m": list(frame.com_xyz),
        "inertia_diag_kg_m2": list(frame.inertia_diag),
    }
    return {
        "geometry": {key: _value(key, getattr(g, field), exact) for key, field in _GEOMETRY},
        "limits": {key: _value(key, getattr(lim, field), exact) for key, field in _LIMITS},
        "inertia": bodies,
        "gravity_m_s2": params.gravity,
        "nominal_height_m": _value("nominal_height_m", params.nominal_height, exact),
    }


def parameters_yaml(params: LegParameters, exact: Mapping[str, float] | None = None, header: str = "") -> str:
    """YAML text of :func:`parameters_dict`, with ``header`` as leading comment lines."""
    lines = "".join(f"# {line}\n" if line else "#\n" for line in header.splitlines())
    return lines + yaml.safe_dump(parameters_dict(params, exact), sort_keys=False, default_flow_style=None)
