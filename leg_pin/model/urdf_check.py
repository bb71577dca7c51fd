"""Physical checks of the inertials a loader reads from a URDF.

urdfdom (under ``pin.buildModelFromUrdf``) accepts a negative mass, a negative or
triangle-violating inertia, and drops an ``<inertial>`` whose mass it cannot parse (``nan``,
``heavy``) with only a message on stderr, so the link loads massless. Two independent checks close
that gap:

* :func:`read_urdf_inertials` parses the file itself (expat, a DOCTYPE and so every entity refused,
  nothing fetched) and checks each link's ``<inertial>``: mass a finite number >= 0, inertia six
  finite numbers forming a positive-definite matrix whose principal moments satisfy the triangle
  inequality (each <= the sum of the other two), centre of mass finite. A link with mass 0 and
  inertia 0 is a massless frame and is accepted; mass 0 with a non-zero inertia is not.
* :func:`check_model_inertias` checks every body inertia of the built Pinocchio model the same way,
  and that the model's total mass equals the file's (an inertial the parser dropped shows there).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._util.text import shorten
from .._util.xml import parse_xml
from ..errors import ModelFileError

_INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
#: Relative slack of the positive-definiteness and triangle-inequality tests (rounding of written
#: values).
INERTIA_RTOL = 1e-9
#: Largest relative difference between the file's and the model's total mass.
MASS_RTOL = 1e-9


@dataclass(frozen=True)
class LinkInertial:
    """One link's ``<inertial>`` as read from the file.

    Attributes:
        link: Link name.
        mass: Mass [kg].
        inertia: Inertia matrix about the centre of mass, link axes [kg m^2], (3, 3).
        com: Centre of mass in the link frame [m], (3,).
    """

    link: str
    mass: float
    inertia: np.ndarray
    com: np.ndarray


def _float(where: str, text: str | None) -> float:
    if text is None:
        raise ModelFileError(f"{where} is missing")
    try:
        value = float(text)
    except ValueError:
        raise ModelFileError(f"{where} = {shorten(repr(text))} is not a number") from None
    if not math.isfinite(value):
        raise ModelFileError(f"{where} = {shorten(repr(text))} is not finite")
    return value


def check_inertia(where: str, mass: float, inertia: np.ndarray) -> None:
    """Check one body's mass and rotational inertia (about its centre of mass).

    Args:
        where: What the body is, for messages (e.g. ``"URDF x.urdf: link foot"``).
        mass: Mass [kg].
        inertia: Inertia matrix about the centre of mass [kg m^2], (3, 3).

    Raises:
        ModelFileError: A non-finite or negative mass; a non-finite, non-symmetric or not
            positive-definite inertia, or one violating the triangle inequality; zero mass with a
            non-zero inertia. The message names the body and the values.
    """
    if not math.isfinite(mass) or mass < 0.0:
        raise ModelFileError(f"{where}: mass {mass!r} kg must be finite and >= 0")
    inertia = np.asarray(inertia, dtype=float)
    if not np.isfinite(inertia).all():
        raise ModelFileError(
            f"{where}: inertia is not finite: {np.array2string(inertia.ravel(), precision=4)}"
        )
    scale = float(np.abs(inertia).max())
    if mass == 0.0:
        if scale != 0.0:
            raise ModelFileError(
                f"{where}: mass 0 with a non-zero inertia (largest entry {scale:g} kg m^2): "
                "a massless frame needs inertia 0, a body a positive mass"
            )
        return
    if not np.allclose(inertia, inertia.T, rtol=0.0, atol=INERTIA_RTOL * scale):
        raise ModelFileError(f"{where}: inertia matrix is not symmetric")
    moments = np.linalg.eigvalsh(0.5 * (inertia + inertia.T))
    shown = ", ".join(f"{m:.6g}" for m in moments)
    if moments[0] <= INERTIA_RTOL * scale:
        raise ModelFileError(
            f"{where}: inertia is not positive definite (principal moments {shown} kg m^2)"
        )
    if moments[2] > moments[0] + moments[1] + INERTIA_RTOL * scale:
        raise ModelFileError(
            f"{where}: principal moments {shown} kg m^2 violate the triangle inequality "
            "(each must be <= the sum of the other two)"
        )


def read_urdf_inertials(text: str | bytes, where: str) -> list[LinkInertial]:
    """Parse a URDF's ``<inertial>`` elements and check each (see the module docstring).

    Args:
        text: The URDF (XML) text.
        where: Name of the file, for messages.

    Returns:
        One :class:`LinkInertial` per link that has an ``<inertial>``, in file order.

    Raises:
        ModelFileError: The XML is malformed or has a DOCTYPE (DTDs and entities are refused), a
            link has more than one ``<inertial>``, or an inertial fails :func:`check_inertia`.
    """
    stack: list[str] = []
    link: list[str] = [""]
    found: list[dict[str, Any]] = []

    def start(tag: str, attrs: dict[str, str]) -> None:
        stack.append(tag)
        if stack == ["robot", "link"]:
            link[0] = attrs.get("name", "?")
        elif stack == ["robot", "link", "inertial"]:
            if found and found[-1]["link"] == link[0]:
                raise ModelFileError(
                    f"{where}: link {shorten(link[0])} has more than one <inertial>"
                )
            found.append({"link": link[0]})
        elif (
            stack[:3] == ["robot", "link", "inertial"]
            and len(stack) == 4
            and tag in ("mass", "inertia", "origin")
        ):
            found[-1][tag] = dict(attrs)

    def end(tag: str) -> None:
        stack.pop()

    parse_xml(text, where, "a URDF", start, end)
    out = []
    for entry in found:
        name = f"{where}: link {shorten(str(entry['link']))}"
        if "mass" not in entry:
            raise ModelFileError(f"{name}: <inertial> has no <mass>")
        mass = _float(f"{name}: <mass value>", entry["mass"].get("value"))
        if "inertia" not in entry:
            raise ModelFileError(f"{name}: <inertial> has no <inertia>")
        values = {
            k: _float(f"{name}: <inertia {k}>", entry["inertia"].get(k)) for k in _INERTIA_KEYS
        }
        matrix = np.array(
            [
                [values["ixx"], values["ixy"], values["ixz"]],
                [values["ixy"], values["iyy"], values["iyz"]],
                [values["ixz"], values["iyz"], values["izz"]],
            ]
        )
        com = np.zeros(3)
        origin = entry.get("origin", {})
        if "xyz" in origin:
            parts = origin["xyz"].split()
            if len(parts) != 3:
                raise ModelFileError(
                    f"{name}: <origin xyz> = {shorten(repr(origin['xyz']))} needs 3 numbers"
                )
            com = np.array([_float(f"{name}: <origin xyz>", p) for p in parts])
        if "rpy" in origin:
            parts = origin["rpy"].split()
            if len(parts) != 3:
                raise ModelFileError(
                    f"{name}: <origin rpy> = {shorten(repr(origin['rpy']))} needs 3 numbers"
                )
            for p in parts:
                _float(f"{name}: <origin rpy>", p)
        check_inertia(name, mass, matrix)
        out.append(LinkInertial(str(entry["link"]), mass, matrix, com))
    return out


def check_model_inertias(model: Any, where: str, expected_mass_kg: float | None = None) -> None:
    """Check every body inertia of a Pinocchio model, and its total mass against the file's.

    Args:
        model: A ``pin.Model`` (bodies of links joined by fixed joints are already merged).
        where: Name of the file, for messages.
        expected_mass_kg: Total of the file's link masses [kg] (from :func:`read_urdf_inertials`),
            or ``None`` to skip that comparison.

    Raises:
        ModelFileError: A body fails :func:`check_inertia` (named by its joint), or the model's
            total mass differs from the file's: the parser dropped an ``<inertial>``.
    """
    total = 0.0
    for index, inertia in enumerate(model.inertias):
        joint = model.names[index]
        mass = float(inertia.mass)
        if not np.isfinite(inertia.lever).all():
            raise ModelFileError(f"{where}: body of joint {joint}: centre of mass is not finite")
        check_inertia(f"{where}: body of joint {joint}", mass, np.asarray(inertia.inertia))
        total += mass
    if expected_mass_kg is not None and abs(total - expected_mass_kg) > MASS_RTOL * max(
        abs(expected_mass_kg), 1.0
    ):
        raise ModelFileError(
            f"{where}: the loaded model weighs {total:.6g} kg "
            f"but the file's links total {expected_mass_kg:.6g} kg: "
            "the URDF parser dropped an <inertial> (see its messages above)"
        )
