"""The numbers of a hydraulic actuator: a differential cylinder, its oil and lines, its valve.

Every number the actuator model uses is a named field here, with its unit in the name; the
defaults are the project's cylinder (32 mm bore, 20 mm rod, 21 MPa supply) and the valve chosen
for the gaits (see :class:`ValveSpec`). Pressures are gauge pressures [Pa] (the return line at
0 Pa), so the lowest physical pressure, an absolute zero less the oil's vapour pressure, is about
-1e5 Pa.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from ..errors import HydraulicsError

#: Cylinder bore (piston diameter) [m].
BORE_M = 0.032
#: Piston-rod diameter [m].
ROD_M = 0.020
#: Supply pressure [Pa] (21 MPa).
SUPPLY_PA = 21.0e6
#: Return (tank) pressure [Pa], gauge.
RETURN_PA = 0.0

#: Litres per minute in m^3/s.
L_PER_MIN = 1.0e-3 / 60.0


def _check_numbers(spec: object) -> None:
    """Convert every field of a spec dataclass to float; refuse non-numbers and non-finite ones."""
    for field in fields(spec):  # type: ignore[arg-type]
        value = getattr(spec, field.name)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            try:
                value = float(value)
            except (TypeError, ValueError):
                raise HydraulicsError(f"{field.name} must be a number, got {value!r}") from None
        if not math.isfinite(float(value)):
            raise HydraulicsError(f"{field.name} must be finite, got {value!r}")
        object.__setattr__(spec, field.name, float(value))


def _require(ok: bool, name: str, value: float, limit: str) -> None:
    """Raise a HydraulicsError naming the value and the limit it breaks, unless ``ok``."""
    if not ok:
        raise HydraulicsError(f"{name} = {value!r} breaks the limit {limit}")


@dataclass(frozen=True)
class CylinderSpec:
    """A differential (single-rod) hydraulic cylinder, its lines, its oil and its supply.

    The same for all three cylinders of a leg. Volumes: the cap chamber holds
    ``dead_volume_cap_m3 + A_cap (l - stroke_min)`` and the annulus
    ``dead_volume_annulus_m3 + A_ann (stroke_max - l)``, each plus ``line_volume_m3`` of oil in the
    manifold and line between the valve and the chamber. The effective bulk modulus of a chamber
    puts the oil and the line's compliance in series:
    1 / beta_eff = 1 / beta_oil + (V_line / V) / beta_line.

    Attributes:
        bore_m: Bore (piston diameter) [m], > 0.
        rod_m: Rod diameter [m], 0 < rod_m < bore_m.
        supply_pa: Supply pressure p_s [Pa], > return_pa.
        return_pa: Return pressure p_r [Pa], >= 0 (gauge).
        dead_volume_cap_m3: Cap chamber volume at the shortest length [m^3], > 0.
        dead_volume_annulus_m3: Annulus chamber volume at the longest length [m^3], > 0.
        line_volume_m3: Oil between the valve and each chamber [m^3], >= 0.
        oil_bulk_modulus_pa: Bulk modulus of the oil beta_oil [Pa], > 0 (mineral oil
            1.4-1.6 GPa; entrained air lowers it).
        line_bulk_modulus_pa: Effective bulk modulus of the line's wall beta_line [Pa], > 0.
        coulomb_friction_n: Seal friction at speed [N], >= 0.
        viscous_friction_n_s_m: Viscous friction [N s/m], >= 0.
        friction_speed_m_s: Speed over which the Coulomb friction rises (tanh smoothing) [m/s], > 0.
        piston_leakage_m3_s_pa: Laminar leakage across the piston seal [m^3/(s Pa)], >= 0.
        cavitation_pa: Lowest chamber pressure (gauge) [Pa]: the oil's vapour pressure less the
            atmosphere, in (-1.013e5, return_pa). A chamber driven below it cavitates: held at
            it, and counted.
        relief_pa: Opening pressure of the chambers' relief valves [Pa], > supply_pa: a chamber
            compressed above it vents to return, and is counted.
    """

    bore_m: float = BORE_M
    rod_m: float = ROD_M
    supply_pa: float = SUPPLY_PA
    return_pa: float = RETURN_PA
    dead_volume_cap_m3: float = 5.0e-6
    dead_volume_annulus_m3: float = 5.0e-6
    line_volume_m3: float = 3.0e-6
    oil_bulk_modulus_pa: float = 1.4e9
    line_bulk_modulus_pa: float = 5.0e9
    coulomb_friction_n: float = 40.0
    viscous_friction_n_s_m: float = 300.0
    friction_speed_m_s: float = 2.0e-3
    piston_leakage_m3_s_pa: float = 0.0
    cavitation_pa: float = -0.95e5
    relief_pa: float = 25.0e6

    def __post_init__(self) -> None:
        """Convert the fields to float and check their limits.

        Raises:
            HydraulicsError: A field is not a finite number or breaks its limit (named with the
                limit), or the supply gives no pulling force.
        """
        _check_numbers(self)
        _require(self.bore_m > 0.0, "bore_m", self.bore_m, "bore_m > 0 m")
        _require(
            0.0 < self.rod_m < self.bore_m,
            "rod_m",
            self.rod_m,
            f"0 < rod_m < bore_m = {self.bore_m!r} m",
        )
        _require(self.return_pa >= 0.0, "return_pa", self.return_pa, "return_pa >= 0 Pa")
        _require(
            self.supply_pa > self.return_pa,
            "supply_pa",
            self.supply_pa,
            f"supply_pa > return_pa = {self.return_pa!r} Pa",
        )
        if self.max_retract_force_n <= 0.0:
            raise HydraulicsError(
                f"supply_pa = {self.supply_pa!r} Pa with return_pa = {self.return_pa!r} Pa gives "
                "no pulling force (need supply_pa A_ann > return_pa A_cap)"
            )
        for name in ("dead_volume_cap_m3", "dead_volume_annulus_m3"):
            _require(getattr(self, name) > 0.0, name, getattr(self, name), f"{name} > 0 m^3")
        for name in (
            "line_volume_m3",
            "coulomb_friction_n",
            "viscous_friction_n_s_m",
            "piston_leakage_m3_s_pa",
        ):
            _require(getattr(self, name) >= 0.0, name, getattr(self, name), f"{name} >= 0")
        for name in ("oil_bulk_modulus_pa", "line_bulk_modulus_pa", "friction_speed_m_s"):
            _require(getattr(self, name) > 0.0, name, getattr(self, name), f"{name} > 0")
        _require(
            -1.013e5 < self.cavitation_pa < self.return_pa,
            "cavitation_pa",
            self.cavitation_pa,
            f"-1.013e5 Pa < cavitation_pa < return_pa = {self.return_pa!r} Pa",
        )
        _require(
            self.relief_pa > self.supply_pa,
            "relief_pa",
            self.relief_pa,
            f"relief_pa > supply_pa = {self.supply_pa!r} Pa",
        )

    @property
    def cap_area_m2(self) -> float:
        """Piston (cap side) area pi bore^2 / 4 [m^2]."""
        return 0.25 * math.pi * self.bore_m**2

    @property
    def annulus_area_m2(self) -> float:
        """Annulus (rod side) area pi (bore^2 - rod^2) / 4 [m^2]."""
        return 0.25 * math.pi * (self.bore_m**2 - self.rod_m**2)

    @property
    def max_extend_force_n(self) -> float:
        """Largest pushing force p_s A_cap - p_r A_ann [N] (the stall force, friction aside)."""
        return self.supply_pa * self.cap_area_m2 - self.return_pa * self.annulus_area_m2

    @property
    def max_retract_force_n(self) -> float:
        """Largest pulling force p_s A_ann - p_r A_cap [N] (the stall force, friction aside)."""
        return self.supply_pa * self.annulus_area_m2 - self.return_pa * self.cap_area_m2


@dataclass(frozen=True)
class ValveSpec:
    """A four-way, critical-centre servo valve: its rated flow, its spool dynamics, its leakage.

    The default is a valve of the size of Moog's 30 Series micro servo valves (the Type 30
    catalogue lists the Series 30 at 12 L/min rated flow at a 210 bar valve drop, 0.19 kg). The
    fastest flows are the swing's, not the stance's: at full travel an unloaded cylinder moves
    at 0.318 m/s extending with this valve and 0.115 m/s with a HyQ-size one (2.5 L/min at
    70 bar), while the walk's swing asks 0.144 m/s at step 0.3 m and 0.265 m/s at 0.6 m. The
    HyQ-size valve carries the 0.3 m walk (its swing valves at full travel 14 % of the time) but
    not the 0.6 m one (forces at their limit 10.6 % of the time, cavitation); this one reaches
    full travel at 0.6 m only briefly (0.12 s in 10 s): about the smallest that carries the
    gaits (docs/walking.md). The spool's bandwidth is an assumption of this model (the
    catalogue text available gives none): a second-order spool with its 90-degree phase lag at
    ``bandwidth_hz``, damping ``damping_ratio``.

    Flow through each metering land: Q = K_v x sqrt(dp), x the spool in [-1, 1] and dp the drop
    across the land; K_v = rated_flow / sqrt(rated_drop / 2) (the rated drop is the whole valve's,
    both lands in series). Below ``laminar_drop_pa`` the square root turns into a cubic that is
    linear at zero (the laminar regime), so the flow is smooth and finite-slope everywhere.
    Leakage: each land passes ``leakage_m3_s_pa`` dp at any spool position.

    Attributes:
        rated_flow_m3_s: Flow at full spool and the rated valve drop [m^3/s], > 0.
        rated_drop_pa: Valve pressure drop at the rated flow, both lands [Pa], > 0.
        bandwidth_hz: Spool natural frequency (90-degree phase lag) [Hz], > 0.
        damping_ratio: Spool damping ratio [-], > 0.
        leakage_m3_s_pa: Laminar leakage of each land [m^3/(s Pa)], >= 0.
        laminar_drop_pa: Pressure drop below which the land's flow is laminar [Pa], > 0.
    """

    rated_flow_m3_s: float = 12.0 * L_PER_MIN
    rated_drop_pa: float = 21.0e6
    bandwidth_hz: float = 200.0
    damping_ratio: float = 0.7
    leakage_m3_s_pa: float = 2.0e-13
    laminar_drop_pa: float = 1.0e5

    def __post_init__(self) -> None:
        """Convert the fields to float and check their limits.

        Raises:
            HydraulicsError: A field is not a finite number or breaks its limit.
        """
        _check_numbers(self)
        for name in (
            "rated_flow_m3_s",
            "rated_drop_pa",
            "bandwidth_hz",
            "damping_ratio",
            "laminar_drop_pa",
        ):
            _require(getattr(self, name) > 0.0, name, getattr(self, name), f"{name} > 0")
        _require(
            self.leakage_m3_s_pa >= 0.0,
            "leakage_m3_s_pa",
            self.leakage_m3_s_pa,
            "leakage_m3_s_pa >= 0",
        )

    @property
    def flow_gain(self) -> float:
        """K_v: one land's flow per unit spool and per sqrt(Pa) [m^3/(s sqrt(Pa))]."""
        return self.rated_flow_m3_s / math.sqrt(0.5 * self.rated_drop_pa)

    @property
    def omega_rad_s(self) -> float:
        """Spool natural frequency 2 pi bandwidth_hz [rad/s]."""
        return 2.0 * math.pi * self.bandwidth_hz
