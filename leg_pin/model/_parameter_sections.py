"""The sections of the leg's parameters (geometry, limits, inertia, hydraulics) and their shape.

:class:`~leg_pin.model.params.LegParameters` holds one of each section. Its methods call the
schema (:mod:`leg_pin.model.schema`) and the checks behind :func:`~leg_pin.model.params.validate`
(the private ``_validate``), so it sits above them and they name it by its shape,
:class:`LegParametersLike`. The sections sit below all three; :mod:`leg_pin.model.params`
re-exports every name here. Lengths in metres, angles in radians, masses in kilograms, inertias
in kg m^2. The hydraulic actuator's numbers are :mod:`leg_pin.hydraulics.spec`'s dataclasses,
gathered here in :class:`Hydraulics`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

from ..errors import ParameterError
from ..hydraulics.spec import CylinderSpec, ValveSpec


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
class Hydraulics:
    """The hydraulic actuator of every cylinder of the leg: the cylinder and its servo valve.

    Each validates itself on construction (raising :class:`~leg_pin.errors.HydraulicsError`
    naming the value and the limit it breaks). The defaults are the project's cylinder (32 mm
    bore, 20 mm rod, 21 MPa supply) and valve; a parameter file without a ``hydraulics`` section
    gets them.

    Attributes:
        cylinder: Bore, rod, pressures, volumes, bulk moduli, friction, leakage, cavitation and
            relief of each of the three (identical) cylinders.
        valve: Rated flow and drop, spool bandwidth and damping, leakage of each servo valve.
    """

    cylinder: CylinderSpec = field(default_factory=CylinderSpec)
    valve: ValveSpec = field(default_factory=ValveSpec)


class LegParametersLike(Protocol):
    """What the schema and the checks read of a leg's parameters.

    In practice a :class:`~leg_pin.model.params.LegParameters`.

    That class is defined above the modules that read it (its methods call them), so they name it
    by this shape; a type checker accepts a ``LegParameters`` wherever this is asked for.
    """

    @property
    def geometry(self) -> Geometry:
        """Link lengths and fixed angles."""
        ...

    @property
    def limits(self) -> Limits:
        """Joint-space limits."""
        ...

    @property
    def inertia(self) -> Inertia:
        """Inertial data per body type."""
        ...

    @property
    def gravity(self) -> float:
        """Magnitude of gravity, acting along -Z [m/s^2]."""
        ...

    @property
    def nominal_height(self) -> float:
        """Stance foot point is (0, 0, -nominal_height) in the hip frame [m]."""
        ...

    @property
    def hydraulics(self) -> Hydraulics:
        """The hydraulic actuator's numbers (cylinder and valve)."""
        ...
